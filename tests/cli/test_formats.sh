#!/bin/sh
# Results in the formats simulation users read (issue 12, item 6): CSV
# headers with units, `-o OUT.mat` (MATLAB, read back with scipy.io.loadmat
# and compared with the CSV of the same run, double for double), an
# unknown extension refused, and everything that reads damperlab's own CSVs
# (regress references, {type: csv} inputs) taking both the headers with
# units and the old ones without.
#
# usage: test_formats.sh DAMPER SRC PYTHON
set -u
damper=$1
src=$2
py=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
cd "$tmp" || exit 1
check=$src/tests/cli/mat_check.py
version=$("$damper" --version | sed -n 's/^damper \([^ ]*\) .*/\1/p')
cp "$src/models/default.yaml" .

# CSV: every column with its unit, time in s
"$damper" run default.yaml -q -o d.csv
expect "CSV: exit 0" [ $? -eq 0 ]
expect "CSV: header with units" [ "$(head -n 1 d.csv)" = "time [s],chamber.p [Pa],orifice.Q [m^3/s],orifice.dp [Pa],pump.Q [m^3/s],tank.Q [m^3/s]" ]
"$damper" run default.yaml -o - 2>/dev/null >stdout.csv
expect "CSV on standard output: the same bytes" cmp -s stdout.csv d.csv

# .mat: the same run, read by scipy, the same doubles
"$damper" run default.yaml -o d.mat >mat.out 2>mat.err
expect ".mat: exit 0" [ $? -eq 0 ] || cat mat.err
expect ".mat: summary" [ "$(tail -n 1 mat.out)" = "wrote 501 rows x 6 columns to d.mat" ]
expect ".mat: nothing on stderr" [ ! -s mat.err ]
expect ".mat: scipy reads it, the values are the CSV's" \
  "$py" "$check" d.mat d.csv default.yaml "$version"
expect ".mat: no temporary file" [ -z "$(ls -a | grep '\.tmp\.')" ]
"$py" -c "
import scipy.io
d = scipy.io.loadmat('d.mat', squeeze_me=True)
assert d['chamber_p'][0] == 5e6 and d['time'][-1] == 0.5, d
" 2>&1
expect ".mat: loadmat(squeeze_me=True): chamber_p, time" [ $? -eq 0 ]
"$damper" run default.yaml -q -o UPPER.MAT
expect ".MAT in capitals is MATLAB too" "$py" -c "import scipy.io; scipy.io.loadmat('UPPER.MAT')"

# byte for byte run after run, given the date (SOURCE_DATE_EPOCH)
SOURCE_DATE_EPOCH=0 "$damper" run default.yaml -q -o e1.mat
SOURCE_DATE_EPOCH=0 "$damper" run default.yaml -q -o e2.mat
expect ".mat: the same bytes run after run" cmp -s e1.mat e2.mat
expect ".mat: created from SOURCE_DATE_EPOCH" "$py" -c "
import scipy.io
m = scipy.io.loadmat('e1.mat', squeeze_me=True, simplify_cells=True)['damperlab']
assert m['created'] == '1970-01-01T00:00:00Z', m"

# an existing .mat keeps its mode; a link is written through
chmod 600 e1.mat
"$damper" run default.yaml -q -o e1.mat
expect ".mat replaced: mode kept" [ "$(stat -c %a e1.mat)" = 600 ]
if [ "$(id -u)" -ne 0 ]; then # root may write any file: nothing to test
  chmod 444 e1.mat
  "$damper" run default.yaml -q -o e1.mat 2>ro.err
  expect ".mat replacing a read-only file: exit 0" [ $? -eq 0 ] || cat ro.err
  expect ".mat replacing a read-only file: mode kept" [ "$(stat -c %a e1.mat)" = 444 ]
fi
ln -s e2.mat link.mat
"$damper" run default.yaml -q -o link.mat
expect ".mat through a link: the link stays" [ -L link.mat ]

# MATLAB names: '.' -> '_', an 'x' before a digit, 63 characters at most,
# unique (a suffix _2); a non-ASCII model file name as UTF-8
long=a123456789b123456789c123456789d123456789e123456789f123456789g1234
cat >"dämpfer.yaml" <<YAML
name: names
components:
  1st: {type: chamber, V: 1 l, p0: 1 bar}
  ${long}x: {type: chamber, V: 1 l, p0: 1 bar}
  ${long}y: {type: chamber, V: 1 l, p0: 1 bar}
  pump: {type: flow_source, Q: 1 l/min}
