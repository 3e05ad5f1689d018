#!/bin/sh
# The sweep, bench and diagnose reports as a person sees them: headless Chromium
# loads each report.html with no script errors, and the plots are in its
# DOM with their series; what was run on each page (model, SHA-256, --set,
# version, date), each plot's data as CSV beside it, in the user's units.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
chromium=$(command -v chromium || command -v chromium-browser || true)
expect "chromium is installed (make test installs it)" [ -n "$chromium" ]
SOURCE_DATE_EPOCH=1700000000 "$damper" sweep "$src/models/monotube.yaml" \
  --velocities "50,150,300 mm/s" --over bleed.clicks=0,40 \
  --set rod_seal.Fc=50N -o "$tmp" >/dev/null
expect "sweep writes the report" [ -s "$tmp/report.html" ]
# the page says what was run: the model file, the hash sha256sum gives,
# the --set and --over, the version and the date (SOURCE_DATE_EPOCH)
sha=$(sha256sum "$src/models/monotube.yaml" | cut -c1-64)
expect "sweep: the model's SHA-256 on the page" grep -q "<th align=\"left\">SHA-256</th><td><code>$sha</code>" "$tmp/report.html"
expect "sweep: the --set on the page" grep -q "<code>rod_seal.Fc=50N</code>" "$tmp/report.html"
expect "sweep: the --over key on the page" grep -q "varied (--over)</th><td><code>bleed.clicks</code>" "$tmp/report.html"
expect "sweep: the version on the page" grep -q "damperlab</th><td>$("$damper" --version | head -n 1 | awk '{print $2}')</td>" "$tmp/report.html"
expect "sweep: the date on the page" grep -q "date</th><td>2023-11-14 22:13:20 UTC</td>" "$tmp/report.html"
# each plot's data beside it: 2 x 2 F-v branches of 3 points; 3 loops
for p in fv fv_loops loops; do
  expect "sweep: $p.csv beside $p.svg" [ -s "$tmp/$p.csv" ]
