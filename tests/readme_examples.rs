//! The `gundamq …` command lines of the README and of the user guide
//! (`docs/`, but for its two logs) run as written, in a scratch folder
//! beside the shipped worlds, robots, models and tutorial files, with this
//! build's binary first on the PATH: a renamed flag or a moved world fails
//! here, not in a newcomer's terminal. (`cargo …`, `git …` and `pip …`
//! lines are the build itself and are not rerun; the Python blocks run in
//! `python/tests/test_readme.py`.) A block after the comment
//! `<!-- not run by the tests: … -->` is skipped (hours of training), and
//! a `toml` block after `<!-- file: PATH -->` must be that shipped file.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The comment that keeps the next block out of the tests.
const NOT_RUN: &str = "<!-- not run by the tests";

/// Every command line of a page's `sh` blocks that calls `gundamq`,
/// without its trailing comment.
fn gundamq_lines(markdown: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let (mut in_sh, mut skip_next) = (false, false);
    for line in markdown.lines() {
        match (in_sh, line.trim_start()) {
            (false, l) if l.starts_with(NOT_RUN) => skip_next = true,
            (false, l) if l.starts_with("```sh") => {
                in_sh = !skip_next;
                skip_next = false;
            }
            (false, l) if l.starts_with("```") => skip_next = false,
            (true, l) if l.starts_with("```") => in_sh = false,
            (true, l) if l.starts_with("gundamq ") => {
                let command = l.split("  #").next().unwrap_or(l).trim_end();
                lines.push(command.to_string());
            }
            _ => {}
        }
    }
    lines
}

/// The guide's pages with examples to run: every page under `docs/` but
/// the design and model logs (history, whose commands were true then) and
/// the generated CLI reference.
fn guide_pages() -> Vec<PathBuf> {
    let mut pages = Vec::new();
    for dir in [repo().join("docs"), repo().join("docs/tutorials")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let skipped = ["design-log.md", "model-log.md", "cli.md"].contains(&name.as_str());
            if path.extension().is_some_and(|e| e == "md") && !skipped {
                pages.push(path);
            }
        }
    }
    pages.sort();
    pages
}

fn scratch() -> PathBuf {
    // One folder per call: the tests run side by side and each removes its own.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("gundamq-readme-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    for shipped in ["worlds", "robots", "models", "tutorial", "python"] {
        let link = d.join(shipped);
        if !link.exists() {
            std::os::unix::fs::symlink(repo().join(shipped), link).unwrap();
        }
    }
    d
}

/// Runs each line in a fresh scratch folder's view of the repository, and
/// checks that what it says it writes is there.
fn run_all(source: &str, lines: &[String]) {
    let bin = Path::new(env!("CARGO_BIN_EXE_gundamq")).parent().unwrap();
    let path = std::env::join_paths(
        std::iter::once(bin.to_path_buf()).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())),
    )
    .unwrap();
    let dir = scratch();
    for line in lines {
        let out = Command::new("bash")
            .arg("-c")
            .arg(line)
            .current_dir(&dir)
            .env("PATH", &path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{source}: `{line}` failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let words: Vec<&str> = line.split_whitespace().collect();
        for pair in words
            .windows(2)
            .filter(|w| ["--out", "--html", "--gif", "--mcap", "--svg"].contains(&w[0]))
        {
            assert!(dir.join(pair[1]).exists(), "{source}: `{line}` wrote no {}", pair[1]);
        }
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn the_readme_command_lines_run_as_written() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let lines = gundamq_lines(&readme);
    assert!(lines.len() >= 2, "the README shows gundamq commands: {lines:?}");
    run_all("README.md", &lines);
}

/// The guide's lines, but for those the README test already runs.
#[test]
fn the_guides_command_lines_run_as_written() {
    let readme = gundamq_lines(&std::fs::read_to_string(repo().join("README.md")).unwrap());
    if std::env::var_os("GUNDAMQ_XACRODOC").is_none() && Command::new("xacrodoc").arg("--help").output().is_err() {
        eprintln!("xacrodoc is not installed: the guide's xacro lines will fail (`pip install xacrodoc`, or set GUNDAMQ_XACRODOC)");
    }
    let mut total = 0;
    for page in guide_pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let lines: Vec<String> = gundamq_lines(&text)
            .into_iter()
            .filter(|l| !readme.contains(l))
            .collect();
        total += lines.len();
        run_all(&page.strip_prefix(repo()).unwrap().display().to_string(), &lines);
    }
    assert!(total >= 20, "the guide shows gundamq commands ({total} found)");
}

/// Every fenced `lang` block right after a `<!-- KIND: LABEL -->` comment
/// on a guide page: `(page, label, block)`.
fn marked_blocks(kind: &str, lang: &str) -> Vec<(PathBuf, String, String)> {
    let (open, fence) = (format!("<!-- {kind}: "), format!("```{lang}\n"));
    let mut found = Vec::new();
    for page in guide_pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let mut rest = text.as_str();
        while let Some(at) = rest.find(&open) {
            let after = &rest[at + open.len()..];
            let label = after.split(" -->").next().unwrap().trim().to_string();
            let body = after.split_once(fence.as_str()).unwrap().1;
            let (block, tail) = body.split_once("```").unwrap();
            found.push((page.clone(), label, block.to_string()));
            rest = tail;
        }
    }
    found
}

/// A `text` block marked `<!-- output of: COMMAND -->` is what the command
/// prints (the guide shows output only where it is deterministic).
#[test]
fn the_guides_outputs_are_what_the_commands_print() {
    let shown = marked_blocks("output of", "text");
    assert!(!shown.is_empty(), "the guide shows a command's output");
    let bin = Path::new(env!("CARGO_BIN_EXE_gundamq"));
    for (page, command, block) in shown {
        let dir = scratch();
        let args: Vec<&str> = command.split_whitespace().skip(1).collect();
        let out = Command::new(bin).args(&args).current_dir(&dir).output().unwrap();
        std::fs::remove_dir_all(dir).ok();
        assert!(out.status.success(), "{}: `{command}` failed", page.display());
        assert_eq!(
            String::from_utf8_lossy(&out.stdout),
            block,
            "{}: `{command}` prints other than the page shows",
            page.display()
        );
    }
}

/// A `toml` block marked `<!-- file: PATH -->` is that file, byte for byte.
#[test]
fn the_guides_file_blocks_are_the_shipped_files() {
    let shown = marked_blocks("file", "toml");
    assert!(
        shown.len() >= 2,
        "the tutorial shows its world files ({} found)",
        shown.len()
    );
    for (page, name, block) in shown {
        let shipped = std::fs::read_to_string(repo().join(&name)).unwrap();
        assert_eq!(
            block,
            shipped,
            "{}: the block marked {name} differs from the file",
            page.display()
        );
    }
}
