# The dyno baseline of dyno.yaml for data with a measured oil temperature
# (a column T, e.g. `T [degC]`): the baseline stays isothermal, and the
# thermal candidate drives the oil's temperature with the measured one
# instead of inferring the heating from a heat capacity.
extends: dyno.yaml
name: monotube_baseline_T
experiment:
  temperature: T
