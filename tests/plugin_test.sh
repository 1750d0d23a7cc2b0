#!/usr/bin/env bash
# The plugin boundary: loading by --plugin and BLOCKFLOW_PLUGIN_PATH, <requires>, and one
# clear error naming the plugin file for each way a plugin can be broken.
# Usage: plugin_test.sh BLOCKFLOW PLUGIN_DIR
set -u
blockflow=$1
plugins=$2
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/check.sh"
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
for case in "wrong_abi:plugin ABI version 999; this blockflow loads version" \
            "missing_entry:no entry point 'blockflow_plugin_register'" \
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
  grep -q "^output.xml:5: error: block 'probe' (ThrowingOutput, plugin throwing_blocks (.*throwing_blocks.so)) threw at t = 0.5: output() is out of its depth$" err.txt
check "... keeping the rows before it" test "$(tail -2 output.csv.partial | head -1)" = "0.4,0.4"
diagram integer.xml ThrowingInteger
check "a block throwing a non-exception exits 1" test "$(status_of "$blockflow" run integer.xml $throwing -o integer.csv)" = 1
check "... and says so" grep -q "threw at t = 0: an exception that is not a std::exception" err.txt

# A diagram never loads code: naming a library's path in <requires> does not load it.
diagram by_path.xml Gain "$plugins/marker.so"
export BLOCKFLOW_TEST_MARKER=$work/marker-was-loaded
check "a diagram naming a library path exits 2" test "$(status_of "$blockflow" run by_path.xml)" = 2
check "... and the library was not loaded" test ! -e "$BLOCKFLOW_TEST_MARKER"
"$blockflow" validate plain.xml --plugin "$plugins/marker.so" >/dev/null
check "(the marker works: --plugin loads it)" test -e "$BLOCKFLOW_TEST_MARKER"

if [ "$failures" -gt 0 ]; then echo "$failures checks failed"; exit 1; fi
echo "all plugin checks passed"