connections:
  n: [1st.a, ${long}x.a, ${long}y.a, pump.a]
outputs: [1st.p, ${long}x.p, ${long}y.p, n.p]
solver: {t_end: 10 ms}
YAML
"$damper" run "dämpfer.yaml" -q -o n.mat 2>n.err
expect "names: exit 0" [ $? -eq 0 ] || cat n.err
"$damper" run "dämpfer.yaml" -q -o n.csv
expect "names: the .mat against the CSV" "$py" "$check" n.mat n.csv "dämpfer.yaml" "$version"
expect "names: x1st_V, the long ones cut and _2" "$py" -c "
import scipy.io
v = list(scipy.io.loadmat('n.mat', squeeze_me=True)['variables'])
want = ['time', 'x1st_p', '$(echo "$long" | cut -c1-63)', '$(echo "$long" | cut -c1-61)_2', 'n_p']
assert v == want, (v, want)"

# an unknown extension: a usage error, exit 1, nothing written
formats="the formats are .csv (CSV text) and .mat (MATLAB), or '-' for CSV on standard output"
"$damper" run default.yaml -o out.txt >out 2>err
expect "-o out.txt: exit 1" [ $? -eq 1 ]
expect "-o out.txt: message" [ "$(cat err)" = "damper: -o out.txt: unknown output format '.txt'; $formats" ]
expect "-o out.txt: no summary" [ ! -s out ]
expect "-o out.txt: no file" [ ! -e out.txt ]
"$damper" run default.yaml -o results 2>err
expect "-o results: exit 1" [ $? -eq 1 ]
expect "-o results: message" [ "$(cat err)" = "damper: -o results: no extension to tell the output format; $formats" ]
expect "-o results: no file" [ ! -e results ]
echo keep >old.h5
"$damper" run default.yaml -q -o old.h5 2>err
expect "-o old.h5: exit 1" [ $? -eq 1 ]
expect "-o old.h5: the file is left alone" [ "$(cat old.h5)" = keep ]
expect "no temporary files" [ -z "$(ls -a | grep '\.tmp\.')" ]
expect "-h names the formats" sh -c "'$damper' run -h | grep -q 'its format by its extension: .csv or .mat'"

# a solver failure: the samples computed are in the .mat, marked partial
cat >fail.yaml <<'YAML'
components:
  ch: {type: chamber, V: 1 l, p0: 3 bar}
  tube: {type: laminar_restriction, d: 1 mm, L: 1 m}
  tank: {type: pressure_source}
connections:
  up: [ch.a, tube.a]
  down: [tube.b, tank.a]
solver: {t_end: 1 s, dt_out: 1 ms, max_steps: 1}
YAML
"$damper" run fail.yaml -q -o fail.mat 2>fm.err
expect "failure, .mat: exit 4" [ $? -eq 4 ]
expect "failure, .mat: the message says where the samples are" \
  grep -q "^  the 1 sample computed up to t = .* s is in fail.mat$" fm.err
"$damper" run fail.yaml -q -o fail.csv 2>/dev/null
expect "failure, .mat: partial, the note and values of the CSV" \
  "$py" "$check" fail.mat fail.csv fail.yaml "$version" partial
# a run that fails before its first sample writes nothing, leaves the old
cp fail.mat before.mat
"$damper" run fail.yaml -q -o before.mat --set solver.t_end=-1 2>/dev/null
expect "an input error leaves an existing .mat alone" cmp -s fail.mat before.mat
"$damper" run fail.yaml -q -o before.mat --timeout 1e-9s 2>bm.err
expect "stopped in the initialization: exit 4" [ $? -eq 4 ] || cat bm.err
expect "stopped in the initialization: the old .mat left alone" cmp -s fail.mat before.mat

