#!/bin/sh
# Line and branch coverage that the fuzz corpora reach, per source file
# (clang source-based coverage): builds the replay programs of tests/fuzz
# in build-cov/ with -fprofile-instr-generate -fcoverage-mapping, replays
# each target's seed corpus, its regression inputs and what `make fuzz`
# found (build-fuzz/corpus/<target>), and prints llvm-cov's report for the
# files that target is about.   sh scripts/fuzz-coverage.sh [JOBS]
# (FUZZ_COVERAGE_TARGETS="args data" for some targets only)
set -eu
jobs=${1:-2}
cov=build-cov
CC=clang cmake -S . -B $cov -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_FLAGS="-fprofile-instr-generate -fcoverage-mapping" >/dev/null
targets=${FUZZ_COVERAGE_TARGETS:-"model units csv expr set eqtype args plugin svg data"}
for t in $targets; do
  cmake --build $cov -j "$jobs" --target replay_fuzz_$t >/dev/null
done
for t in $targets; do
  case $t in
  model) files="core/dm_yaml.c core/dm_model.c core/dm_netlist.c" ;;
  units) files="core/dm_units.c" ;;
  csv) files="core/dm_csv.c" ;;
  expr) files="core/dm_expr.c" ;;
  set) files="core/dm_model.c" ;;
  eqtype) files="core/dm_eqtype.c core/dm_expr.c" ;;
  args) files="cli/cli_args.c cli/cli_fit.c" ;;
  plugin) files="core/dm_registry.c" ;;
  svg) files="cli/cli_svg.c" ;;
  data) files="analysis/dm_data.c core/dm_csv.c" ;;
  esac
  dirs="tests/fuzz/corpus/$t tests/fuzz/regress/$t"
  [ -d build-fuzz/corpus/$t ] && dirs="$dirs build-fuzz/corpus/$t"
  rm -f $cov/$t.profraw
  # shellcheck disable=SC2086
  LLVM_PROFILE_FILE=$cov/$t.profraw $cov/tests/replay_fuzz_$t $dirs |
    grep -E 'replayed|passed'
  llvm-profdata merge -sparse $cov/$t.profraw -o $cov/$t.profdata
  echo "== fuzz_$t"
  # shellcheck disable=SC2086
  llvm-cov report $cov/tests/replay_fuzz_$t -instr-profile=$cov/$t.profdata \
    $files | sed -n '1p;3,$p'
done
