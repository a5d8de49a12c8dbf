#!/bin/sh
# ABI check with libabigail: the types and functions of the installed headers, as LIBRARY's debug info has them,
# equal the committed baseline. After a deliberate change: tests/abi/check_abi.sh LIBRARY BASELINE INCLUDE --update
# (and say what changed in CHANGELOG.md's ABI section).
# Usage: check_abi.sh LIBRARY BASELINE INCLUDE_DIR [--update]
set -eu
lib=$1
base=$2
inc=$3
for t in abidw abidiff; do
  command -v "$t" >/dev/null || { echo "$t not found: install abigail-tools (scripts/setup-deps does)" >&2; exit 1; }
done
opts="--drop-private-types --exported-interfaces-only"
if [ "${4:-}" = --update ]; then
  # shellcheck disable=SC2086
  abidw --headers-dir "$inc" $opts --no-show-locs --no-corpus-path --no-comp-dir-path --out-file "$base" "$lib"
  root=$(cd "$inc/.." && pwd) # translation units by their path in the tree, not on this machine
  sed -i "s#path='$root/#path='#" "$base"
  echo "ABI baseline written to $base"
  exit 0
fi
set +e
# shellcheck disable=SC2086
abidiff --fail-no-debug-info --headers-dir2 "$inc" $opts --no-show-locs "$base" "$lib"
rc=$?
set -e
if [ $rc -ne 0 ]; then
  echo "the ABI differs from $base (abidiff status $rc); if the change is meant, update the baseline with" >&2
  echo "  sh $0 $lib $base $inc --update" >&2
  exit 1
fi
echo "ABI: the exported interfaces match $base"
