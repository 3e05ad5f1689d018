# gas_release: p_rel must be > 0
components:
  ch:  {type: piston_chamber, A: 5 cm^2, V0: 20 ml}
  wall: {type: fixed}
  gas: {type: gas_release, p_rel: 0 bar, V_l: 20 ml, tau_rel: 0.2 s, tau_abs: 1 s}
connections:
  c: [ch.a, gas.a]
  w: [ch.x, wall.a]
