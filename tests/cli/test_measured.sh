#!/bin/sh
# Measured data beside the model (docs/sweep.md, docs/cli.md): damper run
# --drive replaces a model's stroke with a CSV column (spline by default,
# the rate continuous to the file's end), and sweep --data puts measured
# dyno runs beside the model: the deviation of the force at peak velocity,
# against closed forms of a linear damper with a 300 N preload (model
# d = 2000 N s/m, "measured" d = 2200 N s/m: dev = -200 v); the refusals
# by exact message.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
m=$src/tests/models
# near COL VALUE TOL FILE ROW (VALUE an awk expression of the row's fields)
near() {
  awk -F, -v row="$5" "NR == row + 1 { e = (\$$1) - ($2); if (e < 0) e = -e; ok = e <= $3 } END { exit !ok }" "$4"
}
# a "measured" run of d = 2200 N s/m and 300 N outward: 2 Hz, 25 mm, 1.5 s
awk 'BEGIN { pi = 3.14159265358979; A = 0.025; w = 2 * pi * 2
  print "time [s],x [mm],F [N]"
  for (i = 0; i <= 1500; i++) { t = i * 0.001
    printf "%.6f,%.9f,%.6f\n", t, 1000 * A * sin(w * t), 2200 * A * w * cos(w * t) - 300 } }' >"$tmp/m1.csv"
# the same kind at 0.8 Hz, 20 mm, as a dyno exports it: sec, in, lbf
awk 'BEGIN { pi = 3.14159265358979; A = 0.02; w = 2 * pi * 0.8
  print "Time (sec),Position (in),Force (lbf)"
  for (i = 0; i <= 2500; i++) { t = i * 0.001
    printf "%.6f,%.9f,%.6f\n", t, A * sin(w * t) / 0.0254, (2200 * A * w * cos(w * t) - 300) / 4.4482216152605 } }' >"$tmp/m2.csv"

# run --drive: the stroke from m1.csv; F = 2000 v - 300 with v the
# file's motion, to the last sample
"$damper" run "$m/dyno_preload.yaml" --drive dyno.x=$tmp/m1.csv:x -o "$tmp/run.csv" -q
expect "run --drive exits 0" [ $? -eq 0 ]
expect "run --drive: F = d v - 300 N at every sample (v of the file's sine)" awk -F, 'NR > 1 { v = 0.025 * 4 * 3.14159265358979 * cos(4 * 3.14159265358979 * $1); e = $2 - (2000 * v - 300); if (e < 0) e = -e; if (e > m) m = e } END { exit !(m < 0.05 && NR == 1002) }' "$tmp/run.csv"
expect "run --drive: the rate at the file's last sample is the motion's" near 4 '0.025 * 4 * 3.14159265358979' 1e-4 "$tmp/run.csv" 1001
out=$("$damper" run "$m/dyno_preload.yaml" --drive dyno.x=$tmp/m1.csv:x --set solver.t_end=2s -o "$tmp/r2.csv" 2>&1)
expect "run --drive past the file's end: exit 2" [ $? -eq 2 ]
expect "run --drive past the file's end: the message names both" [ "$out" = "damper: --drive dyno.x: $tmp/m1.csv: column 'x' covers t = 0 .. 1.5 s, but the run is t = 0 .. 2 s (solver.t_start .. t_end); shorten the run (--set solver.t_end=1.5 s) or give a file that covers it" ]
expect "no file written" [ ! -e "$tmp/r2.csv" ]
out=$("$damper" run "$m/dyno_preload.yaml" --drive dyno.x=$tmp/m1.csv:y -o "$tmp/r2.csv" 2>&1)
expect "run --drive unknown column" [ "$out" = "damper: --drive dyno.x: $tmp/m1.csv: no column 'y'; columns are: time, x, F" ]
out=$("$damper" run "$m/dyno_preload.yaml" --drive dyno.x -o "$tmp/r2.csv" 2>&1)
expect "run --drive without =FILE:COLUMN: exit 1" [ $? -eq 1 ]
expect "run --drive without =FILE:COLUMN" [ "$out" = "damper run: --drive 'dyno.x' is not COMP.PARAM=FILE:COLUMN (e.g. dyno.x=dyno.csv:x)" ]
out=$("$damper" run "$m/dyno_preload.yaml" --drive dyno.x=$tmp/m1.csv:x --interp cubic 2>&1)
expect "run --interp cubic" [ "$out" = "damper run: --interp: 'cubic' is not spline, smooth or linear" ]
out=$("$damper" run "$m/dyno_preload.yaml" --drive dyno.y=$tmp/m1.csv:x -o "$tmp/r2.csv" 2>&1)
expect "run --drive of a parameter that is not there" [ "$out" = "damper: --drive dyno.y: $m/dyno_preload.yaml: input 'dyno.y': component 'dyno' (position_source) has no parameter 'y'; it has x" ]

