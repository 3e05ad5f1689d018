# A measured oil temperature drives a model (issue 10, item 6): a flow
# of 1 l/min through a laminar bleed whose viscosity follows the oil's
# temperature (Vogel law), the temperature prescribed from the data's
# `T [degC]` column through temperature_source.T. The pressure drop is
# the Hagen-Poiseuille dp = 128 mu(T) L Q / (pi d^4); tests/analysis/
# test_data.c checks it at every sample against the closed form.
name: thermal_drive
components:
  pump:  {type: flow_source, Q: 0}
  bleed: {type: laminar_restriction_thermal, d: 1 mm, L: 20 mm}
  tank:  {type: pressure_source, p: 0}
  oil:   {type: temperature_source, T: 20 degC}
connections:
  in:   [pump.a, bleed.a]
  out:  [bleed.b, tank.a]
  oilT: [bleed.heat, oil.a]
experiment:
  drive:
    pump.Q: Q
    oil.T: {column: T, noise: 0.05 degC}
  compare: {bleed.dp: dp, bleed.T: T}
outputs: [pump.Q, bleed.dp, bleed.T]
solver: {t_end: 1 s, dt_out: 10 ms, rtol: 1e-8, atol: 1e-8}
