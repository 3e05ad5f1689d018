#!/bin/sh
# Number lists, --over lists and counts on the command line (issue 11 item
# 5, issue 13): exponents are numbers, not units; NaN, infinity, overflow
# and empty values are refused with a message; nothing is cut (a list past
# 1023 characters, --over past 256 values); a bare number where the SI
# reading is implausible is refused with a hint; the summary repeats the
# values as read, with units.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
model=$src/tests/models/dyno_damper.yaml
bench=$src/models/valve_bench.yaml

# refused CMD MESSAGE ARGS...: exit 1, exactly one line, MESSAGE, no output
refused() {
  msg=$1
  shift
  rm -rf "$tmp/o"
  "$damper" "$@" -o "$tmp/o" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  expect "$msg: exit 1" [ $rc -eq 1 ] || echo "exit $rc"
  expect "$msg: message" [ "$(cat "$tmp/err")" = "$msg" ] || cat "$tmp/err"
  expect "$msg: no run" [ ! -e "$tmp/o/sweep.csv" ] && [ ! -e "$tmp/o/bench.csv" ]
}

# exponents: 0.1 and 1e-1 are the same velocity, two runs
"$damper" sweep "$model" --velocities 0.1,1e-1 -o "$tmp/e" >"$tmp/e.out" 2>&1
expect "0.1,1e-1: exit 0" [ $? -eq 0 ] || cat "$tmp/e.out"
expect "0.1,1e-1: two runs at 0.1 m/s" [ "$(cut -d, -f3 "$tmp/e/sweep.csv" | tail -n +2 | sort -u)" = "0.1" ]
expect "0.1,1e-1: the summary names the values with their unit" grep -qx "velocities: 0.1, 0.1 m/s" "$tmp/e.out"
# a unit per value, or one for the list
"$damper" sweep "$model" --velocities "50mm/s,0.1 m/s" -o "$tmp/u" >"$tmp/u.out" 2>&1
expect "per-value units: the summary" grep -qx "velocities: 0.05, 0.1 m/s" "$tmp/u.out" || cat "$tmp/u.out"
"$damper" sweep "$model" --velocities "50,100 mm/s" -o "$tmp/l" >"$tmp/l.out" 2>&1
expect "list unit: the summary" grep -qx "velocities: 0.05, 0.1 m/s" "$tmp/l.out" || cat "$tmp/l.out"
expect "list unit: sweep.csv in m/s" [ "$(cut -d, -f3 "$tmp/l/sweep.csv" | tail -n +2 | tr '\n' ' ')" = "0.05 0.1 " ]

refused "damper sweep: --velocities: 'nan' is not a number (NaN and infinity are refused)" \
  sweep "$model" --velocities nan
refused "damper sweep: --velocities: 'inf' is not a number (NaN and infinity are refused)" \
  sweep "$model" --velocities 0.1,inf
refused "damper sweep: --velocities: value 1 of 1: '1e400' is out of range" \
  sweep "$model" --velocities 1e400
refused "damper sweep: --velocities: value 2 of 3 is empty" \
  sweep "$model" --velocities 0.1,,0.2
refused "damper sweep: --velocities: value 1 of 1: '5 bar' is a pressure [Pa], expected a velocity [m/s]" \
  sweep "$model" --velocities "5 bar"
# bare numbers: SI where plausible, refused with a hint where not
refused "damper sweep: --velocities: '50' has no unit: a bare number is m/s, and 50 m/s is more than the 10 m/s that is plausible; give a unit, e.g. '50,100 mm/s'" \
  sweep "$model" --velocities 50,100
refused "damper bench: --qmax: '10' has no unit: a bare number is m^3/s, and 10 m^3/s is more than the 0.01 m^3/s that is plausible; give a unit, e.g. '30,60 l/min'" \
  bench "$bench" --qmax 10,20,30

