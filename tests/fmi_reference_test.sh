#!/usr/bin/env bash
# The FMU block against the Modelica Association's Reference-FMUs (../shared/reference-fmus,
# external test material, never copied here): builds them for FMI 2.0 and 3.0 into WORK
# (once: kept between runs), then runs tests/fmi_reference_test.cpp's cases on them.
# Skips (exit 77) when ../shared is not there.
# Usage: fmi_reference_test.sh TESTS_BINARY SOURCE_DIR WORK
set -euo pipefail
tests=$1 source=$2 work=$3
source "$(dirname "$0")/find_shared.sh"
find_shared "$source" reference-fmus/CMakeLists.txt
if [ -z "$shared" ]; then
  echo "SKIP: no ../shared/reference-fmus (external test material; see docs/fmi.md)"
  exit 77
fi
reference=$shared/reference-fmus
mkdir -p "$work"
for v in 2 3; do
  if [ ! -f "$work/build$v/fmus/BouncingBall.fmu" ]; then
    # Their build treats warnings as errors; GCC 12 warns of a strncpy in Resource.
    cmake -S "$reference" -B "$work/build$v" -DFMI_VERSION=$v -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_C_FLAGS=-Wno-error=stringop-truncation > "$work/build$v.log" 2>&1 ||
      { tail -20 "$work/build$v.log"; exit 1; }
    cmake --build "$work/build$v" -j2 >> "$work/build$v.log" 2>&1 ||
      { tail -20 "$work/build$v.log"; exit 1; }
  fi
  rm -rf "$work/fmi$v"
  mkdir -p "$work/fmi$v"
  cp "$work/build$v"/fmus/*.fmu "$work/fmi$v/"
done
BLOCKFLOW_REFERENCE_FMUS=$work BLOCKFLOW_REFERENCE_SOURCES=$reference "$tests" "[reference-fmus]"
