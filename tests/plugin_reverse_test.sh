#!/usr/bin/env bash
# The plugin boundary the other way round from plugin_compilers_test.sh: plugins built by
# GCC (g++ over libstdc++, gcc for C) loaded into a blockflow built by clang (.ci/run uses
# the fuzz build's). The C++ plugin's lag must give the built-in blocks' numbers exactly,
# the C thermostat its closed form.
# Usage: plugin_reverse_test.sh BLOCKFLOW SOURCE_DIR
set -u
blockflow=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
source "$src/tests/check.sh"
cd "$work"
unset BLOCKFLOW_PLUGIN_PATH
# An instrumented blockflow (the fuzz build's AddressSanitizer) loading uninstrumented code.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0}

check "g++ builds the lag plugin" g++ -std=c++20 -O2 -shared -fPIC -fvisibility=hidden \
  -fvisibility-inlines-hidden -Wall -Wextra -Wpedantic -Werror -I"$src/core/include" \
  -I/usr/include/eigen3 "$src/tests/plugins/lag_plugin.cpp" -o lag.so
check "... it runs in the clang-built blockflow" test "$(status_of "$blockflow" run \
  "$src/tests/plugins/lag_compare.xml" --plugin ./lag.so -q -o lag.csv)" = 0
check "... giving the built-in blocks' numbers exactly" \
  awk -F, 'NR > 1 && $2 != $3 { bad = 1 } END { exit bad || NR < 10 }' lag.csv

check "gcc builds the C example" gcc -std=c99 -Wall -Wextra -pedantic -Werror -O2 -shared \
  -fPIC -fvisibility=hidden -I"$src/core/include" "$src/examples/plugins/thermostat.c" \
  -o thermostat.so
check "... it runs in the clang-built blockflow" test "$(status_of "$blockflow" run \
  "$src/examples/plugins/thermostat_room.xml" --plugin ./thermostat.so -q -o room.csv)" = 0
# The heater first switches off where T reaches 21: t = 600 ln(15/9).
check "... switching off at the closed form's time" awk -F, '
  NR > 2 && $3 == 0 && on && !seen { seen = 1; d = $1 - 600 * log(15 / 9); near = d * d < 1e-12 }
  { on = $3 == 1 } END { exit !(seen && near) }' room.csv

if [ "$failures" -gt 0 ]; then echo "$failures checks failed"; exit 1; fi
echo "all reverse plugin checks passed"
