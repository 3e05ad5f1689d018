#!/bin/sh
# The warm-up run of the done-means of docs/diagnose.md: the independent
# generator's dyno at 0.2, 0.4 and 0.6 m/s for 100 cycles each while the
# oil heats by 40 K, with a measured temperature channel; three cycles are
# kept of each run, early, midway and late (window.py), as an engineer
# keeps a few cycles of a long run for a fit:
#   indep_heat.sh DAMPER ROOT PYTHON SEED MODEL
# MODEL is dyno_T (the measured temperature drives the thermal candidate)
# or dyno (it infers the heating). Asserts the verdict thermal and the
# gain over the noise.
set -u
damper=$1 root=$2 py=$3 seed=$4 model=$5
. "$root/tests/lib/expect.sh"
. "$root/tests/diagnose/gain.sh"
. "$root/tests/diagnose/drawing.sh"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$py" -W ignore "$root/tests/diagnose/indep/gen.py" dyno thermal "$seed" "$out/run" \
  --temperature --cycles 100 --heat 40 || exit 1
w="$root/tests/diagnose/indep/window.py"
"$py" "$w" "$out/run/data_1.csv" "$out/data_1.csv" 2 3 &&
  "$py" "$w" "$out/run/data_2.csv" "$out/data_2.csv" 48 3 &&
  "$py" "$w" "$out/run/data_3.csv" "$out/data_3.csv" 96 3 || exit 1
eval "$(indep_drawing "$out/run/spec.txt")"
"$damper" diagnose "$root/examples/diagnose/$model.yaml" --data "$out/data_1.csv" \
  --data "$out/data_2.csv" --data "$out/data_3.csv" -o "$out/d" "$@" >"$out/log" 2>&1
rc=$?
cat "$out/log"
j="$out/d/diagnosis.json"
expect "diagnose exits 0" [ "$rc" -eq 0 ]
verdict=$(sed -n 's/^  "cause": "\([a-z_-]*\)",$/\1/p' "$j")
expect "named '$verdict' is the hidden 'thermal' (seed $seed, $model)" [ "$verdict" = thermal ]
expect_gain "$j"
expect_summary