# interrupted: what was computed, marked partial
(exec "$damper" run "$src/tests/cli/crawl.yaml" -q -o c.mat --timeout 60s 2>c.err) &
pid=$!
sleep 1
kill -INT $pid
wait $pid
expect "SIGINT, .mat: exit 130" [ $? -eq 130 ] || cat c.err
expect "SIGINT, .mat: the message says where" grep -q "computed up to t = .* s are in c.mat$" c.err
"$damper" run "$src/tests/cli/crawl.yaml" -q -o c.csv --set solver.t_end=0.002s
expect "SIGINT, .mat: partial, interrupted by SIGINT" \
  "$py" "$check" c.mat c.csv "$src/tests/cli/crawl.yaml" "$version" partial-other
expect "SIGINT, .mat: the note" "$py" -c "
import scipy.io
m = scipy.io.loadmat('c.mat', squeeze_me=True, simplify_cells=True)['damperlab']
assert m['note'].startswith('partial: interrupted by SIGINT; '), m"
expect "SIGINT, .mat: no temporary file" [ -z "$(ls -a | grep '\.tmp\.')" ]

# regress: a reference without units (written before the headers had
# them) compares; --update writes units; a reference in other units is
# read in them; one of the wrong dimension fails naming it
mkdir suite
cp default.yaml suite/
sed '1s/ \[[^]]*\]//g' d.csv >suite/default.ref.csv
expect "old reference: no units in it" [ "$(head -n 1 suite/default.ref.csv)" = "time,chamber.p,orifice.Q,orifice.dp,pump.Q,tank.Q" ]
"$damper" regress suite >r.out
expect "regress: an old reference without units passes" [ $? -eq 0 ] || cat r.out
"$damper" regress suite --update >/dev/null
expect "regress --update: the header of damper run" [ "$(head -n 1 suite/default.ref.csv)" = "$(head -n 1 d.csv)" ]
expect "regress --update: the same values as damper run" cmp -s suite/default.ref.csv d.csv
"$damper" regress suite >r.out
expect "regress: a reference with units passes" [ $? -eq 0 ] || cat r.out
awk -F, 'BEGIN { OFS = "," } NR == 1 { $2 = "chamber.p [bar]"; $1 = "time [ms]" } NR > 1 { $2 = sprintf("%.10g", $2 / 1e5); $1 = $1 * 1000 } { print }' d.csv >suite/default.ref.csv
"$damper" regress suite >r.out
expect "regress: a reference in bar and ms is read in them" [ $? -eq 0 ] || cat r.out
sed -i '1s/chamber.p \[bar\]/chamber.p [m]/' suite/default.ref.csv
"$damper" regress suite >r.out
expect "regress: a unit of another dimension: exit 5" [ $? -eq 5 ]
expect "regress: a unit of another dimension: message" \
  [ "$(head -n 1 r.out)" = "FAIL default                      suite/default.ref.csv: column 'chamber.p' has unit 'm', expected a pressure [Pa]" ]

# {type: csv} reading a damperlab result: the column by its bare name,
# converted from the unit in the header
cat >replay.yaml <<'YAML'
name: replay
components:
  ch:   {type: chamber, V: 1 l, K: 1 GPa, p0: 1 bar}
  pump: {type: flow_source, Q: {type: csv, file: d.csv, column: pump.Q}}
connections:
  n: [ch.a, pump.a]
outputs: [pump.Q]
solver: {t_end: 0.5 s, dt_out: 1 ms}
YAML
"$damper" run replay.yaml -q -o replay.csv 2>rp.err
expect "{type: csv} of a result: runs" [ $? -eq 0 ] || cat rp.err
expect "{type: csv} of a result: pump.Q replayed" \
  [ "$(cut -d, -f5 d.csv | tail -n +2)" = "$(cut -d, -f2 replay.csv | tail -n +2)" ]
sed 's/pump.Q \[m^3\/s\]/pump.Q [l\/min]/' d.csv >dl.csv
sed 's/file: d.csv/file: dl.csv/' replay.yaml >replay_l.yaml
"$damper" run replay_l.yaml -q -o replay_l.csv
expect "{type: csv}: the header's unit converts (l/min)" awk -F, -v q="$(sed -n 3p replay.csv | cut -d, -f2)" \
  'NR == 3 { r = $2 / q * 60000; exit !(r > 0.999999 && r < 1.000001) }' replay_l.csv

expect_summary
