# A component type declared by equations in the model file: a turbulent
# orifice with a laminar region, draining a chamber into a tank beside the
# built-in orifice with the same law (docs/custom-components.md).
name: eq_valve
types:
  eq_orifice:
    doc: the orifice law in equations
    ports: {a: hydraulic, b: hydraulic}
    parameters:
      Cd: 0.7
      A: {value: 1 mm^2, unit: m^2}
      dp_cr: {value: 10 Pa, unit: Pa}
    variables:
      Q: {unit: m^3/s, nominal: 1e-4}
    equations:
      - Q = Cd*A*sqrt(2/860)*(a.p - b.p)/((a.p - b.p)^2 + dp_cr^2)^0.25
    flows: {a: Q, b: -Q}
    outputs:
      dp: {expr: a.p - b.p, unit: Pa}
components:
  c1:   {type: chamber, V: 0.1 l, p0: 50 bar}
  v1:   {type: eq_orifice, A: 0.2 mm^2}
  t1:   {type: pressure_source, p: 1 bar}
connections:
  up: [c1.a, v1.a]
  dn: [v1.b, t1.a]
outputs: [c1.p, v1.Q, v1.dp]
solver: {t_end: 20 ms, dt_out: 1 ms}
