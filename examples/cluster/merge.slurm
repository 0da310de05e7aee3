#!/usr/bin/env bash
# The merge step of examples/cluster/sweep.slurm: after every array task succeeded,
#   sbatch --dependency=afterok:<array job id> examples/cluster/merge.slurm
# (TRIGRASP and OUT must reach this job too: export them before both sbatch commands, as
# sbatch passes the submitting shell's environment by default).
# combines $OUT/shards/* into $OUT/merged: the results one unsharded sweep writes, byte for
# byte, without a second copy of the shards' journals (add --keep-journal for one).
# It refuses (exit 2, nothing written) a missing, duplicated or unfinished shard.
#SBATCH --job-name=trigrasp-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=trigrasp-merge-%j.log
#SBATCH --open-mode=append
set -euo pipefail
TRIGRASP=${TRIGRASP:-trigrasp}
OUT=${OUT:-campaign}
exec "$TRIGRASP" merge "$OUT"/shards/* --output "$OUT/merged"
