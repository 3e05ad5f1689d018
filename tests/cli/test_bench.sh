#!/bin/sh
# damper bench on the shim-valve paper's flow stand (models/valve_bench.yaml,
# Valve 1): no loop without disc friction, a loop with it that widens with
# preload, is independent of the ramp rate, opens where the stack mechanics
# (damper stack) says; the files, plots and report; deterministic across
# thread counts; a failing run is reported while the others go on; Ctrl-C
# keeps the runs that finished; bad input.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
model="$src/models/valve_bench.yaml"
# bench.csv columns: 1 run, 2 over, 3 Qmax, 4 H, 5 p_open, 6 p_knee,
# 7 p_max, 8 area, 9 Q_at_H, 10 steps, 11 ok
col() { awk -F, -v r="$2" -v c="$3" 'NR == r + 1 { print $c }' "$1/bench.csv"; }
mkdir "$tmp/f" "$tmp/p" "$tmp/p1" "$tmp/r" "$tmp/fail" "$tmp/int"

# friction: none gives no loop (H below 0.1 %; the model's own viscous
# filter leaves 2e-6), the paper's mu = 0.25 a loop of percents
"$damper" bench "$model" --over valve.mu_f=0,0.25 -o "$tmp/f" >"$tmp/f.out" 2>&1
expect "bench runs (mu_f 0, 0.25)" [ $? -eq 0 ] || cat "$tmp/f.out"
h0=$(col "$tmp/f" 1 4)
h1=$(col "$tmp/f" 2 4)
expect "no friction, no loop (H = $h0 %)" awk -v h="$h0" 'BEGIN { exit !(h < 0.1 && h > -0.1) }'
expect "disc friction opens a loop (H = $h1 %)" awk -v h="$h1" 'BEGIN { exit !(h > 1) }'
# --set applies to every run: no friction, no loop at any preload
mkdir "$tmp/s"
"$damper" bench "$model" --over valve.h_pre=0,0.2mm --set valve.mu_f=0 -o "$tmp/s" >/dev/null 2>&1
expect "--set valve.mu_f=0: no loop at h_pre 0 and 0.2 mm" awk -F, 'NR > 1 { n++; if (!($4 < 0.1 && $4 > -0.1 && $11 == 1)) bad = 1 } END { exit !(n == 2 && !bad) }' "$tmp/s/bench.csv"
# the loop area is no larger than its widest gap times the peak flow, and
# positive (p_up > p_down) with friction; nearly nothing without
expect "loop area within its bound" awk -F, 'NR == 3 { a = $8; b = $4 / 100 * $7 * $3; exit !(a > 0 && a < b) }' "$tmp/f/bench.csv"
expect "no friction, no area" awk -F, 'NR == 2 { a = $8 < 0 ? -$8 : $8; exit !(a < 1e-4 * $7 * $3) }' "$tmp/f/bench.csv"

# preload: H grows with the hub-land height (paper Fig. 13), and the
# opening pressure is the stack's (damper stack, same geometry) within
# 1 bar: the lift threshold (1 % of the largest lift) lies about
# 0.01 (p_max - p_open) = 0.2-0.3 bar above the opening on the stack's
# linear lift law, and the ports add a little drop
"$damper" bench "$model" --over valve.h_pre=0,0.1mm,0.2mm -o "$tmp/p" -j 2 >"$tmp/p.out" 2>&1
expect "bench runs (h_pre 0, 0.1, 0.2 mm)" [ $? -eq 0 ] || cat "$tmp/p.out"
ha=$(col "$tmp/p" 1 4)
hb=$(col "$tmp/p" 2 4)
hc=$(col "$tmp/p" 3 4)
expect "H grows with preload ($ha < $hb < $hc %)" awk -v a="$ha" -v b="$hb" -v c="$hc" 'BEGIN { exit !(a < b && b < c) }'
k=1
for pre in 0 0.1mm 0.2mm; do
  ps=$("$damper" stack --discs "17.6x0.15*5,17.6x0.20,17.6x0.25" --clamp 4.5mm \
    --port-radius 6mm --preload $pre | awk '/^opening pressure/ { print $3 }')
  po=$(col "$tmp/p" $k 5)
  expect "h_pre $pre: opens at $po Pa, damper stack $ps bar" awk -v o="$po" -v s="$ps" 'BEGIN { d = o / 1e5 - s; exit !(s != "" && d > -1 && d < 1) }'
  k=$((k + 1))
done
expect "the knee of the 0.2 mm loop is the opening too" awk -F, 'NR == 4 { d = ($6 - $5) / 1e5; exit !(d > -1 && d < 1) }' "$tmp/p/bench.csv"
expect "p_max above the opening" awk -F, 'NR > 1 { if (!($7 > $5)) bad = 1 } END { exit bad }' "$tmp/p/bench.csv"

