#!/usr/bin/env bash
# Plugins built by other compilers and standard libraries than blockflow's: the C++ plugins
# with clang++ over libstdc++ and over libc++, the C one with cc and clang, each loaded into
# this (GCC-built) blockflow. Nothing but C crosses the boundary, so each must give the
# numbers of the plugin built with the project's compiler, to the last bit, and export no
# blockflow name but its entry point.
# Usage: plugin_compilers_test.sh BLOCKFLOW SOURCE_DIR PLUGIN_DIR
set -u
blockflow=$1
src=$2
plugins=$3
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/check.sh"
cd "$work"
unset BLOCKFLOW_PLUGIN_PATH

includes="-I$src/core/include -I/usr/include/eigen3"
if ! command -v clang++ >/dev/null; then
  echo "skipped: no clang++ (scripts/setup installs it)"
  exit 77  # ctest: skipped
fi
toolchains=("clang++ -stdlib=libstdc++")
if echo '#include <vector>' | clang++ -stdlib=libc++ -x c++ -fsyntax-only - 2>/dev/null; then
  toolchains+=("clang++ -stdlib=libc++")
else
  echo "note: no libc++ headers (libc++-dev), so clang over libstdc++ only"
fi

# Of blockflow's names, the library exports blockflow_plugin alone: none of the C++ layer's
# (the standard library's own templates may stay visible, as its headers ask).
exports_only_entry() {
  test "$(nm -D --defined-only "$1" | awk '{ print $3 }' | grep blockflow)" = blockflow_plugin
}

# The reference runs, with the plugins built by CMake (the project's compiler).
"$blockflow" run "$src/examples/plugins/coulomb_servo.xml" --plugin "$plugins/friction_models.so" \
  -q -o friction.reference.csv
"$blockflow" run "$src/examples/plugins/thermostat_room.xml" --plugin "$plugins/thermostat.so" \
  -q -o thermostat.reference.csv
cp "$src/tests/plugins/lag_compare.xml" lag.xml

for toolchain in "${toolchains[@]}"; do
  tag=$(echo "$toolchain" | tr -c 'a-z0-9+\n' _)
  for plugin in friction_models:examples/plugins/stribeck_friction.cpp lag:tests/plugins/lag_plugin.cpp; do
    name=${plugin%%:*}
    file=$name.$tag.so
    check "$toolchain builds $name" $toolchain -std=c++20 -O2 -shared -fPIC -fvisibility=hidden \
      -fvisibility-inlines-hidden -Wall -Wextra -Wpedantic -Werror $includes \
      "$src/${plugin#*:}" -o "$file"
    check "... exporting blockflow_plugin only" exports_only_entry "$file"
  done
  check "$toolchain's friction plugin runs in blockflow" \
    test "$(status_of "$blockflow" run "$src/examples/plugins/coulomb_servo.xml" \
            --plugin "friction_models.$tag.so" -q -o friction.$tag.csv)" = 0
  check "... giving the numbers of the one built with blockflow's compiler" \
    cmp -s friction.reference.csv friction.$tag.csv
  check "$toolchain's lag plugin runs" \
    test "$(status_of "$blockflow" run lag.xml --plugin "lag.$tag.so" -q -o lag.$tag.csv)" = 0
  check "... giving the built-in blocks' numbers exactly" \
    awk -F, 'NR > 1 && $2 != $3 { bad = 1 } END { exit bad || NR < 10 }' lag.$tag.csv
done

# Built without -fvisibility=hidden, as a careless build would: plugin.h keeps its own layer
# hidden, so two such plugins in one process keep their own registries and host pointers.
for plugin in friction_models:examples/plugins/stribeck_friction.cpp lag:tests/plugins/lag_plugin.cpp; do
  name=${plugin%%:*}
  check "clang++ builds $name with default visibility" clang++ -std=c++20 -O2 -shared -fPIC \
    $includes "$src/${plugin#*:}" -o "$name.visible.so"
  check "... exporting blockflow_plugin only" exports_only_entry "$name.visible.so"
done
check "two such plugins load into one blockflow" test "$(status_of "$blockflow" run lag.xml \
  --plugin lag.visible.so --plugin friction_models.visible.so -q -o both.csv)" = 0
check "... each with its own types" test "$(status_of "$blockflow" run \
  "$src/examples/plugins/coulomb_servo.xml" --plugin lag.visible.so \
  --plugin friction_models.visible.so -q -o both_friction.csv)" = 0
check "... and numbers" cmp -s friction.reference.csv both_friction.csv

for cc in cc clang; do
  check "$cc -std=c99 -Wall -Wextra -pedantic builds the C example without a warning" \
    $cc -std=c99 -Wall -Wextra -pedantic -Werror -O2 -shared -fPIC -fvisibility=hidden \
    -I"$src/core/include" "$src/examples/plugins/thermostat.c" -o thermostat.$cc.so
  check "... exporting blockflow_plugin only" exports_only_entry thermostat.$cc.so
  check "... and it runs" test "$(status_of "$blockflow" run \
    "$src/examples/plugins/thermostat_room.xml" --plugin "thermostat.$cc.so" -q \
    -o thermostat.$cc.csv)" = 0
  check "... giving the numbers of the one CMake built" \
    cmp -s thermostat.reference.csv thermostat.$cc.csv
done

if [ "$failures" -gt 0 ]; then echo "$failures checks failed"; exit 1; fi
echo "all plugin compiler checks passed"
