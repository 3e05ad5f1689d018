# gas_release: the bubbles' pressure floor must lie below the release pressure
components:
  ch:  {type: piston_chamber, A: 5 cm^2, V0: 20 ml}
  wall: {type: fixed}
  gas: {type: gas_release, p_rel: 0.8 bar, V_l: 20 ml, tau_rel: 0.2 s, tau_abs: 1 s, p_min: 1 bar}
connections:
  c: [ch.a, gas.a]
  w: [ch.x, wall.a]
