#!/bin/sh
# The installed library, as a user sees it: install into a temporary
# prefix; libdamperlab.so with its SONAME and only the public API exported;
# every installed header compiles on its own (-std=c11 -Wall -Wextra
# -Werror -pedantic; damperlab.h also as C++); then a small C program
# (tests/install/consumer.c) is built against the prefix twice, with
# pkg-config and with find_package(damperlab), and runs the monotube
# through the API with the installed .so (checked with ldd), against what
# the installed `damper run` writes for the same model.
#   test_install.sh BUILD_DIR SOURCE_DIR CC [CFLAGS]
set -u
bin=$1
src=$2
cc=$3
cflags=${4:-}
here=$src/tests/install
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib/expect.sh"
prefix=$tmp/prefix

cmake --install "$bin" --prefix "$prefix" >"$tmp/install.log" 2>&1
expect "cmake --install into $prefix" [ $? -eq 0 ] || cat "$tmp/install.log"
libdir=$(dirname "$(find "$prefix" -name 'libdamperlab.so' | head -n 1)")
inc=$prefix/include/damperlab
v=$(sed -n 's/^project(damperlab VERSION \([0-9.]*\) .*/\1/p' "$src/CMakeLists.txt")
expect "libdamperlab.so.$v installed" [ -f "$libdir/libdamperlab.so.$v" ]
expect "libdamperlab.so -> libdamperlab.so.0 -> libdamperlab.so.$v" \
  [ "$(readlink "$libdir/libdamperlab.so")" = libdamperlab.so.0 -a \
    "$(readlink "$libdir/libdamperlab.so.0")" = "libdamperlab.so.$v" ]
