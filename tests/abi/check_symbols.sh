#!/bin/sh
# ABI check: the exported symbols of libterrabld.so equal tests/abi/symbols.txt, and all are tbld_*.
# Usage: check_symbols.sh LIBRARY SYMBOLS_TXT
set -eu
lib=$1
want=$2
got=$(mktemp)
trap 'rm -f "$got"' EXIT
# Defined dynamic symbols, without the version node (an absolute symbol named after lib/terrabld.map).
nm -D --defined-only "$lib" | awk '$2 != "A" {print $3}' | sed 's/@.*//' | sort -u >"$got"
bad=$(grep -v '^tbld_' "$got" || true)
if [ -n "$bad" ]; then
  echo "symbols outside the tbld_ namespace are exported:" >&2
  echo "$bad" >&2
  exit 1
fi
internal=$(grep -E '^tbld__|^tbld_shim_' "$got" || true)
if [ -n "$internal" ]; then
  echo "internal symbols are exported:" >&2
  echo "$internal" >&2
  exit 1
fi
if ! diff -u "$want" "$got"; then
  echo "exported symbols differ from $want (update it with the change, and CHANGELOG.md's ABI section)" >&2
  exit 1
fi
# The version node is the one the map file defines.
nm -D --defined-only "$lib" | awk '$2 == "A" {print $3}' | grep -qx 'TBLD_0.1'
echo "ABI: $(wc -l <"$got") exported symbols match $want"
