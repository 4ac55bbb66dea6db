#!/usr/bin/env bash
# A real one-node Slurm cluster on localhost, from Debian's slurmctld, slurmd,
# slurm-client and munge (tools/install_deps.sh): submits a 6-run sweep with
# tools/slurm_submit.sh as 3 shards plus the merge, and checks the merged
# result against the same sweep run unsharded.
#
#   usage: slurm_test.sh LAVENDER_PROGRAM SOURCE_DIR
#
# Everything (keys, sockets, state, spool, logs, results) lives in one
# mktemp -d folder; the daemons run in the foreground as this script's
# children and are always stopped, and the folder removed, on the way out.
# Needs root (SlurmUser=root, as in CI's container) and no other host.
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: $0 LAVENDER_PROGRAM SOURCE_DIR" >&2
  exit 2
fi
lavender=$(realpath -- "$1")
src=$(realpath -- "$2")
[ -x "$lavender" ] || { echo "slurm_test: no program at $1" >&2; exit 2; }

say() { echo "slurm_test: $*"; }
fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }

# Missing Slurm is a failure, not a skip: CI installs it (tools/install_deps.sh).
for tool in mungekey munged slurmctld slurmd sbatch squeue scontrol scancel sinfo python3; do
  command -v "$tool" >/dev/null ||
    fail "$tool not found: install Slurm and munge with tools/install_deps.sh (slurmctld slurmd slurm-client munge)"
done
[ "$(id -u)" -eq 0 ] || fail "needs root: the test cluster runs its daemons and jobs as root (SlurmUser=root)"

tmp=$(mktemp -d /tmp/lavender-slurm-test.XXXXXX)
munged_pid="" slurmctld_pid="" slurmd_pid=""
export SLURM_CONF=$tmp/slurm.conf

# True while process $1 runs (a child that ended stays a zombie until waited
# for, and kill -0 succeeds on a zombie).
alive() {
  local st
  [ -n "$1" ] || return 1
  st=$(ps -o stat= -p "$1" 2>/dev/null) || return 1
  [[ $st != Z* ]]
}

# slurmstepd detaches from slurmd; ours are the ones started with our SLURM_CONF.
our_stepds() {
  local p
  for p in $(pgrep -x slurmstepd || true); do
    if tr '\0' '\n' 2>/dev/null <"/proc/$p/environ" | grep -qxF "SLURM_CONF=$SLURM_CONF"; then
      echo "$p"
    fi
  done
}

kill_tree() {  # pid: SIGKILL it and every descendant
  local c
  kill -STOP "$1" 2>/dev/null || true  # no new children while we look
  for c in $(pgrep -P "$1" || true); do kill_tree "$c"; done
  kill -KILL "$1" 2>/dev/null || true
}

stop_daemon() {  # name pid: SIGTERM, wait up to 15 s, then SIGKILL; reaps it
  local end=$((SECONDS + 15))
  [ -n "$2" ] || return 0
  kill -TERM "$2" 2>/dev/null || true
  while alive "$2" && [ "$SECONDS" -lt "$end" ]; do sleep 0.1; done
  if alive "$2"; then
    echo "slurm_test: $1 ($2) ignored SIGTERM for 15 s; killing it" >&2
    kill -KILL "$2" 2>/dev/null || true
  fi
  wait "$2" 2>/dev/null || true
}

