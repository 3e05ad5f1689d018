# Valve flow bench of the shim-valve hysteresis paper: the flow is ramped
# linearly 0 -> 30 l/min in 2 s and back to 0 in 2 s (quasi-static), the
# valve discharges into a tank, and the pressure drop is recorded against
# the flow. Valve 1 of the paper's Table 1 (five 17.6x0.15 discs, then
# 17.6x0.20 and 17.6x0.25), hub-land height difference 0.20 mm.
# Not in the paper, chosen here: clamp radius 4.5 mm and opening radius
# 6 mm, which give an opening pressure of about 35 bar (the paper: 32-37
# bar for all its valves) and about 0.11 mm lift at 30 l/min (the paper's
# FSI: 0.100 mm); port area 50 mm^2. Oil of the paper: 860 kg/m^3,
# 0.017 Pa s. No disc friction here; valve_bench_v1_friction.yaml has it.
name: valve_bench_v1
components:
  pump:  {type: flow_source, Q: ramp}
  valve:
    type: shim_stack
    discs: "17.6x0.15*5,17.6x0.20,17.6x0.25"
    r_clamp: 4.5 mm
    r_port: 6 mm
    h_pre: 0.2 mm
    A_port: 50 mm^2
    rho: 860 kg/m^3
    mu: 0.017 Pa*s
  tank:  {type: pressure_source, p: 1 bar}
inputs:
  ramp: {type: table, points: [[0, 0], [2 s, 30 l/min], [4 s, 0]]}
connections:
  inlet:  [pump.a, valve.a]
  outlet: [valve.b, tank.a]
outputs: [pump.Q, valve.Q, valve.dp, valve.lift, valve.p_surf,
          valve.F_friction, valve.p_elastic]
solver: {t_end: 4 s, dt_out: 5 ms, rtol: 1e-7}
