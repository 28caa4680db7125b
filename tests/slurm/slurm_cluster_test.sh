#!/usr/bin/env bash
# A real Slurm in the suite (issue 31): starts a one-node cluster from Debian's slurm-wlm
# (AuthType=auth/none, no munge, slurmctld and slurmd without systemd) in a scratch spool
# and log folder on free ports, runs a 4-shard sweep with `quatasc-bench compare --slurm
# --wait`, and checks that the merged compare.json equals a one-process sweep of the same
# axes and seeds (timings and origin aside), and that the script `--slurm --dry-run` prints
# is the one submitted. Stops the daemons it started on every exit path. Where the daemons
# cannot start, it says why and exits 77 (ctest: SKIPPED), never 0.
#
# usage: slurm_cluster_test.sh QUATASC_BENCH SCRATCH_DIR
set -u
bench="$1"
D="$2"

skip() {
  echo "SKIPPED: $*"
  exit 77
}
fail() {
  echo "FAILED: $*"
  exit 1
}

for tool in slurmctld slurmd sbatch scontrol sinfo scancel python3; do
  command -v "$tool" >/dev/null 2>&1 || skip "$tool not found (Debian: apt-get install slurm-wlm)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root to start job steps (this user: $(id -un))"

rm -rf "$D"
mkdir -p "$D/etc" "$D/state" "$D/spool" "$D/log" || fail "cannot create $D"
export SLURM_CONF="$D/etc/slurm.conf"

stop_cluster() {
  scancel --partition=ci >/dev/null 2>&1
  for daemon in slurmd slurmctld; do
    if [ -f "$D/$daemon.pid" ]; then
      pid="$(cat "$D/$daemon.pid")"
      kill "$pid" 2>/dev/null
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null
    fi
  done
}
trap stop_cluster EXIT
trap 'exit 1' INT TERM

# Two free TCP ports (the kernel's choice), away from any Slurm the host may run.
read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
# The CPUs slurmd sees: more in the config would set the node DOWN.
cpus="$(slurmd -C 2>/dev/null | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' | head -n 1)"
[ -n "$cpus" ] || skip "slurmd -C printed no CPUs"

cat > "$SLURM_CONF" <<CONF
ClusterName=quatasc-ci
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=ci Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
cat > "$D/etc/cgroup.conf" <<CONF
CgroupPlugin=cgroup/v1
IgnoreSystemd=yes
CgroupAutomount=no
CONF

slurmctld -i >"$D/log/slurmctld.out" 2>&1 || skip "slurmctld did not start: $(tail -n 3 "$D/log/slurmctld.out" "$D/log/slurmctld.log" 2>/dev/null)"
slurmd >"$D/log/slurmd.out" 2>&1 || skip "slurmd did not start: $(tail -n 3 "$D/log/slurmd.out" "$D/log/slurmd.log" 2>/dev/null)"
idle=""
for _ in $(seq 150); do
  state="$(sinfo -h -N -o %T 2>/dev/null | head -n 1)"
  [ "$state" = "idle" ] && { idle=yes; break; }
  sleep 0.2
done
[ -n "$idle" ] || skip "the node did not come up idle within 30 s (state '${state:-none}'): $(tail -n 5 "$D/log/slurmd.log" 2>/dev/null)"
echo "cluster up: slurmctld port $ctld_port, slurmd port $d_port, $cpus CPUs"

axes=(--solvers active_set --weightings identity,paper --representations quaternion --seeds 2)
"$bench" compare --slurm --dry-run "${axes[@]}" --shards 4 --partition ci --time 00:10:00 --max-running 2 \
  --out "$D/sweep" >"$D/dry_run.sbatch" || fail "compare --slurm --dry-run"
"$bench" compare --slurm --wait "${axes[@]}" --shards 4 --partition ci --time 00:10:00 --max-running 2 \
  --out "$D/sweep" || fail "compare --slurm --wait (logs: $D/sweep/slurm)"
cmp "$D/dry_run.sbatch" "$D/sweep/slurm/compare.sbatch" || fail "the submitted script is not the one --dry-run printed"
"$bench" compare "${axes[@]}" --jobs 2 -q --out "$D/one_process" >/dev/null || fail "the one-process sweep"

