# An expression over composite parameters: the orifice area from the bore
# diameter, A = n pi/4 d^2. tests/composite/test_composite.sh checks that
# the turbulent pressure drop at a fixed flow scales as 1/A^2 (d^-4).
name: composite_expr
composites:
  bore:
    ports: {a: o.a, b: o.b}
    parameters:
      d: {value: 2 mm, unit: m}
      n: 1
    components:
      o: {type: orifice, A: $(n*pi/4*d^2)}
components:
  pump: {type: flow_source, Q: 10 l/min}
  col: {type: chamber, V: 0.1 l, K: 1.5 GPa, p0: 10 bar}
  valve: {type: bore}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, col.a, valve.a]
  out: [valve.b, tank.a]
outputs: [valve.o.dp, valve.o.Q]
solver: {t_end: 0.5 s}
