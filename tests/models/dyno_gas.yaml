# A linear damper with a monotube's gas force on its 16 mm rod: 14 bar of
# gas (isothermal, 5 l, so that +-25 mm of rod change its volume by 0.1 %)
# pushes the rod out with p0 A_rod = 14e5 * pi 0.008^2 = 281.487 N; the dyno
# reads d v - p A_rod. The gas force at mid-stroke is -p0 A_rod (the mean
# of the two ends' forces differs from it by p0 A_rod e^2 / (1 - e^2),
# e = A_rod 25 mm / V0 = 1.0e-3: 0.3 mN).
name: dyno_gas
components:
  dyno:   {type: position_source, x: stroke}
  damper: {type: linear_damper, d: 2000 N*s/m}
  gas:    {type: gas_spring, A: 2.0106193e-4 m^2, s: -1, V0: 5 l, p0: 14 bar, n: 1}
  body:   {type: fixed}
inputs:
  stroke: {type: sine, amplitude: 25 mm, frequency: 2 Hz}
connections:
  rod:  [dyno.a, damper.b, gas.x]
  base: [damper.a, body.a]
outputs: [dyno.F, damper.f, dyno.v, gas.p]
solver: {t_end: 1 s, dt_out: 1 ms, rtol: 1e-6}
