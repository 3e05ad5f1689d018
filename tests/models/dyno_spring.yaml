# The linear damper of dyno_damper.yaml beside a linear spring, on the
# dyno: F = d v + k x. Over a whole cycle of x = A sin(w t) the peak force is
# sqrt((d v)^2 + (k A)^2); over a window |x| <= s A around mid-stroke it is
# d v sqrt(1 - s^2) + k A s (while s is below the peak's own sin); the
# force at v = 0 is +-k A at the two ends, 0 on average (the static force
# at mid-stroke).
name: dyno_spring
components:
  dyno:   {type: position_source, x: stroke}
  damper: {type: linear_damper, d: 2000 N*s/m}
  spring: {type: spring, k: 40 kN/m}
  body:   {type: fixed}
inputs:
  stroke: {type: sine, amplitude: 25 mm, frequency: 2 Hz}
connections:
  rod:  [dyno.a, damper.b, spring.b]
  base: [damper.a, spring.a, body.a]
outputs: [dyno.F, damper.f, dyno.v]
solver: {t_end: 1 s, dt_out: 1 ms, rtol: 1e-6}
