# The monotube on the dyno with internal steps capped at 0.1 us: IDA crawls
# (1.5 s of stroke would take about 1.5e7 steps, minutes of wall time), so
# the wall-clock bound ends the run (tests/cli/test_timeout.sh).
extends: ../../models/monotube.yaml
solver: {max_step: 1e-7 s, max_steps: 1e9, max_wall_time: 1 s}
