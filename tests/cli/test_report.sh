#!/bin/sh
# The sweep, bench and diagnose reports as a person sees them: headless Chromium
# loads each report.html with no script errors, and the plots are in its
# DOM with their series.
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
"$damper" diagnose "$src/examples/diagnose/bench.yaml" --data "$tmp/gen/data_1.csv" \
  --data "$tmp/gen/data_2.csv" --data "$tmp/gen/data_3.csv" -o "$tmp/diag" -q
expect "diagnose writes the report" [ -s "$tmp/diag/report.html" ]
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
  expect "diagnose: no script errors" [ "$(grep -c 'Uncaught\|CONSOLE(' "$tmp/dchromium.log")" -eq 0 ]
fi
expect_summary
