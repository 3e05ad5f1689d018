# The model connects a port the composite does not have.
composites:
  pair:
    ports: {a: o1.a, b: o1.b}
    components:
      o1: {type: orifice, A: 1 mm^2}
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: pair}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, valve.in]
  out: [valve.b, tank.a]
