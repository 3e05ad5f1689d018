# A long flow-bench test in which the oil warms (the design notes ([Design] of docs/references.md), section 6,
# effect `thermal`): a sine flow of 0.15 l/s at 2 Hz for 2 minutes (240
# cycles) through a piston valve made of a laminar bleed passage (a
# 1 mm x 20 mm tube) in parallel with a 1.5 mm^2 blow-off orifice, against
# a 40 bar back pressure. Both dissipate into one lumped heat capacity
# (800 J/K: the oil and the body around it), which loses heat to the 20 C
# air through 3 W/K. The oil warms from 20 C to about 31 C, its viscosity
# falls to about 0.70 of its start (Vogel law), the bleed passes more of
# the flow and the pressure drop at peak flow falls from about 14.6 bar in
# the first cycle to about 11.1 bar in the last: 24 % over 240 cycles.
# The pure laminar path would lose 30 %; the turbulent orifice, which
# does not feel the viscosity, holds some of it.
name: thermal_drift
components:
  pump:  {type: flow_source, Q: {type: sine, amplitude: 0.15 l/s, frequency: 2 Hz}}
  ch:    {type: chamber, V: 0.05 l, K: 1.5 GPa, p0: 40 bar}
  bleed: {type: laminar_restriction_thermal, d: 1 mm, L: 20 mm}
  valve: {type: orifice_thermal, A: 1.5 mm^2, Cd: 0.7}
  tank:  {type: pressure_source, p: 40 bar}
  oil:   {type: heat_capacity, C: 800 J/K, T0: 20 degC}
  conv:  {type: thermal_conductance, G: 3 W/K}
  air:   {type: temperature_source, T: 20 degC}
connections:
  a:    [pump.a, ch.a, bleed.a, valve.a]
  b:    [bleed.b, valve.b, tank.a]
  oilT: [bleed.heat, valve.heat, oil.a, conv.a]
  amb:  [conv.b, air.a]
outputs: [pump.Q, bleed.dp, bleed.Q, valve.Q, oil.T, bleed.mu, bleed.P_heat,
          valve.P_heat, conv.Q_flow, oil.E]
solver: {t_end: 120 s, dt_out: 5 ms, rtol: 1e-6, atol: 1e-6}
