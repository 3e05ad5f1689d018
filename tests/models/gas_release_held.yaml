# gas_release on a node held at a prescribed pressure: the closed forms of
# release (below p_rel: G grows linearly) and absorption (above it: G
# decays exponentially). The tank takes the oil the growing gas displaces.
name: gas_release_held
components:
  gas:  {type: gas_release, p_rel: 0.8 bar, V_l: 20 cm^3, tau_rel: 0.5 s, tau_abs: 0.2 s}
  tank: {type: pressure_source, p: 0.5 bar}
connections:
  c: [gas.a, tank.a]
outputs: [gas.G, gas.Vg, gas.rate, gas.Q, tank.Q]
solver: {t_end: 0.5 s, dt_out: 1 ms, rtol: 1e-8, atol: 1e-12}
