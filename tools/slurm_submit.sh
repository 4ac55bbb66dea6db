#!/usr/bin/env bash
# Submits a scenario as a sharded sweep to Slurm: a job array whose task T
# runs shard T+1 of N (`lavender run --shard`), and a merge job that starts
# when every task has ended, successfully or not (afterany), so that a failed
# shard still leaves a merge log saying which runs are missing and the
# command that re-runs them.
#
#   shard K  -> OUT/shards/K        merged result -> OUT
#   Slurm logs -> OUT/shards/slurm/ (beside the shards: OUT itself holds only what the merge writes)
set -euo pipefail

usage() {
  cat <<'USAGE'
usage: tools/slurm_submit.sh SCENARIO [options] [-- extra lavender run arguments]

Submits SCENARIO (a scenario file, or a shipped scenario's name such as smoke)
to Slurm as N shards (a job array, one `lavender run --shard K/N` per task)
and a merge job (`lavender merge`) that runs when all shards have ended.

options:
  --shards N           number of shards, array tasks (default 4)
  --cpus-per-task C    CPUs per shard, passed as lavender's -j C (default 2)
  --partition P        Slurm partition (default: the cluster's default)
  --time T             time limit of each job, in sbatch's format (default: the partition's)
  --out DIR            where results go (default: results/<scenario name>)
  --help               this text

Arguments after -- go to every `lavender run`, e.g. -- --set controller.v_max=0.4
or -- --resume (re-submit, skipping runs already finished).

The program is $LAVENDER if set, else the repository's build/src/app/lavender,
else lavender on PATH. It and OUT must be reachable under the same path on the
compute nodes (a shared file system).
USAGE
}

die() { echo "slurm_submit: $*" >&2; exit 2; }
need_value() { [[ $# -ge 2 && -n $2 ]] || die "$1 needs a value (see --help)"; }
positive_int() { [[ $2 =~ ^[1-9][0-9]*$ ]] || die "$1 must be a positive integer, got '$2'"; }

scenario="" shards=4 cpus=2 partition="" time_limit="" out=""
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --help|-h) usage; exit 0 ;;
    --shards) need_value "$@"; shards=$2; shift 2 ;;
    --shards=*) shards=${1#*=}; shift ;;
    --cpus-per-task) need_value "$@"; cpus=$2; shift 2 ;;
    --cpus-per-task=*) cpus=${1#*=}; shift ;;
    --partition) need_value "$@"; partition=$2; shift 2 ;;
    --partition=*) partition=${1#*=}; shift ;;
    --time) need_value "$@"; time_limit=$2; shift 2 ;;
    --time=*) time_limit=${1#*=}; shift ;;
    --out) need_value "$@"; out=$2; shift 2 ;;
    --out=*) out=${1#*=}; shift ;;
    --) shift; extra=("$@"); break ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [ -z "$scenario" ] || die "one scenario only, got '$scenario' and '$1'"
       scenario=$1; shift ;;
  esac
done
[ -n "$scenario" ] || { usage >&2; die "no scenario given"; }
positive_int --shards "$shards"
positive_int --cpus-per-task "$cpus"
for a in "${extra[@]+"${extra[@]}"}"; do
  case $a in
    --shard|--shard=*|--out|--out=*|-j|-j*)
      die "'$a' after -- is set by this script (use --shards, --out, --cpus-per-task)" ;;
  esac
done

