#!/usr/bin/env bash
# Submits a sharded comparison and its merge; prints the two job ids.
#   scripts/slurm/submit-compare.sh N OUT_DIR COMPARE_ARGS…
# e.g. scripts/slurm/submit-compare.sh 16 runs/paper dynamic:0.15 dynamic:0.35 --seeds 100
# Extra sbatch options (partition, account, time) go in SBATCH_ARGS.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
n="$1"; out="$2"; shift 2
mkdir -p "$out"
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_ARGS:-} --array="0-$((n - 1))" "$here/compare.sbatch" "$out" "$@")
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_ARGS:-} --dependency="afterok:${array%%;*}" "$here/merge.sbatch" "$out")
echo "compare array job $array ($n shards), merge job $merge; results in $out/merged"
