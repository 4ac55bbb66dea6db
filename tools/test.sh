#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (CTest). Rendering tests use Mesa's llvmpipe
# through EGL: no display and no GPU are needed. Then builds the loaders' fuzz targets (clang, ASan +
# UBSan, build-fuzz/) and runs each on its seed corpus and a fixed number of executions from a fixed
# seed, the same on every run (tests/fuzz/README.md). Each phase's time is printed at its end.
set -euo pipefail
cd "$(dirname "$0")/.."
phase() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  echo "tools/test.sh: $name took $((SECONDS - start)) s" >&2
}
phase "setting up" tools/install_deps.sh
phase "the build" tools/build.sh
phase "the tests" bash -c 'cd build && ctest --output-on-failure -j "${LAVENDER_TEST_JOBS:-2}" --timeout 900'
phase "the fuzz build" tools/fuzz.sh build
phase "the fuzz targets" bash -c 'cd build-fuzz && ctest --output-on-failure -L fuzz -j "${LAVENDER_TEST_JOBS:-2}"'
echo "tools/test.sh: all passed in $SECONDS s" >&2
