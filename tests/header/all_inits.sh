#!/bin/sh
# Every TBLD_*_INIT macro of the public headers is in header_c.c's list (which instantiates each and calls its _init).
# Usage: all_inits.sh INCLUDE_DIR HEADER_C
set -eu
want=$(grep -ho '#define TBLD_[A-Z_]*_INIT\b' "$1"/terrabld/*.h | sed 's/#define TBLD_//; s/_INIT$//' | sort)
have=$(grep -o 'X([a-z_]*, [A-Z_]*)' "$2" | sed 's/.*, //; s/)//' | sort)
if [ "$want" != "$have" ]; then
  echo "the INIT macros of the headers and the list in $2 differ:" >&2
  printf '%s\n' "$want" >/tmp/tbld_inits_want.$$; printf '%s\n' "$have" >/tmp/tbld_inits_have.$$
  diff /tmp/tbld_inits_want.$$ /tmp/tbld_inits_have.$$ >&2 || true
  rm -f /tmp/tbld_inits_want.$$ /tmp/tbld_inits_have.$$
  exit 1
fi
echo "header: $(printf '%s\n' "$want" | wc -l) INIT macros, each instantiated by $2"
