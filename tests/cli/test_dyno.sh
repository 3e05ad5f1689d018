#!/bin/sh
# damper sweep by the dyno conventions (docs/sweep.md), against closed
# forms: the gas force and the gas-force corrected force of a linear
# damper with a constant preload and with a gas spring on its rod (p0
# A_rod), the force at peak velocity, the window around mid-stroke (a
# spring beside the damper), the velocity presets, the sign switch, the
# cavitation flag, and the refusals of a bad preset, window, sign, p-min.
# The sweeps run at --resolution 0.001 % (rtol 1e-6): the closed forms are
# checked to 1e-3 N, finer than the default resolution of 0.1 % of the peak.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
m=$src/tests/models
# near COL VALUE TOL FILE ROW: |$COL - VALUE| <= TOL on data row ROW (VALUE
# an awk expression of the row's fields)
near() {
  awk -F, -v row="$5" "NR == row + 1 { e = (\$$1) - ($2); if (e < 0) e = -e; ok = e <= $3 } END { exit !ok }" "$4"
}

# the columns, labelled with their units (the pressure ones only for a
# model with a hydraulic chamber)
"$damper" sweep "$m/dyno_preload.yaml" --resolution 0.001% --velocities preset:3step -o "$tmp/pre" -j 2 >"$tmp/pre.out" 2>&1
expect "preload sweep exits 0" [ $? -eq 0 ]
expect "sweep.csv header" [ "$(head -n 1 "$tmp/pre/sweep.csv")" = "run,over,v [m/s],F_rebound [N],F_compression [N],steps,ok,F_gas [N],F_rebound_corr [N],F_compression_corr [N],F_vpeak_rebound [N],F_vpeak_compression [N],F_vpeak_rebound_corr [N],F_vpeak_compression_corr [N],v_peak_rebound [m/s],v_peak_compression [m/s],F_v0 [N]" ]
# preset:3step is 0.1, 0.3, 0.6 m/s
expect "preset:3step = 0.1,0.3,0.6 m/s" [ "$(cut -d, -f3 "$tmp/pre/sweep.csv" | tail -n +2 | tr '\n' ' ')" = "0.1 0.3 0.6 " ]
expect "the summary repeats the preset's velocities" grep -q "^velocities: 0.1, 0.3, 0.6 m/s$" "$tmp/pre.out"
# a 300 N outward force, constant: F_gas = -300 N, raw = +-d v - 300 N,
# corrected = +-d v
for r in 1 2 3; do
  expect "preload row $r: F_gas = -300 N" near 8 -300 1e-3 "$tmp/pre/sweep.csv" $r
  expect "preload row $r: raw rebound = d v - 300 N" near 4 '2000 * $3 - 300' 1e-3 "$tmp/pre/sweep.csv" $r
  expect "preload row $r: raw compression = -d v - 300 N" near 5 '-2000 * $3 - 300' 1e-3 "$tmp/pre/sweep.csv" $r
  expect "preload row $r: corrected rebound = d v" near 9 '2000 * $3' 1e-3 "$tmp/pre/sweep.csv" $r
  expect "preload row $r: corrected compression = -d v" near 10 '-2000 * $3' 1e-3 "$tmp/pre/sweep.csv" $r
  expect "preload row $r: corrected force at peak velocity = d v" near 13 '2000 * $3' 1e-3 "$tmp/pre/sweep.csv" $r
  expect "preload row $r: the cycle's force at v = 0 = -300 N" near 17 -300 1e-3 "$tmp/pre/sweep.csv" $r
done

# a gas spring of 14 bar on a 16 mm rod: the gas force is p0 A_rod =
# 281.487 N (outward: the dyno pushes, -281.487 N); corrected = d v
"$damper" sweep "$m/dyno_gas.yaml" --resolution 0.001% --velocities "0.1,0.6" -o "$tmp/gas" -j 2 >/dev/null 2>&1
expect "gas sweep exits 0" [ $? -eq 0 ]
for r in 1 2; do
  expect "gas row $r: F_gas = -p0 A_rod" near 8 '-14e5 * 3.14159265358979 * 0.008 ^ 2' 1e-4 "$tmp/gas/sweep.csv" $r
  expect "gas row $r: the cycle's force at v = 0 = -p0 A_rod" near 17 '-14e5 * 3.14159265358979 * 0.008 ^ 2' 0.01 "$tmp/gas/sweep.csv" $r
  expect "gas row $r: corrected rebound = d v" near 9 '2000 * $3' 0.01 "$tmp/gas/sweep.csv" $r
  expect "gas row $r: corrected compression = -d v" near 10 '-2000 * $3' 0.01 "$tmp/gas/sweep.csv" $r
  expect "gas row $r: raw at peak velocity = d v - p0 A_rod" near 11 '2000 * $3 - 14e5 * 3.14159265358979 * 0.008 ^ 2' 0.01 "$tmp/gas/sweep.csv" $r
