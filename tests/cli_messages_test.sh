#!/usr/bin/env bash
# What the runner says: one prefix for its errors, the options it takes, what validate
# shows, the warnings it gives and the times it writes.
# Usage: cli_messages_test.sh BLOCKFLOW SOURCE_DIR
set -u
blockflow=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/check.sh"
cd "$work"

first=$src/diagrams/examples/first_order.xml

# A sine beside an integrator under dopri5: the solver takes its own steps.
cat >sine.xml <<'XML'
<diagram name="sine" format="1">
  <simulation stop="1" solver="dopri5" rtol="1e-3"/>
  <block type="Sine" name="s"/>
  <block type="Integrator" name="x"/>
  <connect from="s" to="x"/>
  <log signal="x"/>
  <metric name="peak" signal="s" reduce="max"/>
</diagram>
XML

# --max-step bounds an error-controlled solver's steps, for run and for sweep.
"$blockflow" run sine.xml -o free.csv 2>free.txt >/dev/null
"$blockflow" run sine.xml -o bounded.csv --max-step 0.01 2>bounded.txt >/dev/null
check "--max-step 0.01 takes at least 100 steps" grep -q "in 10[0-9] major steps" bounded.txt
check "without it, far fewer" grep -Eq "in [0-9]{1,2} major steps" free.txt
check "--max-step -1 exits 2" test "$(status_of "$blockflow" run sine.xml --max-step -1)" = 2
check "naming the option" test "$(cat err.txt)" = "blockflow: error: --max-step must be positive"
check "sweep takes --max-step" test "$(status_of "$blockflow" sweep sine.xml --vary 'x.initial=0' -o s.csv --max-step 0.01 -q)" = 2
check "(x.initial is no diagram parameter: the sweep got as far as compiling)" grep -q "^blockflow: error: --vary x.initial:" err.txt

# An unknown block parameter: a close match, and the parameters there are.
cat >freq.xml <<'XML'
<diagram name="freq" format="1">
  <block type="Sine" name="y" freq="2"/>
</diagram>
XML
check "an unknown parameter exits 2" test "$(status_of "$blockflow" run freq.xml)" = 2
check "with a did-you-mean and the list" test "$(cat err.txt)" = "freq.xml:2: error: block 'y' (Sine) has no parameter 'freq'; did you mean 'frequency'? (parameters: amplitude, frequency, phase, bias)"

# Every independent fault of a diagram, each on its own line in file order; exit 2, no CSV.
cat >faults.xml <<'XML'
<diagram name="faults" format="1">
  <simulation stop="1" step="0.01"/>
  <block type="Sine" name="s"/>
  <block type="Gain" name="g"/>
  <block type="Gian" name="typo"/>
  <block type="Gain" name="h"/>
  <connect from="s" to="g"/>
  <block type="Sine" name="w" frequenzy="2"/>
  <connect from="g" to="h"/>
  <block type="Integrator" name="x"/>
  <connect from="h" to="x"/>
  <connect from="s" to="x.v"/>
  <log signal="x"/>
</diagram>
XML
check "three faults exit 2" test "$(status_of "$blockflow" run faults.xml -o faults.csv)" = 2
check "each on its own line, in file order" test "$(cut -d' ' -f1-2 err.txt | tr '\n' ' ')" = "faults.xml:5: error: faults.xml:8: error: faults.xml:12: error: "
check "the unknown type" grep -qx "faults.xml:5: error: unknown block type 'Gian' for block 'typo'; did you mean 'Gain'?" err.txt
check "the bad parameter" grep -qx "faults.xml:8: error: block 'w' (Sine) has no parameter 'frequenzy'; did you mean 'frequency'? (parameters: amplitude, frequency, phase, bias)" err.txt
check "the port that is not there" grep -qx "faults.xml:12: error: block 'x' (Integrator) has no input 'v'; its inputs: u" err.txt
check "and no CSV" test ! -e faults.csv
check "validate lists them as well" bash -c "'$blockflow' validate faults.xml 2>&1 >/dev/null | diff - err.txt"

# --vary's faults name --vary, not --set; --set's name --set.
check "--vary cc exits 2" test "$(status_of "$blockflow" sweep "$first" --vary cc=1,2 -o s.csv)" = 2
check "naming --vary" test "$(cat err.txt)" = "blockflow: error: --vary cc: diagram 'first_order' has no parameter 'cc' (parameters: tau, Ts)"
check "--set cc exits 2" test "$(status_of "$blockflow" run "$first" --set cc=1)" = 2
check "naming --set" test "$(cat err.txt)" = "blockflow: error: --set cc: diagram 'first_order' has no parameter 'cc' (parameters: tau, Ts)"

