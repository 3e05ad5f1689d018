#!/bin/sh
# One hidden-effect case on data from the independent generator
# (tests/diagnose/indep/gen.py: its own valve, damper, rig and sensors,
# sharing no code with the component library), so that the baseline is
# never exactly right:
#   indep_case.sh DAMPER ROOT PYTHON KIND EFFECTS SEED
# EFFECTS is none, one effect, or two joined by '+'. Asserts: the verdict
# names exactly the hidden effects (`none` for none); for an effect, the
# held-out error falls by more than the noise's scatter. The effect's
# parameter against the truth is printed (the confusion run counts it).
set -u
damper=$1 root=$2 py=$3 kind=$4 effects=$5 seed=$6
. "$root/tests/lib/expect.sh"
. "$root/tests/diagnose/gain.sh"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$py" -W ignore "$root/tests/diagnose/indep/gen.py" "$kind" "$effects" "$seed" "$out" || exit 1
. "$root/tests/diagnose/drawing.sh"
eval "$(indep_drawing "$out/spec.txt")"
[ $# -eq 0 ] || echo "drawing: $*"
"$damper" diagnose "$root/examples/diagnose/$kind.yaml" --data "$out/data_1.csv" \
  --data "$out/data_2.csv" --data "$out/data_3.csv" -o "$out/d" "$@" >"$out/log" 2>&1
rc=$?
cat "$out/log"
j="$out/d/diagnosis.json"
expect "diagnose exits 0" [ "$rc" -eq 0 ]
got=$(sed -n 's/^  "causes": \[\(.*\)\],$/\1/p' "$j" | tr -d '" ' | tr ',' '\n' | sort | tr '\n' '+' | sed 's/+$//')
verdict=$(sed -n 's/^  "cause": "\([a-z_-]*\)",$/\1/p' "$j")
[ -n "$got" ] || got=$verdict
want=$(echo "$effects" | tr '+' '\n' | sort | tr '\n' '+' | sed 's/+$//')
expect "named '$got' is the hidden '$want' (seed $seed)" [ "$got" = "$want" ]
if [ "$effects" != none ]; then
  expect_gain "$j"
  while read -r t_effect t_param t_value; do
    line=$(grep "^  \"effect\": {.*\"$t_param\"" "$j" | sed "s/.*\"$t_param\": {//")
    value=$(echo "$line" | sed 's/^"value": \([^,]*\),.*/\1/')
    unc=$(echo "$line" | sed 's/^[^}]*"uncertainty": \([^,]*\),.*/\1/')
    echo "truth $t_param = $t_value; diagnosed ${value:-?} +/- ${unc:-?}"
  done <"$out/truth.txt"
fi
expect_summary
