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
# Every type the exported functions reach, but the handles the headers keep opaque (typedef struct tbld_x tbld_x;):
# their insides are the library's own. (--headers-dir would drop every type of the baseline, which keeps no
# source locations, and so hide every change of a public struct.)
supp=$(mktemp)
trap 'rm -f "$supp"' EXIT
opaque=$(grep -ho 'typedef struct tbld_[a-z0-9_]* tbld_[a-z0-9_]*;' "$inc"/terrabld/*.h | awk '{print $3}' | sort -u |
  paste -sd'|' -)
printf '[suppress_type]\n  name_regexp = ^(struct )?(%s)$\n' "$opaque" >"$supp"
opts="--exported-interfaces-only"
if [ "${4:-}" = --update ]; then
  # shellcheck disable=SC2086
  abidw $opts --no-show-locs --no-corpus-path --no-comp-dir-path --out-file "$base" "$lib"
  root=$(cd "$inc/.." && pwd) # translation units by their path in the tree, not on this machine
  sed -i "s#path='$root/#path='#" "$base"
  echo "ABI baseline written to $base"
  exit 0
fi
set +e
# shellcheck disable=SC2086
abidiff --fail-no-debug-info --suppressions "$supp" $opts --no-show-locs "$base" "$lib"
rc=$?
set -e
if [ $rc -ne 0 ]; then
  echo "the ABI differs from $base (abidiff status $rc); if the change is meant, update the baseline with" >&2
  echo "  sh $0 $lib $base $inc --update" >&2
  exit 1
fi
echo "ABI: the exported interfaces match $base"
