#!/bin/sh
# damper fmu end to end: the archive and its modelDescription.xml against
# the standard's rules (check_fmu.py), the packed model runs as the model
# it came from (`extends:` merged, a csv input packed), the refusals with
# their messages and exit codes, nothing replaced that -o did not name,
# and the FMU binary found in an installed prefix.
#   test_fmu_cli.sh DAMPER ROOT BUILD PLUGIN
set -u
damper=$1 root=$2 build=$3 plugin=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$root/tests/lib/expect.sh"
mono=$root/models/monotube.yaml
cd "$tmp" || exit 1
# a member of an archive on stdout; an archive unpacked (Python's zipfile:
# no unzip needed)
member() {
  python3 -c 'import sys, zipfile; sys.stdout.buffer.write(zipfile.ZipFile(sys.argv[1]).read(sys.argv[2]))' "$1" "$2"
}
unpack() { python3 -m zipfile -e "$1" "$2"; }

# the defaults: the model's inputs and outputs, named after the model
"$damper" fmu "$mono" >out.txt 2>err.txt
expect "export with the defaults exits 0" [ $? -eq 0 ] || cat err.txt
expect "writes monotube.fmu here" [ -f monotube.fmu ]
expect "says what it wrote" grep -q "^monotube.fmu: FMI 2.0 Co-Simulation FMU, modelIdentifier monotube, guid {" out.txt
expect "1 input, 13 outputs" grep -q "^  1 input, 13 outputs, 0 parameters; 0 csv files" out.txt
python3 "$root/tests/fmu/check_fmu.py" monotube.fmu stroke >check.txt
expect "monotube.fmu follows FMI 2.0" [ $? -eq 0 ] || cat check.txt
mode=$(stat -c %a monotube.fmu)
expect "0666 minus the umask ($mode)" [ "$mode" = "$(printf '%o' $((0666 & ~$(umask))))" ]
ls -a >files.txt
expect "no temporary file left" [ "$(grep -c tmp files.txt)" -eq 0 ]

# an existing file the user did not name is never replaced
cp monotube.fmu before.fmu
"$damper" fmu "$mono" --parameter bleed.clicks >out.txt 2>err.txt
expect "an existing default output: exit 6" [ $? -eq 6 ]
expect "... named" grep -qx "damper: monotube.fmu exists; name it with -o to replace it" err.txt
expect "... and left as it was" cmp -s monotube.fmu before.fmu
# named with -o, it is replaced
"$damper" fmu "$mono" -q -o monotube.fmu --parameter bleed.clicks
expect "-o replaces it" [ $? -eq 0 ]
expect "... with the new FMU" sh -c '! cmp -s monotube.fmu before.fmu'
python3 "$root/tests/fmu/check_fmu.py" monotube.fmu stroke >check.txt
expect "with a parameter, still FMI 2.0" [ $? -eq 0 ] || cat check.txt
member monotube.fmu modelDescription.xml >md.xml
expect "bleed.clicks is a tunable parameter" grep -q 'name="bleed.clicks" valueReference="14" description="needle setting' md.xml
expect "... with its start and range" grep -q '<Real min="0" start="10"/>' md.xml
# and the same export twice gives the same GUID
g1=$(grep -o 'guid="[^"]*"' md.xml)
"$damper" fmu "$mono" -q -o again.fmu --parameter bleed.clicks
g2=$(member again.fmu modelDescription.xml | grep -o 'guid="[^"]*"')
expect "the same export, the same GUID ($g1)" [ "$g1" = "$g2" ]
"$damper" fmu "$mono" -q -o other.fmu --parameter bleed.clicks --set bleed.clicks=12
g3=$(member other.fmu modelDescription.xml | grep -o 'guid="[^"]*"')
expect "another --set, another GUID" [ "$g1" != "$g3" ]
member other.fmu resources/damperlab.yaml >desc.yaml
member other.fmu modelDescription.xml >md2.xml
expect "the --set travels in resources/damperlab.yaml" grep -qx -- '- "bleed.clicks=12"' desc.yaml
expect "... and is the parameter's start" grep -q '<Real min="0" start="12"/>' md2.xml

# a model that extends another: packed merged, it runs as the original
soft=$root/models/variants/monotube_soft_rebound.yaml
"$damper" fmu "$soft" -q -o soft.fmu
expect "export of a model with extends" [ $? -eq 0 ]
unpack soft.fmu x
expect "... packed without extends" sh -c '! grep -q "^extends:" x/resources/model.yaml'
"$damper" run "$soft" -q -o a.csv --set solver.t_end=0.2
"$damper" run x/resources/model.yaml -q -o b.csv --set solver.t_end=0.2
expect "... and runs as the original, byte for byte" cmp -s a.csv b.csv
# a csv input: packed, pointing into resources/csv
csvm=$root/tests/models/csv_input.yaml
"$damper" fmu "$csvm" -q -o csv.fmu --input pump.Q --output ch.p
expect "export of a model with a csv input" [ $? -eq 0 ]
python3 "$root/tests/fmu/check_fmu.py" csv.fmu pump.Q >check.txt
expect "csv.fmu follows FMI 2.0" [ $? -eq 0 ] || cat check.txt
unpack csv.fmu y
expect "... the csv file packed" cmp -s y/resources/csv/flow_ramp.csv "$root/tests/models/flow_ramp.csv"
expect "... and named so" grep -q 'file: "csv/flow_ramp.csv"' y/resources/model.yaml
"$damper" run "$csvm" -q -o a.csv
"$damper" run y/resources/model.yaml -q -o b.csv
expect "... runs as the original" cmp -s a.csv b.csv