# the files: a loop per run (rising then falling, up to Qmax), the plot
# with a solid and a dashed branch per run, H against the --over value,
# the report with both plots and the table
expect "loop_3.csv: header" [ "$(head -1 "$tmp/p/loop_3.csv")" = "time [s],Q [m^3/s],dp [Pa],lift [m],branch" ]
expect "loop_3.csv: rising to 30 l/min, then falling" awk -F, 'NR > 1 { if ($2 > q) q = $2; if ($5 == 1 && seen) bad = 1; if ($5 == -1) seen = 1 } END { exit !(!bad && seen && q > 0.000499 && q < 0.000501) }' "$tmp/p/loop_3.csv"
expect "dpq.svg: 6 branches" [ "$(grep -c '<polyline class="series"' "$tmp/p/dpq.svg")" -eq 6 ]
expect "dpq.svg: 3 dashed (falling)" [ "$(grep -c 'stroke-dasharray' "$tmp/p/dpq.svg")" -eq 3 ]
expect "dpq.svg: the runs are labelled" grep -q "valve.h_pre = 0.2mm, Qmax 30 l/min" "$tmp/p/dpq.svg"
expect "h.svg: one series of 3 points" [ "$(grep -v 'class="legend"' "$tmp/p/h.svg" | grep -c '<circle')" -eq 3 ]
expect "report: both plots inline" [ "$(grep -c '<svg' "$tmp/p/report.html")" -eq 2 ]
expect "report: 3 rows" [ "$(grep -c '^<tr><td>' "$tmp/p/report.html")" -eq 3 ]
expect "report: no external files" [ "$(grep -c 'src=\|href=' "$tmp/p/report.html")" -eq 0 ]

# deterministic: one thread writes the same files as two
"$damper" bench "$model" --over valve.h_pre=0,0.1mm,0.2mm -o "$tmp/p1" -j 1 >/dev/null 2>&1
same=0
for f in bench.csv loop_1.csv loop_2.csv loop_3.csv dpq.svg; do
  cmp -s "$tmp/p/$f" "$tmp/p1/$f" || same=1
done
expect "-j 1 and -j 2 give the same files" [ $same -eq 0 ]

# rate and amplitude: Coulomb friction makes the relative loop width
# independent of the ramp time; 30 and 60 l/min (paper Fig. 14) within 20 %
"$damper" bench "$model" --ramp-time 0.5s --qmax 30,60l/min --ramps 2 -o "$tmp/r" >"$tmp/r.out" 2>&1
expect "bench runs (0.5 s ramps, 30 and 60 l/min)" [ $? -eq 0 ] || cat "$tmp/r.out"
expect "H the same at 0.5 s as at 2 s ramps" awk -F, -v h="$h1" 'NR == 2 { d = $4 / h - 1; exit !(d > -0.02 && d < 0.02) }' "$tmp/r/bench.csv"
expect "H at 60 l/min within 20 % of 30 l/min" awk -F, 'NR == 2 { a = $4 } NR == 3 { r = $4 / a; exit !(r > 0.8 && r < 1.2) }' "$tmp/r/bench.csv"
expect "--ramps 2: the loop is the second ramp" awk -F, 'NR == 2 { exit !($1 > 0.999 && $1 < 1.001) }' "$tmp/r/loop_1.csv"

# a failing run is reported, the others go on (exit 4)
"$damper" bench "$model" --over valve.h_pre=0.1mm,-1mm,0.2mm -o "$tmp/fail" >"$tmp/fail.out" 2>&1
expect "a failing run exits 4" [ $? -eq 4 ]
expect "it names the run and the parameter" grep -q "run 2 (Qmax = 30 l/min, -1mm) failed: .*'h_pre' of 'valve'.*out of range" "$tmp/fail.out"
expect "the others finish (ok 1, 0, 1)" [ "$(awk -F, 'NR > 1 { printf "%s", $11 }' "$tmp/fail/bench.csv")" = "101" ]
expect "the report shows the failure" grep -q "failed: " "$tmp/fail/report.html"
# the summary on stdout in the unit --qmax was given in, as the plots and
# the page are: 0.5 l/s, not 30 l/min; the failure names it too
"$damper" bench "$model" --qmax "0.5 l/s" --over valve.h_pre=0.1mm,-1mm -o "$tmp/ls" >"$tmp/ls.out" 2>"$tmp/ls.err"
expect "--qmax in l/s: the values as read" grep -qx "peak flows: 0.5 l/s" "$tmp/ls.out"
expect "--qmax in l/s: the table's header" grep -qx "valve.h_pre    Qmax \[l/s\]     H \[%\]  p_open \[bar\]  knee \[bar\]  p_max \[bar\]   area \[W\]" "$tmp/ls.out"
expect "--qmax in l/s: the run's peak flow 0.5" awk '$1 == "0.1mm" { ok = $2 == 0.5 } END { exit !ok }' "$tmp/ls.out"
expect "--qmax in l/s: the failure in l/s" grep -q "^damper bench: run 2 (Qmax = 0.5 l/s, -1mm) failed: " "$tmp/ls.err"

