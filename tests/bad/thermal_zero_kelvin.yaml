components:
  oil: {type: heat_capacity, T0: -20}
  air: {type: temperature_source, T: 20 degC}
  conv: {type: thermal_conductance}
connections:
  h: [oil.a, conv.a]
  amb: [conv.b, air.a]
