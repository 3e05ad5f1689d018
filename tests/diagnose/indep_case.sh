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
# a dyno's drawing: the bore, the rod, the volumes and the gas charge as
# filled, as a user sets them (the fit starts at that charge)
# (the compression oil split between the piston's and the floating
# piston's walls: the latter 8 mm of bore)
set --
if [ -f "$out/spec.txt" ]; then
  eval "$(awk '{ v[$1] = $2 } END { pi = 3.141592653589793
    Ap = pi * v["bore"]^2 / 4; Ar = pi * v["rod"]^2 / 4; Vf = Ap * 0.008
    printf "set -- --set rebound.A=%.6gm^2 --set rebound.V0=%.6gm^3", Ap - Ar, v["rebound_volume"]
    printf " --set comp_p.A=%.6gm^2 --set comp_p.V0=%.6gm^3", Ap, v["compression_volume"] - Vf
    printf " --set comp_f.A=%.6gm^2 --set comp_f.V0=%.6gm^3 --set gas.A=%.6gm^2", Ap, Vf, Ap
    printf " --set gas.V0=%.6gm^3 --set leakage.D=%.6gm", v["gas_volume"], v["bore"]
    for (i = split("rebound comp_p comp_f gas", c, " "); i > 0; i--)
      printf " --set %s.p0=%.6gPa", c[i], v["gas_charge"]
    printf "\n" }' "$out/spec.txt")"
  echo "drawing: $*"
fi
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
