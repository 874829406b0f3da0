//! A set of output files that replaces the previous set in one step.
//!
//! Each file of a run (`results.csv`, `results.json`, the SVGs, a shard's
//! manifest…) goes into a staging folder beside the target folder. Commit
//! swaps the two folders with one `renameat2(RENAME_EXCHANGE)` on Linux,
//! then deletes the old set. A reader therefore sees the previous run's
//! set or this run's, never a mix. An interrupt before the swap leaves
//! the previous set as it was, and files of the previous run that this run
//! does not write (an SVG of a scenario no longer run) are gone after it.
//! Only a folder of gundamq's own is ever replaced ([`super::ownership`]).

use super::ownership::{
    check_apart_from_inputs, check_replaceable, file_digest, plain_relative, MANIFEST, MANIFEST_FORMAT,
};
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Marks a staging folder as this module's, so that only such folders are
/// ever cleared as stale.
const STAGING_MARK: &str = ".gundamq-staging";

/// Files being written for `target`, swapped in whole by [`OutputSet::commit`].
/// Dropped without commit, the staging folder is removed and `target` is
/// untouched.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let out = dir.path().join("results");
/// let mut set = gundamq::io::OutputSet::create(&out, &[]).unwrap();
/// set.write("a.csv", b"x\n").unwrap();
/// assert!(!out.exists()); // nothing is visible before the commit
/// set.commit().unwrap();
/// assert_eq!(std::fs::read(out.join("a.csv")).unwrap(), b"x\n");
/// ```
#[derive(Debug)]
pub struct OutputSet {
    target: PathBuf,
    staging: PathBuf,
    files: Vec<String>,
    digests: BTreeMap<String, String>,
    committed: bool,
}

impl OutputSet {
    /// Starts a set for the folder `target`. It fails before any work when
    /// `target` exists and holds files gundamq did not write, or when it
    /// is, contains or lies inside one of the run's `inputs`.
    pub fn create(target: &Path, inputs: &[PathBuf]) -> Result<OutputSet> {
        check_apart_from_inputs(target, inputs)?;
        let target = resolve(target)?;
        check_replaceable(&target)?;
        let (parent, name) = split(&target)?;
        std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
        remove_stale_staging(&parent, &name);
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(|e| Error::io(&staging, e))?;
        }
        std::fs::create_dir(&staging).map_err(|e| Error::io(&staging, e))?;
        std::fs::write(staging.join(STAGING_MARK), b"").map_err(|e| Error::io(&staging, e))?;
        Ok(OutputSet {
            target,
            staging,
            files: Vec::new(),
            digests: BTreeMap::new(),
            committed: false,
        })
    }

    /// The folder the set replaces.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where `rel` will be once the set is committed (for messages).
    pub fn final_path(&self, rel: &str) -> PathBuf {
        self.target.join(rel)
    }

    /// Writes `rel` (a relative path, `/`-separated, without `..`) into the set.
    pub fn write(&mut self, rel: &str, bytes: &[u8]) -> Result<()> {
        check_relative(rel, &self.target)?;
        if self.files.iter().any(|f| f == rel) {
            return Err(Error::invalid(
                "output file",
                format!("{} would be written twice by one run", self.final_path(rel).display()),
            ));
        }
        let path = self.staging.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(self.final_path(rel), e))?;
        }
        std::fs::write(&path, bytes).map_err(|e| Error::io(self.final_path(rel), e))?;
        self.files.push(rel.to_string());
        self.digests.insert(rel.to_string(), file_digest(bytes));
        Ok(())
    }

    /// A folder `rel` inside the set for a writer that makes its own files
    /// there (a training run); the folder goes in whole.
    pub fn dir(&mut self, rel: &str) -> Result<PathBuf> {
        check_relative(rel, &self.target)?;
        let path = self.staging.join(rel);
        std::fs::create_dir_all(&path).map_err(|e| Error::io(self.final_path(rel), e))?;
        let entry = format!("{rel}/");
        if !self.files.contains(&entry) {
            self.files.push(entry);
        }
        Ok(path)
    }

    /// The files written so far, relative to the target, in write order.
    pub fn files(&self) -> &[String] {
        &self.files
    }

    /// Writes the manifest and swaps the set in for the previous one.
    pub fn commit(mut self) -> Result<()> {
        let manifest = serde_json::json!({ "format": MANIFEST_FORMAT, "files": self.files, "digests": self.digests });
        let manifest_path = self.staging.join(MANIFEST);
        let text = serde_json::to_string_pretty(&manifest).expect("a list of names serializes");
        std::fs::write(&manifest_path, text).map_err(|e| Error::io(self.target.join(MANIFEST), e))?;
        let mark = self.staging.join(STAGING_MARK);
        std::fs::remove_file(&mark).map_err(|e| Error::io(&mark, e))?;
        // The target may have changed while the run worked.
        check_replaceable(&self.target)?;
        if self.target.exists() {
            exchange(&self.staging, &self.target)?;
            // The staging path now holds the previous set; a file that came
            // into it since the check above is kept, the set with it.
            match check_replaceable(&self.staging) {
                Ok(()) => {
                    let _ = std::fs::remove_dir_all(&self.staging);
                }
                Err(e) => eprintln!(
                    "warning: the previous {} was kept at {}: {e}",
                    self.target.display(),
                    self.staging.display()
                ),
            }
        } else {
            std::fs::rename(&self.staging, &self.target).map_err(|e| Error::io(&self.target, e))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

fn check_relative(rel: &str, target: &Path) -> Result<()> {
    if !plain_relative(rel) || rel == MANIFEST || rel == STAGING_MARK {
        return Err(Error::invalid(
            "output file",
            format!("`{rel}` is not a plain relative path inside {}", target.display()),
        ));
    }
    Ok(())
}

/// An existing target through its symbolic links, so the swap replaces the
/// folder and not the link; a new one as given.
fn resolve(target: &Path) -> Result<PathBuf> {
    if target.exists() {
        target.canonicalize().map_err(|e| Error::io(target, e))
    } else {
        Ok(target.to_path_buf())
    }
}

fn split(target: &Path) -> Result<(PathBuf, String)> {
    let name = target
        .file_name()
        .ok_or_else(|| Error::invalid("output folder", format!("{} names no folder", target.display())))?
        .to_string_lossy()
        .into_owned();
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name))
}

