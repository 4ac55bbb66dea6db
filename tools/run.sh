#!/usr/bin/env bash
# The newcomer's one command: installs what is missing, builds, and runs the
# main job. Extra arguments go to `lavender run`.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
exec build/src/app/lavender run "$@"
