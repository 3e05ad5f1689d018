# A twin-tube damper on the dyno: rebound and compression chambers in the
# inner tube, the reserve chamber (gas over oil) between the tubes. The
# piston valve is a rebound shim stack with an intake check valve; the base
# valve is the compression stack (the hysteresis paper's Valve 1) with a
# replenishing check valve that refills the compression chamber from the
# reserve on rebound. The dyno drives the rod (x > 0: extension, rebound);
# dyno.F is the force it applies.
#
# Assumed (no source gives them): bore 32 mm, rod 12.5 mm, the piston's
# rebound stack, port areas, check valves, 3 bar reserve gas.
name: twin_tube
definitions:
  oil: &oil {K: 1.5 GPa, x_air: 0.001, p_vap: 2 kPa, p0: 3 bar}
components:
  dyno:  {type: position_source, x: stroke}
  body:  {type: fixed}
  rebound:     {type: piston_chamber, A: 6.8151e-4 m^2, s: -1, V0: 80 cm^3, <<: *oil}
  compression: {type: piston_chamber, A: 8.0425e-4 m^2, s: 1, V0: 90 cm^3, <<: *oil}
  reserve:     {type: gas_reservoir, V_g0: 150 cm^3, V_oil0: 150 cm^3, p0: 3 bar, n: 1.4}
  piston_rebound:
    type: shim_stack
    discs: "17.6x0.15*3,17.6x0.20,15x0.20,13x0.20"
    r_clamp: 4.5 mm
    r_port: 6 mm
    h_pre: 0.1 mm
    A_port: 40 mm^2
  piston_intake: {type: check_valve, p_crack: 0.3 bar, dp_open: 1 bar, A_max: 30 mm^2}
  base_compression:
    type: shim_stack
    discs: "17.6x0.15*5,17.6x0.20,17.6x0.25"     # the paper's Valve 1
    r_clamp: 4.5 mm
    r_port: 6 mm
    h_pre: 0.2 mm
    A_port: 50 mm^2
  base_replenish: {type: check_valve, p_crack: 0.2 bar, dp_open: 0.5 bar, A_max: 40 mm^2}
  leakage:  {type: annular_leakage, D: 32 mm, c: 0.02 mm, L: 6 mm}
  rod_seal: {type: seal_friction, model: 0, Fc: 40 N, Fs: 50 N}
inputs:
  stroke: {type: sine, amplitude: 25 mm, frequency: 1.27 Hz}   # 0.2 m/s peak
connections:
  rod:   [dyno.a, rebound.x, compression.x, leakage.x_piston, rod_seal.a]
  fixed: [body.a, leakage.x_wall, rod_seal.b]
  R:     [rebound.a, piston_rebound.a, piston_intake.b, leakage.a]
  C:     [compression.a, piston_rebound.b, piston_intake.a, base_compression.a, base_replenish.b, leakage.b]
  res:   [reserve.a, base_compression.b, base_replenish.a]
outputs: [dyno.a.x, dyno.v, dyno.F, rebound.p, compression.p, reserve.p,
          reserve.V_oil, piston_rebound.Q, piston_intake.Q,
          base_compression.Q, base_replenish.Q]
solver: {t_end: 2.4 s, dt_out: 1 ms, rtol: 1e-6, max_step: 2 ms}
