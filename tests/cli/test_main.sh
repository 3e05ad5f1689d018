#!/bin/sh
# The command table: every command that answers `damper CMD --help` is in
# `damper --help`, and `damper --version` gives the project's version.
#   test_main.sh DAMPER ROOT
set -u
damper=$1 root=$2
. "$root/tests/lib/expect.sh"
help=$("$damper" --help)
expect "--help exits 0" [ $? -eq 0 ]
for c in run check list sweep bench frf regress stack fit diagnose fmu; do
  "$damper" "$c" --help >/dev/null 2>&1
  expect "'$c --help' exits 0" [ $? -eq 0 ]
  expect "--help lists '$c'" sh -c 'printf "%s\n" "$1" | grep -q "^  $2 "' - "$help" "$c"
done
v=$(sed -n 's/^project(damperlab VERSION \([0-9.]*\) .*/\1/p' "$root/CMakeLists.txt")
out=$("$damper" --version)
expect "--version exits 0" [ $? -eq 0 ]
expect "--version names $v, SUNDIALS, KLU and the plugin ABI ($out)" \
  sh -c 'printf "%s\n" "$1" | grep -Eq "^damper $2 \(SUNDIALS [0-9]+\.[0-9]+\.[0-9]+, IDA with KLU [0-9]+\.[0-9]+\.[0-9]+ of SuiteSparse [0-9]+\.[0-9]+\.[0-9]+; plugin ABI [0-9]+\.[0-9]+\)$"' - "$out" "$v"
# the ABI printed is the one in dm_component.h
abi=$(sed -n 's/^#define DM_ABI_MAJOR \([0-9]*\)$/\1/p' "$root/core/dm_component.h").$(sed -n 's/^#define DM_ABI_MINOR \([0-9]*\)$/\1/p' "$root/core/dm_component.h")
expect "--version's ABI is dm_component.h's $abi" \
  sh -c 'printf "%s\n" "$1" | grep -q "; plugin ABI $2)$"' - "$out" "$abi"
"$damper" nope >/dev/null 2>err.txt
expect "an unknown command exits 1" [ $? -eq 1 ]
expect "and names it" grep -q "^damper: unknown command 'nope'" err.txt
rm -f err.txt
# the man page names every command of the table the usage is written from
for c in $("$damper" --help | awk '/^commands:/ { on = 1; next } on && /^$/ { exit } on && /^  [a-z]/ { print $1 }'); do
  expect "docs/damper.1 has the command $c" grep -q "^\.B $c\b" "$root/docs/damper.1"
done
# the bash completion offers the commands of the table, and every command
# whose --help has -j/--jobs takes it in the man page and the completion
cmds=$("$damper" --help | awk '/^commands:/ { on = 1; next } on && /^$/ { exit } on && /^  [a-z]/ { print $1 }' | tr '\n' ' ')
comp=$root/scripts/damper.bash-completion
expect "the completion's commands are the table's ($cmds)" [ "$(sed -n 's/^ *local cmds="\(.*\)"$/\1/p' "$comp") " = "$cmds" ]
for c in $cmds; do
  if "$damper" "$c" --help | grep -q -- "--jobs N"; then
    expect "$c: the man page has -j N|--jobs N" grep -q "^\.B $c .*\[\\\\-j \\\\fIN\\\\fR|\\\\-\\\\-jobs \\\\fIN\\\\fR\]" "$root/docs/damper.1"
    expect "$c: the completion has -j and --jobs" sh -c 'grep -E "^ *([a-z]+ \| )*$1\)|^ *$1( \| [a-z]+)*\)" "$2" | grep -q -- " -j --jobs "' - "$c" "$comp"
    expect "$c: docs/cli.md's synopsis has -j N|--jobs N" grep -q "^damper $c .*\[-j N|--jobs N\]" "$root/docs/cli.md"
  fi
done
expect_summary
