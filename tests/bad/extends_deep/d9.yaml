name: d9
components:
  ch: {type: chamber, V: 1 l}
  t: {type: pressure_source, p: 1 bar}
  o: {type: orifice, A: 1 mm^2}
connections:
  up: [ch.a, o.a]
  dn: [o.b, t.a]
