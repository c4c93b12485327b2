#!/bin/sh
# The shared library exports the public API and nothing else: every
# defined dynamic symbol starts with kiwi_, and every function the public
# headers declare with KIWI_EXPORT is there.
#   check_exports.sh LIBRARY.so INCLUDE_DIR
set -eu
lib=$1
include=$2
# the linker's bounds of SanitizerCoverage's sections (__start___sancov_*,
# __stop___sancov_*) appear in a -DKIWI_FUZZ=ON build only: not API
exported=$(nm -D --defined-only "$lib" | awk 'NF == 3 { print $3 }' |
  grep -v '^__st\(art\|op\)___sancov_' | sort)
stray=$(printf '%s\n' "$exported" | grep -v '^kiwi_' || true)
if [ -n "$stray" ]; then
  echo "symbols outside the kiwi_ API exported from $lib:" >&2
  printf '%s\n' "$stray" >&2
  exit 1
fi
declared=$(cat "$include"/kiwi.h "$include"/kiwi/*.h |
  tr '\n' ' ' | grep -o 'KIWI_EXPORT[^(;]*(' |
  grep -o 'kiwi_[a-z0-9_]*($' | tr -d '(' | sort -u)
missing=$(printf '%s\n' "$declared" | while read -r name; do
  printf '%s\n' "$exported" | grep -qx "$name" || echo "$name"
done)
if [ -n "$missing" ]; then
  echo "declared with KIWI_EXPORT but not exported from $lib:" >&2
  printf '%s\n' "$missing" >&2
  exit 1
fi
echo "$(printf '%s\n' "$exported" | wc -l) symbols, all kiwi_, every declared one present"
