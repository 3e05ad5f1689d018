# An inner port left unconnected: the structural check names the inner
# component by its full path, at its line in the composite's definition.
composites:
  pair:
    ports: {a: o1.a, b: o2.b}
    components:
      o1: {type: orifice, A: 1 mm^2}
      o2: {type: orifice, A: 1 mm^2}
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: pair}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, valve.a]
  out: [valve.b, tank.a]