# Every fault that is not a diagram's reads "blockflow: error:", on one line.
for args in "run" "run $first --bogus" "frob" "run $first --stop" "sweep $first --vary tau=1 --jobs 0" \
  "run $first --set x" "run $first --stop abc" "blocks Gian" "run $first --solver dopri"; do
  # shellcheck disable=SC2086
  status=$(status_of "$blockflow" $args)
  check "'$args' exits 2" test "$status" = 2
  check "'$args': one line, blockflow: error:" bash -c "grep -q '^blockflow: error: ' err.txt && test \$(wc -l <err.txt) = 1"
done

# A misspelt command or option gets its close match; a bad option value names the option.
check "a misspelt command" test "$(status_of "$blockflow" rn "$first")" = 2
check "gets its match and the commands" test "$(cat err.txt)" = "blockflow: error: unknown command 'rn'; did you mean 'run'? (commands: run, validate, blocks, plot, graph, sweep, export-fmu)"
check "a misspelt option" test "$(status_of "$blockflow" run "$first" --max-stp 0.1)" = 2
check "gets its match" test "$(cat err.txt)" = "blockflow: error: run has no option '--max-stp'; did you mean '--max-step'? (see blockflow run --help)"
check "--max-step abc exits 2" test "$(status_of "$blockflow" run "$first" --max-step abc)" = 2
check "blaming the option, not the diagram" test "$(cat err.txt)" = "blockflow: error: --max-step: unknown parameter 'abc' in 'abc'"

# Solver options the run's solver does not use are said to be unused.
status_of "$blockflow" run "$first" -o unused.csv --rtol 1e-3 --max-step 1 >/dev/null
check "--rtol and --max-step under rk4" grep -q "^blockflow: warning: --rtol, --max-step are for the error-controlled solvers; rk4 takes fixed steps (--step)$" err.txt
status_of "$blockflow" run sine.xml -o unused.csv --step 0.1 >/dev/null
check "--step under dopri5" grep -q "^blockflow: warning: --step is for the fixed-step solvers; dopri5 takes steps of its own (--max-step bounds them)$" err.txt

# validate shows what the run will use.
"$blockflow" validate "$src/diagrams/examples/servo_reversals.xml" >out.txt
check "error control: its tolerances" grep -q "^simulation: 0 s to 2 s, solver dopri5 (error control: rtol 1e-08, atol 1e-11, zero crossings located)$" out.txt
check "error control: no fixed step" bash -c "! grep -q 'step 0.001' out.txt"
"$blockflow" validate "$first" >out.txt
check "a Step's mode is a mode, not a discrete state; one rate is '1 rate'" grep -q "^first_order: 5 blocks, 5 signals, 1 continuous and 0 discrete states, 1 mode, 1 zero-crossing function, 1 rate$" out.txt
check "a fixed step, and that it does not locate crossings" grep -q "^simulation: 0 s to 5 s, solver rk4, step 0.001 s (zero crossings not located: a fixed step)$" out.txt
"$blockflow" validate sine.xml --max-step 0.1 >out.txt
check "validate takes --max-step and shows it" grep -q "max step 0.1 s" out.txt

# A diagram that keeps nothing: a warning, not a silent CSV of times.
cat >silent.xml <<'XML'
<diagram name="silent" format="1">
  <simulation stop="1" step="0.1"/>
  <block type="Sine" name="s"/>
</diagram>
XML
check "a run that logs nothing still exits 0" test "$(status_of "$blockflow" run silent.xml)" = 0
check "but warns" grep -q "^silent.xml: warning: the diagram has no <log> and no <metric>: the CSV will hold its header only" err.txt
check "(the header, indeed)" test "$(cat silent.csv)" = "time"
check "--quiet silences it" test "$(status_of "$blockflow" run silent.xml -q)" = 0 -a ! -s err.txt

# Grid times print as written: every="0.3" gives 0.9, not 0.8999999999999999.
for solver in rk4 dopri5; do
  cat >every.xml <<XML
<diagram name="every" format="1">
  <simulation stop="2" solver="$solver" step="0.001"/>
  <block type="Clock" name="t"/>
  <block type="Integrator" name="x"/>
  <connect from="t" to="x"/>
  <log signal="x" every="0.3"/>
  <log signal="t" name="slow" every="0.15"/>
