# The elastomer bump stop of issue 14: a 40 kg body at 1.5 m/s onto a
# 2e5 N/m stop (restitution mode: contact and separation are events, the
# damping is set per impact from the restitution). By default nothing but
# the stop acts on the body (a free impact, rebound r * 1.5 m/s).
# tests/components/test_end_stop.c adds the force `push` (a constant push
# onto the stop, then a pull off it: a ramp), the spring `pull` (600 N
# pulling the body off at contact: k = 2000 N/m, s0 = 0.3 m) and varies
# restitution, the force law and the tolerances.
name: end_stop_bump
components:
  body: {type: mass, m: 40 kg, x0: 1 mm, v0: -1.5 m/s}
  stop: {type: end_stop, k_c: 2e5 N/m, e: 1, restitution: 0.5}
  ground: {type: fixed}
  push: {type: force_source, F: 0 N}
  pull: {type: spring, k: 0 N/m, s0: 0.3 m}
connections:
  base: [ground.a, stop.a, pull.a]
  top: [stop.b, body.a, push.a, pull.b]
outputs: [body.a.x, body.v, stop.F, stop.penetration, stop.in_contact,
          stop.P, stop.contacts, stop.dent, stop.v_impact]
solver: {t_end: 0.1 s, dt_out: 0.1 ms, rtol: 1e-6}
