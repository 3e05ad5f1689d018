#!/bin/sh
# Ctrl-C and SIGTERM (issue 11, item 7): a run stops at the next step,
# writes the samples so far with a last line '# partial: interrupted by
# SIGINT; ...', removes its temporary file and exits 130 (SIGTERM: 143);
# in a sweep the first SIGINT stops the runs already going (each would
# crawl for a minute) and the table says which ran; an interrupted
# diagnose exits 130 and leaves the previous set.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
crawl=$src/tests/cli/crawl.yaml

for sig in INT TERM; do
  want=130
  [ $sig = TERM ] && want=143
  # the crawling monotube: minutes unbounded; started, it is stopped
  (cd "$tmp" && exec "$damper" run "$crawl" -q -o c.csv --timeout 60s 2>c.err) &
  pid=$!
  sleep 1
  kill -$sig $pid
  wait $pid
  rc=$?
  expect "run, SIG$sig: exit $want" [ "$rc" -eq "$want" ] || cat "$tmp/c.err"
  reached=$(sed -n 's/.*interrupted at t = \([0-9.e-]*\) s.*/\1/p' "$tmp/c.err")
  expect "run, SIG$sig: the message" \
    [ "$(head -n 1 "$tmp/c.err")" = "damper: $crawl: integration interrupted at t = $reached s of t_end = 1.5 s (signal $((want - 128)))" ]
  n=$(($(wc -l <"$tmp/c.csv") - 2))
  expect "run, SIG$sig: the partial mark, last line" \
    [ "$(tail -n 1 "$tmp/c.csv")" = "# partial: interrupted by SIG$sig; $n samples up to t = $reached s of t_end = 1.5 s" ]
  expect "run, SIG$sig: the samples so far ($n)" [ "$n" -ge 1 ]
  last=$(tail -n 2 "$tmp/c.csv" | head -n 1 | cut -d, -f1)
  expect "run, SIG$sig: complete rows up to the stop" \
    awk -v l="$last" -v r="$reached" -v n="$n" 'BEGIN { exit !(l <= r && r - l < 1e-3 && (l - (n - 1) * 1e-3) ^ 2 < 1e-20) }'
  expect "run, SIG$sig: no temporary file" [ -z "$(ls -a "$tmp" | grep '\.tmp\.')" ]
  rm -f "$tmp/c.csv"
done

# sweep: two crawling runs on two threads, then two more; SIGINT stops all
(cd "$tmp" && exec "$damper" sweep "$crawl" -o sw --velocities 0.1,0.2,0.3,0.4 \
  --cycles 2 -j 2 --timeout 60s >sw.out 2>sw.err) &
pid=$!
sleep 1
kill -INT $pid
t0=$(date +%s)
wait $pid
rc=$?
t1=$(date +%s)
expect "sweep, SIGINT: exit 130" [ "$rc" -eq 130 ] || cat "$tmp/sw.err"
expect "sweep, SIGINT: the running runs stopped at once ($((t1 - t0)) s)" [ $((t1 - t0)) -le 5 ]
expect "sweep, SIGINT: sweep.csv marked partial" \
  [ "$(tail -n 1 "$tmp/sw/sweep.csv")" = "# partial: interrupted by SIGINT; 0 of 4 runs done" ]
expect "sweep, SIGINT: no run reported as failed" [ -z "$(grep failed "$tmp/sw.err")" ]
expect "sweep, SIGINT: the report says partial" grep -q "<b>Partial</b>: interrupted by SIGINT" "$tmp/sw/report.html"
expect "sweep, SIGINT: no INCOMPLETE mark" [ ! -e "$tmp/sw/INCOMPLETE" ]

# diagnose: interrupted, the previous set stays
model=$src/examples/diagnose/bench.yaml
data=$src/tests/io/friction_bench.csv
(cd "$tmp" && "$damper" diagnose "$model" --data "$src/tests/io/bench_small.csv" -o dg -q --max-iter 1 -j 2)
find "$tmp/dg" -type f | sort | xargs cksum >"$tmp/before"
(cd "$tmp" && exec "$damper" diagnose "$model" --data "$data" -o dg -q -j 2 2>dg.err) &
pid=$!
sleep 0.5
kill -INT $pid
wait $pid
expect "diagnose, SIGINT: exit 130" [ $? -eq 130 ] || cat "$tmp/dg.err"
find "$tmp/dg" -type f | sort | xargs cksum >"$tmp/after"
expect "diagnose, SIGINT: the previous set unchanged" cmp -s "$tmp/before" "$tmp/after"
expect "diagnose, SIGINT: no staging directory" [ -z "$(ls -a "$tmp/dg" | grep damper-stage)" ]
expect_summary
