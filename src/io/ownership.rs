//! Which files of an output folder are gundamq's to replace.
//!
//! A folder is gundamq's when its manifest ([`MANIFEST`]) says so, and then
//! only the files the manifest lists are, each as gundamq wrote it (the
//! manifest keeps a digest of each): anything else in it (a user's
//! `notes.txt`, a folder of their own, a table edited by hand) makes the
//! folder refused, as git refuses a checkout over local changes. A folder without a manifest is
//! adopted only when every file in it carries a name an older gundamq wrote
//! ([`ADOPTABLE_NAMES`], and one SVG per scenario its `results.csv` names),
//! never by extension alone. An output folder also never is, contains or
//! lies inside one of the run's inputs, symbolic links resolved.

use crate::{Error, Result};
use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

/// Hidden file naming the set's files. It marks a folder gundamq may replace.
pub const MANIFEST: &str = ".gundamq-outputs.json";
pub(super) const MANIFEST_FORMAT: &str = "gundamq-outputs/2";
/// The format before digests: its listed files are taken as written.
const MANIFEST_FORMAT_V1: &str = "gundamq-outputs/1";

/// Every file name a gundamq command wrote at the top of an output folder
/// before manifests existed (`compare`, `eval --out`, `merge`, a shard,
/// `reproduce`); with the scenario SVGs, the only names such a folder may
/// hold to be adopted.
pub const ADOPTABLE_NAMES: [&str; 15] = [
    "results.csv",
    "results.json",
    "timings.csv",
    "summary.md",
    "eval.json",
    "episodes.json",
    "shard.json",
    "table1.md",
    "table1.csv",
    "table2.md",
    "table2.csv",
    "table3.md",
    "table3.csv",
    "table4.md",
    "table4.csv",
];

/// A scenario's name as it appears in its picture's file name: ASCII
/// letters, digits, `-` and `_` kept, everything else `_`.
///
/// ```
/// assert_eq!(gundamq::io::file_safe("dynamic:0.25"), "dynamic_0_25");
/// ```
pub fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Fails unless `target` may be replaced: it does not exist, or is an empty
/// folder, or holds only files gundamq wrote (see the module doc).
pub(super) fn check_replaceable(target: &Path) -> Result<()> {
    let Ok(meta) = std::fs::symlink_metadata(target) else {
        return Ok(());
    };
    if !meta.is_dir() {
        return Err(Error::invalid(
            "output folder",
            format!("{} exists and is not a folder; give a folder path", target.display()),
        ));
    }
    let manifest = target.join(MANIFEST);
    let owned = if std::fs::symlink_metadata(&manifest).is_ok() {
        read_manifest(&manifest)?
    } else {
        Owned::Adoptable(scenario_pictures(target))
    };
    match foreign_entry(target, target, &owned)? {
        None => Ok(()),
        Some(file) => Err(Error::invalid(
            "output folder",
            format!(
                "{} holds {}, which gundamq did not write{}; refusing to replace the folder: move that file \
                 away or give a new or empty folder",
                target.display(),
                file.display(),
                match owned {
                    Owned::Listed { .. } if owned.file(&relative(target, &file).unwrap_or_default()) =>
                        " as it is now (it changed since gundamq wrote it)",
                    Owned::Listed { .. } => " (its manifest does not list it)",
                    Owned::Adoptable(_) => " (the folder has no gundamq manifest)",
                }
            ),
        )),
    }
}

/// Fails when `target` is, contains or lies inside one of `inputs` (those
/// that exist), symbolic links resolved: replacing it would consume them.
pub(super) fn check_apart_from_inputs(target: &Path, inputs: &[PathBuf]) -> Result<()> {
    let out = resolve_partly(target)?;
    for input in inputs {
        let Ok(real) = input.canonicalize() else {
            continue;
        };
        let relation = if real == out {
            Some("is")
        } else if real.starts_with(&out) {
            Some("contains")
        } else if out.starts_with(&real) {
            Some("lies inside")
        } else {
            None
        };
        if let Some(relation) = relation {
            return Err(Error::invalid(
                "output folder",
                format!(
                    "{} {relation} the input {}; writing there would replace it: give an output folder apart \
                     from every input",
                    target.display(),
                    input.display()
                ),
            ));
        }
    }
    Ok(())
}

/// What a folder's owner may hold.
enum Owned {
    /// The manifest's entries: files, and folders (ending in `/`) that
    /// were written whole; the files' digests as written.
    Listed {
        files: Vec<String>,
        digests: BTreeMap<String, String>,
    },
    /// No manifest: [`ADOPTABLE_NAMES`] and these scenario pictures.
    Adoptable(Vec<String>),
}

impl Owned {
    fn file(&self, rel: &str) -> bool {
        match self {
            Owned::Listed { files, .. } => files.iter().any(|f| f == rel),
            Owned::Adoptable(pictures) => ADOPTABLE_NAMES.contains(&rel) || pictures.iter().any(|p| p == rel),
        }
    }

    /// An owned file that still holds what gundamq wrote there.
    fn unchanged(&self, rel: &str, path: &Path) -> Result<bool> {
        if !self.file(rel) {
            return Ok(false);
        }
        match self {
            Owned::Listed { digests, .. } => match digests.get(rel) {
                Some(digest) => {
                    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
                    Ok(*digest == file_digest(&bytes))
                }
                None => Ok(true),
            },
            Owned::Adoptable(_) => Ok(true),
        }
    }

