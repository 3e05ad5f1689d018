# The stop of the Modelica Standard Library's Friction example (its
# MassWithStopAndFriction "stop1"): a 1 kg body with Stribeck friction
# (F_Coulomb 5 N, F_Stribeck 10 N, fexp 2 s/m, F_prop 1 N*s/m: Fc = 5 N,
# Fs = 15 N, vs = 1/fexp = 0.5 m/s, sigma2 = 1 N*s/m, the exponential
# curve) driven by 25 N sin(2 pi 0.25 Hz t) between stops at -25 m and
# +25 m, which the library's model makes perfectly plastic (the velocity
# is set to 0 at a stop and the body stays there while the force pushes
# it on). Here: a friction_mass and a two-sided plastic end_stop
# (restitution 0, 1e6 N/m). tests/components/test_end_stop.c compares it
# with the same body and a rigid plastic stop integrated independently.
name: end_stop_msl
components:
  body:
    type: friction_mass
    m: 1 kg
    gravity: 0
    model: 0
    Fc: 5 N
    Fs: 15 N
    vs: 0.5 m/s
    sigma2: 1 N*s/m
    v_eps: 1 mm/s
    stribeck: 1
  force: {type: force_source, F: {type: sine, amplitude: 25 N, frequency: 0.25 Hz}}
  stop: {type: end_stop, k_c: 1e6 N/m, restitution: 0, s_min: -25 m, s_max: 25 m}
  ground: {type: fixed}
connections:
  base: [ground.a, stop.a]
  top: [stop.b, body.a, force.a]
outputs: [body.a.x, body.v, stop.F, stop.penetration, stop.in_contact,
          stop.contacts, force.F]
solver: {t_end: 5 s, dt_out: 1 ms, rtol: 1e-6}
