#!/bin/sh
# SIGINT and SIGKILL at random points of `run`, `sweep` and `diagnose`
# (issue 11): N times each (default 20), then every output must be
# complete, marked partial (SIGINT), or absent, a result directory either
# one whole set or marked INCOMPLETE (only a SIGKILL in the instant of the
# replacement can leave that), and no temporary file may remain. A SIGKILL
# can leave one thing, which the next writer removes: a diagnose's staging
# directory, or a temporary file named OUT.tmp.PID.XXXXXX when it lands
# between the two system calls that replace an existing file (link, then
# rename); at most one at any time, of a dead process, none at the end.
#   test_signals.sh DAMPER SRC [N] [SEED]
set -u
damper=$1
src=$2
n=${3:-20}
seed=${4:-$(date +%s)}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
echo "seed $seed (test_signals.sh DAMPER SRC $n $seed repeats this)"
mono=$src/models/monotube.yaml
model=$src/examples/diagnose/bench.yaml
data=$src/tests/io/bench_small.csv
# the k-th random delay in [0, max) s, from the seed
delay() { awk -v s="$seed" -v k="$1" -v m="$2" 'BEGIN { srand(s); for (i = 0; i < k; i++) r = rand(); printf "%.3f", m * r }'; }
no_tmp() { [ -z "$(find "$1" -name '*.tmp.*' 2>/dev/null)" ]; }
# after a SIGKILL: at most one temporary file, of a process that is gone
dead_tmp() {
  l=$(find "$1" -name '*.tmp.*' 2>/dev/null)
  [ -z "$l" ] && return 0
  [ "$(echo "$l" | wc -l)" -eq 1 ] || return 1
  p=$(echo "$l" | sed 's/.*\.tmp\.\([0-9]*\)\.......$/\1/')
  case $p in '' | *[!0-9]*) return 1 ;; esac
  ! kill -0 "$p" 2>/dev/null
}
tmp_ok() { if [ "$1" = INT ]; then no_tmp "$2"; else dead_tmp "$2"; fi; }

# run: the CSV is absent, complete (its last row at t_end = 1.5 s, no
# comment) or marked partial in its last line
check_run() { # SIG FILE
  f=$2
  [ -e "$f" ] || return 0
  last=$(tail -n 1 "$f")
  case $last in
  "# partial: interrupted by SIGINT; "*) # (a SIGKILL may keep an earlier one)
    [ "$(grep -c '^#' "$f")" -eq 1 ] ;;
  *) [ "$(echo "$last" | cut -d, -f1)" = 1.5 ] && ! grep -q '^#' "$f" ;;
  esac
}
# sweep: nothing of the set, or the set: sweep.csv (complete or marked
# partial) with a loop file for every run that is ok, and the plots and
# report; or INCOMPLETE after a SIGKILL
check_sweep() { # SIG DIR
  d=$2
  if [ -e "$d/INCOMPLETE" ]; then
    [ "$1" = KILL ]
    return
  fi
  [ -e "$d/sweep.csv" ] || {
    [ -z "$(ls "$d" 2>/dev/null)" ]
    return
  }
  for f in fv.svg loops.svg report.html; do
    [ -f "$d/$f" ] || return 1
  done
  ok=$(awk -F, 'NR > 1 && $7 == 1 { print "loop_" $1 ".csv" }' "$d/sweep.csv" | sort)
  [ "$ok" = "$(cd "$d" && ls loop_*.csv 2>/dev/null | sort)" ] || return 1
  rows=$(grep -vc -e '^#' -e '^run' "$d/sweep.csv")
  case $(tail -n 1 "$d/sweep.csv") in
  "# partial: interrupted by SIGINT; $rows of 4 runs done") ;;
  "#"*) return 1 ;;
  *) [ "$rows" -eq 4 ] ;;
  esac
}
# diagnose: nothing of the set, or the whole set; INCOMPLETE only after a
# SIGKILL; a staging directory only after a SIGKILL, at most one
check_diagnose() { # SIG DIR
  d=$2
  stages=$(ls -a "$d" 2>/dev/null | grep -c damper-stage)
  if [ "$1" = INT ]; then
    [ "$stages" -eq 0 ] && [ ! -e "$d/INCOMPLETE" ] || return 1
  else
    [ "$stages" -le 1 ] || return 1
    [ -e "$d/INCOMPLETE" ] && return 0
  fi
  if [ -e "$d/diagnosis.json" ]; then
    for f in extended.yaml baseline.yaml report.html candidates; do
      [ -e "$d/$f" ] || return 1
    done
    [ "$(tail -c 8 "$d/report.html")" = "</html>" ] || [ "$(tail -n 1 "$d/report.html")" = "</body></html>" ]
  else
    [ -z "$(ls "$d" 2>/dev/null)" ]
  fi
}

