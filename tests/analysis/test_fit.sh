#!/bin/sh
# damper fit against a closed form, and its errors on bad data and bad
# experiment/fit sections: test_fit.sh DAMPER SRC
set -u
damper=$1 src=$2
. "$src/tests/lib/expect.sh"
here="$src/tests/analysis"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$here/laminar_fit.yaml" "$tmp/m.yaml"
cd "$tmp" || exit 1

# data: a sine flow (0.2 l/s peak... in l/min), dp = k mu Q + noise + offset
# with k = 128 L / (pi d^4); the regression of dp on k Q gives mu and the
# offset in closed form (ordinary least squares).
awk 'BEGIN { srand(11); pi = 3.141592653589793; k = 128 * 0.02 / (pi * 1e-12)
  print "time,Q [l/min],dp [bar]"
  for (i = 0; i <= 1000; i++) {
    t = i / 1000; q = 2e-6 * sin(2 * pi * 3 * t) + 1e-6
    u = rand(); v = rand(); n = sqrt(-2 * log(1 - u)) * cos(2 * pi * v)
    printf "%.3f,%.10g,%.10g\n", t, q * 60000, (k * 0.031 * q + 2e4 * n + 5e3) / 1e5 } }' >data.csv
"$damper" fit m.yaml --data data.csv -o out >fit.log 2>&1
expect "fit exits 0" [ $? -eq 0 ] || cat fit.log
# the closed form from the data as written (units back to SI)
ols=$(awk -F, 'NR > 1 { pi = 3.141592653589793; k = 128 * 0.02 / (pi * 1e-12)
  x = k * $2 / 60000; y = $3 * 1e5; n++; sx += x; sy += y; sxx += x * x; sxy += x * y; yy[n] = y; xx[n] = x }
  END { a = (n * sxy - sx * sy) / (n * sxx - sx * sx); b = (sy - a * sx) / n
        for (i = 1; i <= n; i++) { r = yy[i] - a * xx[i] - b; rss += r * r }
        s2 = rss / (n - 2); se = sqrt(s2 / (sxx - sx * sx / n))
        printf "%.12g %.12g %.12g", a, se, b }' data.csv)
set -- $ols
mu=$(sed -n 's/.*"params": {"tube.mu": \([^,]*\),.*/\1/p' out/fit.json)
se=$(sed -n 's/.*"stderr": {"tube.mu": \([^,]*\),.*/\1/p' out/fit.json)
off=$(sed -n 's/.*"offset(tube.dp)": \([^}]*\)}.*/\1/p' out/fit.json | head -1)
expect "mu $mu equals the regression's $1 (to 1 % of its standard error)" \
  awk -v a="$mu" -v b="$1" -v s="$2" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 0.01 * s) }'
expect "standard error $se equals the regression's $2 (to 2 %)" \
  awk -v a="$se" -v b="$2" 'BEGIN { d = a / b - 1; if (d < 0) d = -d; exit !(d < 0.02) }'
expect "the sensor offset $off equals the regression's intercept $3 (to 1 Pa)" \
  awk -v a="$off" -v b="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 1) }'
expect "the truth 0.031 is within 3 standard errors" \
  awk -v a="$mu" -v s="$se" 'BEGIN { d = a - 0.031; if (d < 0) d = -d; exit !(d < 3 * s) }'
# m.yaml bounds the offset at 0.2 bar; the default bound (2 % of the range, about 2 kPa) cannot take the
# 5 kPa of the data: the offset is reported on its bound, without an
# interval, and the identifiability report says why
sed 's/compare: {tube.dp: {column: dp, offset_max: 0.2 bar}}/compare: {tube.dp: dp}/' m.yaml >bound.yaml
"$damper" fit bound.yaml --data data.csv -o outb >fitb.log 2>&1
expect "a bounded offset fit exits 0" [ $? -eq 0 ]
expect "the offset is on its upper bound" grep -q "^  offset(tube.dp) .* -  .*(on its upper bound)$" fitb.log
expect "the report names it" grep -q "offset(tube.dp) sits on its upper bound" fitb.log
expect "fit.json lists it at its bound" grep -q '"at_bound": \["offset(tube.dp)"\]' outb/fit.json
bnd=$(sed -n 's/.*"upper_bound": {"tube.mu": [^,]*, "offset(tube.dp)": \([^}]*\)}.*/\1/p' outb/fit.json)
expect "the bound $bnd is 2 % of the measured range" \
  awk -F, -v b="$bnd" 'NR > 1 { y = $3 * 1e5; if (NR == 2 || y < lo) lo = y; if (NR == 2 || y > hi) hi = y }
    END { d = b / (0.02 * (hi - lo)) - 1; if (d < 0) d = -d; exit !(d < 1e-9) }' data.csv