done

# force at peak velocity of the linear damper: d v_peak, v_peak = v
"$damper" sweep "$m/dyno_damper.yaml" --resolution 0.001% --velocities "0.1,0.2,0.3" -o "$tmp/lin" -j 2 >/dev/null 2>&1
for r in 1 2 3; do
  expect "linear row $r: v_peak = v" near 15 '$3' 1e-9 "$tmp/lin/sweep.csv" $r
  expect "linear row $r: force at peak velocity = d v_peak" near 11 '2000 * $15' 1e-3 "$tmp/lin/sweep.csv" $r
  expect "linear row $r: force at peak compression velocity = d v" near 12 '2000 * $16' 1e-3 "$tmp/lin/sweep.csv" $r
  expect "linear row $r: no gas force" near 8 0 1e-3 "$tmp/lin/sweep.csv" $r
done

# the window: F = d v + k x, 200 N + 1000 N at 0.1 m/s. Whole cycle: the
# peak is sqrt(200^2 + 1000^2); --window 10 % (or 2.5 mm): 200 sqrt(0.99) +
# 100; the force at peak velocity (mid-stroke) is 200 N either way and the
# static force 0 (+-k A at the ends)
"$damper" sweep "$m/dyno_spring.yaml" --resolution 0.001% --velocities 0.1 -o "$tmp/sp0" -j 1 >/dev/null 2>&1
"$damper" sweep "$m/dyno_spring.yaml" --resolution 0.001% --velocities 0.1 --window "10 %" -o "$tmp/sp1" -j 1 >/dev/null 2>&1
expect "window sweep exits 0" [ $? -eq 0 ]
"$damper" sweep "$m/dyno_spring.yaml" --resolution 0.001% --velocities 0.1 --window 2.5mm -o "$tmp/sp2" -j 1 >/dev/null 2>&1
expect "no window: peak = sqrt((d v)^2 + (k A)^2)" near 4 'sqrt(200 ^ 2 + 1000 ^ 2)' 0.1 "$tmp/sp0/sweep.csv" 1
expect "no window: compression peak" near 5 '-sqrt(200 ^ 2 + 1000 ^ 2)' 0.1 "$tmp/sp0/sweep.csv" 1
expect "window 10 %: d v sqrt(1 - s^2) + k A s" near 4 '200 * sqrt(0.99) + 100' 0.05 "$tmp/sp1/sweep.csv" 1
expect "window 10 %: compression" near 5 '-200 * sqrt(0.99) - 100' 0.05 "$tmp/sp1/sweep.csv" 1
"$damper" sweep "$m/dyno_spring.yaml" --resolution 0.001% --velocities 0.1 --window 10% -o "$tmp/sp3" -j 1 >/dev/null 2>&1
expect "window 10% = window '10 %'" [ "$(cut -d, -f4,5 "$tmp/sp1/sweep.csv")" = "$(cut -d, -f4,5 "$tmp/sp3/sweep.csv")" ]
expect "window 2.5 mm = window 10 % of 25 mm" [ "$(cut -d, -f4,5 "$tmp/sp1/sweep.csv")" = "$(cut -d, -f4,5 "$tmp/sp2/sweep.csv")" ]
expect "window: force at peak velocity d v" near 11 200 1e-3 "$tmp/sp1/sweep.csv" 1
expect "spring: static force 0 (the ends' +-k A cancel)" near 8 0 1e-3 "$tmp/sp0/sweep.csv" 1

# the presets, by name too
"$damper" sweep "$m/dyno_damper.yaml" --resolution 0.001% --velocities octave -o "$tmp/oct" -j 2 >/dev/null 2>&1
expect "octave = 0.131,0.262,0.524,1.047 m/s" [ "$(cut -d, -f3 "$tmp/oct/sweep.csv" | tail -n +2 | tr '\n' ' ')" = "0.131 0.262 0.524 1.047 " ]
"$damper" sweep "$m/dyno_damper.yaml" --resolution 0.001% --velocities preset:thesis -o "$tmp/th" -j 2 >/dev/null 2>&1
expect "thesis = the default stencil" [ "$(cut -d, -f3 "$tmp/th/sweep.csv" | tail -n +2 | tr '\n' ' ')" = "0.02 0.05 0.075 0.1 0.15 0.2 0.25 0.3 " ]

