//! Timeline files: one [`Timeline`] as CBOR (RFC 8949), written whole
//! and atomically, read with its format, version and consistency checked.

use super::timeline::{Timeline, FORMAT, VERSION};
use crate::{Error, Result};
use serde::Deserialize;
use std::path::Path;

/// The file name extension `compare --record` and `run --record` use.
pub const EXTENSION: &str = "timeline";

/// The timeline as the bytes of its file.
pub fn to_bytes(timeline: &Timeline) -> Vec<u8> {
    let mut out = Vec::new();
    ciborium::into_writer(timeline, &mut out).expect("a timeline serializes into memory");
    out
}

/// Writes `timeline` to `path` (whole, or not at all).
pub fn write(path: &Path, timeline: &Timeline) -> Result<()> {
    crate::io::write_file_atomic(path, &to_bytes(timeline))
}

/// Reads the timeline at `path`.
pub fn read(path: &Path) -> Result<Timeline> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    from_bytes(&bytes, path)
}

/// The fields every version has, read first so that another version gets
/// its own message rather than a field's.
#[derive(Deserialize)]
struct Identity {
    format: Option<String>,
    version: Option<u32>,
}

/// The timeline in `bytes`, read from `origin` (named in errors).
pub fn from_bytes(bytes: &[u8], origin: &Path) -> Result<Timeline> {
    let field = origin.display().to_string();
    let damaged = |e: String| {
        Error::invalid(
            &field,
            format!("not a readable gundamq timeline (truncated or damaged: {e}); record it again"),
        )
    };
    let id: Identity = ciborium::from_reader(bytes).map_err(|e| damaged(e.to_string()))?;
    if id.format.as_deref() != Some(FORMAT) {
        return Err(Error::invalid(
            &field,
            format!("not a gundamq timeline (its `format` is not `{FORMAT}`)"),
        ));
    }
    match id.version {
        Some(VERSION) => {}
        other => {
            let v = other.map_or("no".to_string(), |v| v.to_string());
            return Err(Error::invalid(
                &field,
                format!(
                    "a timeline of version {v}; this gundamq reads version {VERSION}: record the episode again \
                     with this gundamq, or replay it with the gundamq that wrote it"
                ),
            ));
        }
    }
    let timeline: Timeline = ciborium::from_reader(bytes).map_err(|e| damaged(e.to_string()))?;
    check(&timeline).map_err(|why| Error::invalid(&field, why))?;
    Ok(timeline)
}

/// What a reader of a timeline may rely on: frames in time order, with
/// finite numbers and one entry per moving obstacle.
pub fn check(t: &Timeline) -> std::result::Result<(), String> {
    if t.frames.is_empty() {
        return Err("a timeline without frames".into());
    }
    let movers = t.header.movers.len();
    let mut last = f32::NEG_INFINITY;
    for (i, f) in t.frames.iter().enumerate() {
        let numbers = f.pose.iter().chain([&f.t, &f.v, &f.omega]);
        let poses = f.movers.iter().flatten().flatten();
        if !numbers.chain(poses).all(|v| v.is_finite()) {
            return Err(format!("frame {i} (t = {} s) has a number that is not finite", f.t));
        }
        if f.t < last {
            return Err(format!("frame {i} (t = {} s) comes before the frame ahead of it", f.t));
        }
        if f.movers.len() != movers {
            return Err(format!(
                "frame {i} has {} moving obstacles; the header lists {movers}",
                f.movers.len()
            ));
        }
        last = f.t;
    }
    Ok(())
}
