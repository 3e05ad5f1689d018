#!/bin/sh
# Determinism: the same inputs give byte-identical outputs, run after run
# and at any number of threads (damper run, sweep with its loops, plots and
# report, fit, regress --update).
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
# the reports' date is the only thing that may differ: fixed as
# reproducible builds fix it
SOURCE_DATE_EPOCH=1700000000
export SOURCE_DATE_EPOCH

for m in monotube twin_tube valve_bench; do
  "$damper" run "$src/models/$m.yaml" -q -o "$tmp/$m.1.csv" >/dev/null 2>&1
  "$damper" run "$src/models/$m.yaml" -q -o "$tmp/$m.2.csv" >/dev/null 2>&1
  expect "run $m twice: same bytes" cmp -s "$tmp/$m.1.csv" "$tmp/$m.2.csv"
done

# a nonlinear sweep (6 runs) on 1, 2 and 3 threads: every file the same
for j in 1 2 3; do
  mkdir -p "$tmp/sw$j"
  "$damper" sweep "$src/models/monotube.yaml" --velocities "50,150,300 mm/s" \
    --over bleed.clicks=0,40 -j $j -o "$tmp/sw$j" >"$tmp/sw$j.out" 2>&1
  expect "sweep -j $j exits 0" [ $? -eq 0 ]
done
expect "sweep writes the 6 loops" [ -s "$tmp/sw1/loop_6.csv" ]
expect "sweep -j1 and -j2: the same files, byte for byte" \
  diff -r "$tmp/sw1" "$tmp/sw2"
expect "sweep -j1 and -j3: the same files, byte for byte" \
  diff -r "$tmp/sw1" "$tmp/sw3"

# a fit (its batches of simulations on the pool) on 1 and 2 threads: the
# same fit.json and fitted model
mkdir -p "$tmp/fit"
cp "$src/tests/analysis/laminar_fit.yaml" "$tmp/fit/m.yaml"
awk 'BEGIN { srand(11); pi = 3.141592653589793; k = 128 * 0.02 / (pi * 1e-12)
  print "time,Q [l/min],dp [bar]"
  for (i = 0; i <= 1000; i++) {
    t = i / 1000; q = 2e-6 * sin(2 * pi * 3 * t) + 1e-6
    u = rand(); v = rand(); n = sqrt(-2 * log(1 - u)) * cos(2 * pi * v)
    printf "%.3f,%.10g,%.10g\n", t, q * 60000, (k * 0.031 * q + 2e4 * n + 5e3) / 1e5 } }' >"$tmp/fit/data.csv"
for j in 1 2; do
  (cd "$tmp/fit" && "$damper" fit m.yaml --data data.csv -j $j -q -o "o$j" >/dev/null 2>&1)
  expect "fit -j $j exits 0" [ $? -eq 0 ]
done
expect "fit -j1 and -j2: the same files, byte for byte" \
  diff -r "$tmp/fit/o1" "$tmp/fit/o2"
# regress --update writes the same references twice
mkdir -p "$tmp/r1" "$tmp/r2"
"$damper" regress "$src/models" --refs "$tmp/r1" --update >/dev/null 2>&1
expect "regress --update exits 0" [ $? -eq 0 ]
"$damper" regress "$src/models" --refs "$tmp/r2" --update >/dev/null 2>&1
expect "regress --update: the same references" diff -r "$tmp/r1" "$tmp/r2"
expect_summary
