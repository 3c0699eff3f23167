#!/usr/bin/env bash
# test_install.sh - make install into a temporary prefix, then the C example built
# against the installed copy with pkg-config and with CMake's find_package, each
# reproducing the paper's golden hashes (U = 5); make uninstall leaves the prefix empty.
# A tool that is absent (pkg-config, cmake: make deps installs them) is reported and
# skipped. Usage: bash tools/install/test_install.sh BUILD
set -u
BUILD=${1:?usage: test_install.sh BUILD}
REPO=$(cd "$(dirname "$0")/../.." && pwd)
case $BUILD in /*) ;; *) BUILD=$REPO/$BUILD ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/demkernel_install.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
golden="$REPO/host_tests/golden/paper_u5.txt"
passed=0 failed=0
ok()  { echo "ok   $1"; passed=$((passed + 1)); }
bad() { echo "FAIL $1${2:+: $2}"; failed=$((failed + 1)); }

# A bare make builds and never installs (the install rules come first in the Makefile).
if make -n -C "$REPO" BUILD="$BUILD" PREFIX="$T/prefix" 2>&1 | grep -q "$T/prefix"; then
  bad "a bare make does not install" "make -n writes into PREFIX"
else ok "a bare make builds and does not install"; fi
make -s -C "$REPO" BUILD="$BUILD" PREFIX="$T/prefix" install >"$T/install.log" 2>&1 || { cat "$T/install.log"; exit 1; }
for f in lib/libdem.a lib/libdem.so include/dem.h include/dem_config.h bin/demsim lib/pkgconfig/demkernel.pc \
         lib/cmake/demkernel/demkernelConfig.cmake; do
  [ -e "$T/prefix/$f" ] || bad "installed: $f"
done
[ $failed -eq 0 ] && ok "make install PREFIX=...: archive, shared library, headers, demsim, pkg-config, CMake package, Python"
nm -D --defined-only "$T/prefix/lib/libdem.so" | awk '{print $3}' | grep -v '^dem_' | grep -q . &&
  bad "libdem.so exports only dem_* symbols" "$(nm -D --defined-only "$T/prefix/lib/libdem.so" | awk '{print $3}' | grep -v '^dem_' | head -3)" ||
  ok "libdem.so exports only the C ABI (dem_*)"

if command -v pkg-config >/dev/null 2>&1; then
  export PKG_CONFIG_PATH="$T/prefix/lib/pkgconfig"
  # shellcheck disable=SC2046
  cc -std=c99 "$REPO/port/c_example/main.c" $(pkg-config --cflags demkernel) "$T/prefix/lib/libdem.a" -o "$T/ex_static" &&
  # shellcheck disable=SC2046
  cc -std=c99 "$REPO/port/c_example/main.c" $(pkg-config --cflags --libs demkernel) -Wl,-rpath,"$T/prefix/lib" -o "$T/ex_pc"
  if "$T/ex_pc" "$golden" 5 >"$T/pc.out" 2>&1 && ldd "$T/ex_pc" | grep -q "$T/prefix/lib/libdem.so" &&
     "$T/ex_static" "$golden" 5 >>"$T/pc.out" 2>&1; then
    ok "pkg-config --cflags --libs demkernel: the C example against the installed libdem.so (and libdem.a) reproduces the goldens"
  else bad "pkg-config: the C example against the installed copy" "$(tail -n 2 "$T/pc.out")"; fi
else
  echo "skip pkg-config: not installed (make deps)"
fi

if command -v cmake >/dev/null 2>&1; then
  mkdir -p "$T/cm"
  cat >"$T/cm/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.13)
project(demkernel_user C)
find_package(demkernel 1 REQUIRED)
add_executable(ex "$REPO/port/c_example/main.c")
target_link_libraries(ex demkernel::dem)
add_executable(ex_shared "$REPO/port/c_example/main.c")
target_link_libraries(ex_shared demkernel::dem_shared)
CMAKE
  if cmake -S "$T/cm" -B "$T/cm/b" -DCMAKE_PREFIX_PATH="$T/prefix" >"$T/cm.log" 2>&1 &&
     cmake --build "$T/cm/b" >>"$T/cm.log" 2>&1 && "$T/cm/b/ex" "$golden" 5 >>"$T/cm.log" 2>&1 &&
     "$T/cm/b/ex_shared" "$golden" 5 >>"$T/cm.log" 2>&1; then
    ok "CMake find_package(demkernel): demkernel::dem and demkernel::dem_shared reproduce the goldens"
  else bad "CMake find_package(demkernel)" "$(tail -n 5 "$T/cm.log")"; fi
else
  echo "skip cmake: not installed (make deps)"
fi

if /usr/bin/python3 -c 'import ctypes' 2>/dev/null; then
  py=$(make -s -C "$REPO" BUILD="$BUILD" PREFIX="$T/prefix" print-pythondir)
  if env -u DEMKERNEL_LIB PYTHONPATH="$py" /usr/bin/python3 -c 'import demkernel, sys
w = demkernel.World()
print(demkernel.LIBRARY_PATH)
sys.exit(0 if w.disc_count == 0 and demkernel.LIBRARY_PATH.startswith(sys.argv[1]) else 1)' "$T/prefix/lib" \
       >"$T/py.log" 2>&1; then
    ok "the installed Python package imports and loads the installed libdem.so"
  else bad "the installed Python package" "$(tail -n 3 "$T/py.log")"; fi
fi

make -s -C "$REPO" BUILD="$BUILD" PREFIX="$T/prefix" uninstall >/dev/null 2>&1
left=$(find "$T/prefix" -type f | wc -l)
if [ "$left" = 0 ]; then ok "make uninstall removes every installed file"; else bad "make uninstall" "$left files left"; fi
echo "install: $passed passed, $failed failed"
[ $failed -eq 0 ]
