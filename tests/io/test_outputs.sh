#!/bin/sh
# What `-o` may replace (issue 11, items 2 and 12): never an input (the model,
# its `extends:` base, its CSV input, a data file, the fitted model being
# refitted into its own directory), never a file that is not a regular file
# (a device, a FIFO, a link to one); '-' is standard output for `run`; a bad
# -o ("", "/", "DIR/", a missing directory) is refused before the
# integration; new files get 0666 minus the umask, a replaced file keeps its
# mode; a link to a regular file is written through.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'chmod -R u+w "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
cd "$tmp" || exit 1
cp "$src/tests/models/csv_input.yaml" "$src/tests/models/flow_ramp.csv" .
printf 'extends: csv_input.yaml\nsolver: {t_end: 0.1 s}\n' >ext.yaml
sum() { cksum "$@" | awk '{ print $1 $2 }'; }
before=$(sum csv_input.yaml flow_ramp.csv ext.yaml)

# inputs
"$damper" run csv_input.yaml -q -o csv_input.yaml 2>err
expect "-o the model: exit 6" [ $? -eq 6 ]
expect "-o the model: message" \
  [ "$(cat err)" = "damper: csv_input.yaml: is one of the inputs; refusing to overwrite it" ]
"$damper" run csv_input.yaml -q -o flow_ramp.csv 2>err
expect "-o the CSV input: exit 6" [ $? -eq 6 ]
expect "-o the CSV input: message" \
  [ "$(cat err)" = "damper: flow_ramp.csv: is one of the inputs; refusing to overwrite it" ]
"$damper" run ext.yaml -q -o ./csv_input.yaml 2>err
expect "-o the extends base (another spelling): exit 6" [ $? -eq 6 ]
ln csv_input.yaml hardlink.yaml
"$damper" run csv_input.yaml -q -o hardlink.yaml 2>err
expect "-o a hard link to the model: exit 6" [ $? -eq 6 ]
expect "inputs unchanged" [ "$(sum csv_input.yaml flow_ramp.csv ext.yaml)" = "$before" ]

# files that are not regular files
if [ -c /dev/null ]; then
  "$damper" run csv_input.yaml -q -o /dev/null 2>err
  expect "-o /dev/null: exit 6" [ $? -eq 6 ]
  expect "-o /dev/null: message" \
    [ "$(cat err)" = "damper: /dev/null: not a regular file; refusing to replace it (standard output is '-' where a command allows it)" ]
  expect "/dev/null is still a device" [ -c /dev/null ]
  ln -s /dev/null null.csv
  "$damper" run csv_input.yaml -q -o null.csv 2>err
  expect "-o a link to /dev/null: exit 6" [ $? -eq 6 ]
  expect "the link is still a link" [ -L null.csv ]
fi
mkfifo pipe.csv
timeout 10 "$damper" run csv_input.yaml -q -o pipe.csv 2>err
expect "-o a FIFO: exit 6 (no hang)" [ $? -eq 6 ]
expect "-o a FIFO: still a FIFO" [ -p pipe.csv ]

# a link to a regular file: written through, the link stays
echo old >target.csv
ln -s target.csv link.csv
"$damper" run csv_input.yaml -q -o link.csv
expect "-o a link to a file: exit 0" [ $? -eq 0 ]
expect "the link is still a link" [ -L link.csv ]
expect "its target holds the result" [ "$(head -n 1 target.csv)" = "time [s],pump.Q [m^3/s],ch.p [Pa]" ]

# bad -o, refused before the integration (the message, no summary)
mkdir d
for o in "" / d/ d "missing/out.csv"; do
  "$damper" run csv_input.yaml -o "$o" >out 2>err
  rc=$?
  expect "-o '$o': exit 6" [ "$rc" -eq 6 ]
  expect "-o '$o': nothing integrated" [ ! -s out ]
done
"$damper" run csv_input.yaml -o "" 2>err
expect "-o '': message" [ "$(cat err)" = "damper: output path is empty" ]
"$damper" run csv_input.yaml -o d/ 2>err
expect "-o d/: message" [ "$(cat err)" = "damper: d/: is a directory, not an output file" ]
"$damper" run csv_input.yaml -o missing/out.csv 2>err
expect "-o missing/out.csv: message" \
  [ "$(cat err)" = "damper: missing/out.csv: cannot write into missing: No such file or directory" ]