</diagram>
XML
  "$blockflow" run every.xml -o every.csv -q
  check "$solver: the hits of 0.3 are 0.3 ... 1.8" test "$(awk -F, 'NR > 1 && $2 != "" {print $1}' every.csv | tr '\n' ' ')" = "0 0.3 0.6 0.9 1.2 1.5 1.8 "
  check "$solver: those of 0.15 too" test "$(awk -F, 'NR > 1 && $3 != "" {print $1}' every.csv | sed -n 7,8p | tr '\n' ' ')" = "0.9 1.05 "
  "$blockflow" run every.xml -o again.csv -q
  check "$solver: and the run is deterministic" cmp -s every.csv again.csv
done

# A step of an error-controlled solver that ends within rounding of a log's hit ends on it.
cat >fine.xml <<'XML'
<diagram name="fine" format="1">
  <simulation stop="0.1"/>
  <block type="Sine" name="s"/>
  <block type="Integrator" name="x"/>
  <connect from="s" to="x"/>
  <log signal="x" every="0.0003"/>
</diagram>
XML
for solver in dopri5 bs23 rk4; do
  "$blockflow" run fine.xml --solver $solver -o fine.csv -q
  check "$solver: every 0.0003: every time as the decimal it is" test "$(awk -F, 'NR > 1 && length($1) > 7' fine.csv | wc -l)" = 0
done

# An algebraic loop: solved, with a warning even under --quiet; refused on request; a loop
# without a root fails the run (exit 1) and keeps the rows before it in the .partial.
cat >loop.xml <<'XML'
<diagram name="loop" format="1">
  <simulation stop="1" step="0.01"/>
  <block type="Sine" name="s"/>
  <block type="Sum" name="e" signs="+-"/>
  <block type="Product" name="square" ops="**"/>
  <block type="Gain" name="half" gain="0.5"/>
  <connect from="s" to="e.1"/>
  <connect from="e" to="square.1"/>
  <connect from="e" to="square.2"/>
  <connect from="square" to="half"/>
  <connect from="half" to="e.2"/>
  <log signal="e"/>
</diagram>
XML
loop_warning="loop.xml:4: warning: algebraic loop through 'e', 'square', 'half' (1 signal element) solved by Newton's method"
check "a loop that is solved exits 0" test "$(status_of "$blockflow" run loop.xml --stop 0.5 -q -o loop.csv)" = 0
check "warning once, even under --quiet" test "$(cat err.txt)" = "$loop_warning"
check "e = sqrt(1 + 2 sin(2 pi t)) - 1" awk -F, 'NR > 1 { d = $2 - (sqrt(1 + 2 * sin(2 * 3.141592653589793 * $1)) - 1); if (d > 1e-12 || d < -1e-12) exit 1 }' loop.csv
"$blockflow" run loop.xml --stop 0.5 -o loop.csv 2>err.txt >/dev/null
check "the summary counts the solves and Newton iterations" grep -q "algebraic loops: 51 solves, [0-9]* Newton iterations" err.txt
check "validate lists the loop and its cut" bash -c "'$blockflow' validate loop.xml 2>/dev/null | grep -qx \"  'e', 'square', 'half': 1 unknown, at e.y\""
check "--algebraic-loops error exits 2" test "$(status_of "$blockflow" run loop.xml --algebraic-loops error -o refused.csv)" = 2
check "naming the loop in cycle order, one line" test "$(cat err.txt)" = "loop.xml:4: error: algebraic loop e.y → square.1 → square.y → half.u → half.y → e.2: each output depends directly on the input before it; break it with a block whose output depends on its state only (a delay, an integrator), or let it be solved (algebraic_loops=\"solve\")"
check "and no CSV" test ! -e refused.csv
check "a loop without a root (s < -1/2 from t = 7/12) exits 1" test "$(status_of "$blockflow" run loop.xml -o rootless.csv)" = 1
check "naming the loop, the time and the residual" grep -q "^loop.xml:4: error: algebraic loop through 'e', 'square', 'half' did not converge at t = 0.58999999999999997: residual .* after 50 Newton iterations" err.txt
check "the 59 rows before it in the .partial, then why it is incomplete" test "$(grep -c "^0" rootless.csv.partial),$(grep -c "^# blockflow: incomplete: " rootless.csv.partial)" = "59,1"
check "and no CSV" test ! -e rootless.csv

echo "$failures failed"
test "$failures" = 0