# the sign switch: compression positive flips every force (and x, v of the
# loops); the velocity column stays the stencil's
"$damper" sweep "$m/dyno_preload.yaml" --resolution 0.001% --velocities preset:3step --sign compression -o "$tmp/neg" -j 2 >/dev/null 2>&1
expect "--sign compression exits 0" [ $? -eq 0 ]
expect "--sign compression flips every force" [ "$(awk -F, 'NR > 1 { for (j = 4; j <= 16; j++) if (j != 6 && j != 7) printf "%.6g ", -$j; print "" }' "$tmp/pre/sweep.csv")" = "$(awk -F, 'NR > 1 { for (j = 4; j <= 16; j++) if (j != 6 && j != 7) printf "%.6g ", $j; print "" }' "$tmp/neg/sweep.csv")" ]
expect "--sign compression: corrected compression = +d v" near 10 '2000 * $3' 1e-3 "$tmp/neg/sweep.csv" 1
expect "--sign compression: v column unchanged" [ "$(cut -d, -f3 "$tmp/neg/sweep.csv")" = "$(cut -d, -f3 "$tmp/pre/sweep.csv")" ]
expect "--sign compression flips the loop's F" [ "$(awk -F, 'NR == 10 { printf "%.6g", -$4 }' "$tmp/pre/loop_1.csv")" = "$(awk -F, 'NR == 10 { printf "%.6g", $4 }' "$tmp/neg/loop_1.csv")" ]
"$damper" sweep "$m/dyno_preload.yaml" --resolution 0.001% --velocities 0.1 --sign rebound -o "$tmp/pos" -j 1 >/dev/null 2>&1
expect "--sign rebound is the default" [ "$(cut -d, -f4- "$tmp/pos/sweep.csv" | sed -n 2p)" = "$(cut -d, -f4- "$tmp/pre/sweep.csv" | sed -n 2p)" ]

# cavitation: a chamber pulled open faster than its orifice fills it
# (tests/models/cavitation.yaml: 314 mm/s at 10 mm) cavitates; at 10 mm/s,
# and the monotube, not
"$damper" sweep "$m/cavitation.yaml" --resolution 0.001% --velocities "10,314 mm/s" --stroke 10mm -o "$tmp/cav" -j 2 >"$tmp/cav.out" 2>&1
expect "cavitation sweep exits 0" [ $? -eq 0 ]
expect "cavitation: p_min and the flag in sweep.csv" [ "$(head -n 1 "$tmp/cav/sweep.csv" | cut -d, -f18-)" = "p_min [Pa],cavitation" ]
expect "cavitation: 10 mm/s does not cavitate, 314 mm/s does" [ "$(cut -d, -f19 "$tmp/cav/sweep.csv" | tail -n +2 | tr '\n' ' ')" = "0 1 " ]
expect "cavitation: p_min near the 2 kPa vapour pressure at 314 mm/s" awk -F, 'NR == 3 { exit !($18 > 0 && $18 < 3000) }' "$tmp/cav/sweep.csv"
expect "cavitation: p_min near the 3 bar feed at 10 mm/s" awk -F, 'NR == 2 { exit !($18 > 2.8e5 && $18 < 3e5) }' "$tmp/cav/sweep.csv"
expect "cavitation: the table flags it, naming the chamber" grep -q "YES (ch)$" "$tmp/cav.out"
expect "cavitation: the report flags it" grep -q "<b>yes</b> (ch)" "$tmp/cav/report.html"
"$damper" sweep "$m/cavitation.yaml" --resolution 0.001% --velocities "10 mm/s" --stroke 10mm --p-min 2.99bar -o "$tmp/cav2" -j 1 >/dev/null 2>&1
expect "--p-min: a threshold above p_min flags it" [ "$(cut -d, -f19 "$tmp/cav2/sweep.csv" | tail -n +2)" = "1" ]
"$damper" sweep "$src/models/monotube.yaml" --velocities "50,300 mm/s" -o "$tmp/mono" -j 2 >"$tmp/mono.out" 2>&1
expect "monotube: no cavitation" [ "$(cut -d, -f19 "$tmp/mono/sweep.csv" | tail -n +2 | tr '\n' ' ')" = "0 0 " ]
expect "monotube: p_min above 10 bar" awk -F, 'NR > 1 { if (!($18 > 10e5)) bad = 1 } END { exit bad }' "$tmp/mono/sweep.csv"
# the monotube's gas force at rest at mid-stroke: 14 bar less the
# atmosphere on the rod's outer end (p_ext), the model's annulus
# difference 1.6619e-3 - 1.4608e-3 m^2 (261.16 N); the cycle's own force
# at v = 0 within 1 % of it (seal and floating piston)
expect "monotube: F_gas = -(p0 - 1 atm) A_rod" awk -F, 'NR > 1 { e = $8 + (14e5 - 101325) * (1.6619e-3 - 1.4608e-3); if (e < 0) e = -e; if (e > 0.01) bad = 1 } END { exit bad }' "$tmp/mono/sweep.csv"
expect "monotube: F_v0 within 1 % of it" awk -F, 'NR > 1 { e = $17 - $8; if (e < 0) e = -e; if (e > 2.6) bad = 1 } END { exit bad }' "$tmp/mono/sweep.csv"
# the twin-tube: 3 bar on a 12.5 mm rod, 36.8 N, at rest; its cycle's
# force at v = 0 is far from it (the valves' and the oil's lag at the
# stroke's reversal), which is why the static run corrects
"$damper" sweep "$src/models/twin_tube.yaml" --velocities "0.1" -o "$tmp/tt" -j 1 >/dev/null 2>&1
expect "twin-tube: F_gas = -p0 A_rod" near 8 '-3e5 * 3.14159265358979 * 0.00625 ^ 2' 0.01 "$tmp/tt/sweep.csv" 1
expect "monotube: corrected rebound positive at 50 mm/s" awk -F, 'NR == 2 { exit !($9 > 0 && $4 < $9) }' "$tmp/mono/sweep.csv"