# --max-iter 0: a prediction, the parameters as given
"$damper" fit m.yaml --data data.csv --max-iter 0 -o outp >fitp.log 2>&1
expect "a prediction exits 0" [ $? -eq 0 ]
expect "a prediction says so" grep -q "a prediction: the model as given" fitp.log
expect "a prediction keeps mu" grep -q '"params": {"tube.mu": 0.02,' outp/fit.json
# `initial: model`: the start is the model's value, as --set gives it
sed 's/  tube.mu: {initial: 0.02 Pa\*s/  tube.mu: {initial: model/' m.yaml >im.yaml
"$damper" fit im.yaml --data data.csv --max-iter 0 --set tube.mu=0.031Pa*s -o outim >fitim.log 2>&1
expect "initial: model exits 0" [ $? -eq 0 ] || cat fitim.log
expect "initial: model starts at the --set value" grep -q '"params": {"tube.mu": 0.031,' outim/fit.json
# `within: W`: known to +/- W around the model's value (as --set gives it),
# whatever the start
sed 's/  tube.mu: {initial: 0.02 Pa\*s, min: 0.001 Pa\*s, max: 0.2 Pa\*s}/  tube.mu: {initial: model, within: 0.005 Pa*s}/' m.yaml >wi.yaml
"$damper" fit wi.yaml --data data.csv -o outwi >fitwi.log 2>&1
expect "within: exits 0" [ $? -eq 0 ] || cat fitwi.log
expect "within 0.005 of the model's 0.02: mu on its upper bound 0.025" \
  grep -q '"upper_bound": {"tube.mu": 0.025,' outwi/fit.json
expect "and reported so" grep -q "^  tube.mu .*(on its upper bound)$" fitwi.log
"$damper" fit wi.yaml --data data.csv --set tube.mu=0.03Pa*s -o outwi2 >fitwi2.log 2>&1
wmu=$(sed -n 's/.*"params": {"tube.mu": \([^,]*\),.*/\1/p' outwi2/fit.json)
expect "within 0.005 of --set 0.03: mu $wmu is the data's 0.031" \
  awk -v a="$wmu" 'BEGIN { exit !(a > 0.0295 && a < 0.0325) }'
expect "the bounds follow --set" grep -q '"lower_bound": {"tube.mu": 0.025' outwi2/fit.json
sed 's/within: 0.005 Pa\*s/within: -1 Pa*s/' wi.yaml >wn.yaml
check "within: negative" 1 \
  "damper: $tmp/wn.yaml:$(grep -n 'within' wn.yaml | cut -d: -f1):$(grep 'within' wn.yaml | awk '{ print index($0, "-1 Pa") }'): fit 'tube.mu': 'within' must be positive" \
  "$damper" fit wn.yaml --data data.csv
# groups: a second data set through a tube of another oil (mu 0.05); the
# shared fit cannot explain both, mu per group does and finds both values
awk 'BEGIN { srand(12); pi = 3.141592653589793; k = 128 * 0.02 / (pi * 1e-12)
  print "time,Q [l/min],dp [bar]"
  for (i = 0; i <= 1000; i++) {
    t = i / 1000; q = 2e-6 * sin(2 * pi * 3 * t) + 1e-6
    u = rand(); v = rand(); n = sqrt(-2 * log(1 - u)) * cos(2 * pi * v)
    printf "%.3f,%.10g,%.10g\n", t, q * 60000, (k * 0.05 * q + 2e4 * n + 5e3) / 1e5 } }' >data_b.csv
"$damper" fit m.yaml --group thin --data data.csv --group thick --data data_b.csv -o outg1 >g1.log 2>&1
expect "a shared fit over two groups says it does not explain them" \
  grep -q "no parameter per group does not explain the difference between the groups" g1.log
"$damper" fit m.yaml --group thin --data data.csv --group thick --data data_b.csv \
  --per-group tube.mu -o outg2 >g2.log 2>&1
expect "mu per group explains the groups" grep -q "tube.mu per group explains the difference between the groups" g2.log
m1=$(sed -n 's/.*"params": {"tube.mu\[thin\]": \([^,]*\),.*/\1/p' outg2/fit.json)
m2=$(sed -n 's/.*"tube.mu\[thick\]": \([^,]*\),.*/\1/p' outg2/fit.json | head -1)
expect "mu[thin] $m1 is the first group's 0.031" awk -v a="$m1" 'BEGIN { exit !(a > 0.0295 && a < 0.0325) }'
expect "mu[thick] $m2 is the second group's 0.05" awk -v a="$m2" 'BEGIN { exit !(a > 0.0485 && a < 0.0515) }'
# per file (`file: F`): the same two data sets, mu of the first file and mu
# of the second as two entries on the one target
sed 's/^  tube.mu: {\(.*\)}$/  mu_1: {targets: [tube.mu], \1, file: 1}\
  mu_2: {targets: [tube.mu], \1, file: 2}/' m.yaml >pf.yaml
