#!/bin/sh
# Sweeps and fits across processes (docs/scaling.md): `mpirun -n 2` and
# `-n 3` write the same bytes as `-j 1` and `-j 2` (every file of a
# sweep's DIR, a failed run's row and message included, stdout but for
# DIR's name; a fit's fit.json, fitted.yaml and traces); a mistake is
# reported once; a process that fails alone (its model file missing)
# stops every process before the runs, with its message marked; a command
# that does not share its work is refused under mpirun.
#   test_mpi.sh DAMPER SOURCE_DIR MPIEXEC
set -u
damper=$1
src=$2
mpiexec=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
SOURCE_DATE_EPOCH=1700000000
# mpirun as root (containers, CI) and more processes than cores
OMPI_ALLOW_RUN_AS_ROOT=1
OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
OMPI_MCA_rmaps_base_oversubscribe=1
export SOURCE_DATE_EPOCH OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM \
  OMPI_MCA_rmaps_base_oversubscribe
# Under the sanitizers (make sanitize) Open MPI keeps what MPI_Init
# allocated past MPI_Finalize, in plugins it has unloaded (no stack to
# suppress by): no leak check for the processes of mpirun. dm_dist's own
# allocations are checked by test_dist, the runs' by the tests without
# mpirun.
mpi() {
  ASAN_OPTIONS="detect_leaks=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}" "$mpiexec" "$@"
}
mono=$src/models/monotube.yaml
# 2 values x 3 velocities: 6 runs, shared 3+3 and 2+2+2; clicks = 50 is
# beyond the needle's travel: runs 4-6 fail (exit code 4, their rows 0)
for j in 1 2; do
  "$damper" sweep "$mono" --velocities "50,150,300 mm/s" \
    --over bleed.clicks=0,50 -j $j -o "$tmp/j$j" >"$tmp/j$j.out" 2>"$tmp/j$j.err"
  expect "-j $j: exit code 4 (3 runs failed)" [ $? -eq 4 ]
