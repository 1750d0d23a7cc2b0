#!/usr/bin/env bash
# blockflow export-fmu: the mass-spring-damper pushed by a force (examples/fmu) and the
# paper's fixed-PID loop (diagrams/pid_lugre.xml) as FMI 2.0 and 3.0 co-simulation FMUs, run
#   - by blockflow, imported back (the FMU block): the diagram's own numbers, to 1e-9;
#   - with --fmusim, by fmusim, the reference FMU simulator (../shared/fmusim, external
#     test material, built into WORK): its CSV agrees with `blockflow run` to 1e-9. Skips
#     (exit 77) when ../shared is not there.
# With a force and a parameter set from outside, both against the closed form.
# Usage: fmu_export_test.sh BLOCKFLOW SOURCE_DIR WORK [--fmusim]
set -euo pipefail
blockflow=$1 source=$2 work=$3 mode=${4:-}
if [ "$mode" = --fmusim ]; then
  source "$(dirname "$0")/find_shared.sh"
  find_shared "$source" fmusim/build.sh
  if [ -z "$shared" ]; then
    echo "SKIP: no ../shared/fmusim (external test material; see docs/fmi.md)"
    exit 77
  fi
fi
rm -rf "$work"
mkdir -p "$work"
cd "$work"
failures=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAILED: $what"; failures=$((failures + 1)); fi
}

