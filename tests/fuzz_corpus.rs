//! Replays the fuzzing corpus (`fuzz/corpus/TARGET/`, grown by
//! `scripts/fuzz.sh` and minimized) and the inputs of crashes found and
//! fixed (`fuzz/regressions/TARGET/`, never minimized away) through the
//! same entry points the cargo-fuzz targets call: every kept input must
//! load or be refused with an error naming the file, without a panic.

#[path = "../fuzz/harness.rs"]
mod harness;

use std::path::Path;

fn replay(target: &str, entry: fn(&[u8])) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let dir = root.join("corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    assert!(!files.is_empty(), "{} holds no corpus", dir.display());
    if let Ok(found) = std::fs::read_dir(root.join("regressions").join(target)) {
        files.extend(found.map(|e| e.unwrap().path()));
    }
    files.sort();
    for file in &files {
        // A running fuzzer replaces inputs it reduces: skip one gone since the listing.
        let Ok(bytes) = std::fs::read(file) else { continue };
        let outcome = std::panic::catch_unwind(|| entry(&bytes));
        assert!(outcome.is_ok(), "{target}: {} panicked", file.display());
    }
}

#[test]
fn scenario_toml_corpus() {
    replay("scenario_toml", harness::scenario_toml);
}

#[test]
fn urdf_corpus() {
    replay("urdf", harness::urdf);
}

#[test]
fn movingai_map_corpus() {
    replay("movingai_map", harness::movingai_map);
}

#[test]
fn movingai_scen_corpus() {
    replay("movingai_scen", harness::movingai_scen);
}

#[test]
fn model_card_corpus() {
    replay("model_card", harness::model_card);
}

#[test]
fn shard_manifest_corpus() {
    replay("shard_manifest", harness::shard_manifest);
}

#[test]
fn controller_yaml_corpus() {
    replay("controller_yaml", harness::controller_yaml);
}
