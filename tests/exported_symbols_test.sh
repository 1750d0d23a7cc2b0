#!/usr/bin/env bash
# What libblockflow.so exports of blockflow's names must be what core/exported_symbols.txt
# lists: the public headers' declarations (blockflow/export.h), nothing of the engine's own.
# A change to the list is a change to the library's interface: make it on purpose, with
# --update, and say so in the commit.
# Usage: exported_symbols_test.sh LIBRARY LIST [--update]
set -euo pipefail
library=$1
list=$2

# Demangled, blockflow's own names defined by the library (nm's T, D, B, R): what its
# sources define out of line. Vague-linkage symbols (weak, unique: vtables and typeinfo of
# inline classes, templates, inline functions' statics) are left out: they come and go with
# the optimizer's inlining and the sanitizers, and are defined wherever they are used.
exported() {
  nm -D --defined-only "$library" | awk '$2 ~ /^[TDBR]$/ { print $3 }' | c++filt |
    grep -E '^((typeinfo|typeinfo name|vtable|VTT|guard variable) for |(non-)?virtual thunk to )?blockflow::' |
    LC_ALL=C sort -u
}

if [ "${3:-}" = --update ]; then
  exported >"$list"
  echo "wrote $(wc -l <"$list") symbols to $list"
  exit 0
fi
if diff <(exported) "$list" >/dev/null; then
  echo "ok: libblockflow.so exports the $(wc -l <"$list") symbols of $list"
  exit 0
fi
echo "FAILED: libblockflow.so's exported symbols differ from $list (< exported now, > listed):"
diff <(exported) "$list" | grep '^[<>]' | head -40
echo "if the change is intended: $0 $library $list --update"
exit 1
