#!/bin/sh
# The damper command line end to end: run, check, list, help, --set, exit
# codes, and the partial output of a failing run.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"

# run writes the model's outputs as columns, one row per output time
"$damper" run "$src/models/default.yaml" -o "$tmp/d.csv" >"$tmp/run.out" 2>&1
expect "run exits 0" [ $? -eq 0 ]
expect "header" [ "$(head -n 1 "$tmp/d.csv")" = "time [s],chamber.p [Pa],orifice.Q [m^3/s],orifice.dp [Pa],pump.Q [m^3/s],tank.Q [m^3/s]" ]
expect "501 rows + header" [ "$(wc -l <"$tmp/d.csv")" -eq 502 ]
expect "last time 0.5" [ "$(tail -n 1 "$tmp/d.csv" | cut -d, -f1)" = "0.5" ]
expect "first pressure 50 bar" [ "$(sed -n 2p "$tmp/d.csv" | cut -d, -f2)" = "5000000" ]
expect "summary" grep -q "wrote 501 rows x 6 columns to $tmp/d.csv" "$tmp/run.out"

# --set changes the run; a solver option too
"$damper" run "$src/models/default.yaml" -o "$tmp/s.csv" -q \
  --set chamber.p0=20bar --set solver.t_end=0.1s >"$tmp/s.out" 2>&1
expect "--set exits 0" [ $? -eq 0 ]
expect "-q is quiet" [ ! -s "$tmp/s.out" ]
expect "--set p0" [ "$(sed -n 2p "$tmp/s.csv" | cut -d, -f2)" = "2000000" ]
expect "--set t_end" [ "$(wc -l <"$tmp/s.csv")" -eq 102 ]

# a bad --set is a usage error naming the parameter
"$damper" run "$src/models/default.yaml" -o "$tmp/x.csv" --set chamber.V=3kg 2>"$tmp/e"
expect "bad --set unit exits 2" [ $? -eq 2 ]
expect "bad --set message" grep -q "^damper: --set chamber.V:1:1: parameter 'V' of 'chamber' (chamber): '3kg' is a mass \[kg\], expected a volume \[m^3\]$" "$tmp/e"
expect "no output on input error" [ ! -e "$tmp/x.csv" ]

"$damper" run "$src/models/default.yaml" -o "$tmp/x.csv" --set chamber.p0=2bar --set chamber.p0=3bar 2>"$tmp/e"
expect "--set twice exits 1" [ $? -eq 1 ]
expect "--set twice message" grep -q "^damper: --set chamber.p0 is given twice$" "$tmp/e"
"$damper" run "$src/models/default.yaml" -o "$tmp/x.csv" --set chamber.p0= 2>"$tmp/e"
expect "--set without value message" grep -q "^damper: --set chamber.p0: no value after '='$" "$tmp/e"
"$damper" check "$src/models/default.yaml" --tol abc 2>"$tmp/e"
expect "check --tol abc exits 1" [ $? -eq 1 ]

# the monotube on the dyno: a damper dissipates (the mean of F v over
# whole cycles is positive), the flows add up to the rod's displacement,
# and the floating piston makes room for the rod: x_fp = (A_rod/A_bore) x
"$damper" run "$src/models/monotube.yaml" -q -o "$tmp/mono.csv" --set solver.t_end=1.0471s
expect "monotube runs" [ $? -eq 0 ]
# columns: 1 time, 2 x, 3 v, 4 F, ..., 8 x_fp, 9-12 flows R->C
awk -F, 'NR > 1 && $1 > 0.5236 { w += $4 * $3; n++ } END { exit !(n > 100 && w / n > 10) }' "$tmp/mono.csv"
expect "monotube dissipates" [ $? -eq 0 ]
awk -F, 'NR > 1 { e = $8 - 0.12098 * $2; if (e < 0) e = -e; if (e > m) m = e } END { exit !(m < 0.05 * 0.12098 * 0.025) }' "$tmp/mono.csv"
expect "floating piston follows the rod volume" [ $? -eq 0 ]

# the twin-tube: it dissipates, and after whole cycles the reserve holds
# the oil it started with (to 5 % of the rod's swept volume, 6.1e-6 m^3)
"$damper" run "$src/models/twin_tube.yaml" -q -o "$tmp/tt.csv"
expect "twin-tube runs" [ $? -eq 0 ]
awk -F, 'NR > 1 && $1 > 0.787 { w += $4 * $3; n++ } END { exit !(n > 100 && w / n > 10) }' "$tmp/tt.csv"
expect "twin-tube dissipates" [ $? -eq 0 ]
awk -F, 'NR == 2 { v0 = $8 } NR > 1 && $1 > 1.5745 && $1 < 1.5755 { d = $8 - v0; if (d < 0) d = -d; ok = d < 0.05 * 6.135e-6 } END { exit !ok }' "$tmp/tt.csv"
expect "twin-tube reserve oil returns after whole cycles" [ $? -eq 0 ]

