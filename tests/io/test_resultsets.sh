#!/bin/sh
# A result directory holds one set (issue 11, item 6): a smaller sweep
# after a bigger one leaves none of the bigger one's loops; a failing or
# interrupted diagnose leaves the previous diagnosis byte for byte; the
# staging directory of a killed diagnose is removed by the next one; an
# INCOMPLETE mark is gone after a complete run.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
cd "$tmp" || exit 1
mono=$src/models/monotube.yaml

"$damper" sweep "$mono" -o sw --velocities 0.1,0.2,0.3,0.4 --cycles 2 -j 2 >/dev/null
expect "sweep of 4: 4 loops" [ "$(ls sw/loop_*.csv | wc -l)" -eq 4 ]
echo "mine" >sw/notes.txt
"$damper" sweep "$mono" -o sw --velocities 0.2 --cycles 2 -j 2 >/dev/null
expect "sweep of 1 after 4: exit 0" [ $? -eq 0 ]
expect "sweep of 1 after 4: one loop, the new one" [ "$(ls sw/loop_*.csv)" = "sw/loop_1.csv" ]
expect "... sweep.csv has one run" [ "$(grep -vc '^run' sw/sweep.csv)" -eq 1 ]
expect "... a file not of the set is kept" [ "$(cat sw/notes.txt)" = mine ]
expect "... no INCOMPLETE mark" [ ! -e sw/INCOMPLETE ]
expect "... every file of the set" [ -f sw/fv.svg ] && [ -f sw/loops.svg ] && [ -f sw/report.html ]
# the loop written is the run's (v = 0.2 m/s: its peak velocity)
vmax=$(awk -F, 'NR > 1 { if ($3 > m) m = $3 } END { printf "%.3f", m }' sw/loop_1.csv)
expect "... loop_1.csv is the new run's ($vmax m/s)" [ "$vmax" = 0.200 ]

model=$src/examples/diagnose/bench.yaml
data=$src/tests/io/bench_small.csv
"$damper" diagnose "$model" --data "$data" -o dg -q --max-iter 1 -j 2
expect "diagnose: exit 0" [ $? -eq 0 ]
find dg -type f | sort | xargs cksum >before
# a failing diagnose (bad data) leaves the set as it was
printf 'time,Q [l/min],dp [bar]\n0,1,x\n' >bad.csv
"$damper" diagnose "$model" --data bad.csv -o dg -q --max-iter 1 2>/dev/null
expect "a failing diagnose: exit 2" [ $? -eq 2 ]
find dg -type f | sort | xargs cksum >after
expect "... the previous set unchanged" cmp -s before after
expect "... no staging directory left" [ -z "$(ls -a dg | grep damper-stage)" ]
# a killed diagnose leaves its staging directory; the next run removes it
"$damper" diagnose "$model" --data "$data" -o dg -q --max-iter 1 -j 2 &
pid=$!
i=0
while [ -z "$(ls -a dg | grep damper-stage)" ] && [ $i -lt 200 ]; do
  sleep 0.01
  i=$((i + 1))
done
kill -KILL $pid
wait $pid 2>/dev/null
find dg -type f ! -path '*damper-stage*' | sort | xargs cksum >after
expect "a killed diagnose: the previous set unchanged" cmp -s before after
mkdir "dg/.damper-stage-999999999-abcdef" # a dead process's, surely
"$damper" diagnose "$model" --data "$data" -o dg -q --max-iter 1 -j 2
expect "the next diagnose: exit 0" [ $? -eq 0 ]
expect "... removes the staging directories of dead processes" \
  [ -z "$(ls -a dg | grep damper-stage)" ]
touch dg/INCOMPLETE
"$damper" diagnose "$model" --data "$data" -o dg -q --max-iter 1 -j 2
expect "a complete run removes an INCOMPLETE mark" [ ! -e dg/INCOMPLETE ]
expect_summary