# -o - is standard output, the summary goes to stderr, no file named '-'
"$damper" run csv_input.yaml -q -o file.csv
"$damper" run csv_input.yaml -o - >stdout.csv 2>summary
expect "-o -: exit 0" [ $? -eq 0 ]
expect "-o -: the same CSV as a file" cmp -s stdout.csv file.csv
expect "-o -: no file named '-'" [ ! -e ./- ]
expect "-o -: the summary on stderr" grep -q "^wrote 101 rows x 3 columns to standard output$" summary

# the umask (new files), the mode of a replaced file
rm -f file.csv
(umask 027 && "$damper" run csv_input.yaml -q -o file.csv)
expect "umask 027: mode 640" [ "$(stat -c %a file.csv)" = 640 ]
chmod 604 file.csv
"$damper" run csv_input.yaml -q -o file.csv
expect "a replaced file keeps its mode" [ "$(stat -c %a file.csv)" = 604 ]
expect "no temporary file left" [ -z "$(ls -a | grep '\.tmp\.')" ]

# fit: refitting DIR/fitted.yaml into DIR is refused before the fit
model=$src/examples/diagnose/bench.yaml
data=$src/tests/io/bench_small.csv
"$damper" fit "$model" --data "$data" -o fd -q --max-iter 1
expect "fit: exit 0" [ $? -eq 0 ]
fitted=$(sum fd/fitted.yaml)
"$damper" fit fd/fitted.yaml --data "$data" -o fd -q --max-iter 1 2>err
expect "refit into its own directory: exit 6" [ $? -eq 6 ]
expect "refit into its own directory: message" \
  [ "$(cat err)" = "damper: fd/fitted.yaml: is one of the inputs; refusing to overwrite it" ]
expect "refit into its own directory: fitted.yaml unchanged" [ "$(sum fd/fitted.yaml)" = "$fitted" ]
cp "$data" fd/fit.json
"$damper" fit "$model" --data fd/fit.json -o fd -q --max-iter 1 2>err
expect "fit: a data file as fit.json: exit 6" [ $? -eq 6 ]
"$damper" fit "$model" --data "$data" -o - -q 2>err
expect "fit -o -: exit 1" [ $? -eq 1 ]
expect "fit -o -: message" \
  [ "$(cat err)" = "damper: -o -: the command writes a directory of files, which standard output cannot hold" ]

# diagnose and sweep: an input among the set's files is refused before the work
mkdir dg
cp "$data" dg/report.html
"$damper" diagnose "$model" --data dg/report.html -o dg -q --max-iter 1 2>err
expect "diagnose: a data file as DIR/report.html: exit 6" [ $? -eq 6 ]
expect "diagnose: message" \
  [ "$(cat err)" = "damper: dg/report.html: is one of the inputs (dg/report.html); refusing to overwrite it (choose another -o directory)" ]
mkdir sw
cp "$src/models/monotube.yaml" sw/loop_1.csv
"$damper" sweep sw/loop_1.csv -o sw --velocities 0.1 --cycles 2 2>err >/dev/null
expect "sweep: the model as DIR/loop_1.csv: exit 6" [ $? -eq 6 ]
expect "sweep: the model unchanged" cmp -s sw/loop_1.csv "$src/models/monotube.yaml"
"$damper" sweep "$src/models/monotube.yaml" -o - --velocities 0.1 --cycles 2 2>err >/dev/null
expect "sweep -o -: exit 1" [ $? -eq 1 ]

# regress --junit: checked before the models run
mkdir suite
cp csv_input.yaml flow_ramp.csv suite/
"$damper" regress suite --junit "" >out 2>err
expect "regress --junit '': exit 6" [ $? -eq 6 ]
expect "regress --junit '': message" [ "$(cat err)" = "damper: --junit: output path is empty" ]
expect "regress --junit '': no model ran" [ ! -s out ]
"$damper" regress suite --junit suite/csv_input.yaml >out 2>err
expect "regress --junit a model of the suite: exit 6" [ $? -eq 6 ] || cat err
expect "regress --junit a model of the suite: message" \
  [ "$(cat err)" = "damper: --junit: suite/csv_input.yaml: is one of the inputs; refusing to overwrite it" ]
expect "regress --junit a model of the suite: the model unchanged" cmp -s suite/csv_input.yaml csv_input.yaml
expect_summary
