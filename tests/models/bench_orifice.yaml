# The flow stand with a sharp-edged orifice for the valve: dp = rho/2
# (Q / (Cd A))^2 in the turbulent range, the same on the rising and the
# falling ramp (H = 0): a closed form for `damper bench --data`.
name: bench_orifice
components:
  pump:  {type: flow_source, Q: 0}
  valve: {type: orifice, A: 10 mm^2, Cd: 0.7, rho: 860 kg/m^3}
  tank:  {type: pressure_source, p: 0 bar}
connections:
  up:   [pump.a, valve.a]
  down: [valve.b, tank.a]
solver: {t_end: 1 s, dt_out: 1 ms, rtol: 1e-7}
