# Two composites that contain each other.
composites:
  outer:
    ports: {a: inner.a}
    components:
      inner: {type: middle}
  middle:
    ports: {a: again.a}
    components:
      again: {type: outer}
components:
  pump: {type: flow_source, Q: 1 l/min}
  valve: {type: outer}
connections:
  in: [pump.a, valve.a]
