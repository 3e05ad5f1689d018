#!/bin/sh
# valgrind memcheck over the damper CLI end to end: run, check, sweep (two
# threads), regress, stack and list on the project's models, a solver
# failure, a run stopped by its wall-clock bound, and the bad-input
# catalogue. Any invalid read or write, use of uninitialised memory,
# invalid free or definite leak makes valgrind exit 99 and fails the case.
#   sh tests/valgrind/test_valgrind.sh build/damper .
set -u
damper=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
n=0

# vg WANT DESCRIPTION ARGS...: WANT is the damper exit code expected, or
# "fail" for any code but 0 and 99.
vg() {
  want=$1
  d=$2
  shift 2
  n=$((n + 1))
  valgrind -q --error-exitcode=99 --leak-check=full \
    --errors-for-leak-kinds=definite --log-file="$tmp/vg.$n.log" \
    "$damper" "$@" >"$tmp/out.$n" 2>&1
  rc=$?
  if [ "$want" = fail ]; then
    ok=$([ "$rc" -ne 0 ] && [ "$rc" -ne 99 ] && echo 1)
  else
    ok=$([ "$rc" -eq "$want" ] && echo 1)
  fi
  if ! expect "$d (exit $rc, want $want)" [ -n "$ok" ] || [ -s "$tmp/vg.$n.log" ]; then
    [ -s "$tmp/vg.$n.log" ] && cat "$tmp/vg.$n.log"
    [ "$rc" -ne 99 ] || head -n 5 "$tmp/out.$n"
  fi
}

for m in default monotube twin_tube valve_bench; do
  vg 0 "run models/$m" run "$src/models/$m.yaml" -q -o "$tmp/$m.csv"
  vg 0 "check models/$m" check "$src/models/$m.yaml"
done
# (models that read files by relative paths run from their directory)
cd "$src/tests/models" || exit 1
for m in eq_valve csv_input end_stop_drop check_valve_step gas_thermal \
  friction_stroke; do
  vg 0 "run tests/models/$m" run "$m.yaml" -q -o "$tmp/$m.csv"
done
vg 0 "run --set" run "$src/models/default.yaml" -q -o "$tmp/s.csv" \
  --set chamber.p0=20bar --set solver.t_end=0.1s
vg 4 "a solver failure keeps its samples" run "$src/models/default.yaml" -q \
  -o "$tmp/f.csv" --set solver.max_steps=1
cd "$src/tests/cli" || exit 1
vg 4 "a run stopped by max_wall_time" run crawl.yaml -q -o "$tmp/c.csv"
mkdir -p "$tmp/sw"
vg 0 "sweep on two threads" sweep "$src/models/monotube.yaml" \
  --velocities "100,300 mm/s" --over bleed.clicks=0,40 -j 2 -o "$tmp/sw"
vg 0 "regress with a JUnit report" regress "$src/models" \
  --refs "$src/tests/regression" --junit "$tmp/r.xml"
vg 0 "stack" stack --discs "17.6x0.15*5,17.6x0.20,17.6x0.25" --clamp 6mm \
  --port-radius 8mm --preload 0.1mm
vg 0 "list" list
vg 0 "list chamber" list chamber
vg fail "bad --set" run "$src/models/default.yaml" -o "$tmp/x.csv" \
  --set chamber.V=3kg
vg fail "unknown component in --set" check "$src/models/default.yaml" \
  --set nosuch.p=1
vg fail "unknown command" frobnicate
vg fail "missing model file" run "$tmp/none.yaml"
vg fail "a directory as model" check "$src/models"
# the bad-input catalogue
cd "$src/tests/bad" || exit 1
for y in *.yaml; do
  vg fail "bad/$y" check "$y"
done
expect_summary
