#!/usr/bin/env bash
# Merges the shards of a comparison run once every array task has ended:
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/merge.sbatch OUT_DIR
# Writes OUT_DIR/merged, byte-identical to an unsharded run's deterministic files.
#SBATCH --job-name=gundamq-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%x-%j.out
set -euo pipefail
out="$1"
exec "${GUNDAMQ:-gundamq}" merge "$out"/shard-* --out "$out/merged"