# the paper's flow stand: no loop without disc friction (H < 0.5 %), a
# loop with it, and Valve 2 (fewest discs) the narrowest of Table 1's four
# (paper: "the narrowest hysteresis field occurs for Valve 2")
H() {
  "$damper" run "$src/models/valve_bench.yaml" -q -o "$tmp/vb.csv" "$@" &&
    awk -f "$src/tests/cli/hysteresis.awk" "$tmp/vb.csv"
}
h0=$(H --set valve.mu_f=0)
h1=$(H)
h2=$(H --set 'valve.discs=17.6x0.15,17.6x0.20,17.6x0.25*2')
h3=$(H --set 'valve.discs=17.6x0.15*2,15.3x0.20*2,14.4x0.20,13.0x0.15,12.0x0.20')
h4=$(H --set 'valve.discs=17.6x0.15*8')
expect "no friction, no loop (H = $h0 %)" awk -v h="$h0" 'BEGIN { exit !(h < 0.5) }'
expect "disc friction opens a loop (H = $h1 %)" awk -v h="$h1" 'BEGIN { exit !(h > 1) }'
expect "Valve 2 narrowest ($h2 % vs $h1, $h3, $h4)" awk -v a="$h2" -v b="$h1" -v c="$h3" -v d="$h4" 'BEGIN { exit !(a < b && a < c && a < d) }'

# damper regress: references written, a rerun passes, a changed model
# fails with exit 5 and a JUnit failure naming the column
mkdir "$tmp/suite"
cp "$src/tests/models/drain_laminar.yaml" "$tmp/suite/"
"$damper" regress "$tmp/suite" >"$tmp/r.out" 2>&1
expect "regress without references fails" [ $? -eq 5 ]
"$damper" regress "$tmp/suite" --update >"$tmp/r.out" 2>&1
expect "regress --update" [ $? -eq 0 ]
"$damper" regress "$tmp/suite" --junit "$tmp/j.xml" >"$tmp/r.out" 2>&1
expect "regress passes on its own references" [ $? -eq 0 ]
expect "regress summary line" grep -q "^1 passed, 0 failed$" "$tmp/r.out"
sed -i 's/p0: 50 bar/p0: 50.1 bar/' "$tmp/suite/drain_laminar.yaml"
"$damper" regress "$tmp/suite" --junit "$tmp/j.xml" >"$tmp/r.out" 2>&1
expect "regress catches a 0.2 % change" [ $? -eq 5 ]
expect "JUnit failure names the column" grep -q "<failure message=\"worst .* of the tolerance: 'tube.Q' at t = 0 s" "$tmp/j.xml"

# a valving variant extends the base model: only what it writes changes
"$damper" run "$src/models/variants/monotube_soft_rebound.yaml" -q -o "$tmp/soft.csv"
expect "variant runs" [ $? -eq 0 ]
expect "variant keeps the base's columns" [ "$(head -n 1 "$tmp/soft.csv")" = "$(head -n 1 "$tmp/mono.csv")" ]

