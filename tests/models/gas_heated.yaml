# The gas spring at the oil's temperature: stroked by 10 % of its volume at
# 2 Hz while its heat port warms from 25 C to 65 C. At every instant
# p = p0 (V0/V)^n T/T_ref (tests/components/test_volumes.c).
name: gas_heated
components:
  gas: {type: gas_spring_heated, A: 10 cm^2, V0: 100 ml, p0: 10 bar, n: 1.2}
  dyno: {type: position_source, x: {type: sine, amplitude: 10 mm, frequency: 2 Hz}}
  oil: {type: temperature_source, T: {type: ramp, from: 25 degC, to: 65 degC, duration: 1 s}}
connections:
  rod: [gas.x, dyno.a]
  heat: [gas.heat, oil.a]
outputs: [gas.p, gas.V, gas.T, gas.F, dyno.F]
solver: {t_end: 1.5 s, dt_out: 1 ms, rtol: 1e-8, atol: 1e-8}