# Jobs may start in another folder than this one: every path is absolute.
abspath() { realpath -m -- "$1"; }
if [ -f "$scenario" ]; then
  # The scenario's own name (its name: key), as `lavender run` names results/<name>.
  name=$(sed -n -E 's/^name:[[:space:]]*["'\'']?([^"'\''#[:space:]]+).*/\1/p' "$scenario" | head -n1)
  [ -n "$name" ] || name=$(basename "${scenario%.*}")
  scenario=$(abspath "$scenario")
elif [[ $scenario == */* || $scenario == *.yaml || $scenario == *.yml ]]; then
  die "no such scenario file '$scenario'"
else
  name=$scenario  # a shipped scenario, found by the program's search path
fi
out=$(abspath "${out:-results/$name}")

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ -n "${LAVENDER:-}" ]; then
  program=$LAVENDER
elif [ -x "$script_dir/../build/src/app/lavender" ]; then
  program=$script_dir/../build/src/app/lavender
else
  program=$(command -v lavender) || die "no lavender program: set LAVENDER, build the repository (tools/build.sh) or put lavender on PATH"
fi
program=$(abspath "$program")
[ -x "$program" ] || die "the program '$program' is not executable"

command -v sbatch >/dev/null || die "sbatch not found: is this a Slurm submit host?"

if [ -d "$out/shards" ]; then
  for d in "$out/shards"/*; do
    k=${d##*/}
    if [[ -d $d && $k != slurm && ! ( $k =~ ^[1-9][0-9]*$ && $k -le $shards ) ]]; then
      echo "slurm_submit: warning: $d is not one of this submission's $shards shards; the merge leaves it out" >&2
    fi
  done
fi
# Slurm does not create the folders of its log files.
mkdir -p "$out/shards/slurm"

common=(--parsable --job-name="lavender-$name")
[ -z "$partition" ] || common+=(--partition="$partition")
[ -z "$time_limit" ] || common+=(--time="$time_limit")

# Quotes words for the generated batch scripts (nothing for no words).
q() { [ $# -eq 0 ] || printf '%q ' "$@"; }
outq=$(printf '%q' "$out")

array_out=$(sbatch "${common[@]}" --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$out/shards/slurm/array_%A_%a.out" <<BATCH
#!/usr/bin/env bash
set -euo pipefail
k=\$((SLURM_ARRAY_TASK_ID + 1))
echo "lavender shard \$k/$shards of $(q "$scenario")on \$(hostname) (job \${SLURM_ARRAY_JOB_ID}_\${SLURM_ARRAY_TASK_ID})"
exec $(q "$program") run $(q "$scenario")--shard "\$k/$shards" -j $cpus --out $outq/shards/"\$k" $(q "${extra[@]+"${extra[@]}"}")
BATCH
) || { echo "slurm_submit: sbatch refused the shard array" >&2; exit 1; }
array_id=${array_out%%;*}

# The merge names the shards 1..N that exist, so a shard that never started
# is reported as missing runs (exit 1, with the re-run command) and a stale
# folder from an earlier submission with more shards is left out.
merge_out=$(sbatch "${common[@]}" --job-name="lavender-$name-merge" --cpus-per-task=1 \
  --dependency="afterany:$array_id" --output="$out/shards/slurm/merge_%j.out" <<BATCH
#!/usr/bin/env bash
set -euo pipefail
shards=()
for k in \$(seq 1 $shards); do
  d=$outq/shards/\$k
  if [ -d "\$d" ]; then shards+=("\$d"); else echo "merge: shard \$k wrote nothing (\$d)" >&2; fi
done
[ \${#shards[@]} -gt 0 ] || { echo "merge: no shard folder under $outq/shards" >&2; exit 1; }
exec $(q "$program") merge "\${shards[@]}" --out $outq --replace
BATCH
) || { echo "slurm_submit: sbatch refused the merge job; cancelling the array $array_id" >&2
       scancel "$array_id" || true; exit 1; }
merge_id=${merge_out%%;*}

cat <<EOF_REPORT
slurm_submit: $name: $shards shards x $cpus CPU(s)
  shard array: $array_id (task T runs shard T+1, writes $out/shards/T+1)
  merge job:   $merge_id (after the array ends, writes $out)
  Slurm logs:  $out/shards/slurm/array_${array_id}_T.out, $out/shards/slurm/merge_${merge_id}.out
  watch:       squeue -j $array_id,$merge_id    scontrol show job $merge_id
EOF_REPORT
echo "$array_id $merge_id"
