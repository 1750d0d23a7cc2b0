#!/usr/bin/env bash
# What a plugin author does: install blockflow to a prefix, build examples/plugins/ out of
# tree against it with find_package(blockflow), run its diagram with the installed runner.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
test -x "$prefix/bin/blockflow"
test -f "$prefix/include/blockflow/plugin.h"
cmake -S "$src/examples/plugins" -B "$work/plugin" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$work/configure.log"
cmake --build "$work/plugin" >"$work/build.log"
plugin=$work/plugin/friction_models.so
test -f "$plugin"
echo "ok: installed, and the example plugin built against the installed package"

# A constant torque u = 0.5 from omega(0) = 1 rad/s: the velocity never reverses, so the
# Coulomb model is F = Fc + sigma2 omega (the Stribeck term is exp(-1e4) there) and
# J omega' = u - Fc - sigma2 omega has omega(t) = 11 - 10 exp(-2 t).
cd "$work"
"$prefix/bin/blockflow" run "$src/examples/plugins/coulomb_servo.xml" --plugin "$plugin" \
  --set bias=0.5 --set amplitude=0 --set omega0=1 --stop 2 -o constant.csv -q
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
         { t = $1; w = $col["omega_coulomb"]; exact = 11 - 10 * exp(-2 * t)
           e = w - exact; if (e < 0) e = -e; if (e > worst) worst = e }
         END { printf "max |omega - exact| = %.3g rad/s over %d rows\n", worst, NR - 1
               exit !(NR > 100 && worst < 1e-7) }' constant.csv
echo "ok: the plugin's block matches the analytic solution"

# The example as shipped: a sine torque, Coulomb beside LuGre.
"$prefix/bin/blockflow" run "$src/examples/plugins/coulomb_servo.xml" --plugin "$plugin" \
  -o sine.csv -q
test "$(wc -l <sine.csv)" = 402
echo "ok: the example diagram runs"

# Without the plugin it says which one it needs.
if "$prefix/bin/blockflow" validate "$src/examples/plugins/coulomb_servo.xml" 2>err.txt; then
  echo "FAILED: ran without its plugin"; exit 1
fi
grep -q "error: diagram needs plugin friction_models; load it with --plugin or BLOCKFLOW_PLUGIN_PATH" err.txt
# The installed runner packs the installed FMU binary; the FMU runs in the installed runner.
"$prefix/bin/blockflow" export-fmu "$src/examples/fmu/mass_spring_damper.xml" -o msd.fmu
cat > back.xml <<'EOF'
<diagram name="back" format="1">
  <simulation stop="1" step="1e-3"/>
  <block type="Constant" name="no_force" value="0"/>
  <block type="FMU" name="msd" file="msd.fmu" sample_time="1e-3"/>
  <connect from="no_force" to="msd.F"/>
  <log signal="msd.x" name="x"/>
</diagram>
EOF
"$prefix/bin/blockflow" run back.xml -o back.csv -q
test "$(wc -l <back.csv)" = 1002
echo "ok: the installed export-fmu writes an FMU that runs"
echo "all install checks passed"
