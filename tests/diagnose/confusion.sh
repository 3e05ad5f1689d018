#!/bin/sh
# The confusion matrix of damper diagnose over N seeds per hidden effect
# (ctest label `slow`):  confusion.sh DAMPER ROOT [N] [CASES...]
# CASES are kind:effect pairs (default: every effect on the bench and on
# the dyno that the generator has). Prints one row per hidden effect
# (counts of each named cause) and how often the effect's parameter was
# within its stated uncertainty (seeds 100 + FIRST .. 100 + N, FIRST from
# the environment, default 1); fails when fewer than 80 % of the cases
# name the right cause or more than 10 % of the `none` cases name one.
set -u
damper=$1 root=$2 n=${3:-10}
shift 3 2>/dev/null || shift $#
cases=${*:-"bench:none bench:disc_friction bench:compressibility dyno:none dyno:seal_friction dyno:cavitation dyno:thermal dyno:compressibility"}
causes="none disc_friction compressibility cavitation thermal seal_friction"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: >"$tmp/results"
for c in $cases; do
  kind=${c%%:*} effect=${c#*:}
  s=${FIRST:-1}
  while [ "$s" -le "$n" ]; do
    d="$tmp/$kind-$effect-$s"
    sh "$root/tests/diagnose/gen.sh" "$damper" "$effect" "$((100 + s))" "$d" "$kind" >/dev/null 2>&1
    "$damper" diagnose "$root/examples/diagnose/$kind.yaml" --data "$d/data_1.csv" \
      --data "$d/data_2.csv" --data "$d/data_3.csv" -o "$d/out" -q >/dev/null 2>&1
    j="$d/out/diagnosis.json"
    got=$(sed -n 's/^  "cause": "\([a-z_]*\)",$/\1/p' "$j" 2>/dev/null)
    [ -n "$got" ] || got=failed
    read -r t_effect t_param t_value <"$d/truth.txt"
    ok=-
    if [ "$t_effect" != none ] && [ "$got" = "$t_effect" ]; then
      line=$(grep "^  \"effect\": {\"$t_param\"" "$j")
      v=$(echo "$line" | sed 's/.*"value": \([^,]*\),.*/\1/')
      u=$(echo "$line" | sed 's/.*"uncertainty": \([^,]*\),.*/\1/')
      ok=$(awk -v v="$v" -v u="$u" -v t="$t_value" 'BEGIN { d = v - t; if (d < 0) d = -d; print (d <= u) ? "in" : "out" }')
    fi
    secs=$(sed -n 's/^  "seconds": \(.*\)$/\1/p' "$j" 2>/dev/null)
    echo "$kind $effect $s $got $ok ${secs:-0}" >>"$tmp/results"
    echo "$kind $effect seed $((100 + s)): $got (parameter $ok, ${secs:-?} s)"
    rm -rf "$d"
    s=$((s + 1))
  done
done
echo
printf '%-24s' "hidden \\ named"
for k in $causes failed; do printf ' %6.6s' "$k"; done
printf '  %s\n' "param in 95 %"
for c in $cases; do
  kind=${c%%:*} effect=${c#*:}
  printf '%-24s' "$kind:$effect"
  for k in $causes failed; do
    printf ' %6d' "$(awk -v a="$kind" -v e="$effect" -v k="$k" '$1 == a && $2 == e && $4 == k' "$tmp/results" | wc -l)"
  done
  awk -v a="$kind" -v e="$effect" '$1 == a && $2 == e && $5 != "-" { n++; if ($5 == "in") i++ }
    END { if (n) printf "  %d/%d\n", i, n; else print "  -" }' "$tmp/results"
done
awk '{ n++; if ($4 == $2) ok++; if ($2 == "none") { nn++; if ($4 != "none") fp++ }; t += $6 }
  END { printf "\n%d of %d right (%.0f %%); none named a cause %d of %d times; %.1f s per case\n",
        ok, n, 100 * ok / n, fp, nn, t / n
        exit !(ok >= 0.8 * n && fp <= 0.1 * nn) }' "$tmp/results"
