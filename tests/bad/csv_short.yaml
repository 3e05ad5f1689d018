components:
  ch:   {type: chamber, V: 1 l}
  pump: {type: flow_source, Q: {type: csv, file: flow.csv, column: flow}}
connections:
  n: [ch.a, pump.a]
solver: {t_end: 2 s}
