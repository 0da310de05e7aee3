#!/usr/bin/env bash
# Runs examples/cluster/sweep.slurm and merge.slurm on a real single-node Slurm, started
# here by hand (munged, slurmctld, slurmd as root, in a private directory with private
# ports and socket), then stops it again:
#
#   1. the README's submit commands, verbatim except for a small GRASPS: the sweep
#      array, then the merge after it; the merged directory's outputs equal an
#      unsharded run's (cmp);
#   2. a failed index: shard 3 of a second campaign fails, the merge waits
#      (DependencyNeverSatisfied); `sbatch --array=3 …` is resubmitted and the held merge
#      pointed at it, as the README says; the merged outputs equal the unsharded run's;
#   3. a requeue: a finished task requeued (`scontrol requeue`) runs again, keeps its
#      finished shard (--resume, exit 0) and appends to its log (--open-mode=append).
#
# Usage: examples/cluster/test-slurm.sh [TRIGRASP]   (default target/release/trigrasp)
# Needs root and apt-get (installs slurmctld, slurmd, munge when absent), and daemons
# that start on this machine; otherwise it says why ("skipped: …") and exits 0 without
# testing anything. A wrong result of the scripts exits 1. Idempotent: daemons it left behind
# (pid files in $STATE) are stopped first. About 25 s on 2 cores once Slurm is installed.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$(realpath "${1:-$repo/target/release/trigrasp}")"
STATE=${STATE:-/tmp/trigrasp-slurm-test}
GRASPS_SMALL=${GRASPS_SMALL:-3000}
WAIT_S=${WAIT_S:-150}

skip() { echo "test-slurm: skipped: $*" >&2; exit 0; }
fail() { echo "test-slurm: FAILED: $*" >&2; exit 1; }
[ "$(id -u)" = 0 ] || skip "needs root (it starts slurmctld, slurmd and munged)"
command -v apt-get >/dev/null || skip "needs apt-get to install Slurm"
[ -x "$bin" ] || fail "no trigrasp binary at $bin (build it: cargo build --release)"
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
  ! command -v munged >/dev/null || ! command -v sbatch >/dev/null; then
  echo "test-slurm: installing slurmctld slurmd munge" >&2
  (apt-get install -y -qq slurmctld slurmd munge slurm-client >/dev/null 2>&1) ||
    (apt-get update -qq && apt-get install -y -qq slurmctld slurmd munge slurm-client >/dev/null) ||
    skip "apt-get could not install slurmctld slurmd munge"
fi

stop_daemons() {
  for d in slurmd slurmctld munged; do
    if [ -f "$STATE/$d.pid" ]; then
      pid=$(cat "$STATE/$d.pid")
      if kill -0 "$pid" 2>/dev/null; then
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      fi
      rm -f "$STATE/$d.pid"
    fi
  done
}
stop_daemons
rm -rf "$STATE"
mkdir -p "$STATE"/{state,spool,munge,work}
chmod 700 "$STATE/munge"
trap 'stop_daemons' EXIT

host=$(hostname -s)
cat >"$STATE/slurm.conf" <<EOF
ClusterName=trigrasp-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$STATE/munge/munge.socket
StateSaveLocation=$STATE/state
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=1
SlurmdParameters=config_overrides
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$STATE/slurm.conf"

mungekey --create --keyfile="$STATE/munge/munge.key" --force >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$STATE/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 600 "$STATE/munge/munge.key"
munged --force --key-file="$STATE/munge/munge.key" --socket="$STATE/munge/munge.socket" \
  --pid-file="$STATE/munged.pid" --log-file="$STATE/munged.log" \
  --seed-file="$STATE/munge/munged.seed" || skip "munged did not start: $(tail -1 "$STATE/munged.log" 2>&1)"
slurmctld -f "$SLURM_CONF" || skip "slurmctld did not start: $(tail -1 "$STATE/slurmctld.log" 2>&1)"
slurmd -f "$SLURM_CONF" || skip "slurmd did not start: $(tail -1 "$STATE/slurmd.log" 2>&1)"
for _ in $(seq 100); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 0.2
done
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)' ||
  skip "the node did not come up: $(sinfo 2>&1 | tail -1); $(tail -1 "$STATE/slurmd.log" 2>&1)"
echo "test-slurm: Slurm $(sinfo -V | cut -d' ' -f2) up on $host (2 CPUs)" >&2

# A private working directory laid out as the checkout (the README's commands are run
# from the checkout's root), so that logs and campaigns stay out of the checkout.
work="$STATE/work"
mkdir -p "$work/target/release"
ln -s "$repo/examples" "$repo/scenarios" "$work/"
ln -s "$bin" "$work/target/release/trigrasp"
cd "$work"

