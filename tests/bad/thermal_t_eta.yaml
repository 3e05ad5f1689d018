components:
  bleed: {type: bleed_thermal, D_b: 1.2 mm, clicks: 10, T_ref: 40 degC, T_eta: 320 K}
  tank: {type: pressure_source, p: 1 bar}
  pump: {type: flow_source, Q: 0.1 l/s}
  oil: {type: heat_capacity}
connections:
  a: [bleed.a, pump.a]
  b: [bleed.b, tank.a]
  h: [bleed.heat, oil.a]