show_logs() {
  local f
  for f in "$tmp"/log/* "$tmp"/sharded/shards/slurm/*.out; do
    [ -s "$f" ] || continue
    echo "----- ${f#"$tmp"/} (last 40 lines)"
    tail -n 40 "$f"
  done
}

cleanup() {
  local rc=$? end p
  trap - EXIT INT TERM
  [ "$rc" -eq 0 ] || show_logs >&2 || true
  # Jobs end before the daemons, so that no slurmstepd outlives the cluster:
  # it reports to slurmd and slurmctld on its way out.
  if alive "$slurmctld_pid"; then
    timeout 10 scancel --full --quiet --user=root 2>/dev/null || true
  fi
  end=$((SECONDS + 20))
  while alive "$slurmd_pid" && [ -n "$(our_stepds)" ] && [ "$SECONDS" -lt "$end" ]; do sleep 0.2; done
  for p in $(our_stepds); do
    echo "slurm_test: slurmstepd $p still running; killing it and its job" >&2
    kill_tree "$p"
  done
  stop_daemon slurmd "$slurmd_pid"
  stop_daemon slurmctld "$slurmctld_pid"
  stop_daemon munged "$munged_pid"
  rm -rf -- "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

mkdir -p "$tmp"/{munge,state,spool,log,run}
# munged wants every folder above its socket searchable by all (and none
# writable by others): clients of any user must reach the socket.
chmod 0755 "$tmp" "$tmp/munge"

# ---- munge: its own key, socket and files, in the foreground.
say "starting munged"
mungekey -c -k "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
munged -F --socket="$socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" \
  --seed-file="$tmp/munge/munged.seed" >>"$tmp/log/munged.log" 2>&1 &  # -F logs to stderr
munged_pid=$!
end=$((SECONDS + 10))
while [ "$SECONDS" -lt "$end" ]; do
  [ -S "$socket" ] && break
  alive "$munged_pid" || fail "munged exited (its log below)"
  sleep 0.1
done
[ -S "$socket" ] || fail "munged made no socket in 10 s"
if command -v munge >/dev/null; then
  timeout 10 munge --socket="$socket" -n | timeout 10 unmunge --socket="$socket" >/dev/null || fail "munge cannot encode and decode a credential"
fi

# ---- slurm.conf: localhost only, free ports, every path in $tmp.
free_ports() {  # two TCP ports that are free now
  python3 - <<'PY'
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks:
    s.bind(("127.0.0.1", 0))
print(" ".join(str(s.getsockname()[1]) for s in socks))
PY
}
read -r ctld_port slurmd_port < <(free_ports)
host=$(hostname -s)
node_line=$(slurmd -C | head -n1)  # NodeName=<host> CPUs=... RealMemory=...
[[ $node_line == NodeName=* ]] || fail "slurmd -C printed no node line: $node_line"
node=${node_line%% *}
node=${node#NodeName=}
cat >"$SLURM_CONF" <<CONF
ClusterName=lavender-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF

say "starting slurmctld (port $ctld_port) and slurmd (port $slurmd_port) on $host"
slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.stdout" 2>&1 &
slurmctld_pid=$!
slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.stdout" 2>&1 &
slurmd_pid=$!

# The node is ready when the controller reports it idle.
state=""
end=$((SECONDS + 30))
while [ "$SECONDS" -lt "$end" ]; do
  alive "$slurmctld_pid" || fail "slurmctld exited (its logs below)"
  alive "$slurmd_pid" || fail "slurmd exited (its logs below)"
  state=$(timeout 10 sinfo -h -N -n "$node" -o '%t' 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.1
done
[ "$state" = idle ] || fail "node $node not idle after 30 s (state '$state')"
say "node $node idle"

# ---- the sharded sweep through the submit script.
scenario=$src/tests/cluster/sweep6.yaml
start=$(date +%s.%N)
ids=$(LAVENDER=$lavender timeout 30 "$src/tools/slurm_submit.sh" "$scenario" --shards 3 --cpus-per-task 1 \
        --out "$tmp/sharded" | tail -n1)
read -r array_id merge_id <<<"$ids"
[[ $array_id =~ ^[0-9]+$ && $merge_id =~ ^[0-9]+$ ]] || fail "slurm_submit.sh printed no job ids: '$ids'"
say "submitted array $array_id and merge $merge_id"

# Jobs leave squeue's active states when they end; scontrol then has their
# exit code (sacct would need slurmdbd).
job_field() {  # job field: the field of `scontrol show job` (first task for an array)
  timeout 10 scontrol -o show job "$1" 2>/dev/null | head -n1 | tr ' ' '\n' | sed -n "s/^$2=//p"
}
end=$((SECONDS + 180))
while [ "$SECONDS" -lt "$end" ]; do
  alive "$slurmctld_pid" || fail "slurmctld exited (its logs below)"
  if active=$(timeout 10 squeue -h -j "$array_id,$merge_id" -o '%i' \
                -t PENDING,CONFIGURING,RUNNING,COMPLETING,SUSPENDED 2>/dev/null); then
    [ -n "$active" ] || break
  else
    active="(squeue failed)"
  fi
  sleep 0.1
done
[ -z "$active" ] || fail "jobs still active after 180 s: $(timeout 10 squeue -h -j "$array_id,$merge_id" -t all)"
elapsed=$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$start" "$(date +%s.%N)")

timeout 10 squeue -h -t all -j "$array_id,$merge_id" -o '%i %j %T start %S end %e' | sed 's/^/slurm_test:   /'
for t in 0 1 2; do
  st=$(job_field "${array_id}_$t" JobState) ec=$(job_field "${array_id}_$t" ExitCode)
  [[ $st == COMPLETED && $ec == 0:0 ]] || fail "shard task $t: state $st, exit code $ec"
done
st=$(job_field "$merge_id" JobState) ec=$(job_field "$merge_id" ExitCode)
[[ $st == COMPLETED && $ec == 0:0 ]] || fail "merge job: state $st, exit code $ec"
say "3 shards and the merge completed in $elapsed s"
for k in 1 2 3; do
  [ -f "$tmp/sharded/shards/$k/shard.json" ] || fail "shard $k wrote no shard.json"
done

# ---- the same sweep unsharded, and the comparison.
say "running the sweep unsharded"
timeout 120 "$lavender" run "$scenario" -j 2 --out "$tmp/plain" >"$tmp/log/plain.log" 2>&1 ||
  fail "unsharded run failed: $(tail -n 20 "$tmp/log/plain.log")"

python3 - "$tmp/plain" "$tmp/sharded" <<'PY'
"""The merged sweep equals the unsharded one: tables, sweep.csv and every
trajectory and plot byte for byte; summary.json and result.json equal but for
wall-clock and timing fields."""
import json, pathlib, sys

plain, merged = map(pathlib.Path, sys.argv[1:])
# and but for the command lines, which differ between the shards and the plain run.
TIMING = {"wall_seconds", "real_time_factor", "timing", "command", "commands"}
problems = []

def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in TIMING}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x

def first_difference(a, b, where=""):
    if type(a) is not type(b):
        return f"{where}: {a!r} vs {b!r}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}.{k}: only in {'merged' if k in b else 'plain'}"
            d = first_difference(a[k], b[k], f"{where}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} vs {len(b)} items"
        for i, (u, v) in enumerate(zip(a, b)):
            d = first_difference(u, v, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{where}: {a!r} vs {b!r}"

def files(root, pattern):
    return sorted(p.relative_to(root) for p in root.glob(pattern))

checked = {"byte-identical": 0, "json": 0}

# Both sides hold the same files for each pattern, and `differ` finds no
# difference between each pair (it returns what differs, or None).
def compare(patterns, kind, differ):
    for pattern in patterns:
        want, got = files(plain, pattern), files(merged, pattern)
        if want != got:
            problems.append(f"{pattern}: plain has {[str(p) for p in want]}, merged {[str(p) for p in got]}")
        for rel in want:
            if (merged / rel).exists():
                checked[kind] += 1
                d = differ(plain / rel, merged / rel)
                if d:
                    problems.append(f"{rel}: {d}")

compare(("table.csv", "table.md", "sweep.csv", "variant_*/table.csv", "variant_*/table.md",
         "variant_*/run_*/trajectory.csv", "variant_*/run_*/trajectory.tum",
         "variant_*/run_*/events.jsonl",
         # the plots too: the merge draws them from the same numbers
         "*.png", "variant_*/*.png", "variant_*/run_*/*.png"),
        "byte-identical", lambda a, b: None if a.read_bytes() == b.read_bytes() else "differs")
compare(("summary.json", "variant_*/summary.json", "variant_*/run_*/result.json"), "json",
        lambda a, b: first_difference(strip(json.loads(a.read_text())), strip(json.loads(b.read_text()))))

runs = len(files(plain, "variant_*/run_*/trajectory.csv"))
if runs != 6:
    problems.append(f"the unsharded sweep has {runs} runs, not 6")
if problems:
    print("slurm_test: the merged result differs from the unsharded one:", *problems, sep="\n  ", file=sys.stderr)
    sys.exit(1)
print(f"slurm_test: merged == unsharded: {checked['byte-identical']} files byte-identical, "
      f"{checked['json']} JSON files equal but for timing ({runs} runs)")
PY
say "PASS"