"$damper" fit pf.yaml --data data.csv --data data_b.csv -o outpf >pf.log 2>&1
expect "a per-file fit exits 0" [ $? -eq 0 ] || cat pf.log
p1=$(sed -n 's/.*"params": {"mu_1": \([^,]*\),.*/\1/p' outpf/fit.json)
p2=$(sed -n 's/.*"params": {[^}]*"mu_2": \([^,]*\),.*/\1/p' outpf/fit.json)
expect "mu_1 $p1 is the first file's 0.031" awk -v a="$p1" 'BEGIN { exit !(a > 0.0295 && a < 0.0325) }'
expect "mu_2 $p2 is the second file's 0.05" awk -v a="$p2" 'BEGIN { exit !(a > 0.0485 && a < 0.0515) }'
check "a per-file value for a file not given" 1 \
  "damper: $tmp/pf.yaml:$(grep -n '^  mu_2:' pf.yaml | cut -d: -f1):3: fit 'mu_2': 'file: 2', but there is 1 data file" \
  "$damper" fit pf.yaml --data data.csv
sed 's/file: 2}/file: 0}/' pf.yaml >pf0.yaml
check "file: 0" 1 \
  "damper: $tmp/pf0.yaml:$(grep -n '^  mu_2:' pf0.yaml | cut -d: -f1):$(grep '^  mu_2:' pf0.yaml | awk '{ print index($0, "file: 0") + 6 }'): fit 'mu_2': 'file' must be a data file's number (1 for the first --data)" \
  "$damper" fit pf0.yaml --data data.csv
expect "fitted.yaml runs" "$damper" run out/fitted.yaml -q -o f.csv
expect "fitted.yaml holds the value" grep -q "mu: $(echo "$mu" | cut -c1-6)" out/fitted.yaml
# the traces: measured, model (with its offset) and residual per sample;
# their RMS is the fit's, and residual = measured - model
expect "trace_1.csv has a row per sample" [ "$(wc -l <out/trace_1.csv)" -eq 1002 ]
expect "trace header" [ "$(head -1 out/trace_1.csv)" = "time [s],dp measured [Pa],dp model [Pa],dp residual [Pa]" ]
rms=$(sed -n 's/.*"train_rms": \([^,]*\),.*/\1/p' out/fit.json)
expect "the traces' residual RMS is the fit's $rms and residual = measured - model (to the 10 digits written)" \
  awk -F, -v r="$rms" 'NR > 1 { s += $4 * $4; n++; d = $2 - $3 - $4; if (d < 0) d = -d; if (d > m) m = d }
    END { q = sqrt(s / n) / r - 1; if (q < 0) q = -q; exit !(q < 1e-6 && m < 1e-3) }' out/trace_1.csv
# fitted.yaml starts its fit at the fitted values: a prediction with it is
# the fit (the same error, the same offset), not the base's initial values
"$damper" fit out/fitted.yaml --data data.csv --max-iter 0 -o outf >fitf.log 2>&1
expect "a prediction with fitted.yaml exits 0" [ $? -eq 0 ]
rmsf=$(sed -n 's/.*"train_rms": \([^,]*\),.*/\1/p' outf/fit.json)
expect "the prediction's error $rmsf is the fit's $rms" \
  awk -v a="$rmsf" -v b="$rms" 'BEGIN { d = a / b - 1; if (d < 0) d = -d; exit !(d < 1e-6) }'

# bad input: exact first line of stderr and exit code
check() {
  d=$1 code=$2 msg=$3
  shift 3
  "$@" >/dev/null 2>err.txt
  rc=$?
  expect "$d: exit $code (got $rc)" [ "$rc" -eq "$code" ]
  expect "$d: message" [ "$(head -1 err.txt)" = "$msg" ] || { echo "  got: $(head -1 err.txt)"; echo "  expected: $msg"; }
}
check "no --data" 1 "damper: no data: give --data FILE.csv" "$damper" fit m.yaml
sed 's/Q \[l\/min\]/flow [l\/min]/' data.csv >nocol.csv
check "missing column" 2 "damper: drive pump.Q: nocol.csv: no column 'Q'; columns are: time, flow, dp" \
  "$damper" fit m.yaml --data nocol.csv
sed '5s/.*/0.003,abc,1/' data.csv >nan.csv
check "non-numeric cell" 2 "damper: nan.csv:5: column 2 ('Q'): 'abc' is not a number" \
  "$damper" fit m.yaml --data nan.csv
sed '6s/^0.004/0.001/' data.csv >time.csv
check "time not increasing" 2 "damper: time.csv:6: column 1 ('time'): not increasing (0.001 after 0.003)" \
  "$damper" fit m.yaml --data time.csv