# a run longer than a second: a progress line on stderr (none for a short
# one)
"$damper" run "$m/dyno_preload.yaml" --set solver.t_end=900s -o "$tmp/long.csv" -q 2>"$tmp/long.err"
expect "a long run: progress lines on stderr" grep -q "^damper: progress: t = [0-9.e+]* of 900 s ([0-9.]* s)$" "$tmp/long.err"
expect "a long run: the last line says where it ended" [ "$(tail -n 1 "$tmp/long.err" | sed 's/ ([0-9.]* s)$//')" = "damper: progress: t = 900 of 900 s" ]
"$damper" run "$m/dyno_preload.yaml" -o "$tmp/short.csv" -q 2>"$tmp/short.err"
expect "a short run: nothing on stderr" [ ! -s "$tmp/short.err" ]
rm -f "$tmp/long.csv"

# sweep --data: the runs at the files' peak velocities and amplitudes
"$damper" sweep "$m/dyno_preload.yaml" --data "$tmp/m1.csv" --data "$tmp/m2.csv" -o "$tmp/sw" -j 2 >"$tmp/sw.out" 2>&1
expect "sweep --data exits 0" [ $? -eq 0 ] || cat "$tmp/sw.out"
expect "the velocities are the files' (2 pi f A)" grep -q "^velocities: 0.314159, 0.100531 m/s$" "$tmp/sw.out"
expect "data.csv header" [ "$(head -n 1 "$tmp/sw/data.csv")" = "file,v_peak_rebound [m/s],F_rebound_measured [N],F_rebound_model [N],dev_rebound [N],dev_rebound [%],v_peak_compression [m/s],F_compression_measured [N],F_compression_model [N],dev_compression [N],dev_compression [%],in_range" ]
for r in 1 2; do
  expect "data row $r: in range" near 12 1 0 "$tmp/sw/data.csv" $r
  expect "data row $r: measured rebound = 2200 v - 300" near 3 '2200 * $2 - 300' 0.01 "$tmp/sw/data.csv" $r
  expect "data row $r: model rebound = 2000 v - 300" near 4 '2000 * $2 - 300' 0.01 "$tmp/sw/data.csv" $r
  expect "data row $r: rebound deviation = -200 v" near 5 '-200 * $2' 0.01 "$tmp/sw/data.csv" $r
  expect "data row $r: rebound deviation in % of the measured" near 6 '100 * $5 / ($3 < 0 ? -$3 : $3)' 1e-6 "$tmp/sw/data.csv" $r
  expect "data row $r: compression deviation = -200 v" near 10 '-200 * $7' 0.01 "$tmp/sw/data.csv" $r
done
expect "the dyno export's v is 2 pi 0.8 Hz 20 mm" near 2 '2 * 3.14159265358979 * 0.8 * 0.02' 1e-6 "$tmp/sw/data.csv" 2
expect "the runs' amplitudes are the files' (F-x loop of run 2 reaches 20 mm)" awk -F, 'NR > 1 && $2 > m { m = $2 } END { e = m - 0.02; exit !(e < 1e-6 && e > -1e-6) }' "$tmp/sw/loop_2.csv"
expect "the printed deviation" grep -q "^m1.csv  *0.3142  *391.2  *328.3  *-62.8  *-16.1$" "$tmp/sw.out"
expect "fv.svg: the measured points" grep -q "measured (--data)" "$tmp/sw/fv.svg"
expect "loops.svg: the measured loops, in mm/s (no --velocities: the default unit)" grep -q "measured m2.csv (v = 101 mm/s)" "$tmp/sw/loops.svg"
expect "report: the deviation table" grep -q "<h2>Measured (--data)</h2>" "$tmp/sw/report.html"

# --velocities given: the model's curve interpolated (linear in v: exact)
"$damper" sweep "$m/dyno_preload.yaml" --data "$tmp/m1.csv" --velocities 0.05,0.5 -o "$tmp/sw2" -j 2 >/dev/null 2>&1
expect "interpolated model = 2000 v - 300" near 4 '2000 * $2 - 300' 0.01 "$tmp/sw2/data.csv" 1
"$damper" sweep "$m/dyno_preload.yaml" --data "$tmp/m1.csv" --velocities 0.05,0.2 -o "$tmp/sw3" -j 2 >"$tmp/sw3.out" 2>&1
expect "outside the velocities run: in_range 0" near 12 0 0 "$tmp/sw3/data.csv" 1
expect "outside the velocities run: printed as -" grep -q "^m1.csv  *0.3142  *391.2  *-  *-  *-$" "$tmp/sw3.out"

