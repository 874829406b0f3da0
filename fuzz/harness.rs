//! One entry point per fuzzed reader, shared by the cargo-fuzz targets in
//! `fuzz_targets/` and by `tests/fuzz_corpus.rs`, which replays the kept
//! corpus in the ordinary test suite.
//!
//! Each entry feeds the bytes to the reader as a user's file would reach
//! it (text through UTF-8, as `read_text` does) and checks what every
//! reader promises: no panic, and on refusal one non-empty line that names
//! the file.

use std::path::Path;

/// The file name the readers are told, found again in their errors.
pub const NAME: &str = "fuzzed-input";

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

fn check_refusal(what: &str, file: &Path, err: &gundamq::Error) {
    let message = err.to_string();
    assert!(!message.trim().is_empty(), "{what}: empty error");
    assert!(
        message.contains(&*file.to_string_lossy()) || message.contains(NAME),
        "{what}: the error does not name the file: {message}"
    );
}

/// `Scenario::from_toml`: a world file as `gundamq run FILE` reads it.
pub fn scenario_toml(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new(NAME).with_extension("toml");
    match gundamq::scenario::Scenario::from_toml(text, &file) {
        Ok(s) => {
            // A scenario that loads has a grid the caps allow.
            let (w, h) = s.grid_size();
            assert!(w >= 1 && h >= 1 && w * h <= 16 << 20, "grid {w}×{h}");
        }
        Err(e) => check_refusal("scenario", &file, &e),
    }
}

/// `parse_urdf`: a robot description as `gundamq robot FILE` reads it.
pub fn urdf(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new(NAME).with_extension("urdf");
    let options = gundamq::robot::urdf::UrdfOptions::default();
    match gundamq::robot::urdf::parse_urdf(text, &file, &options) {
        Ok(robot) => {
            assert!(robot.wheel_radius > 0.0 && robot.wheel_radius.is_finite());
            assert!(robot.wheel_separation > 0.0 && robot.wheel_separation.is_finite());
        }
        Err(e) => check_refusal("urdf", &file, &e),
    }
}

/// `parse_movingai`: a MovingAI `.map` grid.
pub fn movingai_map(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new(NAME).with_extension("map");
    match gundamq::scenario::parse_movingai(text, &file) {
        Ok(map) => assert!(map.grid.width() >= 1 && map.grid.height() >= 1),
        Err(e) => check_refusal("map", &file, &e),
    }
}

/// `parse_scen`: a MovingAI `.scen` problem list.
pub fn movingai_scen(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new(NAME).with_extension("scen");
    match gundamq::experiment::parse_scen(text, &file) {
        Ok(problems) => {
            for p in problems {
                assert!(p.optimal.is_finite() && p.optimal >= 0.0, "optimal {}", p.optimal);
            }
        }
        Err(e) => check_refusal("scen", &file, &e),
    }
}

/// `Policy::from_parts`: a model card beside the shipped weights.
pub fn model_card(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new(NAME).with_extension("bpk");
    let weights = include_bytes!("../models/gundamq-default.bpk").to_vec();
    if let Err(e) = gundamq::agent::model::Policy::from_parts(text, weights, &file) {
        check_refusal("model card", &file.with_extension("json"), &e);
    }
}

/// `parse_manifest` and `merge_read`: a shard's `shard.json` as `gundamq
/// merge DIR` reads it (with no records: a manifest listing episodes is
/// refused for them first). No count, index or `N` may panic or allocate
/// without bound.
pub fn shard_manifest(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new(NAME).join("shard.json");
    match gundamq::experiment::shard::parse_manifest(text, &file) {
        Ok(manifest) => {
            assert!(manifest.shard.index < manifest.shard.count);
            if !manifest.episodes.is_empty() {
                return;
            }
            let shard = gundamq::experiment::shard::ShardDir {
                dir: Path::new(NAME).to_path_buf(),
                manifest,
                records: Vec::new(),
            };
            if let Err(e) = gundamq::experiment::shard::merge_read(&[shard]) {
                assert!(!e.to_string().trim().is_empty(), "merge: empty error");
            }
        }
        Err(e) => check_refusal("shard", &file, &e),
    }
}

/// `ControllerParams::parse`: a ros2_control / ROS 1 controller YAML as a
/// world's `controller` names it; aliases are bounded before expansion.
pub fn controller_yaml(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new(NAME).with_extension("yaml");
    match gundamq::robot::controller_params::ControllerParams::parse(text, &file) {
        Ok(p) => {
            for v in [p.wheel_separation_multiplier, p.wheel_radius_multiplier] {
                assert!(v.is_finite() && v > 0.0, "multiplier {v}");
            }
        }
        Err(e) => check_refusal("controller yaml", &file, &e),
    }
}
