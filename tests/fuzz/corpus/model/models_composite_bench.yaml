# Composite components, two deep: a flow bench whose valving is one
# composite (`valving`) holding two instances of another (`stack_bleed`):
# the same stack-and-bleed assembly for rebound (up -> down) and, reversed,
# for compression. tests/models/composite_bench_flat.yaml is this model
# written out by hand; tests/composite/test_composite.sh checks that both
# give the same numbers.
name: composite_bench
composites:
  stack_bleed:
    doc: a port bore, then a shim stack with a bleed in parallel
    ports: {in: port.a, out: out}
    parameters:
      discs: {doc: "the stack's discs, as for shim_stack"}
      A_port: {unit: m^2, min: 1 mm^2, doc: port area of the stack}
      d_port: {value: 6 mm, unit: m, doc: diameter of the port bore}
      mu: {value: 0, unit: "1", doc: disc friction coefficient}
      clicks: 10
    components:
      port:  {type: laminar_restriction, d: $d_port, L: 10 mm}
      stack: {type: shim_stack, discs: $discs, r_clamp: 4.5 mm, A_port: $A_port, mu_f: $mu}
      bleed: {type: bleed, D_b: 1.5 mm, clicks: $clicks}
    connections:
      mid: [port.b, stack.a, bleed.a]
      out: [stack.b, bleed.b]
  valving:
    doc: rebound and compression valves between up and down
    ports: {up: R, down: C}
    parameters:
      rebound_discs: {doc: rebound stack}
      mu: 0
    components:
      rebound:     {type: stack_bleed, discs: $rebound_discs, A_port: 40 mm^2, mu: $mu}
      compression: {type: stack_bleed, discs: "17.6x0.15*5,17.6x0.20,17.6x0.25", A_port: 50 mm^2, mu: $mu, clicks: 5, d_port: 7 mm}
    connections:
      R: [rebound.in, compression.out]
      C: [rebound.out, compression.in]
components:
  pump:   {type: flow_source, Q: {type: sine, amplitude: 12 l/min, frequency: 1 Hz}}
  column: {type: chamber, V: 0.2 l, K: 1.5 GPa, p0: 30 bar}
  valve:  {type: valving, rebound_discs: "17.6x0.15*3,17.6x0.20,15x0.20,13x0.20"}
  tank:   {type: pressure_source, p: 30 bar}
connections:
  inlet:  [pump.a, column.a, valve.up]
  outlet: [valve.down, tank.a]
outputs: [column.p, valve.rebound.stack.Q, valve.rebound.stack.lift,
          valve.rebound.bleed.Q, valve.rebound.mid.p, valve.compression.port.Q,
          valve.compression.stack.lift, valve.compression.stack.b.p, tank.Q]
solver: {t_end: 1 s, dt_out: 2 ms, rtol: 1e-7, max_step: 2 ms}