# --lift none: no lift-based opening (-1), the knee still
"$damper" bench "$model" --lift none -o "$tmp/f" >/dev/null 2>&1
expect "--lift none" awk -F, 'NR == 2 { exit !($5 == -1 && $6 > 30e5 && $6 < 40e5) }' "$tmp/f/bench.csv"

# Ctrl-C once the progress line says runs are done (it comes after the
# first second): exit 130, the finished runs written as a set
hp=0,0.02mm,0.04mm,0.06mm,0.08mm,0.1mm,0.12mm,0.14mm,0.16mm,0.18mm,0.2mm,0.22mm,0.24mm,0.26mm,0.28mm,0.3mm
"$damper" bench "$model" --ramps 50 --over valve.h_pre=$hp \
  -j 1 -o "$tmp/int" >"$tmp/int.out" 2>"$tmp/int.err" &
pid=$!
i=0
while ! grep -q "^damper: progress: [0-9]* of 16 runs done" "$tmp/int.err" 2>/dev/null && [ $i -lt 600 ]; do
  sleep 0.05
  i=$((i + 1))
done
kill -INT $pid
wait $pid
expect "Ctrl-C exits 130" [ $? -eq 130 ]
rows=$(awk -F, 'NR > 1 && $11 == 1' "$tmp/int/bench.csv" | wc -l)
expect "Ctrl-C keeps the finished runs ($rows of 16)" [ "$rows" -ge 1 -a "$rows" -lt 16 ]
expect "Ctrl-C: a loop file per finished run" [ "$(ls "$tmp/int" | grep -c '^loop_.*\.csv$')" -eq "$rows" ]
expect "Ctrl-C: no INCOMPLETE mark left" [ ! -e "$tmp/int/INCOMPLETE" ]
expect "Ctrl-C: no unfinished run in the table" [ "$(grep -v '^#' "$tmp/int/bench.csv" | awk 'END { print NR - 1 }')" -eq "$rows" ]
expect "Ctrl-C: the table is marked partial in its last line" \
  [ "$(tail -n 1 "$tmp/int/bench.csv")" = "# partial: interrupted by SIGINT; $rows of 16 runs done" ]
expect "the progress line: N of 16 runs done (T s)" grep -q "^damper: progress: [0-9]* of 16 runs done ([0-9.]* s)$" "$tmp/int.err"

# bad input
"$damper" bench >/dev/null 2>&1
expect "no model: exit 1" [ $? -eq 1 ]
"$damper" bench "$model" --qmax -5l/min -o "$tmp" >"$tmp/e.out" 2>&1
expect "negative --qmax: exit 1" [ $? -eq 1 ]
expect "negative --qmax: message" grep -q "damper bench: --qmax: .* is not positive" "$tmp/e.out"
"$damper" bench "$model" --ramp-time 2kg -o "$tmp" >"$tmp/e.out" 2>&1
expect "--ramp-time in kg: exit 1" [ $? -eq 1 ]
"$damper" bench "$model" --set valve.bogus=1 -o "$tmp" >"$tmp/e.out" 2>&1
expect "--set of an unknown parameter: exit 1" [ $? -eq 1 ]
expect "--set of an unknown parameter: message" grep -q "has no parameter 'bogus'" "$tmp/e.out"
"$damper" bench "$model" --ramps 0 -o "$tmp" >/dev/null 2>&1
expect "--ramps 0: exit 1" [ $? -eq 1 ]
"$damper" bench "$model" --dp valve.nope -o "$tmp" >"$tmp/e.out" 2>&1
expect "unknown output: exit 2, before any run" [ $? -eq 2 -a ! -f "$tmp/bench.csv" ]
expect "unknown output: message" grep -q "output 'valve.nope': component 'valve' (shim_stack) has no 'nope'" "$tmp/e.out"
# the tank's flow is the flow into the tank: negative, no rising ramp
mkdir "$tmp/neg"
"$damper" bench "$model" --flow tank.Q -o "$tmp/neg" >"$tmp/e.out" 2>&1
expect "a flow that never rises: exit 4" [ $? -eq 4 ]
expect "a flow that never rises: message" grep -q "the loop of --flow tank.Q and --dp valve.dp: hysteresis: peak flow 0 and peak pressure .* must be positive" "$tmp/e.out"
# -o DIR is created, as for the other commands, and its set replaced
"$damper" bench "$model" -o "$tmp/none" --over valve.h_pre=0,0.1mm >"$tmp/e.out" 2>&1
expect "a missing output directory is created" [ $? -eq 0 -a -f "$tmp/none/loop_2.csv" ]
touch "$tmp/none/mine.txt"
"$damper" bench "$model" -o "$tmp/none" >"$tmp/e.out" 2>&1
expect "the earlier set's files are replaced (no loop_2.csv), others kept" [ $? -eq 0 -a ! -e "$tmp/none/loop_2.csv" -a -f "$tmp/none/loop_1.csv" -a -f "$tmp/none/mine.txt" ]
"$damper" bench "$model" -o "$src/models/valve_bench.yaml" >"$tmp/e.out" 2>&1
expect "-o a file: exit 6" [ $? -eq 6 ]

