# The monotube with the thermal effect (the design notes ([Design] of docs/references.md), section 6, `thermal`):
# the valves, bleed and piston leakage become their _thermal variants
# (same parameters; mu is the viscosity at T_ref = 25 C), their heat ports
# share one oil temperature, which a lumped heat capacity (oil and tube)
# stores and a convection conductance gives to the 20 C air. Only what
# changes is written; the rest comes from the base model.
#
# What it shows (--set solver.t_end=30: 57 cycles of the 0.3 m/s stroke):
# the dissipation, mostly in the compression stack, warms the oil by
# 3.4 K, the viscosity falls by 11 %, and the peak forces change by only
# 0.15 % (623.6 -> 622.7 N in rebound). The thesis's valves are turbulent
# orifices whose flow does not depend on the viscosity (it enters only the
# laminar region below dp_cr, a few hundred Pa); what drifts are the
# laminar paths, here the piston leakage. A damper whose bleed is a
# laminar passage drifts far more: tests/models/thermal_drift.yaml.
extends: ../monotube.yaml
name: monotube_thermal
components:
  rebound_stack: {type: shim_stack_thermal}
  compression_stack: {type: shim_stack_thermal}
  bleed: {type: bleed_thermal}
  leakage: {type: annular_leakage_thermal}
  heat_mass: {type: heat_capacity, C: 800 J/K, T0: 20 degC}   # assumed: 0.25 kg oil + 0.7 kg steel
  convection: {type: thermal_conductance, G: 3 W/K}            # assumed: h A of the tube
  ambient: {type: temperature_source, T: 20 degC}
connections:
  oil_T: [rebound_stack.heat, compression_stack.heat, bleed.heat, leakage.heat,
          heat_mass.a, convection.a]
  air_T: [convection.b, ambient.a]
outputs: [dyno.a.x, dyno.v, dyno.F, rebound.p, comp_p.p, heat_mass.T, bleed.mu,
          rebound_stack.P_heat, compression_stack.P_heat, bleed.P_heat,
          leakage.P_heat, convection.Q_flow]
solver: {t_end: 1.5 s}
