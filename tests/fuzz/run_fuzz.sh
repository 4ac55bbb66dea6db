#!/usr/bin/env bash
# run_fuzz.sh BINARY SEED_CORPUS WORK SECONDS|runs=N [LIBFUZZER_FLAGS...]
# Runs one fuzz target on a copy of its seed corpus in WORK (the source tree
# is never written): every seed first, then new inputs, for SECONDS of
# open-ended exploration (tools/fuzz.sh), or for exactly N executions from
# a fixed seed (runs=N, CTest's way: the same inputs on every run, so a CI
# run fails only on a real fault). Prints the executions, the rate, the
# corpus size and the findings. Exit status 0 only without a finding.
# A finding's input is kept in WORK/findings/ (crash-*, timeout-*, leak-*,
# oom-*); add it to the seed corpus once it is fixed.
set -euo pipefail
binary=$1 seeds=$2 work=$3 budget=$4
shift 4
# A fixed number of runs is the same inputs every time only without what
# varies between processes: libFuzzer's timed reload of the corpus; the
# addresses (ASan's and the loaders' pointer comparisons feed the mutator),
# which setarch -R fixes where the system allows it; and the caller's
# environment: the locale alone (LANG=C.UTF-8 or none) changes how the
# loaders' parsers classify bytes above 127, and so which inputs the
# mutator keeps. The target runs in one fixed environment.
launcher=()
case "$budget" in
  runs=*)
    limit=(-runs="${budget#runs=}" -seed=1 -reload=0)
    launcher=(env -i PATH=/usr/bin:/bin HOME=/nonexistent LC_ALL=C)
    if setarch -R true 2>/dev/null; then launcher=(setarch -R "${launcher[@]}"); fi ;;
  *) limit=(-max_total_time="$budget") ;;
esac
name=$(basename "$binary")
rm -rf "$work"
mkdir -p "$work/corpus" "$work/findings"
cp -r "$seeds"/. "$work/corpus/"
status=0
start=$SECONDS
# -timeout: an input that takes this long is a hang; -rss_limit_mb: libtorch's
# arenas and a sanitized build need more than the default 2 GiB.
"${launcher[@]}" "$binary" "$work/corpus" "${limit[@]}" -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 \
  -artifact_prefix="$work/findings/" "$@" >"$work/log.txt" 2>&1 || status=$?
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -1)
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/log.txt" | tail -1)
# slow-unit-* files are inputs over libFuzzer's 10 s report threshold, kept for a look, not findings.
findings=$(find "$work/findings" -type f ! -name 'slow-unit-*' | wc -l)
echo "$name: ${execs:-?} executions in $((SECONDS - start)) s (${rate:-?} exec/s), corpus $(find "$work/corpus" -type f | wc -l) files" \
  "(from $(find "$seeds" -type f | wc -l) seeds), findings: $findings," \
  "slow inputs: $(find "$work/findings" -type f -name 'slow-unit-*' | wc -l)"
if [ "$status" -ne 0 ] || [ "$findings" -ne 0 ]; then
  echo "$name: FAILED (exit status $status); the end of $work/log.txt:"
  tail -n 60 "$work/log.txt"
  ls -l "$work/findings"
  exit 1
fi
