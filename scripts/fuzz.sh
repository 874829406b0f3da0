#!/usr/bin/env bash
# Fuzzes gundamq's file readers with cargo-fuzz (libFuzzer) for SECONDS
# each (default 60), then minimizes each corpus so fuzz/corpus stays small.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#
# Targets: scenario_toml urdf movingai_map movingai_scen model_card
# shard_manifest controller_yaml (all by
# default). cargo-fuzz needs nightly features; RUSTC_BOOTSTRAP=1 lets the
# stable toolchain build them. The sanitizer is off (`-s none`): the readers
# are safe Rust, and without ASan libFuzzer runs several times faster.
# Crashing inputs land in fuzz/artifacts/TARGET/; the script goes on with
# the next target and exits 1 at the end if any target crashed. Once a
# crash is fixed, copy its input into fuzz/regressions/TARGET/ (never
# minimized away; tests/fuzz_corpus.rs replays it with the corpus).
# Minimizing keeps one input per covered edge (-use_counters=0), so the
# corpus stays a few hundred KB.
# Install the tool once: `cargo install cargo-fuzz`.
set -euo pipefail
secs=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario_toml urdf movingai_map movingai_scen model_card shard_manifest controller_yaml)
cd "$(dirname "$0")/../fuzz"
command -v cargo-fuzz >/dev/null || { echo "error: cargo-fuzz is not installed; run: cargo install cargo-fuzz" >&2; exit 2; }
export RUSTC_BOOTSTRAP=1
flags=(-s none -O)
cargo fuzz build "${flags[@]}"
mkdir -p logs
failed=0
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t"
    echo "== $t: ${secs} s" >&2
    if ! cargo fuzz run "${flags[@]}" "$t" "corpus/$t" -- \
        -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
        -print_final_stats=1 >"logs/$t.log" 2>&1; then
        echo "!! $t found a crash: see fuzz/logs/$t.log and fuzz/artifacts/$t/" >&2
        failed=1
    fi
    grep -E "^stat::number_of_executed_units|^Done|^==|SUMMARY" "logs/$t.log" >&2 || true
    cargo fuzz cmin "${flags[@]}" "$t" "corpus/$t" -- -use_counters=0 -max_len=4096 \
        >"logs/$t.cmin.log" 2>&1 || echo "!! minimizing $t failed: see fuzz/logs/$t.cmin.log" >&2
    echo "   corpus: $(ls "corpus/$t" | wc -l) files, $(du -sh --apparent-size "corpus/$t" | cut -f1)" >&2
done
exit $failed