# --data: a measured orifice (Cd 0.77) with a 0.5 bar lower falling branch
# beside the model's (Cd 0.7): p_max model / measured = (0.77 / 0.7)^2,
# H measured = 0.5 bar / p_max
awk 'BEGIN { rho = 860; A = 10e-6; Cd = 0.77; print "Time (sec),Q [l/min],dp [bar]"
  for (i = 0; i <= 2000; i++) { t = i * 0.001; q = (t <= 1 ? t : 2 - t) * 40 / 60000
    dp = rho / 2 * (q / (Cd * A)) ^ 2 / 1e5; if (t > 1 && q > 0) dp -= 0.5
    printf "%.6f,%.9f,%.9f\n", t, q * 60000, dp } }' >"$tmp/bm.csv"
"$damper" bench "$src/tests/models/bench_orifice.yaml" --lift none --data "$tmp/bm.csv" -o "$tmp/bd" -j 1 >"$tmp/bd.out" 2>&1
expect "bench --data exits 0" [ $? -eq 0 ] || cat "$tmp/bd.out"
expect "bench --data: the run at the file's peak flow" grep -q "^peak flows: 40 l/min$" "$tmp/bd.out"
dcol() { awk -F, -v c="$1" 'NR == 2 { print $c }' "$tmp/bd/data.csv"; }
expect "data.csv header" [ "$(head -n 1 "$tmp/bd/data.csv")" = "file,Qmax [m^3/s],p_max_measured [Pa],p_max_model [Pa],dev_p_max [Pa],dev_p_max [%],H_measured [%],H_model [%],dev_H [%],in_range" ]
expect "measured p_max = rho/2 (Q / (Cd A))^2" awk -v v="$(dcol 3)" 'BEGIN { e = v - 430 * (40 / 60000 / 0.77e-5) ^ 2; exit !(e < 1 && e > -1) }'
expect "model / measured p_max = 1.21 (dev 21 %)" awk -v v="$(dcol 6)" 'BEGIN { e = v - 21; exit !(e < 0.01 && e > -0.01) }'
expect "measured H = 0.5 bar / p_max" awk -v h="$(dcol 7)" -v p="$(dcol 3)" 'BEGIN { e = h - 100 * 0.5e5 / p; exit !(e < 1e-3 && e > -1e-3) }'
expect "model H = 0" awk -v h="$(dcol 8)" 'BEGIN { exit !(h < 1e-3 && h > -1e-3) }'
expect "the ramp time is the file's (1 s): 2 s of loop" [ "$(tail -n 1 "$tmp/bd/loop_1.csv" | cut -d, -f1)" = "2" ]
expect "dpq.svg: the measured loop" grep -q "measured bm.csv (Qmax 40 l/min)" "$tmp/bd/dpq.svg"
"$damper" bench "$src/tests/models/bench_orifice.yaml" --lift none --data "$tmp/bm.csv" --qmax "0.5,1 l/s" -o "$tmp/bdl" -j 1 >"$tmp/bdl.out" 2>&1
expect "bench --data --qmax in l/s: the measured table in l/s" grep -qx "file                       Qmax \[l/s\]   p_max meas.   p_max model dev \[bar\]   dev %   H meas.   H model" "$tmp/bdl.out" && awk '$1 == "bm.csv" { ok = $2 == 0.6667 } END { exit !ok }' "$tmp/bdl.out"
printf 'time,Q,dp\n0,0,0\n1,0,1\n2,0,2\n3,0,3\n' >"$tmp/bz.csv"
out=$("$damper" bench "$src/tests/models/bench_orifice.yaml" --lift none --data "$tmp/bz.csv" -o "$tmp/bz" 2>&1)
expect "--data with no flow: exit 2" [ $? -eq 2 ]
expect "--data with no flow: message" [ "$out" = "damper: --data $tmp/bz.csv: hysteresis: peak flow 0 and peak pressure 3 must be positive" ]
"$damper" bench "$model" --over valve.h_pre -o "$tmp" >"$tmp/e.out" 2>&1
expect "--over without values: exit 1" [ $? -eq 1 ]
"$damper" bench --help | grep -q "usage: damper bench MODEL.yaml"
expect "--help" [ $? -eq 0 ]
expect_summary
