# Viscosity follows the heat port's temperature: the oil node is held by a
# temperature source that ramps from 0 C to 100 C while fixed pressure
# drops act on three thermal restrictions. The laminar tube passes
# Q = pi d^4 dp / (128 mu(T) L), so Q mu(T) stays constant; the bleed at a
# drop far below its transition pressure is laminar too (Q ~ 1/mu); the
# same bleed at 20 bar is turbulent and hardly feels the viscosity. The
# source absorbs the heat all three dissipate.
name: thermal_viscosity
components:
  tube:   {type: laminar_restriction_thermal, d: 1 mm, L: 20 mm, mu: 0.017 Pa*s}
  lam:    {type: bleed_thermal, D_b: 1.2 mm, clicks: 10}
  turb:   {type: bleed_thermal, D_b: 1.2 mm, clicks: 10}
  high:   {type: pressure_source, p: 21 bar}
  low:    {type: pressure_source, p: 1 bar}
  nudge:  {type: pressure_source, p: 100000.01 Pa}
  oil:    {type: temperature_source, T: {type: ramp, from: 0 degC, to: 100 degC, duration: 1 s}}
connections:
  hi:   [high.a, tube.a, turb.a]
  lo:   [low.a, tube.b, turb.b, lam.b]
  hi2:  [nudge.a, lam.a]
  oilT: [tube.heat, lam.heat, turb.heat, oil.a]
outputs: [oilT.T, tube.Q, tube.mu, lam.Q, lam.dp, lam.mu, turb.Q, turb.dp,
          tube.P_heat, lam.P_heat, turb.P_heat, oil.Q_flow]
solver: {t_end: 1 s, dt_out: 10 ms, rtol: 1e-10, atol: 1e-10}
