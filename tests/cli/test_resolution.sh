#!/bin/sh
# damper sweep sets its solver tolerances from the resolution it states
# (issue 15): on the shipped monotube's thesis stencil (8 velocities x 8
# bleed settings), every figure of sweep.csv (the printed table rounds
# them) is within the stated resolution of a tight reference run (rtol =
# atol = 1e-9): the forces within 0.1 % of the run's peak force, p_min
# within 1 %. A user's --set solver.rtol wins and is said to; a bad
# --resolution is refused.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
mt=$src/models/monotube.yaml
over="bleed.clicks=0,1,3,5,10,15,20,40"

"$damper" sweep "$mt" --over "$over" -j 2 -o "$tmp/fast" >"$tmp/fast.out" 2>&1
expect "the default sweep exits 0" [ $? -eq 0 ]
expect "it states its resolution and the tolerances from it" \
  grep -q "^forces resolved to 0.1 % of each run's peak force, p_min to 1 %: solver rtol = atol = 0.0001 (--resolution)$" "$tmp/fast.out"
"$damper" sweep "$mt" --over "$over" -j 2 -o "$tmp/ref" \
  --set solver.rtol=1e-9 --set solver.atol=1e-9 >"$tmp/ref.out" 2>&1
expect "the reference sweep exits 0" [ $? -eq 0 ]
expect "the user's tolerances win, and it says so" \
  grep -q "^solver tolerances from --set" "$tmp/ref.out"
# the same runs in the same order; the loose run takes fewer steps
paste -d, "$tmp/ref/sweep.csv" "$tmp/fast/sweep.csv" | awk -F, '
  NR == 1 { n = NF / 2; next }
  {
    pk = ($4 < 0 ? -$4 : $4); c = ($5 < 0 ? -$5 : $5); if (c > pk) pk = c
    if ($1 != $(n + 1) || $3 != $(n + 3)) { print "runs differ"; bad = 1 }
    for (j = 4; j <= n; j++) {
      if (j == 6 || j == 7 || j == 19) continue  # steps, ok, cavitation
      e = $j - $(n + j); if (e < 0) e = -e
      if (j == 18) { q = e / $j; if (q > wp) wp = q }
      else { q = e / pk; if (q > wf) { wf = q; at = "run " $1 " col " j } }
    }
    sr += $6; sf += $(n + 6); rows++
  }
  END {
    printf "worst force change %.3g of the peak (%s), p_min %.3g; steps %.0f -> %.0f per run\n", wf, at, wp, sr / rows, sf / rows
    exit !(rows == 64 && !bad && wf < 1e-3 && wp < 0.01 && sf < sr)
  }' >"$tmp/cmp.out"
rc=$?
cat "$tmp/cmp.out"
expect "every figure within the stated resolution of the reference" [ $rc -eq 0 ]
# the cavitation flags agree
expect "the same cavitation flags" [ "$(cut -d, -f19 "$tmp/ref/sweep.csv")" = "$(cut -d, -f19 "$tmp/fast/sweep.csv")" ]

"$damper" sweep "$mt" --resolution 0 -o "$tmp/bad" >"$tmp/bad.out" 2>&1
expect "--resolution 0 is refused" [ $? -eq 1 ]
expect "with a message" grep -q "^damper sweep: --resolution: '0' is not a share of the peak force in (0, 10\] % (e.g. '0.1 %')$" "$tmp/bad.out"
"$damper" sweep "$mt" --resolution "20 %" -o "$tmp/bad" >"$tmp/bad2.out" 2>&1
expect "--resolution above 10 % is refused" [ $? -eq 1 ]
expect_summary
