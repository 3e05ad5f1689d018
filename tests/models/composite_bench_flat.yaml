# composite_bench.yaml written out flat by hand, in the order the loader
# flattens it (inner components where their composite stands, inner nodes
# before the parent's): the composite must give the same numbers.
name: composite_bench_flat
components:
  pump:   {type: flow_source, Q: {type: sine, amplitude: 12 l/min, frequency: 1 Hz}}
  column: {type: chamber, V: 0.2 l, K: 1.5 GPa, p0: 30 bar}
  valve_rebound_port:  {type: laminar_restriction, d: 6 mm, L: 10 mm}
  valve_rebound_stack: {type: shim_stack, discs: "17.6x0.15*3,17.6x0.20,15x0.20,13x0.20", r_clamp: 4.5 mm, A_port: 40 mm^2, mu_f: 0}
  valve_rebound_bleed: {type: bleed, D_b: 1.5 mm, clicks: 10}
  valve_compression_port:  {type: laminar_restriction, d: 7 mm, L: 10 mm}
  valve_compression_stack: {type: shim_stack, discs: "17.6x0.15*5,17.6x0.20,17.6x0.25", r_clamp: 4.5 mm, A_port: 50 mm^2, mu_f: 0}
  valve_compression_bleed: {type: bleed, D_b: 1.5 mm, clicks: 5}
  tank:   {type: pressure_source, p: 30 bar}
connections:
  valve_rebound_mid:     [valve_rebound_port.b, valve_rebound_stack.a, valve_rebound_bleed.a]
  valve_compression_mid: [valve_compression_port.b, valve_compression_stack.a, valve_compression_bleed.a]
  inlet:  [pump.a, column.a, valve_rebound_port.a, valve_compression_stack.b, valve_compression_bleed.b]
  outlet: [valve_rebound_stack.b, valve_rebound_bleed.b, valve_compression_port.a, tank.a]
outputs: [column.p, valve_rebound_stack.Q, valve_rebound_stack.lift,
          valve_rebound_bleed.Q, valve_rebound_mid.p, valve_compression_port.Q,
          valve_compression_stack.lift, valve_compression_stack.b.p, tank.Q]
solver: {t_end: 1 s, dt_out: 2 ms, rtol: 1e-7, max_step: 2 ms}
