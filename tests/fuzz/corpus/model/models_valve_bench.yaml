# The isolated-valve flow stand of the shim-valve hysteresis paper: the flow
# is ramped 0 -> 30 l/min in 2 s and back to 0 in 2 s (quasi-static) through
# a compression valve into a tank; the pressure drop is recorded against
# the flow (dp-Q loop; hysteresis width H, paper Eq. 5).
#
# Valve 1 of the paper's Table 1 with disc friction mu_f = 0.25 (the
# paper's finding: friction between the discs makes the loop). The other
# stacks of Table 1, on the same stand:
#   Valve 2: --set 'valve.discs=17.6x0.15,17.6x0.20,17.6x0.25*2'
#   Valve 3: --set 'valve.discs=17.6x0.15*2,15.3x0.20*2,14.4x0.20,13.0x0.15,12.0x0.20'
#   Valve 4: --set 'valve.discs=17.6x0.15*8'
#   no friction: --set valve.mu_f=0;  preload: --set valve.h_pre=0.1mm
# Not in the paper, chosen here: clamp radius 4.5 mm and opening radius
# 6 mm (Valve 1 opens at 34.6 bar; the paper: 32-37 bar for all four), port
# area 50 mm^2. The paper's oil: 860 kg/m^3, 0.017 Pa s at 25 C.
name: valve_bench
components:
  pump: {type: flow_source, Q: ramp}
  valve:
    type: shim_stack
    discs: "17.6x0.15*5,17.6x0.20,17.6x0.25"
    r_clamp: 4.5 mm
    r_port: 6 mm
    h_pre: 0.2 mm
    A_port: 50 mm^2
    mu_f: 0.25
    rho: 860 kg/m^3
    mu: 0.017 Pa*s
  tank: {type: pressure_source, p: 1 bar}
inputs:
  ramp: {type: table, points: [[0, 0], [2 s, 30 l/min], [4 s, 0]]}
connections:
  inlet:  [pump.a, valve.a]
  outlet: [valve.b, tank.a]
outputs: [pump.Q, valve.dp, valve.lift, valve.F_friction]
solver: {t_end: 4 s, dt_out: 5 ms, rtol: 1e-7}
