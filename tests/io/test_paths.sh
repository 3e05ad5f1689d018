#!/bin/sh
# Paths inside what damper reads and writes (issue 11, items 9, 10, 12):
# - `diagnose -o rel/dir` and `fit -o rel/dir` write `extends:` paths that
#   resolve from the file (the extended model runs from any directory);
# - a bare plugin name is relative to the model file, never the system's
#   library search (`libc.so.6` is not the system libc);
# - a CSV input pointed at a file that is not a table (as /etc/shadow)
#   does not get its first line quoted in the message.
set -u
damper=$1
src=$2
plugin=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
cd "$tmp" || exit 1
model=$src/examples/diagnose/bench.yaml

# item 9: diagnose into a relative, nested directory, a cause found
mkdir -p work/rel
cd work
"$damper" diagnose "$model" --data "$src/tests/io/friction_bench.csv" -o rel/out \
  -q -j 2 >/dev/null 2>err
expect "diagnose -o rel/out: exit 0" [ $? -eq 0 ] || cat err
expect "the cause is a candidate (extended.yaml extends it)" \
  grep -q '^extends: "candidates/disc_friction.yaml"$' rel/out/extended.yaml
cd "$tmp"
for f in extended.yaml baseline.yaml candidates/disc_friction.yaml; do
  "$damper" check "work/rel/out/$f" >out 2>&1
  expect "$f runs from another directory" grep -q "^check passed" out || cat out
done
(cd work/rel/out && "$damper" check extended.yaml >../../../out 2>&1)
expect "extended.yaml runs from its own directory" grep -q "^check passed" out || cat out
# fit of a model given by a relative path, into a relative directory
mkdir -p m/sub
cp "$model" m/bench.yaml
sed -i "s|^extends: .*|extends: $src/models/valve_bench.yaml|" m/bench.yaml
"$damper" fit m/bench.yaml --data "$src/tests/io/bench_small.csv" -o m/sub/fit \
  -q --max-iter 1 2>err
expect "fit -o m/sub/fit: exit 0" [ $? -eq 0 ] || cat err
(cd / && "$damper" check "$tmp/m/sub/fit/fitted.yaml" >"$tmp/out" 2>&1)
expect "fitted.yaml runs from /" grep -q "^check passed" out || cat out

# item 10: a bare plugin name is beside the model
mkdir p
cat >p/m.yaml <<YAML
plugins: [libc.so.6]
components:
  ch: {type: chamber, V: 1 l, K: 1 GPa, p0: 1 bar}
  src: {type: flow_source, Q: 0}
connections:
  n: [ch.a, src.a]
solver: {t_end: 1 ms, dt_out: 1 ms}
YAML
(cd p && "$damper" check m.yaml >/dev/null 2>../err)
expect "plugins: [libc.so.6]: exit 2 (not the system libc)" [ $? -eq 2 ]
expect "plugins: [libc.so.6]: message" \
  [ "$(cat err)" = "damper: m.yaml:1:11: cannot load plugin './libc.so.6': ./libc.so.6: cannot open: No such file or directory" ]
cp "$plugin" p/conductance.so
cat >p/g.yaml <<YAML
plugins: [conductance.so]
components:
  ch:  {type: chamber, V: 0.1 l, K: 1 GPa, p0: 11 bar}
  val: {type: plugin_conductance, G: 1e-13 m^3/s/Pa}
  tank: {type: pressure_source, p: 1 bar}
connections:
  up: [ch.a, val.a]
  dn: [val.b, tank.a]
solver: {t_end: 0.1 s, dt_out: 0.1 s}
YAML
"$damper" check p/g.yaml >out 2>&1
expect "a bare plugin name beside the model loads from elsewhere" grep -q "^check passed" out || cat out
(cd p && "$damper" check g.yaml >../out 2>&1)
expect "... and from the model's directory" grep -q "^check passed" out || cat out

# item 12: no quoting of a file that is not a table
printf 'root:$6$secretsalt$secrethash:19000:0:99999:7:::\nbin:*:19000::::::\n' >shadow
cat >s.yaml <<YAML
components:
  ch: {type: chamber, V: 1 l, K: 1 GPa, p0: 1 bar}
  pump: {type: flow_source, Q: {type: csv, file: shadow, column: flow}}
connections:
  n: [ch.a, pump.a]
solver: {t_end: 1 s, dt_out: 0.1 s}
YAML
"$damper" run s.yaml -q -o s.csv 2>err
expect "CSV input at a non-table: exit 2" [ $? -eq 2 ]
expect "... the message" \
  [ "$(cat err)" = "damper: s.yaml:3:50: parameter 'Q' of 'pump' (flow_source): shadow:2: column 1: the field is not a number" ]
expect "... no line of the file in it" [ -z "$(grep -e secret -e root -e 'bin:' err)" ]
printf 'time,x\n0,1\n1,2\n' >table.csv
sed 's/file: shadow/file: table.csv/' s.yaml >t.yaml
"$damper" run t.yaml -q -o t.csv 2>err
expect "a real table still names its columns" \
  [ "$(cat err)" = "damper: t.yaml:3:69: parameter 'Q' of 'pump' (flow_source): table.csv: no column 'flow'; columns are: time, x" ]
expect_summary
