#!/usr/bin/env bash
# tools/fuzz.sh TARGET SECONDS [LIBFUZZER_FLAGS...]   runs one loader fuzz target (world, scenario, urdf,
#                                                      mesh, replay, model, regress) for SECONDS
# tools/fuzz.sh build                                  only configures and builds build-fuzz/
#
# The targets are built with clang, libFuzzer, ASan and UBSan in build-fuzz/ (a build of their own; the
# main build is GCC). A run works on a copy of tests/fuzz/corpus/TARGET in build-fuzz/tests/fuzz/long/TARGET
# and prints executions, exec/s, corpus size and findings; a finding's input is left in its findings/.
# See tests/fuzz/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${LAVENDER_JOBS:-$(nproc)}
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1  # clones in other folders share the cache (tools/build.sh)
fi

if [ ! -f build-fuzz/CMakeCache.txt ]; then
  # -O1 with assertions on (no NDEBUG): Eigen's and the project's checks stay armed.
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DLAVENDER_FUZZ=ON -DCMAKE_BUILD_TYPE=Fuzz \
    -DCMAKE_CXX_FLAGS_FUZZ="-O1" "${launcher[@]}" >/dev/null
fi
cmake --build build-fuzz -j "$jobs"
if [ "${1:-}" = build ]; then exit 0; fi

if [ $# -lt 2 ]; then
  sed -n '2,3p' "$0"
  exit 2
fi
target=$1 seconds=$2
shift 2
if [ ! -d "tests/fuzz/corpus/$target" ]; then
  echo "fuzz.sh: no target '$target' (one of: $(ls tests/fuzz/corpus | tr '\n' ' '))" >&2
  exit 2
fi
exec tests/fuzz/run_fuzz.sh "build-fuzz/tests/fuzz/${target}_fuzz" "tests/fuzz/corpus/$target" \
  "build-fuzz/tests/fuzz/long/$target" "$seconds" "$@"