# nothing cut: 210 values (over 1023 characters) whose last is bad fail on
# that last value, where a cut list ran the first 205
long=$(awk 'BEGIN { for (i = 0; i < 209; i++) printf "0.100%d,", i % 10; printf "bogus" }')
expect "the long list is longer than 1023 characters" [ ${#long} -gt 1023 ]
refused "damper sweep: --velocities: 'bogus' is not a number (NaN and infinity are refused)" \
  sweep "$model" --velocities "$long"
# --over: the 257th value is read (it was dropped), and checked
over=$(awk 'BEGIN { for (i = 0; i < 256; i++) printf "%d,", i; for (i = 0; i < 64; i++) printf "x" }')
refused "damper sweep: --over bleed.clicks: value 257 is longer than 63 characters" \
  sweep "$model" --velocities 0.1 --over "bleed.clicks=$over"
refused "damper bench: --over valve.h_pre: value 2 of 2 is empty" \
  bench "$bench" --over valve.h_pre=0,
# the bounds are named
many=$(awk 'BEGIN { for (i = 0; i < 10000; i++) printf "0.1,"; printf "0.1" }')
refused "damper sweep: --velocities: more than 10000 values" \
  sweep "$model" --velocities "$many"
vs=$(awk 'BEGIN { for (i = 0; i < 1000; i++) printf "0.1,"; printf "0.1" }')
ov=$(awk 'BEGIN { for (i = 0; i < 100; i++) printf "%d,", i; printf "100" }')
refused "damper sweep: 1001 velocities x 101 --over values = 101101 runs, at most 100000 are allowed" \
  sweep "$model" --velocities "$vs" --over "a.b=$ov"
# counts and paths
refused "damper sweep: -j: 'x' is not a whole number in [1, 1024]" sweep "$model" -j x
# the jobs option, one parser for every command: -j N, -jN, --jobs N
refused "damper sweep: -j: '0' is not a whole number in [1, 1024]" sweep "$model" -j0
refused "damper bench: --jobs: '1025' is not a whole number in [1, 1024]" bench "$bench" --jobs 1025
refused "damper fit: -j: 'x' is not a whole number in [1, 1024]" fit "$model" -jx --data a.csv
refused "damper diagnose: -j: '65x' is not a whole number in [1, 1024]" diagnose "$model" -j 65x
refused "damper diagnose: -j: '65x' is not a whole number in [1, 1024]" diagnose "$model" -j65x
# the option last, with no value
"$damper" fit "$model" --data a.csv --jobs >"$tmp/out" 2>"$tmp/err"
expect "--jobs last: exit 1" [ $? -eq 1 ]
expect "--jobs last: message" [ "$(cat "$tmp/err")" = "damper fit: --jobs: missing its value, a whole number in [1, 1024]" ] || cat "$tmp/err"
# accepted: fit and diagnose go on to the next check, sweep and bench run
refused "damper: no data: give --data FILE.csv" fit "$model" -j2
refused "damper: no data: give --data FILE.csv" diagnose "$model" --jobs 2
for j in "-j1" "-j 1" "--jobs 1"; do
  rm -rf "$tmp/j"
  # shellcheck disable=SC2086
  "$damper" sweep "$model" --velocities 0.1 $j -o "$tmp/j" >"$tmp/j.out" 2>&1
  expect "sweep $j: exit 0, one run" [ $? -eq 0 ] && [ "$(wc -l <"$tmp/j/sweep.csv")" -eq 2 ] || cat "$tmp/j.out"
  rm -rf "$tmp/j"
  # shellcheck disable=SC2086
  "$damper" bench "$bench" $j -o "$tmp/j" >"$tmp/j.out" 2>&1
  expect "bench $j: exit 0" [ $? -eq 0 ] && [ -s "$tmp/j/bench.csv" ] || cat "$tmp/j.out"
done
refused "damper sweep: --cycles: '1e9' is not a whole number in [2, 10000]" sweep "$model" --cycles 1e9
refused "damper bench: --ramps: '99999999999999999999' is not a whole number in [1, 50]" \
  bench "$bench" --ramps 99999999999999999999
refused "damper sweep: --drive: 'dyno' is not COMP.NAME" sweep "$model" --drive dyno
# bench: the peak flows as read, in the summary
mkdir "$tmp/b"
"$damper" bench "$bench" --qmax "30,60 l/min" -o "$tmp/b" >"$tmp/b.out" 2>&1
expect "bench --qmax: the summary names the values with their unit" grep -qx "peak flows: 30, 60 l/min" "$tmp/b.out" || cat "$tmp/b.out"
expect_summary
