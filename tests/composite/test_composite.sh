#!/bin/sh
# Composite components: a model built from composites gives the same
# numbers, bit for bit, as the same model written out flat; --set reaches
# composite parameters and inner components; errors name the full path.
set -u
damper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../lib/expect.sh"
m=$src/tests/models

# data rows only: the headers differ (valve.rebound.stack.Q vs
# valve_rebound_stack.Q)
same() { cmp -s "$1.data" "$2.data"; }
run() { # NAME MODEL [--set ...]
  name=$1
  model=$2
  shift 2
  "$damper" run "$model" -o "$tmp/$name.csv" -q "$@" 2>"$tmp/$name.err" &&
    tail -n +2 "$tmp/$name.csv" >"$tmp/$name.data"
}

# two deep (valving holds two stack_bleed), and its flat twin
expect "composite bench runs" run c "$m/composite_bench.yaml" || cat "$tmp/c.err"
expect "flat bench runs" run f "$m/composite_bench_flat.yaml"
expect "composite == flat, bit for bit" same "$tmp/c" "$tmp/f"
expect "inner paths in the header" [ "$(head -n 1 "$tmp/c.csv")" = "time [s],column.p [Pa],valve.rebound.stack.Q [m^3/s],valve.rebound.stack.lift [m],valve.rebound.bleed.Q [m^3/s],valve.rebound.mid.p [Pa],valve.compression.port.Q [m^3/s],valve.compression.stack.lift [m],valve.compression.stack.b.p [Pa],tank.Q [m^3/s]" ]

# the twin-tube damper of models/ against its flat version
expect "twin_tube runs" run t "$src/models/twin_tube.yaml"
expect "twin_tube_flat runs" run tf "$m/twin_tube_flat.yaml"
expect "twin_tube composite == flat, bit for bit" same "$tmp/t" "$tmp/tf"

# --set on a composite parameter passed down two levels ($mu -> $mu -> mu_f)
expect "--set valve.mu" run cs "$m/composite_bench.yaml" --set valve.mu=0.25
expect "flat, both stacks' mu_f" run fs "$m/composite_bench_flat.yaml" \
  --set valve_rebound_stack.mu_f=0.25 --set valve_compression_stack.mu_f=0.25
expect "--set valve.mu == flat" same "$tmp/cs" "$tmp/fs"
expect "--set valve.mu changes the run" eval '! same "$tmp/cs" "$tmp/c"'

# --set on an inner component, and on a nested composite's parameter
expect "--set inner" run ci "$m/composite_bench.yaml" --set valve.rebound.stack.mu_f=0.25
expect "flat, one stack" run fi "$m/composite_bench_flat.yaml" --set valve_rebound_stack.mu_f=0.25
expect "--set valve.rebound.stack.mu_f == flat" same "$tmp/ci" "$tmp/fi"
expect "--set nested" run cn "$m/composite_bench.yaml" --set valve.compression.clicks=20
expect "flat bleed" run fn "$m/composite_bench_flat.yaml" --set valve_compression_bleed.clicks=20
expect "--set valve.compression.clicks == flat" same "$tmp/cn" "$tmp/fn"
expect "--set nested changes the run" eval '! same "$tmp/cn" "$tmp/c"'

# a bare number is in the parameter's declared unit (m): 0.006 is 6 mm
expect "--set bare number" run cb "$m/composite_bench.yaml" --set valve.rebound.d_port=0.006
expect "0.006 == the default 6 mm" same "$tmp/cb" "$tmp/c"
expect "--set with unit" run cu "$m/composite_bench.yaml" --set "valve.rebound.d_port=4 mm"
expect "4 mm changes the run" eval '! same "$tmp/cu" "$tmp/c"'

