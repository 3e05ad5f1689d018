# A piston pushes pure oil (K 1.5 GPa) out of a closed chamber through an
# orifice into a 1 bar reservoir: a smooth push from rest to rest,
# x = 10 mm (1 - cos(2 pi 5 Hz t)) over half a period, up to about 200 bar.
# The work on the oil, -(p - p_ext) dV, equals the energy stored by
# compression, (p - p_ext) V/K_eff dp, plus the dissipation dp Qv, with Qv
# the orifice's volume flow at its upstream pressure; dp Q misses by about
# p/K (tests/components/test_restrictions.c).
name: power_balance
components:
  cyl:  {type: piston_chamber, A: 5 cm^2, V0: 50 ml, s: -1, p0: 1 bar, p_ext: 1 bar}
  hole: {type: orifice, A: 1 mm^2}
  tank: {type: pressure_source, p: 1 bar}
  rod:  {type: position_source, x: {type: sine, amplitude: 10 mm, frequency: 5 Hz, phase: -90 deg, offset: 10 mm}}
connections:
  wall: [cyl.x, rod.a]
  up: [cyl.a, hole.a]
  down: [hole.b, tank.a]
outputs: [cyl.p, cyl.V, cyl.K_eff, hole.Q, hole.Qv, hole.dp]
solver: {t_end: 0.1 s, dt_out: 0.05 ms, rtol: 1e-9, atol: 1e-10}
