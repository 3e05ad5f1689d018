# An inner parameter refers to a parameter the composite does not declare.
composites:
  restrictor:
    ports: {a: o.a, b: o.b}
    parameters:
      area: {value: 1 mm^2, unit: m^2}
    components:
      o: {type: orifice, A: $area, Cd: $cd}
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: restrictor}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, valve.a]
  out: [valve.b, tank.a]
