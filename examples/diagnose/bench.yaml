# Baseline for diagnosis on the flow bench: the shim-valve paper's Valve 1
# (models/valve_bench.yaml) with frictionless discs. The data's flow
# drives the pump; its pressure drop is compared with the valve's. A fit
# adjusts the port area and the preload (hub-land height); `damper
# diagnose` then tries the effects the baseline leaves out.
extends: ../../models/valve_bench.yaml
name: valve_bench_baseline
components:
  valve: {mu_f: 0}
experiment:
  time: time
  drive: {pump.Q: Q}
  compare: {valve.dp: dp}
fit:
  valve.A_port: {initial: 40 mm^2, min: 10 mm^2, max: 200 mm^2}
  valve.h_pre: {initial: 0.15 mm, min: 0.01 mm, max: 0.4 mm}
outputs: [pump.Q, valve.dp]
