#!/bin/sh
# examples/hysteresis-study/run.sh reproduces the shim-valve paper's
# qualitative findings on Valve 1 (docs/hysteresis-study.md):
# - Fig. 8: frictionless contact, no loop (H < 0.1 %); the loop widens as
#   the friction factor rises; without friction the pressure level is
#   lower ("an underestimated level of the pressure generated");
# - Fig. 13: H falls with every 0.05 mm step of preload from 0.20 to
#   0 mm; the paper's ratio H(0.20)/H(0) is 8.3/5.7 = 1.46, ours is
#   taken within 20 % of it (the ratio, not the level: our H is about
#   half the paper's, see the docs);
# - Fig. 14: "no significant effect" of 30 vs 60 l/min on H. The paper
#   calls the 31 % change of H over its preload range "a factor
#   affecting the hysteresis level", so an insignificant effect must be
#   well below that: we take half of it, H(60)/H(30) within 0.85..1.15.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
DAMPER=$damper sh "$src/examples/hysteresis-study/run.sh" "$tmp" >"$tmp/log" 2>&1
expect "the study runs" [ $? -eq 0 ] || cat "$tmp/log"
t=$tmp/table.csv
# table.csv: study, parameter, value, Qmax_lpm, H_pct, p_open_bar,
# p_max_bar, area_W, ok
expect "every run ok (11)" [ "$(awk -F, 'NR > 1 && $9 == 1' "$t" | wc -l)" -eq 11 ]
expect "Fig. 8: no friction, no loop" awk -F, '$1 == "friction" && $3 == "0" { f = 1; ok = $5 < 0.1 && $5 > -0.1 } END { exit !(f && ok) }' "$t"
expect "Fig. 8: H rises with the friction factor" awk -F, '$1 == "friction" { if (n && !($5 > h)) bad = 1; h = $5; n++ } END { exit !(n == 4 && !bad) }' "$t"
expect "Fig. 8: without friction the pressure is lower" awk -F, '$1 == "friction" && $3 == "0" { a = $7 } $1 == "friction" && $3 == "0.25" { b = $7 } END { exit !(a < b) }' "$t"
expect "Fig. 13: H falls with every step of preload" awk -F, '$1 == "preload" { if (n && !($5 > h)) bad = 1; h = $5; n++ } END { exit !(n == 5 && !bad) }' "$t"
expect "Fig. 13: H(0.20 mm) / H(0) within 20 % of the paper's 1.46" awk -F, '$1 == "preload" && $3 == "0" { a = $5 } $1 == "preload" && $3 == "0.20mm" { b = $5 } END { r = b / a / (8.3 / 5.7); exit !(r > 0.8 && r < 1.2) }' "$t"
expect "Fig. 14: H(60) / H(30) within 0.85..1.15" awk -F, '$1 == "amplitude" && $3 == "30" { a = $5 } $1 == "amplitude" && $3 == "60" { b = $5 } END { r = b / a; exit !(r > 0.85 && r < 1.15) }' "$t"
expect "the figures" [ -s "$tmp/fig8_friction_H.svg" -a -s "$tmp/fig8_friction_loops.svg" -a -s "$tmp/fig13_preload_H.svg" -a -s "$tmp/fig14_amplitude_loops.svg" ]
expect "Fig. 13 loops: 5 runs, 10 branches" [ "$(grep -c '<polyline class="series"' "$tmp/fig13_preload_loops.svg")" -eq 10 ]
expect "table.md: 11 rows" [ "$(grep -c '^| \(friction\|preload\|amplitude\) |' "$tmp/table.md")" -eq 11 ]
expect_summary
