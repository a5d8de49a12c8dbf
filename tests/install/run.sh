#!/bin/sh
# Installs the build into a temporary prefix and builds examples/minimal.c against it twice: with
# find_package(terrabld) and with pkg-config. Usage: run.sh BUILD_DIR SOURCE_DIR [EXTRA_CFLAGS]
set -eu
build=$1
src=$2
extra=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
libdir=$(dirname "$(find "$prefix" -name 'libterrabld.so.0' | head -n 1)")
# the installed tools start without LD_LIBRARY_PATH (their RUNPATH is $ORIGIN/../lib)
env -u LD_LIBRARY_PATH "$prefix/bin/tbld-check" --version | grep -q '^tbld-check (libterrabld) '
export LD_LIBRARY_PATH="$libdir"
# find_package
cmake -S "$src/tests/install" -B "$work/b" -DCMAKE_PREFIX_PATH="$prefix" -DTBLD_SOURCE_DIR="$src" \
  -DCMAKE_C_FLAGS="$extra" >/dev/null
cmake --build "$work/b" >/dev/null
"$work/b/minimal" "$work/t.ply" | grep -q '"valid":true,"closed":true'
test -s "$work/t.ply"
# pkg-config
pcdir=$(dirname "$(find "$prefix" -name terrabld.pc | head -n 1)")
PKG_CONFIG_PATH=$pcdir pkg-config --exact-version="$(sed -n 's/^Version: //p' "$pcdir/terrabld.pc")" terrabld
# shellcheck disable=SC2046
cc $extra -std=c99 -o "$work/minimal-pc" "$src/examples/minimal.c" $(PKG_CONFIG_PATH=$pcdir pkg-config --cflags --libs terrabld)
"$work/minimal-pc" | grep -q '"valid":true'
# a static link learns every dependency (GDAL too, when the build has it)
if grep -q 'TBLD_WITH_GDAL:BOOL=ON' "$build/CMakeCache.txt"; then
  PKG_CONFIG_PATH=$pcdir pkg-config --static --libs terrabld | grep -q -- '-lgdal'
fi
# the installed Python package imports where the install put it, and finds the installed library itself
pydir=$(find "$prefix" -type d -name terrabld -path '*dist-packages*' | head -n 1)
preload=""  # a sanitizer build's library needs its runtimes first in an uninstrumented interpreter
case "$extra" in *sanitize*) preload="$(cc -print-file-name=libasan.so):$(cc -print-file-name=libubsan.so)" ;; esac
env -u LD_LIBRARY_PATH -u TERRABLD_LIBRARY PYTHONPATH="$(dirname "$pydir")" LD_PRELOAD="$preload" ASAN_OPTIONS=detect_leaks=0 \
  /usr/bin/python3 -c "import terrabld, sys; sys.exit(terrabld.version() != '$(sed -n 's/^Version: //p' "$pcdir/terrabld.pc")')"
# the licence and the docs are installed
test -f "$prefix/share/doc/terrabld/LICENSE" && test -f "$prefix/share/doc/terrabld/docs/guide.md"
test -f "$prefix/share/doc/terrabld/docs/images/4-simplified.png"
# the installed package also has the soname link and the headers
test -e "$libdir/libterrabld.so.0.1.0"
test -f "$prefix/include/terrabld.h"
echo "install tree OK: find_package and pkg-config both build and run examples/minimal.c"
