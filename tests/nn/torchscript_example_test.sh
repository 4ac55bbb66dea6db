#!/usr/bin/env bash
# examples/torchscript/export.py end to end: the model it exports (PyTorch,
# torch.jit.script) drives a smoke run through perception.segmenter:
# torchscript. Without Debian's python3-torch the example says so and this
# exits 77, which CTest reports as skipped.
# Usage: torchscript_example_test.sh LAVENDER SOURCE_DIR
set -euo pipefail
lavender=$1
source_dir=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
status=0
/usr/bin/python3 "$source_dir/examples/torchscript/export.py" --out "$dir/tiny.pt" --skip-status 77 >"$dir/keys.txt" || status=$?
if [ "$status" -ne 0 ]; then exit "$status"; fi
cat "$dir/keys.txt"
grep -q "model: $dir/tiny.pt" "$dir/keys.txt"
"$lavender" run smoke --set perception.segmenter=torchscript --set "perception.torchscript.model=$dir/tiny.pt" \
  --set monitors.time_limit_s=3 --out "$dir/run"
test -s "$dir/run/run_00_seed_1/trajectory.csv"
