# 1 s at dt_out = 1 ns: 1e9 output samples, beyond the 1e8 allowed.
name: samples
components:
  ch: {type: chamber, V: 1 l}
  t: {type: pressure_source, p: 1 bar}
  o: {type: orifice, A: 1 mm^2}
connections:
  up: [ch.a, o.a]
  dn: [o.b, t.a]
solver: {t_end: 1 s, dt_out: 1 ns}
