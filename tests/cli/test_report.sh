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
"$damper" sweep "$src/models/monotube.yaml" --velocities "50,150,300 mm/s" \
  --over bleed.clicks=0,40 -o "$tmp" >/dev/null
expect "sweep writes the report" [ -s "$tmp/report.html" ]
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
