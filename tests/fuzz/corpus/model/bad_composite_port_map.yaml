# An outer port mapped to a node the composite does not have.
composites:
  pair:
    ports: {a: inlet, b: outlet}
    components:
      o1: {type: orifice, A: 1 mm^2}
      o2: {type: orifice, A: 1 mm^2}
    connections:
      inlet: [o1.a, o2.a]
      out: [o1.b, o2.b]
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: pair}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, valve.a]
  out: [valve.b, tank.a]
