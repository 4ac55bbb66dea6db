#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (CTest). Rendering tests use Mesa's llvmpipe
# through EGL: no display and no GPU are needed. Then builds the loaders' fuzz targets (clang, ASan +
# UBSan, build-fuzz/) and runs each for a short time on its seed corpus (tests/fuzz/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
(cd build && ctest --output-on-failure -j "${LAVENDER_TEST_JOBS:-2}" --timeout 900)
tools/fuzz.sh build
cd build-fuzz
ctest --output-on-failure -L fuzz -j "${LAVENDER_TEST_JOBS:-2}"