# refusals
printf 'time,pos2,F\n0,0,0\n1,1,1\n2,2,2\n3,3,3\n' >"$tmp/b1.csv"
out=$("$damper" sweep "$m/dyno_preload.yaml" --data "$tmp/b1.csv" -o "$tmp/b" 2>&1)
expect "--data without a displacement column: exit 2" [ $? -eq 2 ]
expect "--data without a displacement column" [ "$out" = "damper: $tmp/b1.csv: no displacement column (named 'x', 'position', 'displacement', 'stroke', 'dyno.x', any case); columns are: time, pos2, F" ]
printf 'time,x,F\n0,0,0\n1,1,1\n2,2,2\n3,3,3\n' >"$tmp/b2.csv"
out=$("$damper" sweep "$m/dyno_preload.yaml" --data "$tmp/b2.csv" -o "$tmp/b" 2>&1)
expect "--data that is not a cycle" [ "$out" = "damper: --data $tmp/b2.csv: the velocity (from column 'x') does not change sign: not a dyno cycle" ]
expect "nothing written for a refused --data" [ ! -e "$tmp/b" ]
# docs/tutorial.md and the README: the command they show prints the
# deviations they show (the stand-in files of examples/tutorial)
"$damper" sweep "$src/models/monotube.yaml" \
  --data "$src/examples/tutorial/measured_100mms.csv" \
  --data "$src/examples/tutorial/measured_300mms.csv" \
  --velocities "50,100,150,200,250,300,350 mm/s" -o "$tmp/tut" -j 2 >"$tmp/tut.out" 2>&1
expect "tutorial: the sweep exits 0" [ $? -eq 0 ]
expect "tutorial: the deviations docs/tutorial.md shows" [ "$(grep '^measured_' "$tmp/tut.out")" = "$(grep '^measured_' "$src/docs/tutorial.md")" ]

# a {type: csv} input in the model follows the same rule as --drive: a
# file that ends before t_end (or starts after t_start) is refused at the
# run, naming the input, the file, its span and t_end
mkdir "$tmp/csv"
printf 'time,flow [l/min]\n0,0\n1,30\n' >"$tmp/csv/flow.csv"
printf 'time,flow [l/min]\n0.5,0\n2,30\n' >"$tmp/csv/late.csv"
printf 'time,flow [l/min]\n0,0\n1,30\n2,30\n' >"$tmp/csv/long.csv"
cat >"$tmp/csv/m.yaml" <<'YAML'
components:
  ch:   {type: chamber, V: 1 l}
  pump: {type: flow_source, Q: {type: csv, file: flow.csv, column: flow}}
connections:
  n: [ch.a, pump.a]
solver: {t_end: 2 s}
YAML
sed 's/flow.csv/late.csv/' "$tmp/csv/m.yaml" >"$tmp/csv/late.yaml"
(cd "$tmp/csv" && "$damper" run m.yaml -o o.csv >/dev/null 2>"$tmp/csv/err")
expect "csv input past its data: exit 2" [ $? -eq 2 ]
expect "csv input past its data: the message" [ "$(cat "$tmp/csv/err")" = "damper: m.yaml:3:50: input pump.Q: flow.csv: column 'flow' covers t = 0 .. 1 s, but the run is t = 0 .. 2 s (solver.t_start .. t_end); shorten the run (--set solver.t_end=1 s) or give a file that covers it" ] || cat "$tmp/csv/err"
(cd "$tmp/csv" && "$damper" run late.yaml -o o.csv >/dev/null 2>"$tmp/csv/err")
expect "csv input starting after t_start: exit 2" [ $? -eq 2 ]
expect "csv input starting after t_start: the message" [ "$(cat "$tmp/csv/err")" = "damper: late.yaml:3:50: input pump.Q: late.csv: column 'flow' covers t = 0.5 .. 2 s, but the run is t = 0 .. 2 s (solver.t_start .. t_end); shorten the run (--set solver.t_end=2 s) or give a file that covers it" ] || cat "$tmp/csv/err"
(cd "$tmp/csv" && "$damper" run m.yaml --set solver.t_end=1s -o o.csv >/dev/null 2>&1)
expect "csv input: a run that ends with its data exits 0" [ $? -eq 0 ]
(cd "$tmp/csv" && "$damper" run m.yaml --drive pump.Q=long.csv:flow -o o.csv >/dev/null 2>&1)
expect "csv input replaced by a --drive that covers the run: exit 0" [ $? -eq 0 ]
expect_summary
