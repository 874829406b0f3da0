#!/usr/bin/env bash
# One training run of a sweep file a task:
#   sbatch --array=0-29 scripts/slurm/train-sweep.sbatch sweeps/table2.toml models/ablation
# Task I trains entry I into OUT_DIR. A preempted task is requeued by Slurm
# (--requeue) and resumes its checkpoint instead of starting over. Without
# a terminal, training progress is a line every 30 s in the task's log.
#SBATCH --job-name=gundamq-train
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%x-%A_%a.out
#SBATCH --requeue
set -euo pipefail
sweep="$1"; out="$2"
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=0-(ENTRIES-1)}"
# --resume-or-start: a requeued task continues its checkpoint, a new one starts.
exec "${GUNDAMQ:-gundamq}" train --sweep "$sweep" --index "$SLURM_ARRAY_TASK_ID" --out "$out" --resume-or-start
