#!/bin/sh
# Benchmark (make bench): the thesis stencil on the monotube, 8 velocities
# x 8 bleed settings, 3 cycles each, on one thread and on all cores, and
# the monotube's real-time factor at 10 Hz. Prints its figures.
set -eu
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
now() { date +%s.%N; }
over="bleed.clicks=0,1,3,5,10,15,20,40"
t0=$(now)
"$damper" sweep "$src/models/monotube.yaml" --over "$over" -j 1 -o "$tmp" >/dev/null
t1=$(now)
"$damper" sweep "$src/models/monotube.yaml" --over "$over" -o "$tmp" >/dev/null
t2=$(now)
awk -F, 'NR > 1 { s += $6; n++ } END { printf "stencil: %d runs, %.0f steps per run on average\n", n, s / n }' "$tmp/sweep.csv"
echo "$t0 $t1 $t2 $(nproc)" | awk '{ a = $2 - $1; b = $3 - $2; printf "stencil wall time: %.3f s on 1 thread, %.3f s on %d (%.2fx)\n", a, b, $4, a / b }'
# real-time factor: 1 s of a 10 Hz, 10 mm stroke
t3=$(now)
"$damper" run "$src/models/monotube.yaml" -q -o "$tmp/rt.csv" \
  --set 'dyno.x={type: sine, amplitude: 10 mm, frequency: 10 Hz}' \
  --set solver.t_end=1s --set solver.dt_out=0.5ms
t4=$(now)
echo "$t3 $t4" | awk '{ w = $2 - $1; printf "monotube at 10 Hz: 1 s simulated in %.3f s wall (process included): real-time factor %.0fx\n", w, 1 / w }'
# tolerances from the resolution (issue 15): the stencil at the model's
# rtol 1e-6 and at the default --resolution (0.1 % of the peak force,
# rtol = atol = 1e-4), alternately, one thread, 3 rounds: CPU seconds
# (user + sys) of each, the best of each and their ratio
if [ -x /usr/bin/time ]; then
  for r in 1 2 3; do
    /usr/bin/time -f "model %U %S" -a -o "$tmp/cpu" "$damper" sweep "$src/models/monotube.yaml" --over "$over" -j 1 -o "$tmp" --set solver.rtol=1e-6 >/dev/null 2>&1
    awk -F, 'NR > 1 { s += $6; n++ } END { printf "steps %.0f\n", s / n }' "$tmp/sweep.csv" >>"$tmp/steps_model"
    /usr/bin/time -f "resolution %U %S" -a -o "$tmp/cpu" "$damper" sweep "$src/models/monotube.yaml" --over "$over" -j 1 -o "$tmp" >/dev/null 2>&1
    awk -F, 'NR > 1 { s += $6; n++ } END { printf "steps %.0f\n", s / n }' "$tmp/sweep.csv" >>"$tmp/steps_res"
  done
  awk -v sm="$(head -n 1 "$tmp/steps_model" | cut -d' ' -f2)" -v sr="$(head -n 1 "$tmp/steps_res" | cut -d' ' -f2)" '
    { c = $2 + $3; if (!($1 in b) || c < b[$1]) b[$1] = c; all[$1] = all[$1] " " c }
    END { printf "stencil CPU s, 1 thread, 3 rounds alternately: rtol 1e-6 (the model file):%s; --resolution 0.1 %% (rtol 1e-4):%s\n", all["model"], all["resolution"]
          printf "best %.3f s -> %.3f s: %.2fx; steps per run %d -> %d (%.2fx)\n", b["model"], b["resolution"], b["model"] / b["resolution"], sm, sr, sm / sr }' "$tmp/cpu"
fi
