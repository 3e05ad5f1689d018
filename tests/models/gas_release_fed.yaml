# The lag after reversal: two chambers fed from a 1 bar tank through a
# 1.3 mm^2 orifice each, on one wall pulled out at 10 ml/s for 100 ms and
# pushed back. The orifice holds `bare` (pure oil) at about 0.5 bar while
# the wall pulls, well above the vapour pressure: the oil stays liquid and
# the pressure climbs back above the tank's within microseconds of the
# reversal. In `ch` air comes out of the oil below p_rel = 0.8 bar, and the
# wall must first compress that gas cushion before the pressure builds.
name: gas_release_fed
components:
  ch:     {type: piston_chamber, A: 5 cm^2, V0: 20 cm^3, s: 1, p0: 1 bar}
  gas:    {type: gas_release, p_rel: 0.8 bar, V_l: 20 cm^3, tau_rel: 0.2 s, tau_abs: 1 s}
  feed:   {type: orifice, A: 1.3 mm^2}
  bare:   {type: piston_chamber, A: 5 cm^2, V0: 20 cm^3, s: 1, p0: 1 bar}
  feed_b: {type: orifice, A: 1.3 mm^2}
  tank:   {type: pressure_source, p: 1 bar}
  dyno:   {type: position_source, x: {type: table, points: [[0 s, 0 mm], [100 ms, 2 mm], [200 ms, 0 mm]]}}
connections:
  c: [ch.a, gas.a, feed.b]
  b: [bare.a, feed_b.b]
  t: [tank.a, feed.a, feed_b.a]
  wall: [ch.x, bare.x, dyno.a]
outputs: [ch.p, gas.G, gas.Vg, feed.Q, bare.p, feed_b.Q, dyno.a.x]
solver: {t_end: 0.2 s, dt_out: 0.05 ms, rtol: 1e-9, atol: 1e-12}
