#!/bin/sh
# Data whose values overflow the computation are refused (issue 11, item
# 8): with dp = 1e300 Pa in one row, fit printed RMS inf and a standard
# error of -nan with exit 0. Now fit and diagnose refuse the file, naming
# the row, the column and the bound; nothing is written. A value just
# within the bound gives finite results.
set -u
damper=$1 src=$2
. "$src/tests/lib/expect.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$src/tests/analysis/laminar_fit.yaml" "$tmp/m.yaml"
cd "$tmp" || exit 1
gen() { # VALUE: 101 rows, row 51 (line 52) has dp = VALUE
  awk -v big="$1" 'BEGIN { pi = 3.141592653589793; k = 128 * 0.02 / (pi * 1e-12)
    print "time,Q [l/min],dp [Pa]"
    for (i = 0; i <= 100; i++) { t = i / 100; q = 2e-6 * sin(2 * pi * 3 * t) + 1e-6
      printf "%.3f,%.10g,%.10g\n", t, q * 60000, (i == 50 ? big : k * 0.031 * q) } }'
}
gen 1e300 >big.csv
msg="damper: big.csv:52: column 3 ('dp'): compare tube.dp: 1e+300 Pa is beyond what the fit's sums of squares can hold (at most 3.34e+152 Pa in magnitude for 101 rows)"
"$damper" fit m.yaml --data big.csv -o fit >out 2>err
rc=$?
expect "fit, dp = 1e300 Pa: exit 2" [ $rc -eq 2 ] || echo "exit $rc"
expect "fit, dp = 1e300 Pa: message" [ "$(cat err)" = "$msg" ] || cat err
expect "fit, dp = 1e300 Pa: nothing on stdout" [ ! -s out ]
expect "fit, dp = 1e300 Pa: nothing written" [ ! -e fit/fit.json ] && [ ! -e fit/fitted.yaml ]
"$damper" diagnose m.yaml --data big.csv -o diag -q >out 2>err
rc=$?
expect "diagnose, dp = 1e300 Pa: exit 2" [ $rc -eq 2 ] || echo "exit $rc"
expect "diagnose, dp = 1e300 Pa: message" [ "$(head -n 1 err)" = "$msg" ] || cat err
# the time column too (the last row: time still increases)
gen 1 | sed 's/^1.000,/1e155,/' >t.csv
"$damper" fit m.yaml --data t.csv -o fit >out 2>err
expect "a time of 1e155 s: exit 2" [ $? -eq 2 ]
expect "a time of 1e155 s: message" [ "$(cat err)" = "damper: t.csv:102: column 1 ('time'): time: 1e+155 s is beyond what the fit's sums of squares can hold (at most 3.34e+152 s in magnitude for 101 rows)" ] || cat err
# a time step below 1 ns (the stroke's velocity would overflow)
gen 1 | sed 's/^0.510,/0.5000000000001,/' >step.csv
"$damper" fit m.yaml --data step.csv -o fit >out 2>err
expect "a time step of 1e-13 s: exit 2" [ $? -eq 2 ]
expect "a time step of 1e-13 s: message" [ "$(cat err)" = "damper: step.csv:53: column 1 ('time'): time step 1e-13 s (from 0.5 s), below the 1e-09 s a data file may have" ] || cat err
# within the bound: every printed number finite
gen 1e150 >fine.csv
"$damper" fit m.yaml --data fine.csv -o fit >out 2>err
expect "dp = 1e150 Pa: exit 0" [ $? -eq 0 ] || cat err
expect "dp = 1e150 Pa: no inf or nan printed or written" [ -z "$(grep -il 'inf\|nan' out fit/fit.json)" ] || cat out
expect_summary
