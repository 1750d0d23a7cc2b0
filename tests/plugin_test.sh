#!/usr/bin/env bash
# The plugin boundary: loading by --plugin and BLOCKFLOW_PLUGIN_PATH, <requires>, and one
# clear error naming the plugin file for each way a plugin can be broken.
# Usage: plugin_test.sh BLOCKFLOW PLUGIN_DIR
set -u
blockflow=$1
plugins=$2
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/check.sh"
cd "$work"
unset BLOCKFLOW_PLUGIN_PATH
one_line() { test "$(wc -l <err.txt)" = 1; }  # the error is one line

diagram() {  # diagram FILE TYPE [REQUIRES]: a clock through one block of TYPE, logged
  local requires=""
  if [ -n "${3:-}" ]; then requires="<requires plugin=\"$3\"/>"; fi
  cat >"$1" <<XML
<diagram name="${1%.xml}" format="1">
  $requires
  <simulation stop="1" step="0.1"/>
  <block type="Clock" name="clock"/>
  <block type="$2" name="probe"/>
  <connect from="clock" to="probe"/>
  <log signal="probe" name="y"/>
</diagram>
XML
}

# A working plugin, by --plugin and by the search path.
mkdir good_only && cp "$plugins/good.so" good_only/
diagram pass.xml PassThrough good
check "--plugin loads a plugin" test "$(status_of "$blockflow" run pass.xml --plugin "$plugins/good.so" -o pass.csv)" = 0
check "its block computes" test "$(tail -1 pass.csv)" = "1,1"
check "BLOCKFLOW_PLUGIN_PATH loads every .so of its directories" \
  test "$(BLOCKFLOW_PLUGIN_PATH="/nonexistent:$work/none:$work/good_only" status_of "$blockflow" run pass.xml -o p2.csv)" = 0
check "the same plugin named twice is loaded once" \
  test "$(BLOCKFLOW_PLUGIN_PATH="$work/good_only" status_of "$blockflow" validate pass.xml --plugin "$work/good_only/good.so")" = 0
"$blockflow" blocks --plugin "$plugins/good.so" >out.txt
check "blocks names the plugin of each type" grep -q "^plugin good (.*good.so):" out.txt
check "blocks lists the plugin's types under it" bash -c "sed -n '/^plugin good/,\$p' out.txt | grep -q PassThrough"
"$blockflow" blocks PassThrough --plugin "$plugins/good.so" >out.txt
check "blocks TYPE names the plugin" grep -q "\[plugin good (.*good.so)\]" out.txt

# <requires> without the plugin: exit 2, the message the user can act on.
check "a required plugin not loaded exits 2" test "$(status_of "$blockflow" run pass.xml -o req.csv)" = 2
check "... and says how to load it" \
  grep -q "^pass.xml:2: error: diagram needs plugin good; load it with --plugin or BLOCKFLOW_PLUGIN_PATH$" err.txt
check "... in one line" one_line
check "... and writes no CSV" test ! -e req.csv

