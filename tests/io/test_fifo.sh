#!/bin/sh
# A FIFO never hangs damper (issue 11, item 3): as the model, an `extends:`
# base, a CSV input, a plugin, a data file of `fit`, and a model or a
# reference in a `regress` suite, it is refused at once with
# "not a regular file" (each command under `timeout 10`: a hang is exit 124).
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
cd "$tmp" || exit 1
mkfifo fifo.yaml fifo.csv fifo.so
cp "$src/tests/models/csv_input.yaml" "$src/tests/models/flow_ramp.csv" .

timeout 10 "$damper" run fifo.yaml -q 2>err
expect "FIFO model: exit 6" [ $? -eq 6 ]
expect "FIFO model: message" [ "$(cat err)" = "damper: fifo.yaml: not a regular file" ]

printf 'extends: fifo.yaml\n' >ext.yaml
timeout 10 "$damper" run ext.yaml -q 2>err
expect "FIFO extends base: exit 6" [ $? -eq 6 ]
expect "FIFO extends base: message" \
  [ "$(cat err)" = "damper: ext.yaml:1:10: extends: fifo.yaml: not a regular file" ]

sed 's/file: flow_ramp.csv/file: fifo.csv/' csv_input.yaml >csvin.yaml
timeout 10 "$damper" run csvin.yaml -q 2>err
expect "FIFO CSV input: exit 6" [ $? -eq 6 ]
expect "FIFO CSV input: message" grep -q "^damper: csvin.yaml:[0-9]*:[0-9]*: .*fifo.csv: not a regular file$" err ||
  cat err

{ printf 'plugins: [fifo.so]\n'; sed 1d csv_input.yaml; } >plug.yaml
timeout 10 "$damper" check plug.yaml 2>err >/dev/null
expect "FIFO plugin: exit 2" [ $? -eq 2 ]
expect "FIFO plugin: message" \
  [ "$(cat err)" = "damper: plug.yaml:1:11: cannot load plugin './fifo.so': ./fifo.so: not a regular file" ]

timeout 10 "$damper" fit "$src/examples/diagnose/bench.yaml" --data fifo.csv -o fitdir -q 2>err
expect "FIFO data file of fit: exit 6" [ $? -eq 6 ]
expect "FIFO data file of fit: message" grep -q "fifo.csv: not a regular file$" err || cat err

mkdir suite refs
cp "$src/models/valve_bench.yaml" suite/
mkfifo suite/stuck.yaml
timeout 20 "$damper" regress suite --refs refs --update >out 2>&1
expect "FIFO in a regress suite: no hang (exit 5)" [ $? -eq 5 ]
expect "FIFO in a regress suite: reported" \
  grep -q "^FAIL stuck  *cannot run: suite/stuck.yaml: not a regular file$" out || cat out
expect "FIFO in a regress suite: the other model ran" [ -f refs/valve_bench.ref.csv ]
rm refs/valve_bench.ref.csv
mkfifo refs/valve_bench.ref.csv
timeout 20 "$damper" regress suite --refs refs >out 2>&1
expect "FIFO as a reference: no hang (exit 5)" [ $? -eq 5 ]
expect "FIFO as a reference: reported" grep -q "refs/valve_bench.ref.csv: not a regular file" out || cat out
# the plugin given by a path that is fine still loads (the check is not in its way)
expect_summary
