//! File input and output shared by every layer: reading a text file with
//! its name in the error, writing an output file atomically, and replacing
//! a whole set of output files at once ([`OutputSet`]), and the process's
//! allocator setting for training ([`keep_freed_memory`]).

mod allocator;
mod output_set;
pub use allocator::keep_freed_memory;
pub use output_set::OutputSet;

use crate::{Error, Result};
use std::path::Path;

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
