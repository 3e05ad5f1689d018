name: eq_direct
types:
  lam:
    doc: a laminar restriction with the flow written directly
    ports: {a: hydraulic, b: hydraulic}
    parameters: {G: {value: 1e-11, unit: m^3/s/Pa}, p_ref: {value: 1 bar, unit: Pa}}
    flows: {a: G*(a.p - b.p) + 0*tanh(t), b: -G*(a.p - b.p)}
    outputs: {ratio: a.p/p_ref, lg: log(abs(a.p - b.p) + 1), mm: min(a.p, max(b.p, hypot(a.p, b.p)))}
components:
  c1: {type: chamber, V: 0.1 l, p0: 50 bar}
  r1: {type: lam}
  r2: {type: lam, G: 2e-11 m^3/s/Pa}
  t1: {type: pressure_source, p: 1 bar}
connections:
  up: [c1.a, r1.a, r2.a]
  dn: [r1.b, r2.b, t1.a]
outputs: [c1.p, r1.ratio, r2.lg, r1.mm]
solver: {t_end: 20 ms, dt_out: 1 ms}
