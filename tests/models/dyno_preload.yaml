# The linear damper of dyno_damper.yaml with a constant outward force on
# the rod (a gas force without stiffness): the dyno reads d v - 300 N, the
# gas-force corrected force is d v exactly and the gas force -300 N.
name: dyno_preload
components:
  dyno:   {type: position_source, x: stroke}
  damper: {type: linear_damper, d: 2000 N*s/m}
  gas:    {type: force_source, F: 300 N}
  body:   {type: fixed}
inputs:
  stroke: {type: sine, amplitude: 25 mm, frequency: 2 Hz}
connections:
  rod:  [dyno.a, damper.b, gas.a]
  base: [damper.a, body.a]
outputs: [dyno.F, damper.f, dyno.v]
solver: {t_end: 1 s, dt_out: 1 ms, rtol: 1e-6}