python3 - "$D" <<'PY' || fail "the merged sweep differs from the one-process sweep"
import json, sys
d = sys.argv[1]
def load(path):
    with open(path) as f:
        return json.load(f)
def strip(record):  # timings vary from run to run
    return {k: v for k, v in record.items() if "_us" not in k}
merged, single = load(d + "/sweep/compare.json"), load(d + "/one_process/compare.json")
for key in ("cells", "paired", "runs"):
    a, b = [strip(r) for r in merged[key]], [strip(r) for r in single[key]]
    if a != b:
        sys.exit(f"{key}: {a} != {b}")
assert len(merged["runs"]) == 4 and merged["crashes"] == 0, merged["runs"]
tasks = set()
for i in range(4):
    origin = load(f"{d}/sweep/shard_{i}/compare.json")["origin"]
    assert origin["slurm_array_task_id"] == str(i) and origin["slurm_array_job_id"], origin
    tasks.add(origin["slurm_array_job_id"])
assert len(tasks) == 1, tasks  # one array
print(f"merged 4 shards of job array {tasks.pop()}: {len(merged['runs'])} runs equal the one-process sweep")
PY
# Another sweep into the folder of this one is refused before anything is submitted (its
# array tasks would resume the shards there).
if "$bench" compare --slurm --wait --solvers active_set --weightings paper --representations quaternion --seeds 2 \
  --shards 4 --partition ci --time 00:10:00 --out "$D/sweep" 2>"$D/other_sweep.err"; then
  fail "a sweep with other axes into $D/sweep was submitted"
fi
grep -q "shard_0/sweep.csv is of another sweep (resolutions: 'identity,paper' vs 'paper')" "$D/other_sweep.err" ||
  fail "the refusal does not name the folder and the difference: $(cat "$D/other_sweep.err")"
# A failed array task is named with its shard and its log: shard 2's folder is a file here.
mkdir -p "$D/failing"
touch "$D/failing/shard_2"
if "$bench" compare --slurm --wait "${axes[@]}" --shards 4 --partition ci --time 00:10:00 --out "$D/failing" \
  >"$D/failing.out" 2>&1; then
  fail "compare --slurm --wait succeeded with a failed task"
fi
grep -q "shard 2/4 (array task [0-9]*_2) failed (exit status 1); its log: $D/failing/slurm/shard_2.log" "$D/failing.out" ||
  fail "the failed task is not named: $(cat "$D/failing.out")"
[ "$(grep -c "failed (" "$D/failing.out")" -eq 1 ] || fail "other shards named as failed: $(cat "$D/failing.out")"
[ ! -f "$D/failing/compare.json" ] || fail "a sweep with a failed shard was merged"

# tune --slurm: a tiny tune (2 evaluations on one tuning seed) as one job.
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
cat > "$D/tiny_tuning.yaml" <<YAML
version: 1
task: $source_dir/data/tasks/estop_insertion.yaml
parameters:
  - {key: states.release.outputs.z.velocity, min: 0.01, max: 0.08, scale: log}
seeds: {tuning: {first: 8001, count: 1}, confirmation: {first: 9001, count: 1}}
optimizer: {method: subplex, max_evaluations: 2, initial_step: 0.5}
YAML
tune_args=("$D/tiny_tuning.yaml" --out "$D/tune" --no-confirm --no-plot --slurm --partition ci --time 00:10:00
  --cpus-per-task 1)
"$bench" tune "${tune_args[@]}" --dry-run >"$D/tune_dry_run.sbatch" || fail "tune --slurm --dry-run"
"$bench" tune "${tune_args[@]}" --wait || fail "tune --slurm --wait (log: $D/tune/slurm/tune.log)"
cmp "$D/tune_dry_run.sbatch" "$D/tune/slurm/tune.sbatch" || fail "the submitted tune script is not the dry run's"
grep -q "evaluations" "$D/tune/slurm/tune.log" || fail "the tune job printed no summary: $(tail -n 5 "$D/tune/slurm/tune.log")"
[ -f "$D/tune/tune.md" ] || fail "the tune job wrote no tune.md"
echo "PASSED"
