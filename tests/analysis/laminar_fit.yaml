# A flow through a laminar tube into a tank: dp = Q 128 mu L / (pi d^4),
# linear in mu. Fitting mu and the sensor offset to data is an ordinary
# linear regression, whose estimate and standard error have a closed form.
name: laminar_fit
components:
  pump: {type: flow_source, Q: 0}
  tube: {type: laminar_restriction, d: 1 mm, L: 20 mm, mu: 0.02 Pa*s}
  tank: {type: pressure_source, p: 0}
connections:
  in:  [pump.a, tube.a]
  out: [tube.b, tank.a]
experiment:
  drive: {pump.Q: Q}
  compare: {tube.dp: {column: dp, offset_max: 0.2 bar}}
fit:
  tube.mu: {initial: 0.02 Pa*s, min: 0.001 Pa*s, max: 0.2 Pa*s}
outputs: [pump.Q, tube.dp]
solver: {t_end: 1 s, dt_out: 1 ms, rtol: 1e-9, atol: 1e-9}
