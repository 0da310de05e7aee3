#!/usr/bin/env bash
# The merge step of examples/cluster/sweep.slurm: after every array task succeeded,
#   sbatch --dependency=afterok:<array job id> examples/cluster/merge.slurm
# combines $OUT/shards/* into $OUT/merged, byte for byte what one unsharded sweep writes.
# It refuses (exit 2, nothing written) a missing, duplicated or unfinished shard.
#SBATCH --job-name=trigrasp-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=trigrasp-merge-%j.log
set -euo pipefail
TRIGRASP=${TRIGRASP:-trigrasp}
OUT=${OUT:-campaign}
exec "$TRIGRASP" merge "$OUT"/shards/* --output "$OUT/merged"