/// Removes staging folders for `name` left by processes that no longer run
/// (an interrupted run never reaches its own clean-up).
fn remove_stale_staging(parent: &Path, name: &str) {
    let prefix = format!(".{name}.partial-");
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = file.strip_prefix(&prefix).and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if !process_runs(pid) && entry.path().join(STAGING_MARK).is_file() {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

#[cfg(target_os = "linux")]
fn process_runs(pid: u32) -> bool {
    pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists()
}

#[cfg(not(target_os = "linux"))]
fn process_runs(_pid: u32) -> bool {
    true
}

/// Swaps two folders in one step.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> Result<()> {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    match renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE) {
        Ok(()) => Ok(()),
        // File systems without RENAME_EXCHANGE get the two-rename swap.
        Err(rustix::io::Errno::INVAL | rustix::io::Errno::NOSYS) => exchange_by_renames(a, b),
        Err(e) => Err(Error::io(b, e.into())),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(a: &Path, b: &Path) -> Result<()> {
    exchange_by_renames(a, b)
}

/// `b` moves aside, `a` takes its place, the old `b` ends at `a`. Between
/// the two renames `b` is briefly absent, but never mixed.
fn exchange_by_renames(a: &Path, b: &Path) -> Result<()> {
    let aside = a.with_extension("previous");
    std::fs::rename(b, &aside).map_err(|e| Error::io(b, e))?;
    std::fs::rename(a, b).map_err(|e| Error::io(b, e))?;
    std::fs::rename(&aside, a).map_err(|e| Error::io(a, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_commit_replaces_the_whole_previous_set() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let mut first = OutputSet::create(&out, &[]).unwrap();
        first.write("results.csv", b"old").unwrap();
        first.write("old-scenario.svg", b"<svg/>").unwrap();
        first.write("figures/a.png", b"png").unwrap();
        first.commit().unwrap();
        let mut second = OutputSet::create(&out, &[]).unwrap();
        second.write("results.csv", b"new").unwrap();
        // Until the commit, readers see the first set whole.
        assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), b"old");
        second.commit().unwrap();
        assert_eq!(listing(&out), vec![MANIFEST, "results.csv"]);
        assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), b"new");
        // No staging folder or previous set is left beside it.
        assert_eq!(listing(dir.path()), vec!["out"]);
    }

    #[test]
    fn a_set_dropped_before_commit_leaves_the_target_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let mut first = OutputSet::create(&out, &[]).unwrap();
        first.write("results.csv", b"old").unwrap();
        first.commit().unwrap();
        {
            let mut failed = OutputSet::create(&out, &[]).unwrap();
            failed.write("results.csv", b"half").unwrap();
        }
        assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), b"old");
        assert_eq!(listing(dir.path()), vec!["out"]);
    }

    #[test]
    fn a_folder_with_foreign_files_is_refused_before_any_work() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("mine");
        std::fs::create_dir(&out).unwrap();
        std::fs::write(out.join("thesis.tex"), "do not lose me").unwrap();
        let err = OutputSet::create(&out, &[]).unwrap_err().to_string();
        assert!(err.contains("thesis.tex") && err.contains("did not write"), "{err}");
        let file = dir.path().join("a-file");
        std::fs::write(&file, "x").unwrap();
        let err = OutputSet::create(&file, &[]).unwrap_err().to_string();
        assert!(err.contains("not a folder"), "{err}");
    }

    #[test]
    fn a_folder_of_an_older_gundamq_is_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("report");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("table1.md"), "old").unwrap();
        std::fs::write(out.join("results.csv"), "scenario,algo\ndynamic:0.25,bfs\n").unwrap();
        std::fs::write(out.join("dynamic_0_25.svg"), "old").unwrap();
        let mut set = OutputSet::create(&out, &[]).unwrap();
        set.write("table1.md", b"new").unwrap();
        set.commit().unwrap();
        assert_eq!(listing(&out), vec![MANIFEST, "table1.md"]);
    }

    #[test]
    fn stale_staging_of_a_dead_process_is_cleared_and_bad_names_refused() {
        let dir = tempfile::tempdir().unwrap();
        // No process has pid u32::MAX - 1 (Linux caps pids at 2^22).
        let stale = dir.path().join(format!(".out.partial-{}", u32::MAX - 1));
        std::fs::create_dir(&stale).unwrap();
        std::fs::write(stale.join(STAGING_MARK), "").unwrap();
        // A look-alike without the mark is someone else's.
        let lookalike = dir.path().join(format!(".out.partial-{}", u32::MAX - 2));
        std::fs::create_dir(&lookalike).unwrap();
        let mut set = OutputSet::create(&dir.path().join("out"), &[]).unwrap();
        if cfg!(target_os = "linux") {
            assert!(!stale.exists());
        }
        assert!(lookalike.exists());
        for bad in ["", "../x.csv", "/etc/x.csv", "a/../../b", MANIFEST, STAGING_MARK] {
            assert!(set.write(bad, b"x").is_err(), "{bad}");
        }
        set.write("a.csv", b"1").unwrap();
        assert!(set.write("a.csv", b"2").unwrap_err().to_string().contains("twice"));
    }
}