done
expect "-j 1: the 6 rows" [ "$(grep -c '^[1-6],' "$tmp/j1/sweep.csv")" -eq 6 ]
expect "-j 1: 3 failed runs reported" [ "$(grep -c 'failed: .*clicks = 50 is beyond' "$tmp/j1.err")" -eq 3 ]
for n in 2 3; do
  mpi -n $n "$damper" sweep "$mono" --velocities "50,150,300 mm/s" \
    --over bleed.clicks=0,50 -j 1 -o "$tmp/n$n" >"$tmp/n$n.out" 2>"$tmp/n$n.err"
  expect "mpirun -n $n: exits non-zero (runs failed)" [ $? -ne 0 ] || cat "$tmp/n$n.err"
  for j in 1 2; do
    expect "mpirun -n $n and -j $j: the same files" \
      sh -c '[ "$(ls "$1")" = "$(ls "$2")" ]' - "$tmp/j$j" "$tmp/n$n"
    same=1
    for f in "$tmp/j$j"/*; do
      cmp -s "$f" "$tmp/n$n/$(basename "$f")" || { same=0; echo "differs: $(basename "$f")"; }
    done
    expect "mpirun -n $n and -j $j: every file byte for byte" [ $same -eq 1 ]
  done
  expect "mpirun -n $n: stdout as -j 1's but for DIR" \
    sh -c 'sed "s|/n$3/|/j1/|" "$1" | cmp -s - "$2"' - "$tmp/n$n.out" "$tmp/j1.out" "$n"
  expect "mpirun -n $n: the failed runs reported once each, as with -j" \
    sh -c 'grep "failed:" "$1" | cmp -s - "$2"' - "$tmp/n$n.err" "$tmp/j1.err"
done
# with the loops of a run that passed through the transport: 3 processes
# hold runs 2 and 5 on rank 1
expect "a loop computed by rank 1 arrives whole" cmp -s "$tmp/j1/loop_2.csv" "$tmp/n3/loop_2.csv"

# a mistake of the command line, the same on every process: said once
mpi -n 3 "$damper" sweep "$mono" --bogus >"$tmp/u.out" 2>"$tmp/u.err"
expect "mpirun: a usage error exits non-zero" [ $? -ne 0 ]
expect "... and is said once (not by each of 3 processes)" \
  [ "$(grep -c "unexpected argument '--bogus'" "$tmp/u.err")" -eq 1 ]

# process 2 alone cannot read the model (its working directory lacks it)
(cd "$src" && mpi -n 3 sh -c \
  'if [ "$OMPI_COMM_WORLD_RANK" = 2 ]; then cd /; fi
   exec "$0" sweep models/monotube.yaml --velocities "50 mm/s" -o "$1"' \
  "$damper" "$tmp/alone" >"$tmp/a.out" 2>"$tmp/a.err")
expect "one process failing alone: exits non-zero" [ $? -ne 0 ]
expect "... its message, marked with its rank" \
  grep -q '^\[process 2 of 3\] damper: models/monotube.yaml: cannot open: No such file or directory$' "$tmp/a.err"
expect "... rank 0 says the runs did not start" \
  grep -q '^damper sweep: process 2 of 3 (mpirun) stopped before the runs (its message is marked \[process 2 of 3\]); nothing written$' "$tmp/a.err"
expect "... and nothing is written" [ ! -e "$tmp/alone/sweep.csv" ]

# a command that does not share its work
mpi -n 2 "$damper" run "$mono" -q -o "$tmp/run.csv" >/dev/null 2>"$tmp/r.err"
expect "mpirun damper run: refused" [ $? -ne 0 ]
expect "... once, saying why" \
  [ "$(grep -c '^damper run: started by mpirun as one of 2 processes, each would do the same work: run it without mpirun (damper sweep and damper fit share their simulations among processes)$' "$tmp/r.err")" -eq 1 ]
expect "... and writes nothing" [ ! -e "$tmp/run.csv" ]

# a fit (its batches of simulations shared): the laminar orifice of
# tests/analysis on noisy data, as tests/cli/test_determinism.sh fits it
mkdir -p "$tmp/fit"
cp "$src/tests/analysis/laminar_fit.yaml" "$tmp/fit/m.yaml"
awk 'BEGIN { srand(11); pi = 3.141592653589793; k = 128 * 0.02 / (pi * 1e-12)
  print "time,Q [l/min],dp [bar]"
  for (i = 0; i <= 1000; i++) {
    t = i / 1000; q = 2e-6 * sin(2 * pi * 3 * t) + 1e-6
    u = rand(); v = rand(); n = sqrt(-2 * log(1 - u)) * cos(2 * pi * v)
    printf "%.3f,%.10g,%.10g\n", t, q * 60000, (k * 0.031 * q + 2e4 * n + 5e3) / 1e5 } }' >"$tmp/fit/data.csv"
(cd "$tmp/fit" && "$damper" fit m.yaml --data data.csv -j 1 -o j1 >j1.out 2>&1)
expect "fit -j 1 exits 0" [ $? -eq 0 ] || cat "$tmp/fit/j1.out"
# the data's viscosity is 0.031 Pa s
expect "fit -j 1: tube.mu fitted near 0.031 Pa s" \
  grep -q '"params": {"tube.mu": 0\.03[01]' "$tmp/fit/j1/fit.json"
for n in 2 3; do
  (cd "$tmp/fit" && mpi -n $n "$damper" fit m.yaml --data data.csv -j 1 -o n$n >n$n.out 2>&1)
  expect "mpirun -n $n damper fit exits 0" [ $? -eq 0 ] || cat "$tmp/fit/n$n.out"
  expect "mpirun -n $n and -j 1: the same fit, byte for byte" \
    diff -r "$tmp/fit/j1" "$tmp/fit/n$n"
  expect "mpirun -n $n: the same report on stdout but for DIR" \
    sh -c 'sed "s|n$3/|j1/|g" "$1" | cmp -s - "$2"' - "$tmp/fit/n$n.out" "$tmp/fit/j1.out" "$n"
done

# the fit's process 2 alone cannot read the data
(cd "$tmp/fit" && mpi -n 3 sh -c \
  'if [ "$OMPI_COMM_WORLD_RANK" = 2 ]; then cd /; fi
   exec "$0" fit m.yaml --data data.csv -q -o alone' "$damper" >a.out 2>a.err)
expect "a fit's process failing alone: exits non-zero" [ $? -ne 0 ]
expect "... its message, marked" \
  grep -q '^\[process 2 of 3\] damper: m.yaml: cannot open: No such file or directory$' "$tmp/fit/a.err"
expect "... rank 0 says why nothing was fitted, and no other process speaks" \
  sh -c '[ "$(grep "damper" "$1" | sort)" = "$(printf "%s\n" "[process 2 of 3] damper: m.yaml: cannot open: No such file or directory" "damper: process 2 of 3 (mpirun) stopped before the fit (its message is marked [process 2 of 3]); nothing fitted" | sort)" ]' - "$tmp/fit/a.err"
expect "... and writes nothing" [ ! -e "$tmp/fit/alone/fit.json" ]

expect "--version names the MPI" sh -c '"$1" --version | grep -q "^processes: Open MPI v[0-9]"' - "$damper"
expect_summary
