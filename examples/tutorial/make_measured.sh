#!/bin/sh
# Writes the tutorial's "measured" dyno runs: NOT a measurement, a
# stand-in made with the model itself so that the tutorial can be run
# anywhere: models/monotube.yaml with its bleed opened to 20 clicks and a
# 80 N rod seal (the damper on the "dyno" differs from the drawing), two
# runs of 25 mm at 100 and 300 mm/s peak, 3 cycles of which the last two
# are kept (the first is the start from rest at full velocity), exported
# as a dyno does (time from 0, position in mm, force in N) with 2 N of
# noise on the force.
# usage: sh make_measured.sh [DAMPER]   (default ../../build/damper)
set -eu
damper=${1:-../../build/damper}
here=$(cd "$(dirname "$0")" && pwd)
model=$here/../../models/monotube.yaml
for v in 100 300; do
  f=$(awk -v v=$v 'BEGIN { printf "%.6f", v / 1000 / (2 * 3.14159265358979 * 0.025) }')
  t_end=$(awk -v f=$f 'BEGIN { printf "%.6f", 3 / f }')
  "$damper" run "$model" -q -o "$here/.run_$v.csv" \
    --set "dyno.x={type: sine, amplitude: 25 mm, frequency: $f Hz}" --set bleed.clicks=20 \
    --set rod_seal.Fc=80N --set rod_seal.Fs=90N \
    --set solver.t_end="$t_end s" --set solver.dt_out=1ms
  awk -F, -v t0="$(awk -v f=$f 'BEGIN { printf "%.6f", 1 / f }')" 'BEGIN { srand(13); print "time [s],x [mm],F [N]" }
    NR == 1 { for (i = 1; i <= NF; i++) { h = $i; sub(/ \[.*/, "", h); c[h] = i } next }
    $c["time"] < t0 - 1e-9 { next }
    { u = rand(); w = rand(); n = sqrt(-2 * log(1 - u)) * cos(6.283185307179586 * w)
      printf "%.4f,%.5f,%.2f\n", $c["time"] - t0, 1000 * $c["dyno.a.x"], $c["dyno.F"] + 2 * n }' \
    "$here/.run_$v.csv" >"$here/measured_${v}mms.csv"
  rm -f "$here/.run_$v.csv"
done
