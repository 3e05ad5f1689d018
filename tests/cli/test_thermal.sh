#!/bin/sh
# The thermal domain from the command line: `damper list` names it, a node
# offers T and dTdt, a YAML equation type can have thermal ports (a
# conductance in equations cools a heat capacity exactly like the built-in
# one and like the closed form), and a probe of a thermal node that asks
# for a pressure is refused with the names it has.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"

"$damper" list heat_capacity >"$tmp/l"
expect "list: heat_capacity's port is thermal" grep -Eq "^  a +thermal " "$tmp/l"
"$damper" list bleed_thermal >"$tmp/l"
expect "list: bleed_thermal's heat port" grep -Eq "^  heat +thermal " "$tmp/l"
for p in T_ref B_mu T_eta; do
  expect "list: bleed_thermal has $p" grep -Eq "^  $p +K " "$tmp/l"
done
"$damper" list >"$tmp/l"
for t in heat_capacity thermal_conductance temperature_source bleed_thermal \
  orifice_thermal laminar_restriction_thermal annular_leakage_thermal \
  shim_stack_thermal check_valve_thermal; do
  expect "list names $t" grep -q "^$t " "$tmp/l"
done

# Newton cooling: two capacities of 100 J/K at 80 C through 2 W/K to 20 C
# air, one through an equation type: T = 20 C + 60 K exp(-t G/C).
cat >"$tmp/cool.yaml" <<'YAML'
name: cool
types:
  eq_conductance:
    doc: a thermal conductance in equations
    ports: {a: thermal, b: thermal}
    parameters:
      G: {value: 5, unit: W/K}
    flows: {a: G*(a.T - b.T), b: -G*(a.T - b.T)}
components:
  m1:  {type: heat_capacity, C: 100 J/K, T0: 80 degC}
  g1:  {type: eq_conductance, G: 2 W/K}
  m2:  {type: heat_capacity, C: 100 J/K, T0: 80 degC}
  g2:  {type: thermal_conductance, G: 2 W/K}
  air: {type: temperature_source, T: 20 degC}
connections:
  h1: [m1.a, g1.a]
  h2: [m2.a, g2.a]
  amb: [g1.b, g2.b, air.a]
outputs: [h1.T, h2.T, h1.dTdt, g2.Q_flow, air.Q_flow]
solver: {t_end: 100 s, dt_out: 10 s, rtol: 1e-9, atol: 1e-9}
YAML
"$damper" check "$tmp/cool.yaml" >"$tmp/c" 2>&1
expect "check the cooling model" grep -q "^check passed" "$tmp/c"
"$damper" run "$tmp/cool.yaml" -o "$tmp/cool.csv" >"$tmp/r" 2>&1
expect "run the cooling model" [ $? -eq 0 ]
expect "units K, K/s, W in the summary" grep -Eq "^h1.dTdt .* K/s$" "$tmp/r"
expect "Newton cooling: closed form, built-in = equations, air absorbs" \
  awk -F, 'NR > 1 {
    T = 293.15 + 60 * exp(-$1 * 2 / 100)
    if ((d = $2 - T) < 0) d = -d; if (d > e1) e1 = d
    if ((d = $3 - $2) < 0) d = -d; if (d > e2) e2 = d
    if ((d = 100 * $4 + $5) < 0) d = -d; if (d > e3) e3 = d   # C T1 + Q2 = 0
    if ((d = 2 * $5 + $6) < 0) d = -d; if (d > e4) e4 = d     # air: -2 Q
  } END { printf "cooling: closed form %.2e K, built-in vs equations %.2e K, balance %.2e W, %.2e W\n", e1, e2, e3, e4
          exit !(e1 < 1e-5 && e2 < 1e-6 && e3 < 1e-4 && e4 < 1e-4) }' "$tmp/cool.csv"

# a thermal node has no pressure
sed 's/^outputs: .*/outputs: [h1.p]/' "$tmp/cool.yaml" >"$tmp/bad.yaml"
"$damper" check "$tmp/bad.yaml" >/dev/null 2>"$tmp/e"
expect "a pressure of a thermal node exits 2" [ $? -eq 2 ]
expect "the message names T and dTdt" \
  grep -q "output 'h1.p': node 'h1' has 'T' and 'dTdt'" "$tmp/e"

# the long test runs from the command line
"$damper" run "$src/tests/models/thermal_drift.yaml" --set solver.t_end=5 \
  -o "$tmp/d.csv" >"$tmp/r" 2>&1
expect "thermal_drift runs" [ $? -eq 0 ] || cat "$tmp/r"
# the monotube with its valves swapped for the thermal variants (extends):
# the heat the four parts dissipate is what the oil stores plus what the
# air takes (trapezoid over 0.1 ms samples: the valves' power is peaky)
"$damper" run "$src/models/variants/monotube_thermal.yaml" -q \
  --set solver.dt_out=0.1e-3 -o "$tmp/mt.csv" >"$tmp/r" 2>&1
expect "monotube_thermal runs" [ $? -eq 0 ] || cat "$tmp/r"
expect "monotube_thermal: heat balance of the oil" \
  awk -F, 'NR == 2 { T0 = $7 }
    NR > 1 { P = $9 + $10 + $11 + $12; L = $13
      if (NR > 2) { W += 0.5 * ($1 - tp) * (P + Pp); Lo += 0.5 * ($1 - tp) * (L + Lp) }
      tp = $1; Pp = P; Lp = L; T = $7 }
    END { E = 800 * (T - T0)
      printf "monotube_thermal: dissipated %.3f J = stored %.3f J + lost %.3f J (%.1e)\n", W, E, Lo, (E + Lo - W) / W
      d = E + Lo - W; if (d < 0) d = -d
      exit !(T > T0 && d < 1e-4 * W) }' "$tmp/mt.csv"
expect_summary
