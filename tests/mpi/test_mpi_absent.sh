#!/bin/sh
# A damper built without MPI, started by mpirun (as its environment says):
# sweep is refused with the message naming what to install, by the first
# process only, and writes nothing; without a launcher it runs as always.
#   test_mpi_absent.sh DAMPER SOURCE_DIR
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
mono=$src/models/monotube.yaml
msg="damper sweep: started by a launcher (mpirun) as one of 2 processes, but this damper was built without MPI: install Open MPI (Debian: libopenmpi-dev openmpi-bin) and build again, or run one process with -j N threads"
OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 "$damper" sweep "$mono" \
  --velocities "50 mm/s" -o "$tmp/r0" >/dev/null 2>"$tmp/r0.err"
expect "rank 0 of 2: exit code 1" [ $? -eq 1 ]
expect "... the message" [ "$(cat "$tmp/r0.err")" = "$msg" ] || cat "$tmp/r0.err"
expect "... nothing written" [ ! -e "$tmp/r0" ]
OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=1 "$damper" sweep "$mono" \
  --velocities "50 mm/s" -o "$tmp/r1" >/dev/null 2>"$tmp/r1.err"
expect "rank 1 of 2: exit code 1, silent" [ $? -eq 1 -a ! -s "$tmp/r1.err" ]
PMI_SIZE=3 PMI_RANK=0 "$damper" sweep "$mono" --velocities "50 mm/s" \
  -o "$tmp/p" >/dev/null 2>"$tmp/p.err"
expect "a PMI launcher (srun, MPICH) too" grep -q "one of 3 processes" "$tmp/p.err"
"$damper" sweep "$mono" --velocities "50 mm/s" -o "$tmp/plain" >/dev/null 2>&1
expect "without a launcher: runs" [ -s "$tmp/plain/sweep.csv" ]
expect "--version says so" sh -c '"$1" --version | grep -qx "processes: built without MPI (mpirun -n N damper sweep)"' - "$damper"
expect_summary