head -5 data.csv >short.csv
check "too few samples" 2 "damper: short.csv: 4 data rows, a fit needs at least 10" \
  "$damper" fit m.yaml --data short.csv
sed '1s/dp \[bar\]/dp [mm]/' data.csv >unit.csv
check "wrong unit" 2 "damper: compare tube.dp: unit.csv: column 'dp' has unit 'mm', expected a pressure [Pa]" \
  "$damper" fit m.yaml --data unit.csv
check "missing file" 6 "damper: none.csv: cannot open: No such file or directory" \
  "$damper" fit m.yaml --data none.csv
sed '/^experiment:/,/^  compare/d' m.yaml >noexp.yaml
check "no experiment section" 2 "damper: noexp.yaml: the model has no 'experiment' section (which data columns drive which inputs and are compared with which outputs; see docs/yaml.md)" \
  "$damper" fit noexp.yaml --data data.csv
sed 's/  tube.mu: {initial: 0.02 Pa\*s/  tube.mu: {initial: 0.5 Pa*s/' m.yaml >init.yaml
check "initial outside the bounds" 2 "damper: init.yaml:16:12: fit 'tube.mu': initial 0.5 is outside [min, max] = [0.001, 0.2] Pa*s" \
  "$damper" fit init.yaml --data data.csv
check "initial: model outside the bounds" 2 "damper: im.yaml:16:12: fit 'tube.mu': initial 0.5 is outside [min, max] = [0.001, 0.2] Pa*s" \
  "$damper" fit im.yaml --data data.csv --set tube.mu=0.5Pa*s
sed 's/  tube.mu: {/  tube.muu: {/' m.yaml >param.yaml
check "unknown parameter" 2 "damper: param.yaml:16:3: fit 'tube.muu': type 'laminar_restriction' has no parameter 'muu' (see 'damper list laminar_restriction')" \
  "$damper" fit param.yaml --data data.csv
sed 's/drive: {pump.Q: Q}/drive: {tube.d: Q}/' m.yaml >drive.yaml
check "drive not a signal" 2 "damper: drive.yaml:13:11: drive 'tube.d': not a signal parameter (an input can drive only a parameter that is a function of time)" \
  "$damper" fit drive.yaml --data data.csv
sed 's/compare: {tube.dp: {column: dp, offset_max: 0.2 bar}}/compare: {tube.dq: dp}/' m.yaml >out.yaml
"$damper" fit out.yaml --data data.csv >/dev/null 2>err.txt
expect "unknown output: exit 2" [ $? -eq 2 ]
expect "unknown output: names it" grep -q "tube.dq" err.txt
check "per-group parameter not under fit" 1 "damper: --per-group 'tube.d': $tmp/m.yaml has no such parameter under 'fit:'" \
  "$damper" fit m.yaml --group a --data data.csv --group b --data data_b.csv --per-group tube.d
check "per-group with one group" 1 "damper: --per-group needs two --group of data or more" \
  "$damper" fit m.yaml --data data.csv --per-group tube.mu
check "an empty group" 1 "damper: --group 'b' has no --data file after it" \
  "$damper" fit m.yaml --group a --data data.csv --group b
sed 's/offset_max: 0.2 bar/offset_max: -1 bar/' m.yaml >om.yaml
check "a negative offset bound" 2 "damper: om.yaml:14:47: 'offset_max' must be positive" \
  "$damper" fit om.yaml --data data.csv
sed 's/^experiment:/experiment:\n  temperature: T/' m.yaml >temp.yaml
check "a named temperature column that is not there" 2 "damper: temperature: data.csv: no column 'T'; columns are: time, Q, dp" \
  "$damper" fit temp.yaml --data data.csv
# a fit longer than a second says where it is on stderr (a dyno file on
# one thread: about 3 s), one quicker says nothing, -q nothing either
"$damper" fit m.yaml --data data.csv -o quick >/dev/null 2>quick.err
expect "a quick fit: no progress line" [ ! -s quick.err ]
sh "$src/tests/diagnose/gen.sh" "$damper" none 1 dyno dyno
"$damper" fit "$src/examples/diagnose/dyno.yaml" --data dyno/data_1.csv -o slow -j 1 >/dev/null 2>slow.err
expect "a long fit: progress lines with its iteration" grep -q "^damper: progress: fit: iteration [0-9]* of at most 50 ([0-9.]* s)$" slow.err || cat slow.err
expect "a long fit: nothing else on stderr" [ "$(grep -vc "^damper: progress: fit: " slow.err)" -eq 0 ]
"$damper" fit "$src/examples/diagnose/dyno.yaml" --data dyno/data_1.csv -o slowq -j 1 -q >/dev/null 2>slowq.err
expect "a long fit with -q: no progress line" [ ! -s slowq.err ]
expect_summary
