#!/bin/sh
# A plugin's type runs like a built-in (drain through a linear conductance:
# an exponential); the same plugin built for ABI 1.0 (an older minor) runs
# too, and one built for another major or for a newer minor is refused
# (the ABI rule, dm_component.h).
set -u
damper=$1
good=$2
bad=$3
newer=$4
older=$5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
cat >"$tmp/m.yaml" <<YAML
plugins: [$good]
components:
  ch:   {type: chamber, V: 0.1 l, K: 1 GPa, p0: 11 bar}
  val:  {type: plugin_conductance, G: 1e-13 m^3/s/Pa}
  tank: {type: pressure_source, p: 1 bar}
connections:
  up: [ch.a, val.a]
  dn: [val.b, tank.a]
outputs: [ch.p, val.Q]
solver: {t_end: 2 s, dt_out: 0.1 s, rtol: 1e-9}
YAML
"$damper" run "$tmp/m.yaml" -q -o "$tmp/m.csv"
expect "plugin model runs" [ $? -eq 0 ]
# tau = V / (K G) = 1e-4 / (1e9 * 1e-13) = 1 s: p(2) = 1 bar + 10 bar e^-2
p2=$(tail -n 1 "$tmp/m.csv" | cut -d, -f2)
expect "exponential drain through the plugin ($p2)" \
  awk -v p="$p2" 'BEGIN { e = 1e5 + 1e6 * exp(-2); exit !((p - e) ^ 2 < (1e-6 * e) ^ 2) }'
"$damper" check "$tmp/m.yaml" >"$tmp/c.out" 2>&1
expect "check passes with the plugin" grep -q "^check passed" "$tmp/c.out"
# the library's ABI, major.minor, from damper --version
abi=$("$damper" --version | sed -n 's/.*plugin ABI \([0-9]*\.[0-9]*\))$/\1/p')
major=${abi%.*}
minor=${abi#*.}
expect "--version names the ABI as major.minor ($abi)" [ -n "$abi" ]
sed "s|$good|$older|" "$tmp/m.yaml" >"$tmp/o.yaml"
"$damper" run "$tmp/o.yaml" -q -o "$tmp/o.csv"
expect "a plugin built for ABI $major.0 runs" [ $? -eq 0 ]
expect "with the same numbers" cmp -s "$tmp/m.csv" "$tmp/o.csv"
sed "s|$good|$bad|" "$tmp/m.yaml" >"$tmp/b.yaml"
"$damper" check "$tmp/b.yaml" 2>"$tmp/e" >/dev/null
expect "another major exits 2" [ $? -eq 2 ]
expect "another major's message" grep -qx "damper: $tmp/b.yaml:1:11: plugin '$bad' was built for component ABI $((major + 1)).0, this damperlab has ABI $abi; rebuild it against this version" "$tmp/e" || cat "$tmp/e"
sed "s|$good|$newer|" "$tmp/m.yaml" >"$tmp/n.yaml"
"$damper" check "$tmp/n.yaml" 2>"$tmp/e" >/dev/null
expect "a newer minor exits 2" [ $? -eq 2 ]
expect "a newer minor's message" grep -qx "damper: $tmp/n.yaml:1:11: plugin '$newer' was built for component ABI $major.$((minor + 1)), this damperlab has ABI $abi; update damperlab or rebuild it against this version" "$tmp/e" || cat "$tmp/e"
sed "s|$good|$tmp/nope.so|" "$tmp/m.yaml" >"$tmp/n.yaml"
"$damper" check "$tmp/n.yaml" 2>"$tmp/e" >/dev/null
expect "missing plugin exits 2" [ $? -eq 2 ]
expect "missing plugin message" grep -q "cannot load plugin '$tmp/nope.so'" "$tmp/e"
expect_summary