    /// A folder written whole (nothing in it is looked at).
    fn whole_dir(&self, rel: &str) -> bool {
        matches!(self, Owned::Listed { files, .. } if files.iter().any(|f| f.strip_suffix('/') == Some(rel)))
    }

    /// A folder on the way to one of the owned entries.
    fn holds_owned(&self, rel: &str) -> bool {
        let prefix = format!("{rel}/");
        matches!(self, Owned::Listed { files, .. } if files.iter().any(|f| f.starts_with(&prefix)))
    }
}

/// A file's digest as the manifest keeps it.
pub(super) fn file_digest(bytes: &[u8]) -> String {
    format!("fnv1a64:{}", super::fnv1a(&[bytes]))
}

/// The first entry under `dir` (a folder inside `root`) that is not owned.
fn foreign_entry(root: &Path, dir: &Path, owned: &Owned) -> Result<Option<PathBuf>> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .collect::<std::io::Result<_>>()
        .map_err(|e| Error::io(dir, e))?;
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let path = entry.path();
        let kind = entry.file_type().map_err(|e| Error::io(&path, e))?;
        let Some(rel) = relative(root, &path) else {
            return Ok(Some(path));
        };
        if rel == MANIFEST && kind.is_file() {
            continue;
        }
        if kind.is_dir() {
            if owned.whole_dir(&rel) {
                continue;
            }
            if !owned.holds_owned(&rel) {
                return Ok(Some(path));
            }
            if let Some(found) = foreign_entry(root, &path, owned)? {
                return Ok(Some(found));
            }
            continue;
        }
        // A symbolic link is never ours, whatever its name.
        if !(kind.is_file() && owned.unchanged(&rel, &path)?) {
            return Ok(Some(path));
        }
    }
    Ok(None)
}

/// `path` relative to `root`, `/`-separated, when it is plain UTF-8.
fn relative(root: &Path, path: &Path) -> Option<String> {
    let rel = path.strip_prefix(root).ok()?;
    let parts: Option<Vec<&str>> = rel.components().map(|c| c.as_os_str().to_str()).collect();
    Some(parts?.join("/"))
}

fn read_manifest(path: &Path) -> Result<Owned> {
    #[derive(serde::Deserialize)]
    struct Manifest {
        format: String,
        files: Vec<String>,
        #[serde(default)]
        digests: BTreeMap<String, String>,
    }
    let refuse = |why: String| {
        Error::invalid(
            "output folder",
            format!(
                "{} is not a manifest this gundamq wrote ({why}); refusing to replace its folder",
                path.display()
            ),
        )
    };
    let meta = std::fs::symlink_metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() || meta.len() > MAX_MANIFEST_BYTES {
        return Err(refuse(format!(
            "not a plain file of at most {MAX_MANIFEST_BYTES} bytes"
        )));
    }
    let text = super::read_text(path)?;
    let manifest: Manifest = serde_json::from_str(&text).map_err(|e| refuse(e.to_string()))?;
    if manifest.format != MANIFEST_FORMAT && manifest.format != MANIFEST_FORMAT_V1 {
        return Err(refuse(format!(
            "format `{}`, expected `{MANIFEST_FORMAT}`",
            manifest.format
        )));
    }
    if let Some(bad) = manifest.files.iter().find(|f| !plain_relative(f.trim_end_matches('/'))) {
        return Err(refuse(format!("entry `{bad}` is not a plain relative path")));
    }
    Ok(Owned::Listed {
        files: manifest.files,
        digests: manifest.digests,
    })
}

/// A manifest lists file names; it never needs more than this.
const MAX_MANIFEST_BYTES: u64 = 16 << 20;

/// `rel` is non-empty and made only of plain names (no `..`, no root).
pub(super) fn plain_relative(rel: &str) -> bool {
    !rel.is_empty() && Path::new(rel).components().all(|c| matches!(c, Component::Normal(_)))
}

/// The SVG names of the scenarios a pre-manifest `results.csv` names.
fn scenario_pictures(dir: &Path) -> Vec<String> {
    let file = dir.join("results.csv");
    // A results.csv larger than any run writes is nobody's to read whole.
    match std::fs::metadata(&file) {
        Ok(m) if m.len() <= MAX_MANIFEST_BYTES * 64 => {}
        _ => return Vec::new(),
    }
    let Ok(text) = std::fs::read_to_string(&file) else {
        return Vec::new();
    };
    let mut names: Vec<String> = text
        .lines()
        .skip(1)
        .filter_map(|line| line.split(',').next())
        .map(|scenario| format!("{}.svg", file_safe(scenario)))
        .collect();
    names.sort();
    names.dedup();
    names
}

/// `target` with symbolic links resolved as far as it exists, the rest
/// appended as written.
fn resolve_partly(target: &Path) -> Result<PathBuf> {
    let absolute = if target.is_absolute() {
        target.to_path_buf()
    } else {
        std::env::current_dir().map_err(|e| Error::io(target, e))?.join(target)
    };
    let mut existing = absolute.as_path();
    let mut rest = Vec::new();
    loop {
        if let Ok(real) = existing.canonicalize() {
            let mut out = real;
            for part in rest.iter().rev() {
                match part {
                    Component::ParentDir => {
                        out.pop();
                    }
                    Component::CurDir => {}
                    other => out.push(other),
                }
            }
            return Ok(out);
        }
        match (existing.parent(), existing.components().next_back()) {
            (Some(parent), Some(last)) => {
                rest.push(last);
                existing = parent;
            }
            _ => return Ok(absolute),
        }
    }
}
