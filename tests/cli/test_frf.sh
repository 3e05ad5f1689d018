#!/bin/sh
# damper frf end to end: a spring beside a damper against K* = k + i c w
# (frf.csv, the plots' CSV, the report), the display unit of --amplitude,
# and the refusals by exact message.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
m=$src/tests/models/frf_kelvin.yaml

"$damper" frf "$m" --amplitude 2mm --frequencies 0.5..30Hz --points 6 \
  -o "$tmp/k" >"$tmp/k.out" 2>&1
expect "frf exits 0" [ $? -eq 0 ]
expect "frf.csv: 6 frequencies" [ "$(wc -l <"$tmp/k/frf.csv")" -eq 7 ]
expect "frf.csv: the header" [ "$(head -n 1 "$tmp/k/frf.csv")" = "f [Hz],K_mag [N/m],loss_angle [deg],K_storage [N/m],K_loss [N/m],F_amplitude [N],F_mean [N],steps" ]
# k = 20 kN/m, c = 500 N s/m: |K*| = sqrt(k^2 + (c w)^2), atan(c w / k)
expect "frf.csv: |K*| and the loss angle within 1e-5 of the closed form" awk -F, 'NR > 1 { w = 2 * 3.141592653589793 * $1; m = sqrt(2e4 ^ 2 + (500 * w) ^ 2); a = atan2(500 * w, 2e4) * 180 / 3.141592653589793
  if (($2 - m) / m > 1e-5 || ($2 - m) / m < -1e-5 || $3 - a > 1e-3 || $3 - a < -1e-3) bad = 1; n++ } END { exit bad || n != 6 }' "$tmp/k/frf.csv"
expect "frf.csv: the ends of the range" [ "$(awk -F, 'NR == 2 || NR == 7 { printf "%s ", $1 }' "$tmp/k/frf.csv")" = "0.5 30 " ]
expect "frf.csv: the force amplitude A |K*| at 2 mm" awk -F, 'NR > 1 { e = $6 - 0.002 * $2; if (e > 1e-6 * $6 || e < -1e-6 * $6) bad = 1 } END { exit bad }' "$tmp/k/frf.csv"
expect "the plots' data beside them, |K*| in N/mm (the amplitude's unit)" [ "$(head -n 1 "$tmp/k/frf_mag.csv")" = "series,line,frequency [Hz],|K*| [N/mm]" ] && [ -s "$tmp/k/frf_angle.csv" ]
expect "frf_mag.csv: 20 N/mm at 0.5 Hz" awk -F, 'NR == 2 { exit !($4 > 20.06 && $4 < 20.07) }' "$tmp/k/frf_mag.csv"
# the frequency axis logarithmic on both plots: the decade 1..10 Hz as wide
# as 2..20 Hz, and the 6 log-spaced frequencies evenly spaced; the CSV
# keeps the frequencies themselves (0.5 .. 30)
tick() { sed -n "s/.*<text x=\"\([0-9.]*\)\" y=\"[0-9.]*\" text-anchor=\"middle\">$2<\/text>.*/\1/p" "$1"; }
for p in frf_mag frf_angle; do
  svg=$tmp/k/$p.svg
  expect "$p.svg: ticks 0.5 1 2 5 10 20 Hz" [ "$(grep -o 'text-anchor="middle">[0-9.]*</text>' "$svg" | sed 's/.*">//; s/<.*//' | tr '\n' ' ')" = "0.5 1 2 5 10 20 " ]
  expect "$p.svg: log axis, 1..10 Hz as wide as 2..20 Hz" awk -v a="$(tick "$svg" 1)" -v b="$(tick "$svg" 10)" -v c="$(tick "$svg" 2)" -v d="$(tick "$svg" 20)" 'BEGIN { e = (b - a) - (d - c); exit !(b - a > 300 && e < 0.15 && e > -0.15) }'
  expect "$p.svg: the 6 log-spaced frequencies evenly spaced" sh -c 'sed -n "s/.*points=\"\([^\"]*\)\".*/\1/p" "$1" | tr " " "\n" | awk -F, "{ x[NR] = \$1 } END { for (i = 2; i < NR; i++) { e = (x[i + 1] - x[i]) - (x[2] - x[1]); if (e > 0.15 || e < -0.15) bad = 1 } exit bad || NR != 6 }"' - "$svg"
  expect "$p.csv: the frequencies, not their logarithms" [ "$(awk -F, 'NR == 2 || NR == 7 { printf "%s ", $3 }' "$tmp/k/$p.csv")" = "0.5 30 " ]
done
expect "the report: both plots, the table, the model's SHA-256" [ "$(grep -c '<svg' "$tmp/k/report.html")" -eq 2 ] && grep -q "<th>|K\*| \[N/mm\]</th>" "$tmp/k/report.html" && grep -q "$(sha256sum "$m" | cut -c1-64)" "$tmp/k/report.html"
expect "the printed table, in N/mm as the plots" grep -q "^ *30  *96.3465  *78.019  *20  *94.2478$" "$tmp/k.out" && grep -q "^ *f \[Hz\]  *|K\*| \[N/mm\]  *loss \[deg\]  *K' \[N/mm\]  *K'' \[N/mm\]$" "$tmp/k.out"
# a list of frequencies, and --set: c = 1000 N s/m doubles K''
"$damper" frf "$m" --amplitude 1mm --frequencies "1,10 Hz" --set damper.d=1000 \
  -o "$tmp/l" >/dev/null 2>&1
expect "a list: 2 frequencies" [ "$(wc -l <"$tmp/l/frf.csv")" -eq 3 ]
expect "--set d = 1000: K'' = 1000 w at 10 Hz" awk -F, 'NR == 3 { e = $5 / (1000 * 2 * 3.141592653589793 * 10) - 1; exit !(e < 1e-5 && e > -1e-5) }' "$tmp/l/frf.csv"
expect "--set on the page" grep -q "<code>damper.d=1000</code>" "$tmp/l/report.html"

refuse() { # message, then the arguments
  msg=$1
  shift
  "$damper" frf "$m" "$@" -o "$tmp/bad" >/dev/null 2>"$tmp/err"
  rc=$?
  expect "refused: $*: exit 1" [ $rc -eq 1 ]
  expect "refused: $*: the message" [ "$(head -n 1 "$tmp/err")" = "$msg" ] || cat "$tmp/err"
}
refuse "damper frf: --amplitude: '1' has no unit; give one, e.g. '1 mm'" --amplitude 1
refuse "damper frf: --amplitude: one value, not a list of 2" --amplitude 1mm,2mm
refuse "damper frf: --frequencies: '0.5' has no unit; give one, e.g. '0.5..30 Hz'" --frequencies 0.5..30
refuse "damper frf: --frequencies: '30..0.5Hz': F0 (30 Hz) is above F1 (0.5 Hz)" --frequencies 30..0.5Hz
refuse "damper frf: --frequencies: '1..2..3Hz': a range is F0..F1, e.g. '0.5..30 Hz'" --frequencies 1..2..3Hz
refuse "damper frf: --frequencies: 0 Hz is not positive" --frequencies 0..3Hz
refuse "damper frf: --eval 6: the cycles evaluated must be fewer than the 6 run (--cycles), the first lets the model settle" --eval 6
expect "nothing written for a refusal" [ ! -e "$tmp/bad" ]
"$damper" frf "$m" --drive dyno.y -o "$tmp/bad2" >/dev/null 2>"$tmp/err"
expect "an unknown drive: exit 2, named" [ $? -eq 2 ] && grep -q "dyno.y" "$tmp/err"
expect_summary