mkdir "$tmp/run"
k=0
for cmd in run sweep diagnose; do
  for sig in INT KILL; do
    bad=0
    i=0
    t0=$(date +%s)
    while [ $i -lt "$n" ]; do
      i=$((i + 1))
      k=$((k + 1))
      case $cmd in
      run)
        t=$(delay $k 0.25)
        "$damper" run "$mono" -q -o "$tmp/run/out.csv" 2>/dev/null &
        ;;
      sweep)
        t=$(delay $k 0.25)
        "$damper" sweep "$mono" -o "$tmp/sw" --velocities 0.1,0.2,0.3,0.4 \
          --cycles 2 -j 2 >/dev/null 2>&1 &
        ;;
      diagnose)
        t=$(delay $k 0.7)
        "$damper" diagnose "$model" --data "$data" -o "$tmp/dg" -q \
          --max-iter 1 -j 2 >/dev/null 2>&1 &
        ;;
      esac
      pid=$!
      sleep "$t"
      kill -$sig $pid 2>/dev/null
      wait $pid 2>/dev/null
      rc=$?
      case $sig:$rc in
      INT:0 | INT:130 | KILL:0 | KILL:137) ;;
      *)
        echo "  $cmd, SIG$sig after $t s: exit $rc"
        bad=1
        ;;
      esac
      case $cmd in
      run) check_run $sig "$tmp/run/out.csv" && tmp_ok $sig "$tmp/run" ;;
      sweep) check_sweep $sig "$tmp/sw" && tmp_ok $sig "$tmp/sw" ;;
      diagnose) check_diagnose $sig "$tmp/dg" && tmp_ok $sig "$tmp/dg" ;;
      esac || {
        echo "  $cmd, SIG$sig after $t s: outputs not complete, partial or absent"
        ls -la "$tmp/run" "$tmp/sw" "$tmp/dg" 2>/dev/null | sed 's/^/    /'
        bad=1
      }
    done
    echo "$cmd, SIG$sig: $n times in $(($(date +%s) - t0)) s"
    expect "$cmd: SIG$sig at $n random points" [ $bad -eq 0 ]
  done
done
# after the last SIGKILL: complete runs leave nothing temporary
"$damper" run "$mono" -q -o "$tmp/run/out.csv"
expect "run after the kills: exit 0" [ $? -eq 0 ]
expect "... complete, no temporary file" check_run INT "$tmp/run/out.csv" && no_tmp "$tmp/run"
"$damper" sweep "$mono" -o "$tmp/sw" --velocities 0.1,0.2,0.3,0.4 --cycles 2 -j 2 >/dev/null
expect "sweep after the kills: exit 0" [ $? -eq 0 ]
expect "... the whole set, no temporary file" check_sweep INT "$tmp/sw" && no_tmp "$tmp/sw"
expect "... not marked INCOMPLETE" [ ! -e "$tmp/sw/INCOMPLETE" ]
"$damper" diagnose "$model" --data "$data" -o "$tmp/dg" -q --max-iter 1 -j 2
expect "diagnose after the kills: exit 0" [ $? -eq 0 ]
expect "... no staging directory left" [ -z "$(ls -a "$tmp/dg" | grep damper-stage)" ]
expect "... the whole set, no temporary file" check_diagnose INT "$tmp/dg" && no_tmp "$tmp/dg"
expect_summary