job_state() { (scontrol -o show job "$1" 2>/dev/null || true) | tr ' ' '\n' | sed -n "s/^$2=//p" | head -1; }
# Waits until no job of ours is pending or running (a held merge counts as done).
wait_idle() {
  local t=0
  while [ $t -lt $((WAIT_S * 5)) ]; do
    local left
    left=$(squeue -h -o '%T %r' | grep -cvE 'PENDING (DependencyNeverSatisfied)' || true)
    [ "$left" = 0 ] && return 0
    sleep 0.2
    t=$((t + 1))
  done
  squeue >&2
  fail "jobs still running after ${WAIT_S}s"
}
expect_done() { # JOBID: finished with exit 0
  local s e
  s=$(job_state "$1" JobState)
  e=$(job_state "$1" ExitCode)
  [ "$s" = COMPLETED ] && [ "$e" = 0:0 ] ||
    fail "job $1 is $s (exit $e); log: $(cat trigrasp-*"$1"*.log 2>/dev/null | tail -3)"
}
same_outputs() { # DIR_A DIR_B: every result file identical (the journal aside)
  local n=0
  for f in sweep.csv critical.csv fc_fraction.svg measures.svg; do
    cmp "$1/$f" "$2/$f" || fail "$1/$f differs from $2/$f"
    n=$((n + 1))
  done
  cmp "$1/.trigrasp-run/scenario.toml" "$2/.trigrasp-run/scenario.toml" ||
    fail "the scenario copies differ"
  echo "test-slurm: $1 = $2 ($n files, cmp; ${SECONDS}s)" >&2
}

# The unsharded reference.
"$bin" sweep scenarios/paper-trapezoid.toml --half-angles 1:45:1 --grasps "$GRASPS_SMALL" \
  --seed 1 --output whole >/dev/null 2>whole.err

# 1. The README's commands, verbatim but for the campaign's size.
block=$(awk '/^  export TRIGRASP=/{p=1} p{print} p&&/merge.slurm/{exit}' "$repo/README.md" |
  sed 's/^  //')
[ "$(printf '%s\n' "$block" | wc -l)" = 3 ] || fail "the README's submit block was not found"
block=${block//GRASPS=10000000/GRASPS=$GRASPS_SMALL}
echo "test-slurm: running the README's commands:" >&2
printf '    %s\n' "$block" >&2
unset TRIGRASP GRASPS OUT
out=$(bash -c "set -e; $block"$'\n''echo "array job $jid"')
merge_job=$(printf '%s\n' "$out" | sed -n 's/^Submitted batch job //p')
array_job=$(printf '%s\n' "$out" | sed -n 's/^array job //p')
[ -n "$merge_job" ] && [ -n "$array_job" ] || fail "the README's commands submitted: $out"
wait_idle
for k in $(seq 0 7); do expect_done "${array_job}_$k"; done
expect_done "$merge_job"
same_outputs campaign/merged whole

# 2. A failed index, resubmitted; the held merge pointed at the new job.
export TRIGRASP=$PWD/target/release/trigrasp GRASPS=$GRASPS_SMALL OUT=campaign2
mkdir -p campaign2/shards
: >campaign2/shards/3 # a file where shard 3's directory goes: that task fails (exit 2)
jid=$(sbatch --parsable examples/cluster/sweep.slurm)
merge_job=$(sbatch --parsable --dependency=afterok:$jid examples/cluster/merge.slurm)
wait_idle
s=$(job_state "${jid}_3" JobState)
[ "$s" = FAILED ] || fail "task 3 should have failed, it is $s"
r=$(squeue -h -j "$merge_job" -o %r)
[ "$r" = DependencyNeverSatisfied ] || fail "the merge should wait (DependencyNeverSatisfied), it shows '$r'"
rm campaign2/shards/3
new=$(sbatch --parsable --array=3 examples/cluster/sweep.slurm)
scontrol update JobId="$merge_job" Dependency=afterok:"$new"
wait_idle
expect_done "${new}_3"
expect_done "$merge_job"
grep -q "running shard 3 of the campaign's 8" "trigrasp-sweep-${new}_3.log" ||
  fail "the resubmitted task did not say which shard it ran"
same_outputs campaign2/merged whole

# 3. A requeued task: runs again, keeps its finished shard, appends to its log.
log="trigrasp-sweep-${jid}_5.log"
before=$(wc -l <"$log")
scontrol requeue "${jid}_5"
sleep 1
# A requeued job is held back by about two minutes (its BeginTime): start it now (by
# its own job id; the array form ${jid}_5 does not take the update).
scontrol update JobId="$(job_state "${jid}_5" JobId)" StartTime=now || true
wait_idle
expect_done "${jid}_5"
after=$(wc -l <"$log")
[ "$after" -gt "$before" ] ||
  fail "the requeued task's log was not appended to ($before then $after lines)"
runs=$(grep -c '^shard 5/8' "$log" || true)
[ "$runs" -ge 2 ] || fail "the log of the requeued task holds $runs runs, expected 2"
"$bin" merge campaign2/shards/* --output campaign2/merged-again >/dev/null
same_outputs campaign2/merged-again whole
echo "test-slurm: ok (README commands, resubmitted index, requeue with --open-mode=append)" >&2
