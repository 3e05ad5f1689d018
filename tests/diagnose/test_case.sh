#!/bin/sh
# One hidden-effect case: generate data with gen.sh, hand damper diagnose
# only the data and the baseline model, and check what it says.
#   test_case.sh DAMPER ROOT EFFECT SEED [bench|dyno]
# Asserts: the named cause is the hidden effect (or `none`); for an
# effect, the held-out error falls, by more than the noise's scatter, and
# the effect's parameter is within its stated 95 % uncertainty of the
# truth.
set -u
damper=$1 root=$2 effect=$3 seed=$4 kind=${5:-}
. "$root/tests/lib/expect.sh"
. "$root/tests/diagnose/gain.sh"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
sh "$root/tests/diagnose/gen.sh" "$damper" "$effect" "$seed" "$out" $kind || exit 1
read -r t_effect t_param t_value <"$out/truth.txt"
[ -n "$kind" ] || case $effect in
  seal_friction | cavitation | thermal) kind=dyno ;;
  *) kind=bench ;;
esac
"$damper" diagnose "$root/examples/diagnose/$kind.yaml" --data "$out/data_1.csv" \
  --data "$out/data_2.csv" --data "$out/data_3.csv" -o "$out/d" >"$out/log" 2>&1
rc=$?
cat "$out/log"
j="$out/d/diagnosis.json"
expect "diagnose exits 0" [ "$rc" -eq 0 ]
cause=$(sed -n 's/^  "cause": "\([a-z_]*\)",$/\1/p' "$j")
expect "cause '$cause' is the hidden '$t_effect' (seed $seed)" [ "$cause" = "$t_effect" ]
for f in extended.yaml baseline.yaml report.html candidates; do
  expect "$f written" [ -e "$out/d/$f" ]
done
# every candidate of the result set loads from where it was moved to (a
# second-round candidate extends a first-round one by its name, not by
# the staging directory it was written in)
for f in "$out"/d/candidates/*.yaml; do
  expect "$(basename "$f") loads" "$damper" check "$f" >/dev/null 2>&1
done
if grep -q 'damper-stage' "$out"/d/candidates/*.yaml; then
  expect "no candidate names the staging directory" false
fi
if [ "$t_effect" != none ]; then
  expect_gain "$j"
  line=$(grep "^  \"effect\": {\"$t_param\"" "$j")
  value=$(echo "$line" | sed 's/.*"value": \([^,]*\),.*/\1/')
  unc=$(echo "$line" | sed 's/.*"uncertainty": \([^,]*\),.*/\1/')
  expect "$t_param = $value +/- $unc recovers the truth $t_value" \
    awk -v v="$value" -v u="$unc" -v t="$t_value" \
    'BEGIN { d = v - t; if (d < 0) d = -d; exit !(d <= u) }'
fi
expect_summary
