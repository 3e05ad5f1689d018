components:
  bleed: {type: bleed_thermal, D_b: 1.2 mm, clicks: 10}
  tank: {type: pressure_source, p: 1 bar}
  oil: {type: heat_capacity}
connections:
  a: [bleed.a, oil.a]
  b: [bleed.b, tank.a, bleed.heat]
