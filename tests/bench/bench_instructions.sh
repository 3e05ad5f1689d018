#!/bin/sh
# Benchmark (make bench): instructions executed (callgrind) by the
# monotube's 10 Hz real-time case through the CLI, a figure that does not
# depend on the machine's load (wall times on a shared machine do). Skips
# (exit 0, says so) when valgrind is not installed.
set -eu
damper=$1
src=$2
if ! command -v valgrind >/dev/null 2>&1; then
  echo "valgrind not installed: no instruction count"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
valgrind --tool=callgrind --callgrind-out-file=/dev/null \
  "$damper" run "$src/models/monotube.yaml" -o "$tmp/rt.csv" \
  --set 'dyno.x={type: sine, amplitude: 10 mm, frequency: 10 Hz}' \
  --set solver.t_end=1s --set solver.dt_out=0.5ms >"$tmp/out.txt" 2>"$tmp/vg.txt"
steps=$(sed -n 's/.*, \([0-9]*\) steps,.*/\1/p' "$tmp/out.txt")
ir=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/vg.txt")
echo "$ir $steps" | awk '{ printf "monotube at 10 Hz, 1 s, CLI with CSV every 0.5 ms: %.1f M instructions, %d steps, %.0f instructions per step\n", $1 / 1e6, $2, $1 / $2 }'
