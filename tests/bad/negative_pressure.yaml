# an absolute initial pressure below zero (a gauge pressure written where
# an absolute one is meant)
components:
  ch: {type: chamber, V: 1 l, p0: -1 bar}
  tank: {type: pressure_source, p: 1 bar}
  lam: {type: laminar_restriction, d: 1 mm, L: 10 mm}
connections:
  n: [ch.a, lam.a]
  t: [lam.b, tank.a]
