# A spring beside a viscous damper on the dyno (Kelvin-Voigt): the dynamic
# stiffness is K* = k + i c w in closed form, |K*| = sqrt(k^2 + (c w)^2)
# and the loss angle atan(c w / k) (45 degrees at f = k / (2 pi c),
# 6.37 Hz here). `damper frf` checked against it (tests/analysis/test_frf.c).
name: frf_kelvin
components:
  dyno:   {type: position_source, x: stroke}
  spring: {type: spring, k: 20 kN/m}
  damper: {type: linear_damper, d: 500 N*s/m}
  body:   {type: fixed}
inputs:
  stroke: {type: sine, amplitude: 1 mm, frequency: 1 Hz}
connections:
  rod:  [dyno.a, spring.b, damper.b]
  base: [spring.a, damper.a, body.a]
outputs: [dyno.F]
solver: {t_end: 1 s, dt_out: 1 ms, rtol: 1e-8}
