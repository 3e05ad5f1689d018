# Steady temperature: a constant flow through a bleed_thermal heats a heat
# capacity that loses heat to the ambient through a conductance G. After
# many time constants C/G the temperature is T_amb + P/G, P = dp Q the
# dissipated power at that temperature.
name: thermal_steady
components:
  pump:  {type: flow_source, Q: 0.1 l/s}
  bleed: {type: bleed_thermal, D_b: 1.2 mm, clicks: 20}
  tank:  {type: pressure_source, p: 1 bar}
  oil:   {type: heat_capacity, C: 100 J/K, T0: 20 degC}
  conv:  {type: thermal_conductance, G: 10 W/K}
  air:   {type: temperature_source, T: 20 degC}
connections:
  a:    [pump.a, bleed.a]
  b:    [bleed.b, tank.a]
  oilT: [bleed.heat, oil.a, conv.a]
  amb:  [conv.b, air.a]
outputs: [oilT.T, bleed.P_heat, conv.Q_flow, air.Q_flow, bleed.dp]
solver: {t_end: 400 s, dt_out: 10 s, rtol: 1e-9, atol: 1e-9}
