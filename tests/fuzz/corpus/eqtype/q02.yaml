name: eq_osc
types:
  oscillator:
    ports: {a: translational}
    parameters:
      m: {value: 1, unit: kg}
      k: {value: 39.48, unit: N/m}
      x0: {value: 10 mm, unit: m}
    variables:
      x: {unit: m, nominal: 1e-2, start: x0}
      v: {unit: m/s, nominal: 1e-1, start: 0 m/s}
    equations:
      - der(x) = v
      - m*der(v) = -k*(x - a.x)
    flows: {a: -k*(x - a.x)}
    outputs: {f: {expr: k*(x - a.x), unit: N}, e: 0.5*m*v^2}
components:
  osc:    {type: oscillator, x0: 20 mm}
  ground: {type: fixed}
connections:
  g: [osc.a, ground.a]
outputs: [osc.x, osc.v, osc.f, osc.e]
solver: {t_end: 1 s, dt_out: 10 ms}
