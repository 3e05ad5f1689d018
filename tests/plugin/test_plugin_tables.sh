#!/bin/sh
# A plugin's type tables are validated field by field before use: a NULL
# table behind a count, an output or port without a name, an unknown
# domain or kind, duplicate names, bad type names and absurd counts are each
# refused (exit 2) with a message naming the model file, the plugin, the type
# and the field, never a crash. The plugin breaks its own table as
# DM_TEST_BAD_TABLE says (tests/plugin/plugin_bad_tables.c).
set -u
damper=$1
plugin=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
cat >"$tmp/m.yaml" <<YAML
plugins: [$plugin]
components:
  ch:   {type: chamber, V: 0.1 l, K: 1 GPa, p0: 11 bar}
  val:  {type: bad_table}
  tank: {type: pressure_source, p: 1 bar}
connections:
  up: [ch.a, val.a]
  dn: [val.b, tank.a]
solver: {t_end: 0.1 s, dt_out: 0.1 s}
YAML
# the unbroken table loads and runs
"$damper" check "$tmp/m.yaml" >"$tmp/out" 2>&1
expect "the intact table passes check" grep -q "^check passed" "$tmp/out" ||
  cat "$tmp/out"
at="damper: $tmp/m.yaml:1:11: plugin '$plugin'"
refused() { # CASE MESSAGE
  DM_TEST_BAD_TABLE=$1 "$damper" check "$tmp/m.yaml" >/dev/null 2>"$tmp/err"
  rc=$?
  expect "$1: exit 2 (not a signal)" [ $rc -eq 2 ] || echo "exit $rc"
  expect "$1: message" [ "$(cat "$tmp/err")" = "$at: $2" ] || cat "$tmp/err"
}
refused ports_null "type 'bad_table': n_ports is 2 but ports is NULL"
refused params_null "type 'bad_table': n_params is 2 but params is NULL"
refused outputs_null "type 'bad_table': n_outputs is 1 but outputs is NULL"
refused output_no_name "type 'bad_table': output 1 has no name (NULL)"
refused output_no_unit "type 'bad_table': output 1 ('Q') has no unit"
refused port_no_name "type 'bad_table': port 2 has no name (NULL)"
refused port_domain "type 'bad_table': port 2 ('b') has an unknown domain 7"
refused port_duplicate "type 'bad_table': two ports are named 'a' (1 and 2)"
refused param_duplicate "type 'bad_table': two parameters are named 'G' (1 and 2)"
refused param_kind "type 'bad_table': parameter 2 ('H') has an unknown kind 9"
refused type_no_name "a component type has no name (NULL)"
refused type_name "component type 'bad-table' has a name with characters other than letters, digits and '_'"
refused type_name_long "component type 'a123456789012345678901234567890123456789...' has a name longer than 128 characters"
refused n_params_huge "type 'bad_table': n_params is 1099511627776, at most 4096 are allowed"
refused output_names_port "type 'bad_table': output 1 ('b') has the name of port 2"
expect_summary