# damper sweep: on a linear damper the peak forces are +-d v exactly; the
# same sweep on 1 and 2 threads writes the same bytes
mkdir "$tmp/sw1" "$tmp/sw2"
"$damper" sweep "$src/tests/models/dyno_damper.yaml" --velocities "0.1,0.2,0.3" -o "$tmp/sw1" -j 1 >/dev/null
expect "sweep exits 0" [ $? -eq 0 ]
awk -F, 'NR > 1 { e = $4 - 2000 * $3; f = $5 + 2000 * $3; if (e < 0) e = -e; if (f < 0) f = -f; if (e > 1e-3 * 2000 * $3 || f > 1e-3 * 2000 * $3) bad = 1; n++ } END { exit bad || n != 3 }' "$tmp/sw1/sweep.csv"
expect "sweep: F = +-d v on a linear damper" [ $? -eq 0 ]
expect "sweep writes a loop per run" [ -s "$tmp/sw1/loop_3.csv" ]
"$damper" sweep "$src/tests/models/dyno_damper.yaml" --velocities "0.1,0.2,0.3" -o "$tmp/sw2" -j 2 >/dev/null
expect "sweep is deterministic across thread counts" cmp -s "$tmp/sw1/sweep.csv" "$tmp/sw2/sweep.csv"
"$damper" sweep "$src/models/monotube.yaml" --velocities "50,150,300 mm/s" --over bleed.clicks=0,40 -o "$tmp/sw2" >/dev/null
expect "monotube sweep exits 0" [ $? -eq 0 ]
# rebound force grows with velocity, and opening the bleed lowers it
awk -F, 'NR > 1 { f[$2 "," $3] = $4 } END { exit !(f["0,0.05"] < f["0,0.15"] && f["0,0.15"] < f["0,0.3"] && f["40,0.3"] < f["0,0.3"]) }' "$tmp/sw2/sweep.csv"
expect "monotube F-v: rising with velocity, lowered by the bleed" [ $? -eq 0 ]
# sweep --set: the same model change as an --over of one value gives the
# same forces; a bad --set or --drive is refused before any run
"$damper" sweep "$src/models/monotube.yaml" --velocities "300 mm/s" --set bleed.clicks=40 -o "$tmp/sw3" >/dev/null
expect "sweep --set exits 0" [ $? -eq 0 ]
expect "sweep --set bleed.clicks=40 = --over bleed.clicks=40" [ -n "$(awk -F, 'NR == 2 { print $4 }' "$tmp/sw3/sweep.csv")" ] && [ "$(awk -F, 'NR > 1 && $2 == 40 && $3 == 0.3 { print $4, $5 }' "$tmp/sw2/sweep.csv")" = "$(awk -F, 'NR == 2 { print $4, $5 }' "$tmp/sw3/sweep.csv")" ]
"$damper" sweep "$src/models/monotube.yaml" --velocities 0.1 --set bleed.clik=4 -o "$tmp/sw4" >"$tmp/sw4.out" 2>&1
expect "sweep: a bad --set exits 1 before any run" [ $? -eq 1 ] && [ ! -e "$tmp/sw4" ]
expect "sweep: a bad --set names it" grep -q "^damper: --set bleed.clik: component 'bleed' (bleed) has no parameter 'clik'$" "$tmp/sw4.out"
"$damper" sweep "$src/models/monotube.yaml" --velocities 0.1 --drive dyno.y -o "$tmp/sw4" >"$tmp/sw4.out" 2>&1
expect "sweep: a bad --drive exits 2, naming what the component has" [ $? -eq 2 ] && grep -q "input 'dyno.y': component 'dyno' (position_source) has no parameter 'y'; it has x" "$tmp/sw4.out"
# the plots: per bleed setting an F-v rebound and compression branch (apart:
# 3 points each, no segment through v = 0), one F-v and one F-x loop per
# velocity, and a self-contained report holding the three
expect "fv.svg has two branches per --over value" [ "$(grep -c '<polyline class="series"' "$tmp/sw2/fv.svg")" -eq 4 ]
expect "fv.svg: each branch has its 3 velocities" [ "$(grep -o '<polyline class="series"[^>]*points="[^"]*"' "$tmp/sw2/fv.svg" | sed 's/.*points="//; s/"$//' | awk '{ print NF }' | sort -u)" = "3" ]
expect "fv_loops.svg has an F-v loop per velocity" [ "$(grep -c '<polyline class="series"' "$tmp/sw2/fv_loops.svg")" -eq 3 ]
expect "loops.svg has a loop per velocity" [ "$(grep -c '<polyline class="series"' "$tmp/sw2/loops.svg")" -eq 3 ]
expect "report.html holds the three plots" [ "$(grep -c '<svg xmlns' "$tmp/sw2/report.html")" -eq 3 ]
expect "report.html has the table" grep -q "<th>F rebound \[N\]</th>" "$tmp/sw2/report.html"

# a model without outputs writes every unknown
cat >"$tmp/all.yaml" <<'YAML'
components:
  ch: {type: chamber, V: 1 l, p0: 3 bar}
  tube: {type: laminar_restriction, d: 1 mm, L: 1 m}
  tank: {type: pressure_source}
connections:
  up: [ch.a, tube.a]
  down: [tube.b, tank.a]
solver: {t_end: 10 ms}
YAML
"$damper" run "$tmp/all.yaml" -o "$tmp/all.csv" -q
expect "all unknowns" [ "$(head -n 1 "$tmp/all.csv")" = "time [s],up.p [Pa],down.p [Pa],tank.Q [m^3/s]" ]

# a solver failure keeps the samples computed so far and exits 4
cat >"$tmp/fail.yaml" <<'YAML'
components:
  ch: {type: chamber, V: 1 l, p0: 3 bar}
  tube: {type: laminar_restriction, d: 1 mm, L: 1 m}
  tank: {type: pressure_source}
connections:
  up: [ch.a, tube.a]
  down: [tube.b, tank.a]
solver: {t_end: 1 s, dt_out: 1 ms, max_steps: 1}
YAML
"$damper" run "$tmp/fail.yaml" -o "$tmp/fail.csv" >"$tmp/f.out" 2>"$tmp/f.err"
expect "solver failure exits 4" [ $? -eq 4 ]
expect "failure names IDA's flag and the time" grep -q "integration failed at t = .* s: too many internal steps" "$tmp/f.err"
expect "failure says where the samples are" grep -Eq "samples? computed up to t = .* (is|are) in $tmp/fail.csv" "$tmp/f.err"
expect "partial file kept" [ "$(wc -l <"$tmp/fail.csv")" -ge 2 ]

# a chamber on a gas reservoir's node: the initialization failure names the
# node, the components that set its pressure, and the likely cause
cat >"$tmp/twin_bad.yaml" <<EOF
extends: $src/models/twin_tube.yaml
name: twin_bad
components:
  extra: {type: chamber, V: 50 cm^3, p0: 1 bar}
connections:
  res: [reserve.a, base.b, extra.a]
EOF
"$damper" run "$tmp/twin_bad.yaml" -o "$tmp/tb.csv" 2>"$tmp/tb.err"
expect "two volumes on a reservoir's node: exit 4" [ $? -eq 4 ]
expect "the node and the components that disagree" grep -qx "  node 'res': 2 components set its initial pressure, and they disagree: reserve.a (gas_reservoir, p0 = 3 bar), extra.a (chamber, p0 = 1 bar)" "$tmp/tb.err" || cat "$tmp/tb.err"
expect "the hint" grep -qx "  hint: two volumes on a reservoir's node: a gas_reservoir is its node's capacitance (its oil volume and gas); a chamber there is a second one. Remove it, or connect it through a restriction" "$tmp/tb.err"

# run writes the same bytes as before it was on the prepared simulation
# (references written by the damper of commit 3c1c352): the monotube's
# first 50 ms, the model without outputs, and the partial file of the
# failing run (its note names the model as given, hence the cd); the
# monotube as it was then, without the atmosphere on the rod
ref=$src/tests/cli/run_ref
"$damper" run "$src/models/monotube.yaml" --set solver.t_end=50ms \
  --set rebound.p_ext=0 --set comp_p.p_ext=0 -o "$tmp/mono50.csv" -q
expect "monotube CSV byte-identical" cmp -s "$tmp/mono50.csv" "$ref/monotube_50ms.csv"
expect "all-unknowns CSV byte-identical" cmp -s "$tmp/all.csv" "$ref/all.csv"
(cd "$tmp" && "$damper" run fail.yaml -o fail_rel.csv -q 2>/dev/null)
expect "partial CSV byte-identical" cmp -s "$tmp/fail_rel.csv" "$ref/fail.csv"

# check passes on every shipped model and on the test models (those in
# test_types/ need types that only the unit tests register)
for m in "$src"/models/*.yaml "$src"/models/variants/*.yaml "$src"/tests/models/*.yaml; do
  case "$m" in *high_index*) continue ;; esac
  "$damper" check "$m" >"$tmp/c.out" 2>&1
  expect "check $m" [ $? -eq 0 ]
  expect "check $m says passed" grep -q "^check passed" "$tmp/c.out"
done

# list shows every built-in type; list TYPE its parameters with units
"$damper" list >"$tmp/l.out"
for t in chamber orifice laminar_restriction flow_source pressure_source \
  mass spring linear_damper fixed position_source force_source; do
  expect "list has $t" grep -q "^$t " "$tmp/l.out"
done
"$damper" list orifice >"$tmp/lo.out"
expect "list orifice shows A in m^2" grep -Eq "^  A +m\^2 +required" "$tmp/lo.out"
expect "list orifice shows Cd default" grep -Eq "^  Cd +1 +0.7 " "$tmp/lo.out"
"$damper" list orifise 2>"$tmp/e"
expect "list unknown exits 2" [ $? -eq 2 ]
expect "list suggests" grep -q "did you mean 'orifice'" "$tmp/e"

# help for each command, usage errors exit 1
for c in run check list; do
  "$damper" $c --help >"$tmp/h.out"
  expect "$c --help exits 0" [ $? -eq 0 ]
  expect "$c --help prints usage" grep -q "^usage: damper $c" "$tmp/h.out"
done
"$damper" --help | grep -q "exit codes"
expect "main help documents exit codes" [ $? -eq 0 ]
"$damper" frobnicate 2>/dev/null
expect "unknown command exits 1" [ $? -eq 1 ]
"$damper" run 2>/dev/null
expect "run without model exits 1" [ $? -eq 1 ]

expect_summary
