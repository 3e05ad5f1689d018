# A monotube damper on the dyno (thesis chapter 3, Fig. 3.1; valving of
# Table 7.1): rebound and compression chambers on either side of the
# piston, the rebound and compression shim stacks, a bleed needle and the
# piston's annular leakage between them, a floating piston with its seal
# friction over a 14 bar gas chamber, and the rod seal. The dyno drives the
# rod (x > 0: extension, the rebound stroke); dyno.F is the damper force.
# The atmosphere acts on the rod's outer end (p_ext on the two chambers
# the rod moves): the gas force is (p - 1 atm) A_rod, 261.2 N at rest.
#
# Geometry the thesis does not give is assumed and marked "assumed":
# bore 46 mm, rod 16 mm, clamp radius 8 mm, port area 4 x 5 mm holes.
name: monotube
definitions:
  oil: &oil {K: 1.5 GPa, x_air: 0.001, p_vap: 2 kPa}
components:
  dyno:   {type: position_source, x: stroke}
  body:   {type: fixed}
  # rebound chamber: between piston and rod guide, shrinks as the rod
  # extends; annulus bore - rod = 1.461e-3 m^2
  rebound: {type: piston_chamber, A: 1.4608e-3 m^2, s: -1, V0: 150 cm^3, p0: 14 bar, p_ext: 1 atm, <<: *oil}
  # compression chamber: grows with the piston (full bore 1.662e-3 m^2) and
  # shrinks as the floating piston rises: two walls, one oil volume
  comp_p:  {type: piston_chamber, A: 1.6619e-3 m^2, s: 1, V0: 120 cm^3, p0: 14 bar, p_ext: 1 atm, <<: *oil}
  comp_f:  {type: piston_chamber, A: 1.6619e-3 m^2, s: -1, V0: 30 cm^3, p0: 14 bar, <<: *oil}
  gas:     {type: gas_spring, A: 1.6619e-3 m^2, s: -1, V0: 120 cm^3, p0: 14 bar, n: 1.4}
  floating: {type: friction_mass, m: 0.15 kg, gravity: 0, model: 0, Fc: 30 N, Fs: 35 N, sigma2: 50 N*s/m}
  rebound_stack:
    type: shim_stack
    discs: "34x0.20*5,32x0.20,30x0.25,26x0.25,23x0.25,20x0.25,18x0.25"
    r_clamp: 8 mm          # assumed
    r_port: 15 mm
    A_port: 78.5 mm^2      # assumed: 4 x 5 mm ports
  compression_stack:
    type: shim_stack
    discs: "38x0.15*6,36x0.20*2,34x0.25,30x0.25,26x0.25,21x0.25,18x0.25"
    r_clamp: 8 mm          # assumed
    r_port: 16 mm          # thesis 8.4: opening radius 16 mm
    A_port: 78.5 mm^2      # assumed
  bleed:   {type: bleed, D_b: 1.5 mm, n_max: 40, clicks: 10}
  leakage: {type: annular_leakage, D: 46 mm, c: 0.03 mm, L: 8 mm}
  rod_seal: {type: seal_friction, model: 0, Fc: 60 N, Fs: 70 N}
inputs:
  stroke: {type: sine, amplitude: 25 mm, frequency: 1.91 Hz}   # 0.3 m/s peak
connections:
  rod:   [dyno.a, rebound.x, comp_p.x, leakage.x_piston, rod_seal.a]
  fixed: [body.a, leakage.x_wall, rod_seal.b]
  fp:    [comp_f.x, gas.x, floating.a]
  R:     [rebound.a, rebound_stack.a, compression_stack.b, bleed.a, leakage.a]
  C:     [comp_p.a, comp_f.a, rebound_stack.b, compression_stack.a, bleed.b, leakage.b]
outputs: [dyno.a.x, dyno.v, dyno.F, rebound.p, comp_p.p, gas.p, floating.a.x,
          rebound_stack.Q, compression_stack.Q, bleed.Q, leakage.Q,
          rebound_stack.lift, compression_stack.lift]
solver: {t_end: 1.5 s, dt_out: 1 ms, rtol: 1e-6}
