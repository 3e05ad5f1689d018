#!/bin/sh
# The command table: every command that answers `damper CMD --help` is in
# `damper --help`, and `damper --version` gives the project's version.
#   test_main.sh DAMPER ROOT
set -u
damper=$1 root=$2
. "$root/tests/lib/expect.sh"
help=$("$damper" --help)
expect "--help exits 0" [ $? -eq 0 ]
for c in run check list sweep bench regress stack fit diagnose fmu; do
  "$damper" "$c" --help >/dev/null 2>&1
  expect "'$c --help' exits 0" [ $? -eq 0 ]
  expect "--help lists '$c'" sh -c 'printf "%s\n" "$1" | grep -q "^  $2 "' - "$help" "$c"
done
v=$(sed -n 's/^project(damperlab VERSION \([0-9.]*\) .*/\1/p' "$root/CMakeLists.txt")
out=$("$damper" --version)
expect "--version exits 0" [ $? -eq 0 ]
expect "--version names $v, SUNDIALS and the plugin ABI ($out)" \
  sh -c 'printf "%s\n" "$1" | grep -Eq "^damper $2 \(SUNDIALS [0-9.]+, IDA with KLU; plugin ABI [0-9]+\)$"' - "$out" "$v"
"$damper" nope >/dev/null 2>err.txt
expect "an unknown command exits 1" [ $? -eq 1 ]
expect "and names it" grep -q "^damper: unknown command 'nope'" err.txt
rm -f err.txt
expect_summary
