//! The README's `gundamq …` command lines run as written, in a scratch
//! folder beside the shipped worlds and robots, with this build's binary
//! first on the PATH: a renamed flag or a moved world fails here, not in
//! a newcomer's terminal. (`cargo …`, `git …` and `pip …` lines are the
//! build itself and are not rerun; the Python block runs in
//! `python/tests/test_readme.py`.)

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every command line of the README's `sh` blocks that calls `gundamq`,
/// without its trailing comment.
fn gundamq_lines(markdown: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut in_sh = false;
    for line in markdown.lines() {
        match (in_sh, line.trim_start()) {
            (false, l) if l.starts_with("```sh") => in_sh = true,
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

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("gundamq-readme-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    for shipped in ["worlds", "robots", "models"] {
        let link = d.join(shipped);
        if !link.exists() {
            std::os::unix::fs::symlink(repo().join(shipped), link).unwrap();
        }
    }
    d
}

#[test]
fn the_readme_command_lines_run_as_written() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let lines = gundamq_lines(&readme);
    assert!(lines.len() >= 2, "the README shows gundamq commands: {lines:?}");
    let bin = Path::new(env!("CARGO_BIN_EXE_gundamq")).parent().unwrap();
    let path = std::env::join_paths(
        std::iter::once(bin.to_path_buf()).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())),
    )
    .unwrap();
    let dir = scratch();
    for line in &lines {
        let out = Command::new("bash")
            .arg("-c")
            .arg(line)
            .current_dir(&dir)
            .env("PATH", &path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "README: `{line}` failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        // What it says it writes is there.
        let words: Vec<&str> = line.split_whitespace().collect();
        for pair in words
            .windows(2)
            .filter(|w| ["--out", "--html", "--gif", "--mcap"].contains(&w[0]))
        {
            assert!(dir.join(pair[1]).exists(), "README: `{line}` wrote no {}", pair[1]);
        }
    }
    std::fs::remove_dir_all(dir).ok();
}
