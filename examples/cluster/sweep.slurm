#!/usr/bin/env bash
# A friction-sensitivity sweep as a Slurm job array: task K of N runs shard K/N (the
# grasps whose global index is K mod N), into $OUT/shards/K. K is SLURM_ARRAY_TASK_ID;
# N is the campaign's: the first task to start records SLURM_ARRAY_TASK_COUNT in
# $OUT/shard-count and every later task reads it from there, so resubmitting one failed
# index (sbatch --array=3 ..., whose SLURM_ARRAY_TASK_COUNT is 1) runs shard 3 of the
# campaign's 8. --array=0-7 makes 8 shards.
#
#   export TRIGRASP=$PWD/target/release/trigrasp GRASPS=10000000   # both jobs see them
#   jid=$(sbatch --parsable examples/cluster/sweep.slurm)
#   sbatch --dependency=afterok:$jid examples/cluster/merge.slurm
#
# A task that is preempted, requeued or killed continues where its journal stopped:
# --resume is added whenever its directory holds a run, so an unfinished one continues,
# a finished one with the same settings is kept as it is (exit 0), and one made with
# other settings is refused (exit 2) instead of being passed off as this campaign. The
# log is appended to (--open-mode=append), so a requeued task keeps its earlier output.
# Settings come from the environment (exported, or sbatch --export=ALL,GRASPS=...):
#SBATCH --job-name=trigrasp-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=trigrasp-sweep-%A_%a.log
set -euo pipefail
TRIGRASP=${TRIGRASP:-trigrasp}
SCENARIO=${SCENARIO:-scenarios/paper-trapezoid.toml}
HALF_ANGLES=${HALF_ANGLES:-1:45:1}
GRASPS=${GRASPS:-10000000}
SEED=${SEED:-1}
OUT=${OUT:-campaign}
: "${SLURM_ARRAY_TASK_ID:?run this as a job array (sbatch), or set SLURM_ARRAY_TASK_ID}"
: "${SLURM_ARRAY_TASK_COUNT:?run this as a job array (sbatch), or set SLURM_ARRAY_TASK_COUNT}"
mkdir -p "$OUT/shards"
# The campaign's shard count: recorded once (atomically), then always read back.
count_file="$OUT/shard-count"
if [ ! -f "$count_file" ]; then
  tmp=$(mktemp "$OUT/.shard-count.XXXXXX")
  echo "$SLURM_ARRAY_TASK_COUNT" >"$tmp"
  ln "$tmp" "$count_file" 2>/dev/null || true   # atomic: the first task's count wins
  rm -f "$tmp"
fi
shards=$(cat "$count_file")
if [ "$shards" != "$SLURM_ARRAY_TASK_COUNT" ]; then
  echo "note: running shard $SLURM_ARRAY_TASK_ID of the campaign's $shards (from $count_file; this array has $SLURM_ARRAY_TASK_COUNT tasks)" >&2
fi
dir="$OUT/shards/$SLURM_ARRAY_TASK_ID"
resume=()
if [ -f "$dir/.trigrasp-run/manifest.json" ]; then
  resume=(--resume)
fi
exec "$TRIGRASP" sweep "$SCENARIO" --half-angles "$HALF_ANGLES" --grasps "$GRASPS" \
  --seed "$SEED" --shard "$SLURM_ARRAY_TASK_ID/$shards" --output "$dir" "${resume[@]}"
