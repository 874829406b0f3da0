//! Checkpoints of a [`Learner`]: the online and target networks (and the
//! Polyak average, when the learner keeps one), the
//! optimizer state, the replay memory (`replay.bin`: frames, transitions
//! and priorities) and the caller's run state (JSON), in one folder that
//! is written whole and swapped in, so an interruption leaves either the
//! old or the new checkpoint complete. A checkpoint from before the replay
//! memory was saved resumes with an empty buffer.

use super::dqn::Learner;
use super::network::GundamQNet;
use crate::{Error, Result};
use burn::module::Module;
use burn::store::ModuleRecord;
use std::path::{Path, PathBuf};

/// The files of a checkpoint folder.
struct Files {
    online: PathBuf,
    target: PathBuf,
    averaged: PathBuf,
    adam: PathBuf,
    replay: PathBuf,
    state: PathBuf,
}

impl Files {
    fn in_dir(dir: &Path) -> Files {
        Files {
            online: dir.join("online.bpk"),
            target: dir.join("target.bpk"),
            averaged: dir.join("averaged.bpk"),
            adam: dir.join("adam.bpk"),
            replay: dir.join("replay.bin"),
            state: dir.join("state.json"),
        }
    }
}

fn model_error(path: &Path, reason: impl std::fmt::Display) -> Error {
    Error::model_file(path, reason.to_string())
}

/// Writes the learner and `state` into a fresh folder beside `dir`, then
/// swaps it in for `dir`.
pub fn save(dir: &Path, learner: &Learner, state: &serde_json::Value) -> Result<()> {
    let tmp = beside(dir, "partial");
    let old = beside(dir, "previous");
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).map_err(|e| Error::io(&tmp, e))?;
    let f = Files::in_dir(&tmp);
    let write = |p: &Path, e: burn::store::RecordError| model_error(p, format!("cannot write: {e}"));
    let online = learner.online().valid().into_record();
    online.save(&f.online).map_err(|e| write(&f.online, e))?;
    let target = learner.target.clone().into_record();
    target.save(&f.target).map_err(|e| write(&f.target, e))?;
    if let Some(avg) = &learner.averaged {
        let avg = avg.clone().into_record();
        avg.save(&f.averaged).map_err(|e| write(&f.averaged, e))?;
    }
    let adam = learner.optimizer.to_record();
    adam.save(&f.adam).map_err(|e| write(&f.adam, e))?;
    learner.save_replay(&f.replay)?;
    let json = serde_json::to_string_pretty(state).expect("JSON values serialize");
    std::fs::write(&f.state, json).map_err(|e| Error::io(&f.state, e))?;
    let _ = std::fs::remove_dir_all(&old);
    if dir.exists() {
        std::fs::rename(dir, &old).map_err(|e| Error::io(dir, e))?;
    }
    std::fs::rename(&tmp, dir).map_err(|e| Error::io(dir, e))?;
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

/// The checkpoint folder to resume from: `dir`, or the previous one kept
/// beside it when an interruption fell between the two renames of [`save`].
fn existing(dir: &Path) -> PathBuf {
    let old = beside(dir, "previous");
    if !dir.exists() && old.exists() {
        old
    } else {
        dir.to_path_buf()
    }
}

/// `NAME.checkpoint.SUFFIX` beside the checkpoint `NAME.checkpoint`: a name
/// only a checkpoint's own save makes, so clearing it loses nobody's file.
fn beside(dir: &Path, suffix: &str) -> PathBuf {
    let mut name = dir.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".{suffix}"));
    dir.with_file_name(name)
}

/// The run state saved with the checkpoint in `dir` (read before the
/// networks, so the caller can check that it fits), and the file it is in.
pub fn read_state(dir: &Path) -> Result<(serde_json::Value, PathBuf)> {
    let file = Files::in_dir(&existing(dir)).state;
    let text = std::fs::read_to_string(&file).map_err(|e| {
        model_error(
            &file,
            format!("no checkpoint to resume from ({e}); start afresh instead of resuming"),
        )
    })?;
    let json = serde_json::from_str(&text).map_err(|e| model_error(&file, format!("not a checkpoint state: {e}")))?;
    Ok((json, file))
}

/// Loads the networks, the optimizer state and the replay memory of the
/// checkpoint in `dir` into `learner`, which then counts `learn_steps`
/// learning steps. Returns whether the checkpoint had a replay memory.
pub fn restore(dir: &Path, learner: &mut Learner, learn_steps: usize) -> Result<bool> {
    let f = Files::in_dir(&existing(dir));
    let load = |m: GundamQNet, p: &Path| -> Result<GundamQNet> {
        let rec = ModuleRecord::load(p).map_err(|e| model_error(p, e))?;
        let net = m.try_load_record(rec).map_err(|e| model_error(p, e))?;
        if !crate::agent::network::all_finite(&net) {
            return Err(model_error(
                p,
                "the weights hold non-finite numbers (the run diverged before this checkpoint); \
                 resuming would train on NaN: start afresh or branch from an earlier run",
            ));
        }
        Ok(net)
    };
    let online = load(learner.online().clone(), &f.online)?;
    let target = load(learner.target.clone(), &f.target)?;
    let averaged = match &learner.averaged {
        Some(avg) if f.averaged.exists() => Some(load(avg.clone(), &f.averaged)?),
        _ => None,
    };
    let rec = burn::optim::OptimizerRecord::load(&f.adam).map_err(|e| model_error(&f.adam, e))?;
    let optimizer = learner.optimizer.clone().load_record(rec);
    learner.restore(online, target, averaged, optimizer, learn_steps);
    let has_replay = f.replay.exists();
    if has_replay {
        learner.load_replay(&f.replay)?;
    }
    Ok(has_replay)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::dqn::DqnConfig;
    use burn::module::{ModuleMapper, Param};
    use burn::prelude::*;

    /// Every weight NaN: what a diverged run leaves.
    struct Poison;
    impl ModuleMapper for Poison {
        fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
            param.map(|t| t.mul_scalar(f32::NAN))
        }
    }

    #[test]
    fn a_checkpoint_with_non_finite_weights_is_refused_on_resume() {
        let mut cfg = DqnConfig::small_for_tests(100);
        cfg.batch_size = 4;
        cfg.replay.capacity = 16;
        let device = Device::flex();
        let mut learner = Learner::new(cfg.clone(), &device).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let checkpoint = dir.path().join("run.checkpoint");
        save(&checkpoint, &learner, &serde_json::json!({})).unwrap();
        let mut fresh = Learner::new(cfg.clone(), &device).unwrap();
        restore(&checkpoint, &mut fresh, 0).unwrap();
        learner.target = learner.target.clone().map(&mut Poison);
        save(&checkpoint, &learner, &serde_json::json!({})).unwrap();
        let err = restore(&checkpoint, &mut fresh, 0).unwrap_err().to_string();
        assert!(err.contains("target.bpk") && err.contains("non-finite"), "{err}");
        // Saving left nothing beside the checkpoint.
        let beside: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(beside, ["run.checkpoint"]);
    }
}
