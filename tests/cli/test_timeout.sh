#!/bin/sh
# The wall-clock bound for unattended runs (solver.max_wall_time, --timeout):
# a run that crawls ends with a message naming the limit and the time
# reached, exit 4, and a valid partial CSV; in a sweep the timed-out runs
# are reported and the others finish. The ctest TIMEOUT of this test is far
# below what the crawling runs would take unbounded (minutes each).
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
cd "$src/tests/cli" || exit 1

# the header a complete run writes
"$damper" run "$src/models/monotube.yaml" -q -o "$tmp/ref.csv" \
  --set solver.t_end=2ms >/dev/null 2>&1
expect "reference run exits 0" [ $? -eq 0 ]

# solver: {max_wall_time: 1 s} in the model
"$damper" run crawl.yaml -q -o "$tmp/c.csv" 2>"$tmp/c.err"
expect "timed-out run exits 4" [ $? -eq 4 ]
expect "message names the limit and the time reached" \
  grep -q "^damper: crawl.yaml: integration stopped at t = [0-9.e-]* s of t_end = 1.5 s: wall-clock limit solver.max_wall_time = 1 s reached after [0-9.]* s; last step 1e-07 s, the fastest-moving unknown (relative to its tolerance) is the " "$tmp/c.err" ||
  cat "$tmp/c.err"
expect "partial CSV: the same header as a complete run" \
  [ "$(head -n 1 "$tmp/c.csv")" = "$(head -n 1 "$tmp/ref.csv")" ]
# every row complete and numeric, times t0 + k dt_out (1 ms) in order
ncol=$(head -n 1 "$tmp/c.csv" | awk -F, '{ print NF }')
awk -F, -v n="$ncol" 'NR > 1 && !/^#/ { if (NF != n) bad = 1; for (i = 1; i <= NF; i++) if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) bad = 1; d = $1 - (NR - 2) * 1e-3; if (d < -1e-12 || d > 1e-12) bad = 1; rows++ } END { exit bad || rows < 1 }' "$tmp/c.csv"
expect "partial CSV: complete numeric rows at the output times" [ $? -eq 0 ]
# (a run that took a second also wrote progress lines before the error)
reached=$(sed -n 's/.*stopped at t = \([0-9.e-]*\) s.*/\1/p' "$tmp/c.err")
last=$(grep -v '^#' "$tmp/c.csv" | tail -n 1 | cut -d, -f1)
expect "partial CSV: marked partial in its last line" \
  [ "$(tail -n 1 "$tmp/c.csv")" = "# partial: the run failed; $(($(wc -l <"$tmp/c.csv") - 2)) samples up to t = $reached s of t_end = 1.5 s; $(grep -v '^damper: progress: ' "$tmp/c.err" | head -n 1 | sed 's/^damper: //')" ]
expect "partial CSV: only one comment line" [ "$(grep -c '^#' "$tmp/c.csv")" = 1 ]
expect "partial CSV ends at the last output time before the stop" \
  awk -v l="$last" -v r="$reached" 'BEGIN { exit !(l <= r && r - l < 1e-3) }'
expect "no temporary file left" [ -z "$(ls "$tmp" | grep tmp)" ]

# --timeout on run is solver.max_wall_time
"$damper" run "$src/models/monotube.yaml" -q -o "$tmp/t.csv" \
  --set solver.max_step=1e-7s --set solver.max_steps=1e9 --timeout 0.5s \
  2>"$tmp/t.err"
expect "--timeout exits 4" [ $? -eq 4 ]
expect "--timeout: the limit named" \
  grep -q "wall-clock limit solver.max_wall_time = 0.5 s reached" "$tmp/t.err"
expect "--timeout: partial CSV" [ "$(wc -l <"$tmp/t.csv")" -ge 2 ]
"$damper" run "$src/models/monotube.yaml" -q -o "$tmp/u.csv" --timeout 1kg \
  2>"$tmp/u.err"
expect "--timeout with a wrong unit exits 2" [ $? -eq 2 ]
"$damper" run "$src/models/monotube.yaml" -q -o "$tmp/u.csv" \
  --set solver.max_wall_time=-1s 2>"$tmp/u.err"
expect "a negative max_wall_time exits 2" [ $? -eq 2 ]
expect "a negative max_wall_time: message" \
  grep -q "solver: max_wall_time must be >= 0" "$tmp/u.err"
# a bound that is not reached changes nothing
"$damper" run "$src/models/monotube.yaml" -q -o "$tmp/b.csv" \
  --set solver.t_end=2ms --timeout 1h >/dev/null 2>&1
expect "an unreached bound: exit 0, same bytes" cmp -s "$tmp/b.csv" "$tmp/ref.csv"

mkdir -p "$tmp/sw" "$tmp/sw0"
# sweep: the runs with the crawling step size time out, are reported, and
# the others finish with the same forces as without them (3 s: room for
# the normal runs on a loaded machine or under the sanitizers)
"$damper" sweep "$src/models/monotube.yaml" --velocities "100,300 mm/s" \
  --over "solver.max_step=2 ms,1e-7 s" --timeout 3s -j 2 -o "$tmp/sw" \
  >"$tmp/sw.out" 2>"$tmp/sw.err"
expect "sweep with timed-out runs exits 4" [ $? -eq 4 ]
expect "sweep reports each timed-out run" \
  [ "$(grep -c "failed: .*wall-clock limit solver.max_wall_time = 3 s reached" "$tmp/sw.err")" -eq 2 ]
expect "sweep: 2 runs ok, 2 failed" \
  [ "$(awk -F, 'NR > 1 { n[$7]++ } END { print n[1] + 0, n[0] + 0 }' "$tmp/sw/sweep.csv")" = "2 2" ]
"$damper" sweep "$src/models/monotube.yaml" --velocities "100,300 mm/s" \
  --over "solver.max_step=2 ms" -j 1 -o "$tmp/sw0" >/dev/null 2>&1
expect "sweep: the finished runs' forces are those of a plain sweep" \
  [ "$(awk -F, 'NR > 1 && $7 == 1 { print $3, $4, $5 }' "$tmp/sw/sweep.csv")" = "$(awk -F, 'NR > 1 { print $3, $4, $5 }' "$tmp/sw0/sweep.csv")" ]
expect "sweep: the finished runs' loops are those of a plain sweep" \
  cmp -s "$tmp/sw/loop_1.csv" "$tmp/sw0/loop_1.csv"

# regress --timeout: a suite whose model crawls fails (exit 5), naming the limit
mkdir -p "$tmp/suite"
cp crawl.yaml "$tmp/suite/"
sed -i "s|^extends: .*|extends: $src/models/monotube.yaml|" "$tmp/suite/crawl.yaml"
"$damper" run "$src/models/monotube.yaml" -q -o "$tmp/suite/crawl.ref.csv" \
  --set solver.t_end=2ms >/dev/null 2>&1
"$damper" regress "$tmp/suite" --timeout 0.5s >"$tmp/r.out" 2>&1
expect "regress with a crawling model exits 5" [ $? -eq 5 ]
expect "regress names the limit" \
  grep -q "FAIL crawl .*wall-clock limit solver.max_wall_time = 0.5 s reached" "$tmp/r.out" ||
  cat "$tmp/r.out"
expect_summary