done
expect "sweep: fv.csv, 12 points in mm/s" [ "$(head -n 1 "$tmp/fv.csv")" = "series,line,velocity [mm/s] (compression < 0 < rebound),force [N]" ] && [ "$(wc -l <"$tmp/fv.csv")" -eq 13 ]
expect "sweep: fv.csv's 300 mm/s rebound point is the table's" awk -F, -v t="$(awk -F, 'NR == 4 { print $13 }' "$tmp/sweep.csv")" '$1 == "bleed.clicks = 0" && $3 == 300 { d = $4 - t; ok = d < 1e-6 && d > -1e-6 } END { exit !ok }' "$tmp/fv.csv"
expect "sweep: loops.csv in mm, within the 25 mm stroke" awk -F, 'NR > 1 { if ($3 > 25.001 || $3 < -25.001) bad = 1; if ($3 > 24.9) top = 1 } END { exit bad || !top }' "$tmp/loops.csv"
expect "sweep: the velocities' colours are not the --over values'" [ "$(grep -o 'series" fill="none" stroke="#[0-9a-f]*"' "$tmp/fv.svg" | sed 's/.*stroke=/stroke=/' | sort -u | tr '\n' ' ')" = 'stroke="#1f77b4" stroke="#d62728" ' ] && [ "$(grep -o 'polyline class="series" fill="none" stroke="#[0-9a-f]*"' "$tmp/loops.svg" | sort -u | wc -l)" -eq 3 ] && ! grep -q 'polyline class="series" fill="none" stroke="#1f77b4"' "$tmp/loops.svg"
expect "sweep: the same velocity, the same colour on both loop plots" [ "$(grep -o 'polyline class="series" fill="none" stroke="#[0-9a-f]*"' "$tmp/loops.svg")" = "$(grep -o 'polyline class="series" fill="none" stroke="#[0-9a-f]*"' "$tmp/fv_loops.svg")" ]
"$damper" sweep "$src/tests/models/dyno_damper.yaml" --velocities preset:3step \
  --stroke 1in -o "$tmp/m_s" >/dev/null 2>&1
expect "sweep: a preset's own unit (3step: m/s) and --stroke's (in) on the plots" [ "$(head -n 1 "$tmp/m_s/fv.csv")" = "series,line,velocity [m/s] (compression < 0 < rebound),force [N]" ] && grep -q ">displacement \[in\] (extension &gt; 0)<" "$tmp/m_s/loops.svg" && grep -q "<th>v \[m/s\]</th>" "$tmp/m_s/report.html"
SOURCE_DATE_EPOCH=1700000000 "$damper" sweep "$src/models/monotube.yaml" \
  --velocities "50,150,300 mm/s" --over bleed.clicks=0,40 \
  --set rod_seal.Fc=50N -o "$tmp/again" >/dev/null
expect "sweep: the page the same bytes run after run (SOURCE_DATE_EPOCH)" cmp -s "$tmp/report.html" "$tmp/again/report.html"
if [ -n "$chromium" ]; then
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu \
    --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$tmp/profile" \
    --enable-logging=stderr --dump-dom "file://$tmp/report.html" \
    >"$tmp/dom.html" 2>"$tmp/chromium.log"
  expect "chromium loads the report" [ $? -eq 0 ]
  expect "the three plots in the DOM" [ "$(grep -c '<svg' "$tmp/dom.html")" -eq 3 ]
  expect "10 series (2 x 2 F-v branches + 3 F-v loops + 3 F-x loops)" [ "$(grep -o '<polyline class="series"' "$tmp/dom.html" | wc -l)" -eq 10 ]
  expect "the table is there" grep -q "F rebound \[N\]" "$tmp/dom.html"
  expect "no script errors" [ "$(grep -c 'Uncaught\|CONSOLE(' "$tmp/chromium.log")" -eq 0 ]
fi
mkdir "$tmp/bench"
"$damper" bench "$src/models/valve_bench.yaml" --over valve.h_pre=0,0.2mm \
  -o "$tmp/bench" >/dev/null
expect "bench writes the report" [ -s "$tmp/bench/report.html" ]
expect "bench: H's colour is none of the runs' on dpq.svg" [ -z "$(grep -o 'polyline class="series" fill="none" stroke="#[0-9a-f]*"' "$tmp/bench/h.svg" | sed 's/.*stroke=//' | grep -F -f - "$tmp/bench/dpq.svg")" ]
expect "bench: the model's SHA-256 on the page" grep -q "<code>$(sha256sum "$src/models/valve_bench.yaml" | cut -c1-64)</code>" "$tmp/bench/report.html"
expect "bench: no --set: the model as written" grep -q "(--set)</th><td>none: the model as written" "$tmp/bench/report.html"
expect "bench: dpq.csv and h.csv beside the plots, in l/min and bar" [ "$(head -n 1 "$tmp/bench/dpq.csv")" = "series,line,flow [l/min],pressure drop [bar]" ] && [ -s "$tmp/bench/h.csv" ]
# the units --qmax was given in: 0.5 l/s on the plot, the page and the CSV
"$damper" bench "$src/models/valve_bench.yaml" --qmax "0.5 l/s" -o "$tmp/bench_ls" >/dev/null
expect "bench: --qmax in l/s, the plot's flow in l/s" grep -q ">flow \[l/s\]<" "$tmp/bench_ls/dpq.svg"
expect "bench: the loop's peak flow 0.5 l/s in dpq.csv" awk -F, 'NR > 1 && $3 > m { m = $3 } END { exit !(m > 0.499 && m < 0.501) }' "$tmp/bench_ls/dpq.csv"
expect "bench: the page's Qmax in l/s" grep -q "<th>Qmax \[l/s\]</th>" "$tmp/bench_ls/report.html"
if [ -n "$chromium" ]; then
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu \
    --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$tmp/profile" \
    --enable-logging=stderr --dump-dom "file://$tmp/bench/report.html" \
    >"$tmp/bdom.html" 2>"$tmp/bchromium.log"
  expect "chromium loads the bench report" [ $? -eq 0 ]
  expect "bench: both plots in the DOM" [ "$(grep -c '<svg' "$tmp/bdom.html")" -eq 2 ]
  expect "bench: 5 series (2 rising + 2 falling + H)" [ "$(grep -o '<polyline class="series"' "$tmp/bdom.html" | wc -l)" -eq 5 ]
  expect "bench: the falling branches dashed" [ "$(grep -o 'stroke-dasharray' "$tmp/bdom.html" | wc -l)" -eq 2 ]
  expect "bench: the table is there" grep -q "opening pressure" "$tmp/bdom.html"
  expect "bench: no script errors" [ "$(grep -c 'Uncaught\|CONSOLE(' "$tmp/bchromium.log")" -eq 0 ]
fi
# diagnose: a bench case with hidden disc friction (tests/diagnose/gen.sh)
sh "$src/tests/diagnose/gen.sh" "$damper" disc_friction 1 "$tmp/gen" bench
# (the --set gives rig.V the value the model has: the page shows it, the
# diagnosis is the same)
SOURCE_DATE_EPOCH=1700000000 "$damper" diagnose "$src/examples/diagnose/bench.yaml" --data "$tmp/gen/data_1.csv" \
  --data "$tmp/gen/data_2.csv" --data "$tmp/gen/data_3.csv" -o "$tmp/diag" -q \
  --set rig.V=100cm^3
expect "diagnose writes the report" [ -s "$tmp/diag/report.html" ]
# what was run, as on the sweep and bench pages
dg=$tmp/diag/report.html
expect "diagnose: the model's SHA-256 on the page" grep -q "<th align=\"left\">SHA-256</th><td><code>$(sha256sum "$src/examples/diagnose/bench.yaml" | cut -c1-64)</code>" "$dg"
expect "diagnose: the --set on the page" grep -q "(--set)</th><td><code>rig.V=100cm^3</code>" "$dg"
expect "diagnose: the version on the page" grep -q "damperlab</th><td>$("$damper" --version | head -n 1 | awk '{print $2}')</td>" "$dg"
expect "diagnose: the date on the page (SOURCE_DATE_EPOCH)" grep -q "date</th><td>2023-11-14 22:13:20 UTC</td>" "$dg"
# the data's units (l/min, bar): the noise on the page is diagnosis.json's
# (Pa) in bar, the tables' RMS errors in bar
noise_pa=$(sed -n 's/^ *"noise_rms": \([^,]*\),*$/\1/p' "$tmp/diag/diagnosis.json")
expect "diagnose: the noise in bar ($noise_pa Pa)" awk -v b="$(sed -n 's/.*Noise estimated from the data: \([^ ]*\) bar\..*/\1/p' "$dg")" -v p="$noise_pa" 'BEGIN { e = b * 1e5 / p - 1; exit !(p > 0 && e < 1e-3 && e > -1e-3) }'
expect "diagnose: the RMS errors in bar" grep -q "<th>train RMS \[bar\]</th><th>held-out RMS \[bar\]</th>" "$dg" && grep -q "<th>RMS baseline \[bar\]</th>" "$dg"
# the usage names every candidate the page lists
for id in $(sed -n 's/^<tr><td>\([a-z_]*\)[ <].*/\1/p' "$dg" | grep -v '^none$' | sort -u); do
  expect "diagnose --help names the candidate $id" sh -c '"$1" diagnose --help | tr "\n" " " | grep -q "[ ,]$2[ ,]"' - "$damper" "$id"
done
# each plot's data beside it, in l/min and bar: the data series is the
# file's columns as written
for k in 1 2 3; do
  expect "diagnose: signal_$k.csv and residual_$k.csv beside the plots" [ "$(head -n 1 "$tmp/diag/signal_$k.csv")" = "series,line,flow [l/min],valve.dp [bar]" ] && [ "$(head -n 1 "$tmp/diag/residual_$k.csv")" = "series,line,time [s],valve.dp [bar]" ]
done
expect "diagnose: signal_1.csv's data are data_1.csv's Q [l/min] and dp [bar]" awk -F, 'NR == FNR { if (FNR > 1) { q[FNR] = $2; p[FNR] = $3; n = FNR } next }
  FNR > 1 && $1 == "data" { m++; dq = $3 - q[m + 1]; dp = $4 - p[m + 1]; if (dq > 1e-6 || dq < -1e-6 || dp > 1e-6 || dp < -1e-6) bad = 1 }
  END { exit bad || m != n - 1 }' "$tmp/gen/data_1.csv" "$tmp/diag/signal_1.csv"
expect "diagnose: signal_1.csv: data, baseline, extended, 2001 points each" [ "$(awk -F, 'NR > 1 { c[$1]++ } END { for (s in c) print s ":" c[s] }' "$tmp/diag/signal_1.csv" | sort | tr '\n' ' ')" = "baseline:2001 data:2001 extended (disc_friction):2001 " ]
expect "diagnose: residual_1.csv: data - baseline = data - the baseline of signal_1.csv" awk -F, 'NR == FNR { if ($1 == "data") d[++i] = $4; else if ($1 == "baseline") b[++j] = $4; next }
  $1 == "data - baseline" { k++; e = $4 - (d[k] - b[k]); if (e > 1e-6 || e < -1e-6) bad = 1 } END { exit bad || k != 2001 }' "$tmp/diag/signal_1.csv" "$tmp/diag/residual_1.csv"
strokes() { grep -o 'polyline class="series" fill="none" stroke="#[0-9a-f]*"' "$1" | sed 's/.*stroke=//' | tr '\n' ' '; }
expect "diagnose: the data black, each model's colour the same on both plots" [ "$(strokes "$tmp/diag/signal_1.svg")" = '"#000000" "#d62728" "#2ca02c" ' ] && [ "$(strokes "$tmp/diag/residual_1.svg")" = '"#d62728" "#2ca02c" ' ]
# a dyno file in inches and lbf: the velocity in in/s, the force in lbf
sh "$src/tests/diagnose/gen.sh" "$damper" none 1 "$tmp/gend" dyno
awk -F, 'NR == 1 { print "time,x [in],F [lbf]"; next } NR <= 800 { printf "%s,%.9f,%.7f\n", $1, $2 / 25.4, $3 / 4.4482216152605 }' "$tmp/gend/data_1.csv" >"$tmp/gend/in.csv"
"$damper" diagnose "$src/examples/diagnose/dyno.yaml" --data "$tmp/gend/in.csv" \
  -o "$tmp/diagd" -q --max-iter 1 --starts 0
expect "diagnose, dyno in in and lbf: signal_1.csv in in/s and lbf" [ "$(head -n 1 "$tmp/diagd/signal_1.csv")" = "series,line,velocity [in/s],dyno.F [lbf]" ]
expect "diagnose, dyno: the first velocity 0.2 m/s = 7.874 in/s, the force the file's" awk -F, 'NR == FNR { if (FNR == 2) f = $3; next } FNR == 2 { e = $3 / 7.874 - 1; d = $4 - f; exit !($1 == "data" && e < 0.01 && e > -0.01 && d < 1e-6 && d > -1e-6) }' "$tmp/gend/in.csv" "$tmp/diagd/signal_1.csv"
expect "diagnose, dyno: the page in lbf" grep -q "Noise estimated from the data: [0-9.e+-]* lbf\." "$tmp/diagd/report.html"
if [ -n "$chromium" ]; then
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu \
    --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$tmp/profile" \
    --enable-logging=stderr --dump-dom "file://$tmp/diag/report.html" \
    >"$tmp/ddom.html" 2>"$tmp/dchromium.log"
  expect "chromium loads the diagnosis report" [ $? -eq 0 ]
  # two plots per file (signal over the flow, residuals over time)
  expect "diagnose: 6 plots in the DOM" [ "$(grep -c '<svg' "$tmp/ddom.html")" -eq 6 ]
  # data, baseline, extended; two residuals: per file
  expect "diagnose: 15 series" [ "$(grep -o '<polyline class="series"' "$tmp/ddom.html" | wc -l)" -eq 15 ]
  expect "diagnose: the cause is named" grep -q 'id="cause">Cause: <b>disc_friction</b>' "$tmp/ddom.html"
  expect "diagnose: the candidates table" grep -q 'id="candidates"' "$tmp/ddom.html"
  expect "diagnose: what was run, in the DOM" grep -q '<table id="provenance"' "$tmp/ddom.html"
  expect "diagnose: no script errors" [ "$(grep -c 'Uncaught\|CONSOLE(' "$tmp/dchromium.log")" -eq 0 ]
fi
expect_summary
