#!/usr/bin/env bash
# Checks the Slurm recipe end to end on this machine: stands up a single-node Slurm cluster from
# plain processes (munged, slurmctld, slurmd; Debian's munge, slurmctld, slurmd and slurm-client,
# which scripts/install-deps.sh installs), runs an experiment through the scripts that
# `nbvsc run --emit slurm` writes (a job array of trials, then the report job chained with
# --dependency=afterok), waits for it, and checks that every trial and the aggregate equal those of
# the built-in runner (wall-time columns aside). The daemons run as root on non-default ports with
# every file in a temporary folder; the exit trap stops them by their process ids.
#
#   bash scripts/check-slurm.sh [EXPERIMENT]      (default experiments/smoke.yaml)
#   TIMEOUT_S=900 for a longer wait on the jobs (default 600)
set -euo pipefail
cd "$(dirname "$0")/.."
experiment=${1:-experiments/smoke.yaml}
timeout_s=${TIMEOUT_S:-600}
nbvsc=$PWD/build/release/nbvsc
[[ -x "$nbvsc" ]] || { echo "check-slurm: build first ($nbvsc is missing)" >&2; exit 2; }
for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || { echo "check-slurm: $tool is missing (bash scripts/install-deps.sh)" >&2; exit 2; }
done

work=$(mktemp -d)
pids=()
cleanup() {
  local code=$?
  # A job step's slurmstepd outlives its job by a moment; give it that before stopping slurmd.
  sleep 2
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [[ $code -ne 0 ]]; then
    for log in "$work"/*.log; do [[ -f "$log" ]] && { echo "--- $log"; tail -20 "$log"; }; done >&2
  fi
  rm -rf "$work"
  exit "$code"
}
trap cleanup EXIT

# munge: the key, and a socket directory everyone may enter (mktemp gives 700).
mkdir -p "$work/munge"
chmod 755 "$work" "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
socket=$work/munge/munge.socket
munged --foreground --force --key-file="$work/munge/munge.key" --socket="$socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munged.log" \
  --seed-file="$work/munge/munged.seed" >"$work/munged.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S "$socket" ]] && break; sleep 0.1; done
[[ -S "$socket" ]] || { echo "check-slurm: munged did not start" >&2; exit 1; }

host=$(hostname -s)
memory_mb=$(awk '/MemTotal/ {print int($2 / 1024) - 512}' /proc/meminfo)
mkdir -p "$work/state" "$work/spool"
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=nbvsc-check
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
DependencyParameters=kill_invalid_depend
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) RealMemory=$memory_mb State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out.log" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 100); do
  if sinfo -h -o '%T' 2>/dev/null | grep -qx idle; then up=1; break; fi
  sleep 0.2
done
[[ $up -eq 1 ]] || { echo "check-slurm: the node did not come up" >&2; sinfo >&2 || true; exit 1; }
echo "check-slurm: cluster up ($host, $(nproc) CPUs)"

# The experiment through the emitted scripts, and through the built-in runner.
"$nbvsc" run "$experiment" --emit slurm --out "$work/slurm_out" --time 00:20:00 --mem 1G
read -r array report < <(bash "$work/slurm_out/slurm/submit.sh" | sed 's/trials: job \([0-9]*\), report: job \([0-9]*\)/\1 \2/')
echo "check-slurm: submitted job array $array and report job $report"
"$nbvsc" run "$experiment" -j 2 --out "$work/builtin" >"$work/builtin.log" 2>&1
waited=0
while [[ -n "$(squeue -h -j "$array,$report" 2>/dev/null)" ]]; do
  ((waited >= timeout_s)) && { echo "check-slurm: the jobs did not finish in ${timeout_s} s" >&2; squeue >&2; exit 1; }
  sleep 2
  waited=$((waited + 2))
done
[[ -f "$work/slurm_out/report/cells.csv" ]] || {
  echo "check-slurm: the report job did not run (a trial task failed?)" >&2
  tail -n 5 "$work"/slurm_out/slurm/logs/* >&2 || true
  exit 1
}

# Every trial, and the aggregate without its wall-time metrics.
python3 scripts/same-results.py "$work/builtin" "$work/slurm_out"
"$nbvsc" report "$work/builtin" --no-figures >/dev/null
python3 - "$work/builtin/report/cells.csv" "$work/slurm_out/report/cells.csv" <<'EOF'
import csv, sys
timing = {"planning_time", "targeted_planning_time"}
def rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r["metric"] not in timing]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
if a != b:
    sys.exit("check-slurm: the aggregate differs from the built-in runner's")
print(f"check-slurm: the aggregate equals the built-in runner's ({len(a)} cell metrics)")
EOF
echo "check-slurm: passed"
