#!/bin/sh
# Installs the Debian packages damperlab builds with, if any are missing
# (Open MPI for `mpirun -n N damper sweep`: the build goes on without it,
# docs/scaling.md); with the argument "test", also those the test suite
# uses (headless Chromium, to load the HTML reports as a person would;
# Python 3 with numpy and scipy for the independent data generator,
# tests/diagnose/indep; Dask for the Python module's distributed study); with
# "valgrind", valgrind (make valgrind); with "fuzz", clang and llvm
# (libFuzzer, and llvm-cov for scripts/fuzz-coverage.sh; make fuzz).
set -eu
pkgs="build-essential cmake pkg-config libsundials-dev libsuitesparse-dev libyaml-dev libgsl-dev libmatio-dev libzip-dev libopenmpi-dev openmpi-bin"
if [ "${1:-}" = "test" ]; then
  pkgs="$pkgs chromium python3-numpy python3-scipy python3-pytest python3-dask python3-distributed"
fi
if [ "${1:-}" = "valgrind" ]; then
  pkgs="$pkgs valgrind"
fi
if [ "${1:-}" = "fuzz" ]; then
  pkgs="$pkgs clang llvm"
fi
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "damperlab needs these Debian packages:$missing" >&2
  echo "install them with: sudo apt-get install$missing" >&2
  exit 1
fi
echo "installing:$missing"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
# shellcheck disable=SC2086
apt-get install -y -q --no-install-recommends $missing
