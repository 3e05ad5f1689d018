#!/bin/sh
# Limits that limit (issue 11, item 11): each bound is checked while the
# input is read, before the memory or the time is spent, and the message
# names the bound. Generated inputs: a data file of 20000 columns (was a
# minute of a quadratic duplicate check), 4000001 rows (was accepted), a
# run whose output would be 8e7 values (was written), a model of 2000001
# YAML nodes and one of 150000 components (were refused only after the
# whole parse; 50000 composite stages took 132 s, a linear search per
# connection).
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
cd "$tmp" || exit 1
cp "$src/tests/analysis/laminar_fit.yaml" m.yaml

# refused NAME CODE MESSAGE CMD...: exit CODE, MESSAGE as the first line
refused() {
  d=$1 code=$2 msg=$3
  shift 3
  "$@" >out 2>err
  rc=$?
  expect "$d: exit $code" [ $rc -eq "$code" ] || echo "exit $rc"
  expect "$d: message" [ "$(head -n 1 err)" = "$msg" ] || head -n 1 err
}

awk 'BEGIN { printf "time,Q,dp"; for (i = 3; i < 20000; i++) printf ",c%d", i; print "" }' >wide.csv
refused "20000 columns" 2 "damper: wide.csv:1: 20000 columns, at most 1024 are allowed" \
  "$damper" fit m.yaml --data wide.csv -o fit
# 1024 columns are read; the duplicate check is O(n log n) and names the
# pair a left-to-right scan meets first
awk 'BEGIN { printf "time,Q,dp"; for (i = 3; i < 1022; i++) printf ",c%d", i; print ",c1021,c5"
  for (r = 0; r < 20; r++) { printf "%d", r; for (i = 1; i < 1024; i++) printf ",0"; print "" } }' >dup.csv
refused "1024 columns, two duplicates" 2 "damper: dup.csv: duplicate column name 'c1021' (columns 1022 and 1023)" \
  "$damper" fit m.yaml --data dup.csv -o fit
awk 'BEGIN { print "time,Q,dp"; for (i = 0; i <= 4000000; i++) print i ",0,0" }' >long.csv
refused "4000001 rows" 2 "damper: long.csv:4000002: more than 4000000 data rows, the most a file may have" \
  "$damper" fit m.yaml --data long.csv -o fit

# output: samples x columns bounded before the run, no file written
sed 's/dt_out: 1 ns/dt_out: 50 ns/' "$src/tests/bad/too_many_samples.yaml" >out.yaml
refused "8e7 output values" 2 "damper: out.yaml: solver: 20000002 output samples x 4 columns (time and 3 outputs) = 8e+07 values, more than the 5e+07 a run may write (about 850 MB of CSV); raise solver.dt_out, shorten t_end or list fewer outputs" \
  "$damper" run out.yaml -o out.csv
expect "8e7 output values: no file" [ ! -e out.csv ]
refused "8e7 output values, check" 2 "damper: out.yaml: solver: 20000002 output samples x 4 columns (time and 3 outputs) = 8e+07 values, more than the 5e+07 a run may write (about 850 MB of CSV); raise solver.dt_out, shorten t_end or list fewer outputs" \
  "$damper" check out.yaml

# YAML: nodes and entries counted while the text is read
awk 'BEGIN { print "name: n"; print "components:"
  for (i = 0; i < 90000; i++) printf "  c%d: {type: orifice, A: 1 mm^2, B: 1, C: 2, D: 3, E: 4, F: 5, G: 6, H: 7, I: 8, J: 9, K: 10}\n", i }' >nodes.yaml
refused "2000001 YAML nodes" 2 "damper: nodes.yaml:76925:89: more than 2000000 YAML nodes (values, lists and mappings): at most 2000000 are allowed in a model" \
  "$damper" check nodes.yaml
awk 'BEGIN { print "name: chain"; print "components:"
  for (i = 0; i < 50000; i++) printf "  o%d: {type: orifice, A: 1 mm^2}\n  c%d: {type: chamber, V: 1 l}\n  r%d: {type: orifice, A: 2 mm^2}\n", i, i, i
  print "connections:"; for (i = 0; i < 50000; i++) printf "  n%d: [o%d.b, c%d.a, r%d.a]\n", i, i, i, i }' >chain.yaml
refused "50000 chain stages (150000 components)" 2 "damper: chain.yaml:3:3: 'components' has more than 100000 entries: at most 100000 are allowed" \
  "$damper" check chain.yaml
# composites: the components they expand to counted while expanding
awk 'BEGIN { print "name: cchain"; print "composites:"; print "  stage:"; print "    ports: {a: a, b: b}"
  print "    components:"; print "      o: {type: orifice, A: 1 mm^2}"; print "      c: {type: chamber, V: 1 l}"
  print "      r: {type: orifice, A: 2 mm^2}"; print "    connections:"; print "      a: [o.a]"
  print "      m: [o.b, c.a, r.a]"; print "      b: [r.b]"; print "components:"
  for (i = 0; i < 50000; i++) printf "  s%d: {type: stage}\n", i
  print "connections:"; for (i = 0; i < 49999; i++) printf "  n%d: [s%d.b, s%d.a]\n", i, i, i + 1 }' >cchain.yaml
refused "50000 composite stages (150000 components)" 2 "damper: cchain.yaml:7:7: composites expand to more than 100000 components: at most 100000 are allowed" \
  "$damper" check cchain.yaml
awk 'BEGIN { printf "name: list\ncomponents: {c: {type: fixed}}\nx: ["; for (i = 0; i < 100000; i++) printf "1,"; print "1]" }' >list.yaml
refused "a list of 100001 entries" 2 "damper: list.yaml:3:4: 'x' has more than 100000 entries: at most 100000 are allowed" \
  "$damper" check list.yaml
expect_summary
