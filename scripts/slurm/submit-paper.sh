#!/usr/bin/env bash
# The paper's experiments on a cluster: Table II's training sweep (every
# variant × seeds 0–4) as one job array, then the dynamic-protocol tables at
# 100 seeds a cell as a sharded comparison with its merge. Prints the job ids.
#   scripts/slurm/submit-paper.sh OUT_DIR [SHARDS]
# Afterwards: gundamq reproduce --models OUT_DIR/models (Table II mean ± std).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
out="$1"; shards="${2:-16}"
mkdir -p "$out/models/ablation"
cp "$repo"/models/gundamq-default.* "$out/models/"
entries=$(grep -c '^\[\[run\]\]' "$repo/sweeps/table2.toml")
# shellcheck disable=SC2086
train=$(sbatch --parsable ${SBATCH_ARGS:-} --array="0-$((entries - 1))" "$here/train-sweep.sbatch" \
    "$repo/sweeps/table2.toml" "$out/models/ablation")
echo "training sweep: array job $train ($entries runs) into $out/models/ablation"
"$here/submit-compare.sh" "$shards" "$out/dynamic" dynamic:0.05 dynamic:0.15 dynamic:0.25 dynamic:0.35 \
    --algos gundamq,astar,rrt,adaptive-astar,dstar-lite --seeds 100
