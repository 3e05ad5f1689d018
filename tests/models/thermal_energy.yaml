# Energy conservation through the heat port: a sine flow pumps oil through
# a bleed_thermal between a chamber and a tank; the bleed's heat port sits
# on a heat capacity alone, so C (T - T0) must equal the integral of the
# dissipated power dp Q. The oil warms by some 18 K in 1 s, so the
# viscosity falls while the integral runs.
name: thermal_energy
components:
  pump:  {type: flow_source, Q: {type: sine, amplitude: 0.3 l/s, frequency: 5 Hz}}
  ch:    {type: chamber, V: 0.05 l, K: 1.5 GPa, p0: 50 bar}
  bleed: {type: bleed_thermal, D_b: 1.2 mm, clicks: 20}
  tank:  {type: pressure_source, p: 50 bar}
  oil:   {type: heat_capacity, C: 500 J/K, T0: 20 degC}
connections:
  a:    [pump.a, ch.a, bleed.a]
  b:    [bleed.b, tank.a]
  oilT: [bleed.heat, oil.a]
outputs: [bleed.P_heat, bleed.dp, bleed.Q, oil.E, oil.T, bleed.mu]
solver: {t_end: 1 s, dt_out: 0.1 ms, rtol: 1e-9, atol: 1e-9}
