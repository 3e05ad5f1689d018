# Baseline for diagnosis on the dyno, for a monotube whose valving is not
# known in detail: the thesis monotube of models/monotube.yaml, with a
# laminar bleed passage through the piston (a long 1.6 mm hole, in
# parallel with the needle bleed) whose flow depends on the oil's
# viscosity, and a rod seal of a nominal 40 N. The data's stroke drives the
# rod; the measured force is compared with the dyno's.
#
# What a user does not know is fitted: the bleed and the laminar passage
# (how much of the low-speed flow follows the viscosity), the gas charge (one
# pressure for the gas and the oil it loads; the sensor offset is bounded,
# so the gas force p0 A_rod cannot hide in it), and each shim stack's
# preload (its cracking pressure) and stiffness (the discs' Young's modulus
# stands for it: a few percent in thickness are ten in stiffness; with the
# wide ranges, E and h_pre together stand for a valve's preload force and
# its stiffness, whatever the real stack). The
# seal stays at its nominal value: friction beyond it is the seal_friction
# candidate's. `damper diagnose` then tries the effects the baseline leaves
# out.
#
# What a real damper has and the thesis model leaves out, measured on data
# from a simulator that shares no code with damperlab (docs/diagnose.md):
# the atmosphere on the rod (p_ext on both piston walls: -p_atm A_rod,
# about 20 N), a rod seal that presses elastically before it slides (LuGre
# with its pre-sliding stiffness: 40 N over 40 um) instead of a force that
# flips at each reversal, shim stacks whose lift lags (typical 0.2 ms
# opening, 1 ms closing: the squeeze film), a floating piston on a light
# O-ring (5 N), a polytropic gas (n 1.2), and the ports' area free (it sets
# the force at high speed). Together they take the fit of the independent
# dyno data from 20.6 to about 11 N RMS (noise 7.4 N). Set the bore, rod and
# volumes from the damper's drawing (`--set rebound.A=...`, see
# docs/diagnose.md), and the gas charge as filled (the four p0: the charge
# starts there). The charge is free over 1.5-25 bar: it also stands for
# the gas spring's stiffness (p0 n) and trades a few bar with the sensor
# offset (on the independent `none` data it ends 2 bar below the filled
# 11 bar). Where the charge is known, bound it (`within: 1 bar` under its
# fit entry): free, a high charge stands in for gas coming out of the oil
# (docs/diagnose.md).
extends: ../../models/monotube.yaml
name: monotube_baseline
components:
  rebound: {p0: 10 bar, p_ext: 1 atm}
  comp_p: {p0: 10 bar, p_ext: 1 atm}
  comp_f: {p0: 10 bar}
  gas: {p0: 10 bar, n: 1.2}
  floating: {Fc: 5 N, Fs: 5 N}
  rod_seal: {model: 1, Fc: 40 N, Fs: 40 N, sigma0: 1e6 N/m}
  rebound_stack: {tau_open: 0.2 ms, tau_close: 1 ms}
  compression_stack: {tau_open: 0.2 ms, tau_close: 1 ms}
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
  passage.d: {initial: 1.2 mm, min: 0.2 mm, max: 3 mm}
  charge: {targets: [rebound.p0, comp_p.p0, comp_f.p0, gas.p0], initial: model,
           min: 1.5 bar, max: 25 bar}
  rebound_stack.h_pre: {initial: 0.2 mm, min: 0 mm, max: 6 mm}
  rebound_stack.E: {initial: 100 GPa, min: 5 GPa, max: 2000 GPa}
  compression_stack.h_pre: {initial: 0.2 mm, min: 0 mm, max: 6 mm}
  compression_stack.E: {initial: 100 GPa, min: 5 GPa, max: 2000 GPa}
  rebound_stack.A_port: {initial: 78.5 mm^2, min: 10 mm^2, max: 400 mm^2}
  compression_stack.A_port: {initial: 78.5 mm^2, min: 10 mm^2, max: 400 mm^2}
outputs: [dyno.a.x, dyno.F]