# The largest |A's column CA - B's column CB| over the times both have (to 1e-9 s; the
# headers' quotes, as fmusim writes them, ignored): fails above TOL, or with no time shared.
agree() {  # A CA B CB TOL
  awk -F, -v ca="$2" -v cb="$4" -v tol="$5" '
    FNR == 1 {
      for (i = 1; i <= NF; i++) {
        name = $i; gsub(/"/, "", name)
        if (FILENAME == ARGV[1] && name == ca) ia = i
        if (FILENAME != ARGV[1] && name == cb) ib = i
      }
      next
    }
    FILENAME == ARGV[1] { a[sprintf("%.9f", $1)] = $ia; next }
    {
      key = sprintf("%.9f", $1)
      if (!(key in a)) next
      n++; d = a[key] - $ib; if (d < 0) d = -d; if (d > worst) worst = d
    }
    END {
      printf "  %s.%s vs %s.%s: %d times, largest difference %g\n", ARGV[1], ca, ARGV[2], cb, n, worst
      exit !(ia && ib && n > 100 && worst <= tol)
    }' "$1" "$3"
}

# x(t) of m x'' + c x' + k x = F from x0 at rest (underdamped), and the natural frequency
# wn, into closed.csv at the times of FILE.
closed_form() {  # FILE m c k F x0
  awk -F, -v m="$2" -v c="$3" -v k="$4" -v F="$5" -v x0="$6" '
    BEGIN { wn = sqrt(k / m); z = c / (2 * sqrt(k * m)); wd = wn * sqrt(1 - z * z); xs = F / k
            print "time,x,wn" }
    FNR > 1 { t = $1; printf "%.17g,%.17g,%.17g\n", t,
              xs + (x0 - xs) * exp(-z * wn * t) * (cos(wd * t) + z * wn / wd * sin(wd * t)), wn }' "$1" > closed.csv
}

"$blockflow" run "$source/diagrams/examples/mass_spring_damper.xml" -q --no-figures --out msd_run.csv
"$blockflow" run "$source/diagrams/pid_lugre.xml" -q --no-figures --out pid_run.csv
if [ "$mode" = --fmusim ]; then
  check "fmusim builds" bash "$shared/fmusim/build.sh" fmusim > fmusim_build.log 2>&1
fi
printf 'time,F\n0,0\n10,0\n' > no_force.csv
printf 'time,F\n0,1\n10,1\n' > unit_force.csv
run_fmusim() {  # FMU OUT [fmusim options]
  local fmu=$1 out=$2
  shift 2
  if [ -n "${BLOCKFLOW_FMUSIM_PRELOAD:-}" ]; then
    # Under the sanitizers: their runtime first, and fmusim's own leaks not ours to judge
    # (tests/CMakeLists.txt).
    LD_PRELOAD=$BLOCKFLOW_FMUSIM_PRELOAD ASAN_OPTIONS=detect_leaks=0 \
      ./fmusim --interface-type cs --output-interval 1e-3 --output-file "$out" "$@" "$fmu"
  else
    ./fmusim --interface-type cs --output-interval 1e-3 --output-file "$out" "$@" "$fmu"
  fi
}

if [ "$mode" != --fmusim ]; then
  sed "s|DIAGRAM|$source/examples/fmu/mass_spring_damper.xml|" > loop_blocks.xml <<'EOF'
<diagram name="loop_blocks" format="1">
  <simulation stop="10" solver="rk4" step="1e-3"/>
  <subsystem name="msd" file="DIAGRAM"/>
  <block type="Gain" name="feedback" gain="-5"/>
  <block type="ZeroOrderHold" name="held" sample_time="1e-3"/>
  <connect from="msd.x" to="feedback"/>
  <connect from="feedback" to="held"/>
  <connect from="held" to="msd.F"/>
  <log signal="msd.x" name="x" every="1e-3"/>
</diagram>
EOF
  "$blockflow" run loop_blocks.xml -q --no-figures --out loop_blocks.csv
fi

for v in 2 3; do
  echo "FMI $v.0:"
  check "export-fmu writes the mass-spring-damper" \
    "$blockflow" export-fmu "$source/examples/fmu/mass_spring_damper.xml" --fmi $v -o msd$v.fmu
  check "export-fmu writes the paper's fixed-PID loop" \
    "$blockflow" export-fmu "$source/diagrams/pid_lugre.xml" --fmi $v -o pid$v.fmu
  if [ "$mode" = --fmusim ]; then
    # fmusim validates each modelDescription.xml against the standard's schema first.
    check "fmusim runs the mass-spring-damper FMU" \
      run_fmusim msd$v.fmu msd$v.csv --input-file no_force.csv
    check "its x agrees with blockflow run to 1e-9" agree msd$v.csv x msd_run.csv x 1e-9
    check "its v agrees with blockflow run to 1e-9" agree msd$v.csv v msd_run.csv v 1e-9
    check "fmusim runs it with a force and k = 9" \
      run_fmusim msd$v.fmu forced$v.csv --input-file unit_force.csv --start-value k 9 \
      --output-variable x --output-variable natural_frequency
    closed_form forced$v.csv 1 0.4 9 1 1
    check "its x is the closed form's to 1e-9" agree forced$v.csv x closed.csv x 1e-9
    check "its calculated parameter follows k: natural_frequency = 3" \
      agree forced$v.csv natural_frequency closed.csv wn 0
    check "fmusim runs the fixed-PID loop FMU" run_fmusim pid$v.fmu pid$v.csv
    check "its theta agrees with blockflow run's y to 1e-9" agree pid$v.csv theta pid_run.csv y 1e-9
    check "its command agrees with blockflow run's u to 1e-9" \
      agree pid$v.csv command pid_run.csv u 1e-9
  else
    # Imported back: the FMU block steps each FMU at the diagrams' control period.
    sed "s/VERSION/$v/g" > back$v.xml <<'EOF'
<diagram name="back" format="1">
  <simulation stop="10" solver="rk4" step="1e-3"/>
  <block type="Constant" name="no_force" value="0"/>
  <block type="FMU" name="msd" file="msdVERSION.fmu" sample_time="1e-3"/>
  <block type="Constant" name="unit_force" value="1"/>
  <block type="FMU" name="forced" file="msdVERSION.fmu" sample_time="1e-3">
    <set name="k" value="9"/>
  </block>
  <block type="FMU" name="loop" file="pidVERSION.fmu" sample_time="1e-3"/>
  <connect from="no_force" to="msd.F"/>
  <connect from="unit_force" to="forced.F"/>
  <log signal="msd.x" name="x"/>
  <log signal="msd.v" name="v"/>
  <log signal="forced.x" name="forced"/>
  <log signal="loop.theta" name="theta"/>
  <log signal="loop.command" name="command"/>
</diagram>
EOF
    # In a loop closed by a blockflow gain: the FMU's outputs are states (no direct
    # feedthrough listed), so no algebraic loop; the same as the diagram with its feedback
    # held over each 1 ms step, as a co-simulation's input is.
    sed "s/VERSION/$v/g" > loop$v.xml <<'EOF'
<diagram name="loop" format="1">
  <simulation stop="10" solver="rk4" step="1e-3"/>
  <block type="FMU" name="msd" file="msdVERSION.fmu" sample_time="1e-3"/>
  <block type="Gain" name="feedback" gain="-5"/>
  <connect from="msd.x" to="feedback"/>
  <connect from="feedback" to="msd.F"/>
  <log signal="msd.x" name="x"/>
</diagram>
EOF
    check "an exported FMU in a loop with a block runs (its outputs' dependencies listed)" \
      "$blockflow" run loop$v.xml -q --no-figures --out loop$v.csv
    check "and is the diagram with its feedback held over each step, to 1e-9" \
      agree loop$v.csv x loop_blocks.csv x 1e-9
    check "blockflow runs the exported FMUs, imported back" \
      "$blockflow" run back$v.xml -q --no-figures --out back$v.csv
    check "the mass-spring-damper's x is the diagram's own to 1e-9" \
      agree back$v.csv x msd_run.csv x 1e-9
    check "its v too" agree back$v.csv v msd_run.csv v 1e-9
    closed_form back$v.csv 1 0.4 9 1 1
    check "with a force and <set name=\"k\">, x is the closed form's to 1e-9" \
      agree back$v.csv forced closed.csv x 1e-9
    check "the loop's theta is the paper diagram's y to 1e-9" agree back$v.csv theta pid_run.csv y 1e-9
    check "its command is u to 1e-9" agree back$v.csv command pid_run.csv u 1e-9
  fi
done
if [ "$mode" != --fmusim ]; then
  # Bad input: one line naming the file and line, exit 2, and no file written or replaced.
  cat > unconnected.xml <<'EOF'
<diagram name="unconnected" format="1">
  <outport name="y"/>
  <outport name="z"/>
  <block type="Constant" name="c" value="1"/>
  <connect from="c" to="y"/>
</diagram>
EOF
  cat > plugin.xml <<'EOF'
<diagram name="plugin" format="1">
  <requires plugin="lag"/>
  <outport name="y"/>
  <block type="Constant" name="c" value="1"/>
  <connect from="c" to="y"/>
</diagram>
EOF
  "$blockflow" export-fmu "$source/examples/fmu/mass_spring_damper.xml" -o again.fmu
  check "the same diagram makes the same archive, byte for byte" cmp -s msd2.fmu again.fmu
  cat > wide.xml <<'EOF'
<diagram name="wide" format="1">
  <outport name="y"/>
  <block type="Constant" name="c" value="[1, 2]"/>
  <connect from="c" to="y"/>
</diagram>
EOF
  cat > same_name.xml <<'EOF'
<diagram name="same_name" format="1">
  <parameters>
    <parameter name="y" value="3"/>
  </parameters>
  <outport name="y"/>
  <block type="Constant" name="c" value="y"/>
  <connect from="c" to="y"/>
</diagram>
EOF
  cat > no_ports.xml <<'EOF'
<diagram name="no_ports" format="1">
  <block type="Constant" name="c" value="1"/>
</diagram>
EOF
  mkdir -p elsewhere
  printf 'time,v\n0,1\n1,2\n' > elsewhere/data.csv
  cat > elsewhere/offset.xml <<'EOF'
<diagram name="offset" format="1">
  <outport name="y"/>
  <block type="Constant" name="c" value="10"/>
  <connect from="c" to="y"/>
</diagram>
EOF
  sed "s|ABSOLUTE|$PWD/elsewhere/offset.xml|" > absolute.xml <<'EOF'
<diagram name="absolute" format="1">
  <outport name="y"/>
  <subsystem name="b" file="ABSOLUTE"/>
  <connect from="b.y" to="y"/>
</diagram>
EOF
  cat > data_file.xml <<'EOF'
<diagram name="data_file" format="1">
  <outport name="y"/>
  <block type="FromFile" name="data" file="elsewhere/data.csv" column="v"/>
  <connect from="data" to="y"/>
</diagram>
EOF
  echo "not an FMU" > kept.fmu
  fails_with() {  # STATUS EXPECTED_LINE COMMAND...
    local status=$1 line=$2
    shift 2
    set +e
    "$@" > out.txt 2> err.txt
    local got=$?
    set -e
    [ "$got" = "$status" ] && [ "$(wc -l < err.txt)" = 1 ] && grep -qF "$line" err.txt ||
      { echo "  exit $got, stderr:"; cat err.txt; return 1; }
  }
  check "an outport left unconnected: its line, exit 2" fails_with 2 \
    "unconnected.xml:3: error: input 'u' of block 'z' (Outport) is not connected" \
    "$blockflow" export-fmu unconnected.xml -o kept.fmu
  check "and the file named by -o is left as it was" grep -qx "not an FMU" kept.fmu
  check "an outport is one element wide: its line, exit 2" fails_with 2 \
    "wide.xml:2: error: width mismatch: input 'u' of block 'y' (Outport) takes width 1" \
    "$blockflow" export-fmu wide.xml -o wide.fmu
  check "a parameter named as an outport: its line, exit 2" fails_with 2 \
    "same_name.xml:3: error: parameter 'y' has the name of outport 'y': an FMU's variables need names of their own" \
    "$blockflow" export-fmu same_name.xml -o same_name.fmu
  check "no inport or outport: exit 2" fails_with 2 \
    "no_ports.xml:1: error: diagram 'no_ports' has no <inport> or <outport> at its top level" \
    "$blockflow" export-fmu no_ports.xml -o no_ports.fmu
  check "a subsystem named by an absolute path: its line, exit 2" fails_with 2 \
    "absolute.xml:3: error: subsystem 'b': its file '$PWD/elsewhere/offset.xml' is named by an absolute path" \
    "$blockflow" export-fmu absolute.xml -o absolute.fmu
  check "a data file the FMU would not carry: found missing now, exit 2" fails_with 2 \
    "$PWD/data_file.xml:3: error: block 'data' (FromFile): cannot read the CSV file 'resources/model/elsewhere/data.csv': no such file (in the FMU" \
    "$blockflow" export-fmu data_file.xml -o data_file.fmu
  check "a plugin the FMU cannot carry: its line, exit 2" fails_with 2 \
    "plugin.xml:2: error: an exported FMU cannot load plugin 'lag'" \
    "$blockflow" export-fmu plugin.xml -o plugin.fmu
  check "a directory that is not there: exit 2" fails_with 2 \
    "blockflow: error: cannot write the FMU to no/such/dir/x.fmu" \
    "$blockflow" export-fmu "$source/examples/fmu/mass_spring_damper.xml" -o no/such/dir/x.fmu
  check "nothing half-written is left" bash -c \
    'for f in plugin.fmu same_name.fmu no_ports.fmu absolute.fmu data_file.fmu kept.fmu.partial; do
       [ ! -e "$f" ] || exit 1; done'
fi
[ "$failures" = 0 ] || { echo "$failures failed"; exit 1; }