# Broken plugins: exit 2 at load time, one line naming the file.
diagram plain.xml Gain
for case in "wrong_abi:the plugin was built for plugin ABI 999.0; this blockflow loads 1.x" \
            "missing_entry:no entry point 'blockflow_plugin'" \
            "former_interface:built for blockflow's former C++ plugin interface; rebuild it" \
            "null_output:registering the library's block types failed: block type 'NoOutput' has no output() (a required function is NULL)" \
            "failing_open:registering the library's block types failed: the licence server is unreachable" \
            "tiny_descriptor:the descriptor is 8 bytes, too small for plugin ABI 1 (at least" \
            "duplicate_type:the library registers the block type 'Gain', which the built-in library already has" \
            "throwing_register:registering the library's block types failed: the plugin's registration gave up" \
            "nonexistent:cannot load the plugin"; do
  name=${case%%:*}
  message=${case#*:}
  check "$name: exits 2" test "$(status_of "$blockflow" run plain.xml --plugin "$plugins/$name.so")" = 2
  check "$name: names the file and says why" grep -q "^$plugins/$name.so: error: .*$message" err.txt
  check "$name: in one line" one_line
done
echo 'not a library' >fake.so
check "a file that is no library exits 2" test "$(status_of "$blockflow" validate plain.xml --plugin fake.so)" = 2
check "... naming it" grep -q "^fake.so: error: cannot load the plugin: " err.txt
check "a broken plugin on the search path exits 2" \
  test "$(BLOCKFLOW_PLUGIN_PATH="$plugins" status_of "$blockflow" validate plain.xml)" = 2
"$blockflow" blocks --plugin "$plugins/throwing_register.so" >/dev/null 2>&1
check "blocks with a broken plugin exits 2" test $? = 2

# Exceptions from a plugin's code: the factory's at compile time (2), a block's at run
# time (1, the rows so far kept), naming block and plugin file.
throwing="--plugin $plugins/throwing_blocks.so"
diagram factory.xml ThrowingFactory
check "a throwing factory exits 2" test "$(status_of "$blockflow" validate factory.xml $throwing)" = 2
check "... naming the block and the plugin file" \
  grep -q "^factory.xml:5: error: block 'probe' (ThrowingFactory): the factory of plugin throwing_blocks (.*throwing_blocks.so) failed: the factory ran out of memory, it says$" err.txt
diagram output.xml ThrowingOutput
check "a block throwing at run time exits 1" test "$(status_of "$blockflow" run output.xml $throwing -o output.csv)" = 1
check "... naming block, plugin file, time and what" \
  grep -q "^output.xml:5: error: block 'probe' (ThrowingOutput, plugin throwing_blocks (.*throwing_blocks.so)) failed at t = 0.5: output() is out of its depth$" err.txt
check "... keeping the rows before it" test "$(tail -2 output.csv.partial | head -1)" = "0.4,0.4"
diagram integer.xml ThrowingInteger
check "a block throwing a non-exception exits 1" test "$(status_of "$blockflow" run integer.xml $throwing -o integer.csv)" = 1
check "... and says so" grep -q "failed at t = 0: an exception that is not a std::exception" err.txt

# The C boundary (c_boundary_plugin.c): structs of a newer minor version, NULL optional
# functions, and a failure reported through host->error() in each of a block's functions.
c_boundary="--plugin $plugins/c_boundary.so"
diagram grown.xml Grown
check "a plugin, type and vtable of a newer minor version load" \
  test "$(status_of "$blockflow" run grown.xml $c_boundary -o grown.csv)" = 0
check "... and its block computes, its NULL functions the defaults" test "$(tail -1 grown.csv)" = "1,1"
reporting() {  # reporting FILE PHASE [SOLVER]: a clock into a Reporting block told to fail in PHASE
  cat >"$1" <<XML
<diagram name="${1%.xml}" format="1">
  <simulation stop="1" step="0.1" solver="${3:-rk4}"/>
  <block type="Clock" name="clock"/>
  <block type="Reporting" name="probe" phase="$2"/>
  <connect from="clock" to="probe"/>
  <log signal="probe.y" name="y"/>
</diagram>
XML
}
reporting none.xml none rosenbrock23
check "a C block with every function runs" \
  test "$(status_of "$blockflow" run none.xml $c_boundary -o none.csv)" = 0
check "... to the closed form: y(1) = 1/2" \
  awk -F, 'END { d = $2 - 0.5; exit !($1 == 1 && d * d < 1e-16) }' none.csv
check "... its zero crossing located where y = 1/4, at t = 1/sqrt(2)" \
  awk -F, '{ d = $1 - sqrt(0.5) } d * d < 1e-16 { found = 1 } END { exit !found }' none.csv
for case in "create:2:create() was told to fail" \
            "parameter:2:this phase is a parameter error" \
            "configure:2:the block was told to fail here" \
            "misuse:2:set_size(42, ...): no such size"; do
  phase=${case%%:*}; rest=${case#*:}; status=${rest%%:*}; message=${rest#*:}
  reporting "$phase.xml" "$phase"
  check "$phase: exits $status" test "$(status_of "$blockflow" run "$phase.xml" $c_boundary -o "$phase.csv")" = "$status"
  check "$phase: names the block and says why" grep -q "^$phase.xml:4: error: block 'probe' (Reporting): $message$" err.txt
  check "$phase: in one line" one_line
done
for case in initialize:rk4 output:rk4 update:rk4 derivatives:rk4 zero_crossings:dopri5 \
            reset:rk4 jacobian:rosenbrock23; do
  phase=${case%%:*}; solver=${case#*:}
  reporting "$phase.xml" "$phase" "$solver"
  check "$phase: exits 1" test "$(status_of "$blockflow" run "$phase.xml" $c_boundary -o "$phase.csv")" = 1
  check "$phase: names block, plugin file, time and what it said" \
    grep -q "^$phase.xml:4: error: block 'probe' (Reporting, plugin c_boundary (.*c_boundary.so)) failed at t = [0-9.e-]*: the block was told to fail here$" err.txt
done
check "... output: at the time it failed" grep -q "failed at t = 0.5:" <(reporting o.xml output; "$blockflow" run o.xml $c_boundary -o o.csv 2>&1)
reporting silent.xml silent
check "a function failing without a message: exits 1" test "$(status_of "$blockflow" run silent.xml $c_boundary -o silent.csv)" = 1
check "... and says which function" grep -q "failed at t = 0: initialize() returned BF_ERROR without saying why$" err.txt

check "--plugin before the diagram leaves the diagram its own" \
  test "$(status_of "$blockflow" run --plugin "$plugins/c_boundary.so" none.xml -o before.csv)" = 0

# Per-output feedthrough through the plugin layer: a state-computed output fed back is no
# loop, the direct one is.
split() {  # split FILE OUTPUT: PluginSplit's OUTPUT fed back to its input through a Gain
  cat >"$1" <<XML
<diagram name="${1%.xml}" format="1">
  <simulation stop="1" solver="dopri5" algebraic_loops="error"/>
  <block type="Sine" name="u"/>
  <block type="Sum" name="sum" signs="++"/>
  <block type="PluginSplit" name="split"/>
  <block type="Gain" name="back" gain="0.5"/>
  <connect from="u" to="sum.1"/>
  <connect from="back" to="sum.2"/>
  <connect from="sum" to="split"/>
  <connect from="split.$2" to="back"/>
  <log signal="split.held" name="held"/>
</diagram>
XML
}
split held.xml held
check "an output declared DependsOn::nothing() fed back is no loop" \
  test "$(status_of "$blockflow" run held.xml --plugin "$plugins/lag.so" -o held.csv)" = 0
split now.xml now
check "the direct output fed back is one" \
  test "$(status_of "$blockflow" validate now.xml --plugin "$plugins/lag.so")" = 2
check "... named as such" grep -q "algebraic loop" err.txt

# Several plugins in one process, C and C++, and a sweep on threads over a C block.
check "five plugins load side by side" test "$(status_of "$blockflow" run held.xml \
  --plugin "$plugins/lag.so" --plugin "$plugins/good.so" --plugin "$plugins/throwing_blocks.so" \
  --plugin "$plugins/c_boundary.so" --plugin "$plugins/thermostat.so" -o five.csv)" = 0
check "a sweep on 2 threads runs a C plugin's blocks" test "$(status_of "$blockflow" sweep \
  "$here/../examples/plugins/thermostat_room.xml" --plugin "$plugins/thermostat.so" \
  --vary outside=0:5:20 --jobs 2 -o sweep.csv)" = 0
check "... a row per point" test "$(wc -l <sweep.csv)" = 6

# A C++ plugin block computes what the built-in blocks do, to the last bit.
cp "$here/plugins/lag_compare.xml" lag.xml
check "a C++ plugin's lag runs" test "$(status_of "$blockflow" run lag.xml --plugin "$plugins/lag.so" -o lag.csv)" = 0
check "... giving the built-in blocks' numbers exactly" \
  awk -F, 'NR > 1 && $2 != $3 { bad = 1 } END { exit bad || NR < 10 }' lag.csv
sed 's/dopri5/rosenbrock23/' lag.xml >lag_stiff.xml
check "... and under a stiff solver, with its partials" \
  test "$(status_of "$blockflow" run lag_stiff.xml --plugin "$plugins/lag.so" -o lag_stiff.csv)" = 0
check "... the same numbers again" awk -F, 'NR > 1 && $2 != $3 { bad = 1 } END { exit bad || NR < 10 }' lag_stiff.csv
diagram badk.xml PluginLag
sed -i 's/name="probe"/name="probe" k="-1"/' badk.xml
check "a C++ plugin's BlockError: exits 2" test "$(status_of "$blockflow" validate badk.xml --plugin "$plugins/lag.so")" = 2
check "... at the block, naming it" grep -q "^badk.xml:5: error: block 'probe' (PluginLag): k must be positive$" err.txt

# A diagram never loads code: naming a library's path in <requires> does not load it.
diagram by_path.xml Gain "$plugins/marker.so"
export BLOCKFLOW_TEST_MARKER=$work/marker-was-loaded
check "a diagram naming a library path exits 2" test "$(status_of "$blockflow" run by_path.xml)" = 2
check "... and the library was not loaded" test ! -e "$BLOCKFLOW_TEST_MARKER"
"$blockflow" validate plain.xml --plugin "$plugins/marker.so" >/dev/null
check "(the marker works: --plugin loads it)" test -e "$BLOCKFLOW_TEST_MARKER"

if [ "$failures" -gt 0 ]; then echo "$failures checks failed"; exit 1; fi
echo "all plugin checks passed"
