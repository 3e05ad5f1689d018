#!/bin/sh
# The confusion matrix of damper diagnose on the independent generator's
# data (ctest label `slow`):
#   indep_confusion.sh DAMPER ROOT PYTHON [N] [CASES...]
# CASES are kind:effects (effects joined by '+' for two at once); default:
# every single effect on bench and dyno, and three pairs. Seeds 100 + FIRST
# .. 100 + N (FIRST from the environment, default 1); each diagnosis runs
# with -j JOBS (from the environment, default 2). Prints one row per case
# (counts of each verdict), how often each effect's parameter was within
# its stated 95 % uncertainty, and the time per case; fails when fewer than
# 95 % of the cases are named right or `none` is named for a hidden effect.
set -u
damper=$1 root=$2 py=$3 n=${4:-10}
shift 4 2>/dev/null || shift $#
cases=${*:-"bench:none bench:disc_friction bench:compressibility bench:disc_friction+compressibility dyno:none dyno:seal_friction dyno:compressibility dyno:gas_release dyno:thermal dyno:seal_friction+compressibility dyno:seal_friction+thermal"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: >"$tmp/results"
: >"$tmp/params"
. "$root/tests/diagnose/drawing.sh"
for c in $cases; do
  kind=${c%%:*} effects=${c#*:}
  s=${FIRST:-1}
  while [ "$s" -le "$n" ]; do
    d="$tmp/$kind-$effects-$s"
    "$py" -W ignore "$root/tests/diagnose/indep/gen.py" "$kind" "$effects" "$((100 + s))" "$d" >/dev/null 2>&1
    eval "$(indep_drawing "$d/spec.txt")"
    "$damper" diagnose "$root/examples/diagnose/$kind.yaml" --data "$d/data_1.csv" \
      --data "$d/data_2.csv" --data "$d/data_3.csv" -o "$d/out" -q -j "${JOBS:-2}" "$@" >/dev/null 2>&1
    j="$d/out/diagnosis.json"
    got=$(sed -n 's/^  "causes": \[\(.*\)\],$/\1/p' "$j" 2>/dev/null | tr -d '" ' | tr ',' '\n' | sort | tr '\n' '+' | sed 's/+$//')
    [ -n "$got" ] || got=$(sed -n 's/^  "cause": "\([a-z_-]*\)",$/\1/p' "$j" 2>/dev/null)
    [ -n "$got" ] || got=failed
    want=$(echo "$effects" | tr '+' '\n' | sort | tr '\n' '+' | sed 's/+$//')
    while read -r t_effect t_param t_value; do
      [ "$t_effect" = none ] && continue
      line=$(grep "^  \"effect\": {.*\"$t_param\"" "$j" 2>/dev/null | sed "s/.*\"$t_param\": {//")
      ok=-
      if [ -n "$line" ]; then
        v=$(echo "$line" | sed 's/^"value": \([^,]*\),.*/\1/')
        u=$(echo "$line" | sed 's/^[^}]*"uncertainty": \([^,]*\),.*/\1/')
        ok=$(awk -v v="$v" -v u="$u" -v t="$t_value" 'BEGIN { d = v - t; if (d < 0) d = -d; print (d <= u) ? "in" : "out" }')
      fi
      echo "$t_param $ok" >>"$tmp/params"
    done <"$d/truth.txt"
    secs=$(sed -n 's/^  "seconds": \(.*\)$/\1/p' "$j" 2>/dev/null)
    echo "$kind $want $s $got ${secs:-0}" >>"$tmp/results"
    echo "$kind $effects seed $((100 + s)): $got (${secs:-?} s)"
    rm -rf "$d"
    s=$((s + 1))
  done
done
echo
awk '{ k = $1 ":" $2; if (!(k in seen)) { seen[k] = 1; order[++nk] = k }
       cnt[k, $4]++; if (!($4 in named)) { named[$4] = 1; nl[++nn] = $4 }
       tot[k]++; t[k] += $5 }
  END { printf "%-44s", "hidden \\ named"
        for (i = 1; i <= nn; i++) printf " %s", nl[i]; printf "   s/case\n"
        for (j = 1; j <= nk; j++) { k = order[j]; printf "%-44s", k
          for (i = 1; i <= nn; i++) printf " %*d", length(nl[i]), cnt[k, nl[i]]
          printf "   %.0f\n", t[k] / tot[k] } }' "$tmp/results"
echo
awk '{ n[$1]++; if ($2 == "in") i[$1]++ }
  END { for (p in n) printf "%s within its stated 95 %%: %d of %d\n", p, i[p], n[p] }' "$tmp/params"
awk '{ n++; if ($4 == $2) ok++; if ($2 != "none") { ne++; if ($4 == "none") fn++ } }
  END { printf "\n%d of %d right (%.0f %%); none named for a hidden effect %d of %d times\n",
        ok, n, 100 * ok / n, fn, ne
        exit !(ok >= 0.95 * n && fn == 0) }' "$tmp/results"