soname=$(readelf -d "$libdir/libdamperlab.so.$v" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
expect "SONAME libdamperlab.so.0 ($soname)" [ "$soname" = libdamperlab.so.0 ]
expect "the static libraries are not installed" \
  [ -z "$(find "$prefix" -name '*.a')" ]
# the manual page (renders without a groff warning) and the bash
# completion (completes the commands and a command's options)
expect "man page installed" [ -f "$prefix/share/man/man1/damper.1" ]
if command -v groff >/dev/null 2>&1; then
  expect "man page renders without warnings" [ -z "$(groff -man -ww -z "$prefix/share/man/man1/damper.1" 2>&1)" ]
fi
comp=$prefix/share/bash-completion/completions/damper
expect "bash completion installed" [ -f "$comp" ]
if command -v bash >/dev/null 2>&1; then
  expect "completion: the commands" [ "$(bash -c ". '$comp'; COMP_WORDS=(damper sw); COMP_CWORD=1; _damper; echo \${COMPREPLY[*]}")" = "sweep" ]
  expect "completion: an option of sweep" [ "$(bash -c ". '$comp'; COMP_WORDS=(damper sweep --dat); COMP_CWORD=2; _damper; echo \${COMPREPLY[*]}")" = "--data" ]
fi

# Exported: the public API and nothing else. Every defined dynamic symbol
# (but the linker's own) is declared in an installed header, and every
# function of public_symbols.txt is exported.
nm -D --defined-only --format=posix "$libdir/libdamperlab.so.$v" |
  awk '{ print $1 }' | grep -Ev '^(_init|_fini|_edata|_end|__bss_start)$' |
  sort >"$tmp/exported"
expect "some symbols exported" [ -s "$tmp/exported" ]
leaked=""
while read -r sym; do
  grep -qw "$sym" "$inc"/*.h || leaked="$leaked $sym"
done <"$tmp/exported"
expect "every exported symbol is in an installed header (not:$leaked)" [ -z "$leaked" ]
missing=""
while read -r sym; do
  grep -qx "$sym" "$tmp/exported" || missing="$missing $sym"
done <"$here/public_symbols.txt"
expect "every public function is exported (missing:$missing)" [ -z "$missing" ]
expect "internals are not exported (dm_model_load, dm_netlist_build, dm_solver_run)" \
  sh -c '! grep -Eqx "dm_model_load|dm_netlist_build|dm_solver_run|dm_type_chamber" "$1"' - "$tmp/exported"

# The headers: damperlab.h and exactly what it includes, each compiling
# on its own, strictly.
expect "damperlab.h installed" [ -f "$inc/damperlab.h" ]
for h in "$inc"/*.h; do
  name=$(basename "$h")
  printf '#include <%s>\ntypedef int not_empty;\n' "$name" |
    $cc -std=c11 -Wall -Wextra -Werror -pedantic -fsyntax-only -I"$inc" \
      -x c - >"$tmp/h.log" 2>&1
  expect "$name compiles on its own (-std=c11 -pedantic -Werror)" [ $? -eq 0 ] ||
    cat "$tmp/h.log"
done
extra=""
for h in "$inc"/*.h; do
  name=$(basename "$h")
  [ "$name" = damperlab.h ] && continue
  grep -q "#include \"$name\"" "$inc"/*.h || extra="$extra $name"
done
expect "every installed header is reached from damperlab.h (not:$extra)" [ -z "$extra" ]
if command -v c++ >/dev/null 2>&1; then
  printf '#include <damperlab.h>\nint main() { return dm_abi_version() > 0 ? 0 : 1; }\n' |
    c++ -std=c++11 -Wall -Wextra -Werror -pedantic -fsyntax-only -I"$inc" \
      -x c++ - >"$tmp/h.log" 2>&1
  expect "damperlab.h compiles as C++" [ $? -eq 0 ] || cat "$tmp/h.log"
fi

# What the installed CLI writes for the same model: the reference.
"$prefix/bin/damper" run "$src/models/monotube.yaml" -q -o "$tmp/ref.csv"
expect "the installed damper runs the monotube" [ $? -eq 0 ]

uses_installed() { # PROGRAM [LD_LIBRARY_PATH]: ldd finds the prefix's .so
  LD_LIBRARY_PATH=${2:-} ldd "$1" |
    grep -q "libdamperlab.so.0 => $libdir/libdamperlab.so.0 "
}

# 1. pkg-config
pc=$(find "$prefix" -name damperlab.pc | head -n 1)
expect "damperlab.pc installed" [ -n "$pc" ]
export PKG_CONFIG_PATH
PKG_CONFIG_PATH=$(dirname "$pc")
expect "pkg-config knows damperlab $v" [ "$(pkg-config --modversion damperlab)" = "$v" ]
expect "pkg-config --static names the private dependencies" \
  sh -c 'pkg-config --static --libs damperlab | grep -q -- "-lklu" &&
         pkg-config --static --libs damperlab | grep -q -- "-lsundials_ida" &&
         pkg-config --static --libs damperlab | grep -q -- "-lyaml" &&
         pkg-config --static --libs damperlab | grep -q -- "-lgsl"'
# shellcheck disable=SC2046,SC2086
$cc -std=c11 -Wall -Wextra -Werror -pedantic $cflags \
  $(pkg-config --cflags damperlab) "$here/consumer.c" -o "$tmp/consumer_pc" \
  $(pkg-config --libs damperlab) -lm >"$tmp/pc.log" 2>&1
expect "build with pkg-config" [ $? -eq 0 ] || cat "$tmp/pc.log"
expect "the pkg-config build uses the installed libdamperlab.so.0" \
  uses_installed "$tmp/consumer_pc" "$libdir"
LD_LIBRARY_PATH=$libdir "$tmp/consumer_pc" "$src/models/monotube.yaml" \
  "$tmp/ref.csv" >"$tmp/pc.out" 2>&1
expect "the pkg-config build runs the monotube" [ $? -eq 0 ]
cat "$tmp/pc.out"

# 2. find_package(damperlab)
cmake -S "$here" -B "$tmp/build-cmake" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_C_FLAGS="-Werror $cflags" \
  -DCMAKE_EXE_LINKER_FLAGS="$cflags" >"$tmp/cfg.log" 2>&1
expect "configure with find_package(damperlab)" [ $? -eq 0 ] || cat "$tmp/cfg.log"
cmake --build "$tmp/build-cmake" >"$tmp/build.log" 2>&1
expect "build with damperlab::damperlab" [ $? -eq 0 ] || cat "$tmp/build.log"
expect "the CMake build uses the installed libdamperlab.so.0" \
  uses_installed "$tmp/build-cmake/consumer"
"$tmp/build-cmake/consumer" "$src/models/monotube.yaml" "$tmp/ref.csv" \
  >"$tmp/cm.out" 2>&1
expect "the CMake build runs the monotube (its rpath finds the library)" [ $? -eq 0 ]
cat "$tmp/cm.out"
expect "both builds give the same numbers" cmp -s "$tmp/pc.out" "$tmp/cm.out"

# 3. The Python module from the prefix: it finds the installed library by
# itself (no DAMPERLAB_LIB) and the installed damper for fit/diagnose.
# Skipped without numpy (python3-numpy is a test dependency) or under the
# sanitizers (python3 is not instrumented).
py=/usr/bin/python3
if [ -z "$cflags" ] && "$py" -c 'import numpy' 2>/dev/null; then
  env -u DAMPERLAB_LIB -u DAMPERLAB_DAMPER \
    PYTHONPATH="$prefix/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 \
    "$py" - "$src/models/monotube.yaml" "$prefix" >"$tmp/py.out" 2>&1 <<'PY'
import sys, damperlab
model, prefix = sys.argv[1], sys.argv[2]
assert damperlab._lib._name.startswith(prefix), damperlab._lib._name
assert damperlab._damper().startswith(prefix), damperlab._damper()
m = damperlab.Model(model, set={"solver.t_end": 0.5})
f10 = m.run(outputs="dyno.F")["dyno.F"].max()
m.set("bleed.clicks", 20)
f20 = m.run(outputs="dyno.F")["dyno.F"].max()
print("python: peak rebound %.1f N at 10 clicks, %.1f N at 20" % (f10, f20))
assert f20 < f10
PY
  expect "the installed Python module runs the monotube on the installed library" [ $? -eq 0 ]
  cat "$tmp/py.out"
fi
expect_summary
