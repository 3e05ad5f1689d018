#!/bin/sh
# The input bounds that need big files, generated here rather than kept in
# the tree: a model with more components than DM_MODEL_MAX_COMPONENTS
# (100000), one with more nodes, a file over the 16 MiB limit (sparse), and
# files that are not regular files. Each must fail at once with its message
# and exit 2 (6 for a file that cannot be read as one).
set -u
damper=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
cd "$tmp" || exit 1

awk 'BEGIN { print "name: many"; print "components:";
  for (i = 0; i <= 100000; i++) printf "  c%d: {type: fixed}\n", i }' >many.yaml
"$damper" check many.yaml >/dev/null 2>err
expect "100001 components exit 2" [ $? -eq 2 ]
expect "100001 components: message" [ "$(head -n 1 err)" = "damper: many.yaml:3:3: 'components' has more than 100000 entries: at most 100000 are allowed" ] ||
  head -n 1 err
awk 'BEGIN { print "name: nodes"; print "components: {c: {type: fixed}}";
  print "connections:";
  for (i = 0; i <= 100000; i++) printf "  n%d: [c.a]\n", i }' >nodes.yaml
"$damper" check nodes.yaml >/dev/null 2>err
expect "100001 nodes exit 2" [ $? -eq 2 ]
expect "100001 nodes: message" [ "$(head -n 1 err)" = "damper: nodes.yaml:4:3: 'connections' has more than 100000 entries: at most 100000 are allowed" ] ||
  head -n 1 err
# exactly at the limit is accepted as far as the count goes (then fails on
# what the components are: 100000 fixed points are unconnected)
awk 'BEGIN { print "name: many"; print "components:";
  for (i = 1; i <= 100000; i++) printf "  c%d: {type: fixed}\n", i }' >limit.yaml
"$damper" check limit.yaml >/dev/null 2>err
expect "100000 components: past the count" [ -z "$(grep 'at most' err)" ]

printf 'name: big\n' >big.yaml
truncate -s 17M big.yaml
"$damper" check big.yaml >/dev/null 2>err
expect "a 17 MiB file exits 2" [ $? -eq 2 ]
expect "a 17 MiB file: message" [ "$(head -n 1 err)" = "damper: big.yaml: larger than 16 MiB" ] ||
  head -n 1 err
# not regular files: refused before reading (exit 6, a file error)
"$damper" check /dev/zero >/dev/null 2>err
expect "/dev/zero exits 6" [ $? -eq 6 ]
expect "/dev/zero: message" [ "$(head -n 1 err)" = "damper: /dev/zero: not a regular file" ]
"$damper" check "$tmp" >/dev/null 2>err
expect "a directory exits 6" [ $? -eq 6 ]
expect "a directory: message" [ "$(head -n 1 err)" = "damper: $tmp: not a regular file" ]
expect_summary
