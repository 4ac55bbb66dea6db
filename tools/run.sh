#!/usr/bin/env bash
# The newcomer's one command: installs what is missing, builds, and runs the
# main job. Extra arguments go to `lavender run`.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
# The main job replaces its earlier results (results/<scenario>/), unless the
# arguments say what to do with them.
case " $* " in
  *" --resume "* | *" --replace "*) exec build/src/app/lavender run "$@" ;;
  *) exec build/src/app/lavender run "$@" --replace ;;
esac
