# a lagging lift needs both time constants
components:
  valve: {type: shim_stack, discs: "17.6x0.15*5", r_clamp: 4.5 mm, r_port: 6 mm, A_port: 50 mm^2,
          tau_open: 0.3 ms}
connections:
  up: [valve.a]
  down: [valve.b]