# refusals, before any run (no DIR), exit 1 (usage), the option named
refused() {
  msg=$1
  shift
  rm -rf "$tmp/r"
  "$damper" "$@" -o "$tmp/r" >"$tmp/r.out" 2>&1
  rc=$?
  expect "refused ($rc): $msg" [ $rc -eq 1 ] && [ ! -e "$tmp/r" ] && [ "$(cat "$tmp/r.out")" = "$msg" ] || cat "$tmp/r.out"
}
refused "damper sweep: --velocities: unknown preset 'fast'; the presets are thesis, octave, 3step" \
  sweep "$m/dyno_damper.yaml" --velocities preset:fast
refused "damper sweep: --window: '150 %' is not a share of the stroke amplitude in (0, 100] % or a positive length (e.g. '10 %' or '2 mm')" \
  sweep "$m/dyno_damper.yaml" --window "150 %"
refused "damper sweep: --window: '-2 mm' is not a share of the stroke amplitude in (0, 100] % or a positive length (e.g. '10 %' or '2 mm')" \
  sweep "$m/dyno_damper.yaml" --window "-2 mm"
refused "damper sweep: --window: '10 bar' is not a share of the stroke amplitude in (0, 100] % or a positive length (e.g. '10 %' or '2 mm')" \
  sweep "$m/dyno_damper.yaml" --window "10 bar"
refused "damper sweep: --sign: 'up' is neither 'rebound' nor 'compression' (the direction reported positive)" \
  sweep "$m/dyno_damper.yaml" --sign up
refused "damper sweep: --p-min: 'abc' is not a number (NaN and infinity are refused)" \
  sweep "$m/dyno_damper.yaml" --p-min abc
# bare numbers where a quantity has a unit (issue 13 item 3)
refused "damper sweep: --p-min: '2' has no unit; give one, e.g. '0.3 bar'" \
  sweep "$m/dyno_damper.yaml" --p-min 2
refused "damper sweep: --stroke: '25' has no unit: a bare number is m, and 25 m is more than the 0.5 m that is plausible; give a unit, e.g. '25 mm'" \
  sweep "$m/dyno_damper.yaml" --stroke 25
refused "damper sweep: --window: '3' has no unit: a bare number is m, and 3 m is more than the 0.5 m that is plausible; give a unit, e.g. '2 mm'" \
  sweep "$m/dyno_damper.yaml" --window 3
refused "damper sweep: --stroke: one value, not a list of 2" \
  sweep "$m/dyno_damper.yaml" --stroke 25,30mm
refused "damper sweep: --velocities: '50' has no unit: a bare number is m/s, and 50 m/s is more than the 10 m/s that is plausible; give a unit, e.g. '50,100 mm/s'" \
  sweep "$m/dyno_damper.yaml" --velocities 50,100
refused "damper bench: --open-lift: '0.05' has no unit: a bare number is m, and 0.05 m is more than the 0.01 m that is plausible; give a unit, e.g. '0.05 mm'" \
  bench "$src/models/valve_bench.yaml" --open-lift 0.05
refused "damper bench: --qmax: '10' has no unit: a bare number is m^3/s, and 10 m^3/s is more than the 0.01 m^3/s that is plausible; give a unit, e.g. '30,60 l/min'" \
  bench "$src/models/valve_bench.yaml" --qmax 10,20,30
refused "damper sweep: --velocities: unknown preset ''; the presets are thesis, octave, 3step" \
  sweep "$m/dyno_damper.yaml" --velocities preset:
expect_summary
