# Baseline for diagnosis on the dyno: the monotube of models/monotube.yaml
# charged to 5 bar. The data's stroke drives the rod; the measured force
# is compared with the dyno's. A fit adjusts the bleed orifice and the
# charge pressure (gas and oil, one value); `damper diagnose` then tries
# the effects the baseline leaves out.
extends: ../../models/monotube.yaml
name: monotube_baseline
components:
  rebound: {p0: 5 bar}
  comp_p: {p0: 5 bar}
  comp_f: {p0: 5 bar}
  gas: {p0: 5 bar}
experiment:
  time: time
  drive: {dyno.x: x}
  compare: {dyno.F: F}
fit:
  bleed.D_b: {initial: 1.2 mm, min: 0.3 mm, max: 4 mm}
  charge_pressure:
    targets: [gas.p0, rebound.p0, comp_p.p0, comp_f.p0]
    initial: 5 bar
    min: 1 bar
    max: 30 bar
outputs: [dyno.a.x, dyno.F]
