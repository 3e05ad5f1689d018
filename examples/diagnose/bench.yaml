# Baseline for diagnosis on the flow bench, for a shim valve whose details
# are not known: the shim-valve paper's Valve 1 stack
# (models/valve_bench.yaml) with frictionless discs, the rig's oil between
# pump and valve (100 cm^3 at the oil's bulk modulus), and a laminar leak
# past the closed valve. The data's flow drives the pump; its pressure drop
# is compared with the valve's.
#
# What a user does not know is fitted: the port area (the high-flow
# pressure drop), the preload or hub-land height (the opening pressure),
# the stack's stiffness (the slope after opening; the discs' Young's
# modulus stands for it, since thickness tolerances of a few percent change
# a stack's stiffness by ten), and the leak. `damper diagnose` then tries
# the effects the baseline leaves out: disc friction, and a compliance
# beyond the oil's (entrained air, a hose).
extends: ../../models/valve_bench.yaml
name: valve_bench_baseline
components:
  valve: {mu_f: 0}
  rig: {type: chamber, V: 100 cm^3, K: 1.5 GPa, p0: 1 bar}
  leak: {type: laminar_restriction, d: 0.2 mm, L: 10 mm, mu: 0.017 Pa*s}
connections:
  inlet:  [pump.a, valve.a, rig.a, leak.a]
  outlet: [valve.b, tank.a, leak.b]
experiment:
  time: time
  drive: {pump.Q: Q}
  compare: {valve.dp: dp}
fit:
  valve.A_port: {initial: 40 mm^2, min: 10 mm^2, max: 200 mm^2}
  valve.h_pre: {initial: 0.15 mm, min: 0.01 mm, max: 0.6 mm}
  valve.E: {initial: 210 GPa, min: 50 GPa, max: 1000 GPa}
  leak.d: {initial: 0.2 mm, min: 0.02 mm, max: 1 mm}
outputs: [pump.Q, valve.dp]
