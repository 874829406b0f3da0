//! File input and output shared by every layer: reading a text file with
//! its name in the error, writing an output file atomically, and replacing
//! a whole set of output files at once ([`OutputSet`]), and the process's
//! allocator setting for training ([`keep_freed_memory`]).

mod allocator;
mod output_set;
mod ownership;
mod yaml;
pub use allocator::keep_freed_memory;
pub use output_set::OutputSet;
pub use ownership::{file_safe, ADOPTABLE_NAMES, MANIFEST};
pub use yaml::{load_yaml, MAX_YAML_BYTES, MAX_YAML_NODES};

use crate::{Error, Result};
use std::path::Path;

/// FNV-1a 64 over byte slices, in hex: enough to notice that an input or
/// an output changed (not a guard against forgery).
pub fn fnv1a(parts: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for &b in *part {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// Reads a whole text file, naming it in the error.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|cause| Error::io(path, cause))
}

/// Writes `bytes` to `path` through a temporary file in the same folder and
/// a rename, so a failure never leaves a half-written output file.
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| Error::invalid("output path", format!("{} names no file", path.display())))?;
    let tmp = dir.join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| Error::io(path, e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// A TOML parse error as a [`crate::Error::Format`] naming the file and
/// the line the parser stopped at.
pub fn toml_error(path: &Path, text: &str, e: toml::de::Error) -> crate::Error {
    let line = e
        .span()
        .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1)
        .unwrap_or(0);
    crate::Error::format(path, line, "toml", e.message().trim().to_string())
}