# $(expr): A = n pi/4 d^2, so at a fixed turbulent flow dp ~ 1/A^2:
# twice the bore, 1/16 the drop; two bores, 1/4
dp_end() { tail -n 1 "$tmp/$1.csv" | cut -d, -f2; }
ratio() { awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { q = a / b; exit !(q > r * (1 - 1e-4) && q < r * (1 + 1e-4)) }'; }
expect "expr model runs" run e1 "$m/composite_expr.yaml"
expect "expr, d = 4 mm" run e2 "$m/composite_expr.yaml" --set "valve.d=4 mm"
expect "expr, n = 2" run e3 "$m/composite_expr.yaml" --set valve.n=2
expect "dp(2 mm) / dp(4 mm) = 16" ratio "$(dp_end e1)" "$(dp_end e2)" 16
expect "dp(n=1) / dp(n=2) = 4" ratio "$(dp_end e1)" "$(dp_end e3)" 4
"$damper" run "$m/composite_expr.yaml" -o "$tmp/x.csv" --set valve.d=wide 2>"$tmp/e"
expect "non-number in an expression message" [ "$(head -n 1 "$tmp/e")" = "damper: $m/composite_expr.yaml:12:29: composite 'bore': expression 'n*pi/4*d^2': parameter 'd' (wide) is not a number" ]

# errors
"$damper" run "$m/composite_bench.yaml" -o "$tmp/x.csv" --set valve.nu=1 2>"$tmp/e"
expect "unknown composite parameter exits 1" [ $? -eq 1 ]
expect "unknown composite parameter message" [ "$(head -n 1 "$tmp/e")" = "damper: --set valve.nu: component 'valve' (composite valving) has no parameter 'nu'" ]
"$damper" run "$m/composite_bench.yaml" -o "$tmp/x.csv" --set "valve.rebound.A_port=0.5 mm^2" 2>"$tmp/e"
expect "below min exits 2" [ $? -eq 2 ]
expect "below min message" [ "$(head -n 1 "$tmp/e")" = "damper: --set valve.rebound.A_port:1:1: parameter 'A_port' of 'valve.rebound' (composite stack_bleed): 0.5 mm^2 is below the minimum 1 mm^2 (m^2)" ]
"$damper" run "$m/composite_bench.yaml" -o "$tmp/x.csv" --set "valve.rebound.A_port=3 bar" 2>"$tmp/e"
expect "wrong dimension exits 2" [ $? -eq 2 ]
expect "wrong dimension message" [ "$(head -n 1 "$tmp/e")" = "damper: --set valve.rebound.A_port:1:1: parameter 'A_port' of 'valve.rebound' (composite stack_bleed): '3 bar' is a pressure [Pa], expected an area [m^2]" ]
"$damper" run "$m/composite_bench.yaml" -o "$tmp/x.csv" --set valve.rebound.stack.mu_f=3 2>"$tmp/e"
expect "inner out of range exits 2" [ $? -eq 2 ]
expect "inner out of range message" [ "$(head -n 1 "$tmp/e")" = "damper: --set valve.rebound.stack.mu_f:1:1: parameter 'mu_f' of 'valve.rebound.stack' (shim_stack): 3 is out of range [0, 2]" ]
# a value from the instance, out of range inside: the location is the
# instance's text, the component its full path
"$damper" run "$m/composite_bench.yaml" -o "$tmp/x.csv" --set valve.mu=3 2>"$tmp/e"
expect "passed-down out of range message" [ "$(head -n 1 "$tmp/e")" = "damper: --set valve.mu:1:1: parameter 'mu_f' of 'valve.rebound.stack' (shim_stack): 3 is out of range [0, 2]" ]
"$damper" run "$m/composite_bench.yaml" -o "$tmp/x.csv" --set solver.t_end=0.01 --set valve.rebound.stack.nope=1 2>"$tmp/e"
expect "unknown inner parameter message" [ "$(head -n 1 "$tmp/e")" = "damper: --set valve.rebound.stack.nope: component 'valve.rebound.stack' (shim_stack) has no parameter 'nope'" ]
expect_summary
