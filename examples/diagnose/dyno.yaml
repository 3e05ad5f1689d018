# Baseline for diagnosis on the dyno: the monotube of models/monotube.yaml
# charged to 4 bar, with a laminar bleed passage through the piston (a
# long 1.6 mm hole, in parallel with the needle bleed) whose flow depends
# on the oil's viscosity. The data's stroke drives the rod; the measured force
# is compared with the dyno's. A fit adjusts the bleed orifice; the charge
# pressure stays as given, since its gas force p0 A_rod is nearly constant
# and a fit could not tell it from the force sensor's offset (fitted with
# every compared signal). `damper diagnose` then tries the effects the
# baseline leaves out.
extends: ../../models/monotube.yaml
name: monotube_baseline
components:
  rebound: {p0: 4 bar}
  comp_p: {p0: 4 bar}
  comp_f: {p0: 4 bar}
  gas: {p0: 4 bar}
  passage: {type: laminar_restriction, d: 1.6 mm, L: 25 mm}
connections:
  R: [rebound.a, rebound_stack.a, compression_stack.b, bleed.a, leakage.a, passage.a]
  C: [comp_p.a, comp_f.a, rebound_stack.b, compression_stack.a, bleed.b, leakage.b, passage.b]
experiment:
  time: time
  drive: {dyno.x: x}
  compare: {dyno.F: F}
fit:
  bleed.D_b: {initial: 1.2 mm, min: 0.3 mm, max: 4 mm}
outputs: [dyno.a.x, dyno.F]
