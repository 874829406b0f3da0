#!/usr/bin/env bash
# The paper's Tables I–IV and figures with our honest numbers beside the
# paper's, written to report/ (README.md, table*.md/.csv, figures/*.svg
# and *.png).
# Usage: scripts/reproduce-paper.sh [--quick]
#   --quick  fewer seeds: a smoke test in a few minutes, marked as such.
# Ablation models missing from models/ablation/ are trained first with
# `gundamq train` (25 000 steps each; --quick: 2 000).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
# Dirty means the sources or models differ from the commit; the report
# being regenerated does not count.
if [ -n "$(git status --porcelain -- . ':!report' 2>/dev/null)" ]; then commit="$commit+dirty"; fi
# cargo built into CARGO_TARGET_DIR when it is set (as .ci/run sets it).
exec "${CARGO_TARGET_DIR:-target}/release/gundamq" reproduce "$@" --commit "$commit" --out report
