# Composites nested nine deep (c8 holds c7 ... holds c0): one more than
# the loader allows.
composites:
  c0:
    ports: {a: o.a, b: o.b}
    components:
      o: {type: orifice, A: 1 mm^2}
  c1:
    ports: {a: i.a, b: i.b}
    components:
      i: {type: c0}
  c2:
    ports: {a: i.a, b: i.b}
    components:
      i: {type: c1}
  c3:
    ports: {a: i.a, b: i.b}
    components:
      i: {type: c2}
  c4:
    ports: {a: i.a, b: i.b}
    components:
      i: {type: c3}
  c5:
    ports: {a: i.a, b: i.b}
    components:
      i: {type: c4}
  c6:
    ports: {a: i.a, b: i.b}
    components:
      i: {type: c5}
  c7:
    ports: {a: i.a, b: i.b}
    components:
      i: {type: c6}
  c8:
    ports: {a: i.a, b: i.b}
    components:
      i: {type: c7}
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: c8}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, valve.a]
  out: [valve.b, tank.a]
