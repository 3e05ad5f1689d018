#!/bin/sh
# -o DIR of every command that writes a directory (issue 13 item 7): the
# missing parents are created as mkdir -p does, and a component that is a
# file is refused by name, exit 6, before any run.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
sweep_m=$src/tests/models/dyno_damper.yaml
bench_m=$src/models/valve_bench.yaml
frf_m=$src/tests/models/frf_kelvin.yaml
mkdir -p "$tmp/fit"
cp "$src/tests/analysis/laminar_fit.yaml" "$tmp/fit/m.yaml"
awk 'BEGIN { pi = 3.141592653589793; k = 128 * 0.02 / (pi * 1e-12)
  print "time,Q [l/min],dp [bar]"
  for (i = 0; i <= 200; i++) {
    t = i / 200; q = 2e-6 * sin(2 * pi * 3 * t) + 1e-6
    printf "%.3f,%.10g,%.10g\n", t, q * 60000, k * 0.031 * q / 1e5 } }' >"$tmp/fit/data.csv"
touch "$tmp/file"

# run NAME FILE ARGS...: exit 0 and FILE written under a new a/b/c
run() {
  name=$1 file=$2
  shift 2
  "$damper" "$@" -o "$tmp/$name/a/b/c" >"$tmp/out" 2>&1
  expect "$name -o a/b/c: exit 0" [ $? -eq 0 ] || cat "$tmp/out"
  expect "$name -o a/b/c: $file written" [ -s "$tmp/$name/a/b/c/$file" ]
}
# refused NAME ARGS...: -o FILE/x and -o FILE/x/y are refused, naming FILE
refused() {
  name=$1
  shift
  for sub in x x/y; do
    "$damper" "$@" -o "$tmp/file/$sub" >"$tmp/out" 2>"$tmp/err"
    rc=$?
    expect "$name -o file/$sub: exit 6" [ $rc -eq 6 ] || echo "exit $rc"
    expect "$name -o file/$sub: message" [ "$(cat "$tmp/err")" = \
      "damper: $tmp/file/$sub: cannot create the directory: $tmp/file is not a directory" ] || cat "$tmp/err"
  done
}

run sweep sweep.csv sweep "$sweep_m" --velocities 0.1
run bench bench.csv bench "$bench_m"
run frf frf.csv frf "$frf_m" --amplitude 2mm --frequencies 1..2Hz --points 2
run fit fit.json fit "$tmp/fit/m.yaml" --data "$tmp/fit/data.csv" -q
refused sweep sweep "$sweep_m" --velocities 0.1
refused bench bench "$bench_m"
refused frf frf "$frf_m" --amplitude 2mm --frequencies 1..2Hz --points 2
refused fit fit "$tmp/fit/m.yaml" --data "$tmp/fit/data.csv" -q
# the last component a file
"$damper" sweep "$sweep_m" --velocities 0.1 -o "$tmp/file" >"$tmp/out" 2>"$tmp/err"
expect "sweep -o file: exit 6" [ $? -eq 6 ]
expect "sweep -o file: message" [ "$(cat "$tmp/err")" = \
  "damper: $tmp/file: cannot create the directory: $tmp/file is not a directory" ] || cat "$tmp/err"
expect_summary
