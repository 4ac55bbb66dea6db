#!/usr/bin/env bash
# Installs the build into a temporary prefix and runs the installed program
# from an empty folder, on a scenario file that lives there and names a
# shipped world. Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/lavender share/lavender/assets/husky/husky.urdf share/lavender/assets/models/lavender_small.pt \
         share/lavender/worlds/smoke.yaml share/lavender/scenarios/smoke.yaml; do
  [ -e "$prefix/$f" ] || { echo "install_test: $f was not installed"; exit 1; }
done

mkdir "$tmp/work"
cd "$tmp/work"
cat > mine.yaml <<'YAML'
world: {file: worlds/smoke.yaml, set: [rows.length_m=4]}
perception: {segmenter: oracle}
runs: {count: 2, seed: 5}
YAML
unset LAVENDER_PATH
"$prefix/bin/lavender" run mine.yaml -j 2 > table.txt
grep -q "| overall |" table.txt || { echo "install_test: no table printed"; cat table.txt; exit 1; }
python3 - <<'PY'
import json
s = json.load(open("results/mine/summary.json"))
assert s["runs"] == 2, s["runs"]
assert s["successes"] == 2, "installed run did not succeed: %s" % s["successes"]
PY
for r in run_00_seed_5 run_01_seed_6; do
  [ -s "results/mine/$r/trajectory.csv" ] || { echo "install_test: $r has no trajectory"; exit 1; }
done

# A shipped scenario by its bare name.
"$prefix/bin/lavender" run smoke --out smoke >/dev/null
[ -s smoke/run_00_seed_1/trajectory.csv ]
# The network with the shipped model (a second of driving).
"$prefix/bin/lavender" run mine.yaml --out nn --set perception.segmenter=nn --set runs.count=1 \
  --set monitors.time_limit_s=1 >/dev/null
grep -q '"segmenter": "nn"' nn/run_00_seed_5/result.json

# The installed program never reads the source tree: a missing file's
# message lists the working folder and the share folder only.
if "$prefix/bin/lavender" run mine.yaml --set world.file=worlds/none.yaml 2> err.txt; then
  echo "install_test: a missing world was accepted"; exit 1
fi
grep -q "searched: worlds/none.yaml, $prefix/share/lavender/worlds/none.yaml)" err.txt ||
  { echo "install_test: unexpected message:"; cat err.txt; exit 1; }
echo "install_test: ok"
