# A first model: an accumulator-like oil chamber at 50 bar discharging
# through a sharp-edged orifice into a 1 bar tank, while a pump adds a
# pulsating flow. Run it with `make run` or `build/damper run THIS`.
name: orifice_discharge
description: chamber discharging through an orifice, pulsating pump
components:
  chamber: {type: chamber, V: 0.25 l, K: 1.5 GPa, p0: 50 bar}
  orifice: {type: orifice, Cd: 0.7, A: 0.5 mm^2}
  tank:    {type: pressure_source, p: 1 bar}
  pump:    {type: flow_source, Q: pulse}
inputs:
  pulse: {type: sine, amplitude: 1 l/min, frequency: 20 Hz, offset: 1 l/min}
connections:
  upper: [chamber.a, orifice.a, pump.a]
  lower: [orifice.b, tank.a]
outputs: [chamber.p, orifice.Q, orifice.dp, pump.Q, tank.Q]
solver: {t_end: 0.5 s, dt_out: 1 ms, rtol: 1e-6, atol: 1e-6}
