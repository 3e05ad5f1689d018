# the same for a piston chamber's absolute initial pressure
components:
  rod: {type: position_source, x: 0 m}
  body: {type: fixed}
  ch: {type: piston_chamber, A: 1 cm^2, s: 1, V0: 10 cm^3, p0: -2 bar}
connections:
  r: [rod.a, ch.x]
  b: [body.a]
  h: [ch.a]
