# Two closed chambers of pure oil on one wall, pulled apart at constant
# speed and pushed back (5 cm^2, 2 mm out in 100 ms and back in 100 ms:
# 10 ml/s), from 1.2 bar. In `bare` the pressure falls to the vapour
# pressure and vapour fills the difference until the wall is back. In `ch`
# air comes out of the oil below p_rel = 0.8 bar (release time constant
# 0.2 s: at 10 ml/s the plateau is p_rel / (1 + A u tau_rel / V_l) =
# 0.727 bar) and dissolves back slowly (1 s) as the wall compresses it.
name: gas_release_pull
components:
  ch:   {type: piston_chamber, A: 5 cm^2, V0: 20 cm^3, s: 1, p0: 1.2 bar}
  gas:  {type: gas_release, p_rel: 0.8 bar, V_l: 20 cm^3, tau_rel: 0.2 s, tau_abs: 1 s}
  bare: {type: piston_chamber, A: 5 cm^2, V0: 20 cm^3, s: 1, p0: 1.2 bar}
  dyno: {type: position_source, x: {type: table, points: [[0 s, 0 mm], [100 ms, 2 mm], [200 ms, 0 mm]]}}
connections:
  c: [ch.a, gas.a]
  b: [bare.a]
  wall: [ch.x, bare.x, dyno.a]
outputs: [ch.p, ch.V, ch.m, gas.G, gas.Vg, gas.rate, gas.Q, bare.p, bare.gas, dyno.a.x]
solver: {t_end: 0.2 s, dt_out: 0.1 ms, rtol: 1e-9, atol: 1e-12}
