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
    let tmp = dir.with_extension("tmp");
    let old = dir.with_extension("old");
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
    let old = dir.with_extension("old");
    if !dir.exists() && old.exists() {
        old
    } else {
        dir.to_path_buf()
    }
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
        m.try_load_record(rec).map_err(|e| model_error(p, e))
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
