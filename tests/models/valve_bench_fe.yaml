# The valve flow bench of the shim-valve hysteresis paper (0 -> 30 l/min in
# 2 s and back) with Valve 1 of its Table 1 as the discretized stack
# (shim_stack_fe, membrane stretching on) and disc friction mu = 0.25
# with 0.5 um presliding. The one geometry of all four valves (not in the
# paper): clamp 4.25 mm, opening radius 6 mm, port area 50 mm^2.
name: valve_bench_fe
components:
  pump:  {type: flow_source, Q: ramp}
  valve:
    type: shim_stack_fe
    discs: "17.6x0.15*5,17.6x0.20,17.6x0.25"
    r_clamp: 4.25 mm
    r_port: 6 mm
    h_pre: 0.2 mm
    A_port: 50 mm^2
    rho: 860 kg/m^3
    mu: 0.017 Pa*s
    mu_f: 0.25
    x_presl: 0.5 um
  tank:  {type: pressure_source, p: 1 bar}
inputs:
  ramp: {type: table, points: [[0, 0], [2 s, 30 l/min], [4 s, 0]]}
connections:
  inlet:  [pump.a, valve.a]
  outlet: [valve.b, tank.a]
outputs: [pump.Q, valve.dp, valve.lift, valve.p_surf, valve.p_friction,
          valve.V_swept, valve.p_elastic]
solver: {t_end: 4 s, dt_out: 5 ms, rtol: 1e-7}
