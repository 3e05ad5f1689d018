#!/bin/sh
# The shim-valve hysteresis paper's findings on its Valve 1, reproduced
# with `damper bench` on models/valve_bench.yaml:
#   Fig. 8:  frictionless contact gives no loop; H grows with disc friction
#   Fig. 13: H falls as the preload (hub-land height h_pre) drops 0.20 -> 0
#   Fig. 14: H nearly the same at 30 and 60 l/min flow amplitude
# Writes, in OUT_DIR (default: results/ beside this script), the figures
# as SVG and the table as table.csv and table.md. See
# docs/hysteresis-study.md for the comparison with the paper.
#
# usage: run.sh [OUT_DIR]      (DAMPER=path/to/damper, default build/damper)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
damper=${DAMPER:-$root/build/damper}
out=${1:-$here/results}
model=$root/models/valve_bench.yaml
[ -x "$damper" ] || {
  echo "run.sh: no damper at $damper (build first, or set DAMPER)" >&2
  exit 1
}
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# one study: NAME, PARAMETER, VALUES (comma separated, as written), then
# the damper bench options; a row per run appended to the table
echo "study,parameter,value,Qmax_lpm,H_pct,p_open_bar,p_max_bar,area_W,ok" \
  >"$work/table.csv"
study() {
  name=$1 par=$2 vals=$3
  shift 3
  mkdir "$work/$name"
  "$damper" bench "$model" -o "$work/$name" "$@" >"$work/$name.log" 2>&1 || {
    cat "$work/$name.log" >&2
    exit 1
  }
  # bench.csv: run, over, Qmax, H, p_open, p_knee, p_max, area, Q_at_H,
  # steps, ok, one row per value in order
  awk -F, -v s="$name" -v p="$par" -v vals="$vals" '
    BEGIN { split(vals, v, ",") }
    NR > 1 {
      printf "%s,%s,%s,%g,%.4f,%.3f,%.3f,%.4g,%d\n", s, p, v[NR - 1],
        $3 * 60000, $4, $5 / 1e5, $7 / 1e5, $8, $11
    }' "$work/$name/bench.csv" >>"$work/table.csv"
}
mu=0,0.1,0.25,0.4
pre=0,0.05mm,0.10mm,0.15mm,0.20mm
study friction valve.mu_f $mu --over valve.mu_f=$mu
study preload valve.h_pre $pre --over valve.h_pre=$pre
study amplitude Qmax 30,60 --qmax 30,60l/min

cp "$work/table.csv" "$out/table.csv"
cp "$work/friction/h.svg" "$out/fig8_friction_H.svg"
cp "$work/friction/dpq.svg" "$out/fig8_friction_loops.svg"
cp "$work/preload/dpq.svg" "$out/fig13_preload_loops.svg"
cp "$work/preload/h.svg" "$out/fig13_preload_H.svg"
cp "$work/amplitude/dpq.svg" "$out/fig14_amplitude_loops.svg"

{
  echo "| study | parameter | value | Qmax [l/min] | H [%] | opening [bar] | p_max [bar] |"
  echo "|---|---|---|---|---|---|---|"
  awk -F, 'NR > 1 { printf "| %s | %s | %s | %s | %.2f | %.1f | %.1f |\n", $1, $2, $3, $4, $5, $6, $7 }' "$out/table.csv"
} >"$out/table.md"
cat "$out/table.md"
