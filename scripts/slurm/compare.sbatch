#!/usr/bin/env bash
# One shard of a comparison run: submit as a job array, one task a shard.
#   sbatch --array=0-(N-1) scripts/slurm/compare.sbatch OUT_DIR COMPARE_ARGS…
# Task K runs `gundamq compare COMPARE_ARGS… --shard K/N --out OUT_DIR/shard-K`.
# GUNDAMQ names the binary (default: gundamq on PATH). Progress goes to the
# task's Slurm log as a line per finished stage (no terminal, no bar).
#SBATCH --job-name=gundamq-compare
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%x-%A_%a.out
#SBATCH --requeue
set -euo pipefail
out="$1"; shift
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=0-(N-1)}"
n="${SLURM_ARRAY_TASK_COUNT:?submit with sbatch --array=0-(N-1)}"
echo "shard $SLURM_ARRAY_TASK_ID/$n on $(hostname): gundamq compare $* --shard $SLURM_ARRAY_TASK_ID/$n"
exec "${GUNDAMQ:-gundamq}" compare "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$SLURM_ARRAY_TASK_ID/$n" --out "$out/shard-$SLURM_ARRAY_TASK_ID"
