# A lagging shim stack between two pressures: the drop steps from 0 to
# 60 bar at 1 ms (over 10 us) and back to 0 at 11 ms. The ports are so
# large that the whole drop is across the gap and the stack sees it at
# once, so its quasi-static lift L jumps, and the lift x follows it at
# first order: x = L1 (1 - exp(-(t - 1 ms)/tau_open)) while opening,
# x = L1 exp(-(t - 11 ms)/tau_close) while closing
# (tests/components/test_shim_stack.c).
name: valve_lag_step
components:
  up:    {type: pressure_source, p: step}
  valve:
    type: shim_stack
    discs: "17.6x0.15*5,17.6x0.20,17.6x0.25"
    r_clamp: 4.5 mm
    r_port: 6 mm
    h_pre: 0.2 mm
    A_port: 1 m^2
    tau_open: 0.3 ms
    tau_close: 1.2 ms
  down:  {type: pressure_source, p: 1 bar}
inputs:
  step: {type: table, points: [[0, 1 bar], [1 ms, 1 bar], [1.01 ms, 61 bar],
                               [11 ms, 61 bar], [11.01 ms, 1 bar], [20 ms, 1 bar]]}
connections:
  inlet:  [up.a, valve.a]
  outlet: [valve.b, down.a]
outputs: [valve.lift, valve.p_elastic, valve.Q]
solver: {t_end: 20 ms, dt_out: 0.05 ms, rtol: 1e-7}
