#!/usr/bin/env bash
# A friction-sensitivity sweep as a Slurm job array: task K of N runs shard K/N (the
# grasps whose global index is K mod N), into $OUT/shards/K. `--shard auto` reads the shard
# from SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, so --array=0-7 makes 8 shards
# (without the flag, trigrasp ignores those variables and runs the whole campaign).
#
#   jid=$(sbatch --parsable examples/cluster/sweep.slurm)
#   sbatch --dependency=afterok:$jid examples/cluster/merge.slurm
#
# A task that is preempted, requeued or killed continues where its journal stopped:
# --resume is added whenever its directory holds a run, so an unfinished one continues,
# a finished one with the same settings is kept as it is (exit 0), and one made with
# other settings is refused (exit 2) instead of being passed off as this campaign.
# Settings come from the environment (sbatch --export=ALL,GRASPS=...):
#SBATCH --job-name=trigrasp-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --requeue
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
dir="$OUT/shards/$SLURM_ARRAY_TASK_ID"
mkdir -p "$OUT/shards"
resume=()
if [ -f "$dir/.trigrasp-run/manifest.json" ]; then
  resume=(--resume)
fi
exec "$TRIGRASP" sweep "$SCENARIO" --half-angles "$HALF_ANGLES" --grasps "$GRASPS" \
  --seed "$SEED" --shard auto --output "$dir" "${resume[@]}"
