# A composite parameter without a default that the instance does not give.
composites:
  restrictor:
    ports: {a: o.a, b: o.b}
    parameters:
      A: {unit: m^2, doc: flow area}
    components:
      o: {type: orifice, A: $A}
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: restrictor}
  tank: {type: pressure_source, p: 1 bar}
connections:
  in: [pump.a, valve.a]
  out: [valve.b, tank.a]