# refusals: exact messages, exit codes, no file written
refuse() { # CODE MESSAGE ARGS...
  code=$1 msg=$2
  shift 2
  rm -f r.fmu
  "$damper" fmu "$@" >out.txt 2>err.txt
  rc=$?
  expect "$* exits $code (got $rc)" [ $rc -eq "$code" ]
  expect "$* says: $msg" grep -qxF "damper: $msg" err.txt || cat err.txt
  expect "$* writes nothing" [ ! -e r.fmu ]
}
refuse 2 "--output dyno.Q: $mono: output 'dyno.Q': component 'dyno' (position_source) has no 'Q'; it has: F, v, F, a, a.x, a.v, a.F" \
  "$mono" -o r.fmu --output dyno.Q
refuse 2 "--parameter bleed.nope: $mono: parameter 'bleed.nope': component 'bleed' (bleed) has no parameter 'nope'; it has D_b, n_max, clicks, Cd, rho, mu, Re_cr, A_min, D_bore" \
  "$mono" -o r.fmu --parameter bleed.nope
refuse 2 "--parameter nope.x: $mono: parameter 'nope.x': no component 'nope'" \
  "$mono" -o r.fmu --parameter nope.x
refuse 2 "--input dyno.F: $mono: input 'dyno.F': component 'dyno' (position_source) has no parameter 'F'; it has x" \
  "$mono" -o r.fmu --input dyno.F
refuse 2 "--input road: $mono: no input 'road' is declared under 'inputs'" \
  "$mono" -o r.fmu --input road
refuse 2 "--input stroke: inputs 'dyno.x' and 'stroke' both drive dyno.x" \
  "$mono" -o r.fmu --input dyno.x --input stroke
refuse 2 "--parameter dyno.x: 'dyno.x' is a function of time; make it an input of the FMU with --input dyno.x" \
  "$mono" -o r.fmu --parameter dyno.x
refuse 2 "--parameter rebound_stack.discs: 'rebound_stack.discs' is text that shapes the component's equations; fix it in the FMU with --set rebound_stack.discs=VALUE" \
  "$mono" -o r.fmu --parameter rebound_stack.discs
refuse 1 "--output dyno.F: given twice" \
  "$mono" -o r.fmu --output dyno.F --output dyno.F
refuse 1 "$csvm: output pump.Q (the model's): 'pump.Q' is already an input of the FMU (names are unique); name the outputs with --output" \
  "$csvm" -o r.fmu --input pump.Q
# a missing model is a file that cannot be read: 6, as for damper run
refuse 6 "nope.yaml: cannot open: No such file or directory" nope.yaml -o r.fmu
refuse 1 "-o r.zip: an FMU's file name ends in .fmu (FMI 2.0, section 2.3)" \
  "$mono" -o r.zip
mkdir d.fmu
refuse 6 "d.fmu: is a directory, not an output file" "$mono" -o d.fmu
cat >p.yaml <<YAML
plugins: [$plugin]
components:
  ch:   {type: chamber, V: 0.1 l, K: 1 GPa, p0: 11 bar}
  val:  {type: plugin_conductance, G: 1e-13 m^3/s/Pa}
  tank: {type: pressure_source, p: 1 bar}
connections:
  up: [ch.a, val.a]
  dn: [val.b, tank.a]
outputs: [ch.p, val.Q]
YAML
refuse 2 "p.yaml:1:10: plugins cannot be packed into an FMU: a plugin calls into the engine, and the FMU's binary exports only the fmi2 functions; build the component into damperlab or write it with equations (types:)" \
  p.yaml -o r.fmu
sed '/^outputs:/d' p.yaml | sed '/^plugins:/d;s/plugin_conductance, G: 1e-13 m^3\/s\/Pa/orifice, Cd: 0.7, A: 0.5 mm^2/' >n.yaml
refuse 2 "n.yaml: the model lists no 'outputs'; name the FMU's outputs with --output PATH" \
  n.yaml -o r.fmu
"$damper" fmu >/dev/null 2>err.txt
expect "no model: exit 1" [ $? -eq 1 ]
"$damper" fmu "$mono" --bogus >/dev/null 2>err.txt
expect "an unknown option: exit 1" [ $? -eq 1 ]
expect "... named" grep -q "^damper fmu: unexpected argument '--bogus'" err.txt

# installed: damper finds the FMU binary in PREFIX/lib*/damperlab
cmake --install "$build" --prefix "$tmp/prefix" >install.log 2>&1
expect "cmake --install" [ $? -eq 0 ] || cat install.log
so=$(find "$tmp/prefix" -name damperlab_fmu.so)
expect "installs damperlab_fmu.so under lib/damperlab ($so)" sh -c "printf '%s' '$so' | grep -q '/lib[^/]*/damperlab/damperlab_fmu.so$'"
"$tmp/prefix/bin/damper" fmu "$mono" -q -o inst.fmu
expect "the installed damper exports" [ $? -eq 0 ]
member inst.fmu binaries/linux64/monotube.so >inst.so
expect "... with the installed binary" cmp -s inst.so "$so"
expect_summary
