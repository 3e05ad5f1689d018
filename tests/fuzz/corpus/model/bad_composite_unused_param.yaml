# A composite parameter that no inner component refers to.
composites:
  restrictor:
    ports: {a: o.a, b: o.b}
    parameters:
      A: {value: 1 mm^2, unit: m^2}
      Cd: 0.6
    components:
      o: {type: orifice, A: $A}
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: restrictor}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, valve.a]
  out: [valve.b, tank.a]
