#!/bin/sh
# The cost of a fit per simulation (issue 12: the prepared simulation),
# on data from the independent generator (tests/diagnose/indep), one
# thread, the valve-bench and the dyno baselines of examples/diagnose:
# CPU seconds, simulations, CPU per simulation; with valgrind present,
# also the share of instructions spent outside the integration (opening
# the model, building the equations, setting values) for the bench fit.
#   bench_fit.sh DAMPER ROOT PYTHON
set -u
damper=$1 root=$2 py=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for kind in bench dyno; do
  "$py" -W ignore "$root/tests/diagnose/indep/gen.py" "$kind" none 101 "$tmp/$kind" >/dev/null || exit 1
  d=$tmp/$kind
  /usr/bin/time -f "%U %S" -o "$tmp/time" "$damper" fit "$root/examples/diagnose/$kind.yaml" \
    --data "$d/data_1.csv" --data "$d/data_2.csv" --data "$d/data_3.csv" -j 1 \
    -o "$tmp/fit_$kind" >/dev/null 2>&1 || { echo "$kind fit failed"; exit 1; }
  cpu=$(awk '{ print $1 + $2 }' "$tmp/time")
  sims=$(sed -n 's/^  "simulations": \([0-9]*\).*/\1/p' "$tmp/fit_$kind/fit.json")
  awk -v k="$kind" -v c="$cpu" -v s="$sims" 'BEGIN {
    printf "%s fit: %.2f s CPU, %d simulations, %.2f ms per simulation\n", k, c, s, 1000 * c / s }'
done
if command -v valgrind >/dev/null 2>&1; then
  d=$tmp/bench
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$damper" fit \
    "$root/examples/diagnose/bench.yaml" --data "$d/data_1.csv" -j 1 \
    -o "$tmp/fit_cg" >/dev/null 2>&1
  callgrind_annotate --inclusive=yes "$tmp/cg" 2>/dev/null |
    awk '/PROGRAM TOTALS/ { gsub(",", "", $1); tot = $1 }
         /dm_fit_run/ && !f { gsub(",", "", $1); fit = $1; f = 1 }
         /dm_solver_run \[/ && !s { gsub(",", "", $1); solve = $1; s = 1 }
         END { if (tot > 0 && solve > 0)
           printf "bench fit (one file), instructions: %.3g in all, %.1f %% outside the integration\n",
             tot, 100 * (tot - solve) / tot }'
fi
