# A composite's own connections name a port its inner component lacks.
composites:
  pair:
    ports: {a: a, b: b}
    components:
      o1: {type: orifice, A: 1 mm^2}
      o2: {type: orifice, A: 1 mm^2}
    connections:
      a: [o1.a, o2.a]
      b: [o1.b, o2.c]
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: pair}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, valve.a]
  out: [valve.b, tank.a]
