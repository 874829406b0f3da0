//! Hardening II: nothing of the user's is ever deleted. Each case of the
//! second hostile-input probe gets its own test: a user's file in an
//! output folder (with and without a manifest, in subfolders too), an
//! output folder that is, contains or lies inside an input (a shard
//! folder, through a symbolic link too), and a property test over random
//! trees of user files.

use gundamq::io::{OutputSet, MANIFEST};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn gundamq(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gundamq")).args(args).output().unwrap()
}

fn ok(args: &[&str]) {
    let o = gundamq(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

fn fails_with(args: &[&str], needle: &str) -> String {
    let o = gundamq(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    // 1: refused; 2: refused by the argument parser; never a panic (101) or abort.
    assert!(
        matches!(o.status.code(), Some(1 | 2)),
        "{args:?} should fail cleanly: {err}"
    );
    assert!(err.contains(needle), "{args:?}: `{needle}` not in: {err}");
    err
}

fn quick_compare(out: &Path) -> Vec<String> {
    [
        "compare", "empty", "--algos", "bfs", "--modes", "grid", "--seeds", "1", "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

fn run(args: &[String]) -> Output {
    gundamq(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// Every file under `dir` with its bytes, relative paths sorted.
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                files.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    files.sort();
    files
}

#[test]
fn a_users_file_in_an_output_folder_is_never_deleted() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let args = quick_compare(&out);
    assert!(run(&args).status.success());
    // Files with the extensions gundamq writes, at the top and in a subfolder,
    // in a folder gundamq's manifest marks as its own.
    for user in ["notes.txt", "results-by-hand.csv", "my/plot.svg", "my/deep/data.json"] {
        let file = out.join(user);
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(&file, "the user's").unwrap();
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{user}: {err}");
        assert!(
            err.contains("did not write") && err.contains("manifest does not list"),
            "{err}"
        );
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "the user's");
        std::fs::remove_file(&file).unwrap();
        let _ = std::fs::remove_dir_all(out.join("my"));
    }
    assert!(run(&args).status.success(), "the cleaned folder is ours again");
    // A folder without a manifest: a name gundamq writes is not enough when
    // another file sits beside it, and an extension alone is never enough.
    let plain = dir.path().join("plain");
    std::fs::create_dir(&plain).unwrap();
    std::fs::write(plain.join("results.csv"), "mine").unwrap();
    std::fs::write(plain.join("notes.txt"), "mine").unwrap();
    let args = quick_compare(&plain);
    let before = tree(&plain);
    let err = String::from_utf8_lossy(&run(&args).stderr).into_owned();
    assert!(
        err.contains("notes.txt") && err.contains("no gundamq manifest"),
        "{err}"
    );
    assert_eq!(tree(&plain), before);
    // `eval --out` is refused the same way, and so is a symbolic link in the folder.
    std::os::unix::fs::symlink("/etc/hostname", plain.join("link.json")).ok();
    let before = tree(&plain);
    let err = String::from_utf8_lossy(&gundamq(&["eval", "--seeds", "1", "--out", plain.to_str().unwrap()]).stderr)
        .into_owned();
    assert!(err.contains("did not write"), "{err}");
    assert_eq!(tree(&plain), before);
}

#[test]
fn a_merge_never_consumes_its_own_shards() {
    let dir = tempfile::tempdir().unwrap();
    let parent = dir.path().join("runs");
    let shards: Vec<PathBuf> = (0..2).map(|k| parent.join(format!("sh{k}"))).collect();
    for (k, sh) in shards.iter().enumerate() {
        let mut args = quick_compare(sh);
        args.extend(["--shard".into(), format!("{k}/2")]);
        assert!(run(&args).status.success());
    }
    let before: Vec<_> = shards.iter().map(|s| tree(s)).collect();
    let s0 = shards[0].to_str().unwrap();
    let s1 = shards[1].to_str().unwrap();
    let link = dir.path().join("link-to-sh0");
    std::os::unix::fs::symlink(&shards[0], &link).unwrap();
    for (out, relation) in [
        (parent.clone(), "contains the input"),
        (shards[0].clone(), "is the input"),
        (link.clone(), "is the input"),
        (shards[1].join("merged"), "lies inside the input"),
        (parent.join("./sh1/../sh0"), "is the input"),
    ] {
        fails_with(&["merge", s0, s1, "--out", out.to_str().unwrap()], relation);
    }
    let after: Vec<_> = shards.iter().map(|s| tree(s)).collect();
    assert!(before == after, "a refused merge changed a shard");
    // Beside them it works.
    ok(&["merge", s0, s1, "--out", dir.path().join("merged").to_str().unwrap()]);
}

#[test]
fn an_output_folder_may_not_hold_a_runs_world_or_model() {
    let dir = tempfile::tempdir().unwrap();
    let worlds = dir.path().join("worlds");
    std::fs::create_dir(&worlds).unwrap();
    let world = worlds.join("mine.toml");
    std::fs::copy(Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/empty.toml"), &world).unwrap();
    let text = std::fs::read_to_string(&world).unwrap();
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    std::fs::write(&world, text.replace("../robots", robots.to_str().unwrap())).unwrap();
    let w = world.to_str().unwrap();
    fails_with(
        &[
            "compare",
            w,
            "--algos",
            "bfs",
            "--seeds",
            "1",
            "--out",
            worlds.to_str().unwrap(),
        ],
        "contains the input",
    );
    assert!(world.exists());
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/gundamq-default.bpk");
    fails_with(
        &[
            "eval",
            "--seeds",
            "1",
            "--model",
            model.to_str().unwrap(),
            "--out",
            model.parent().unwrap().to_str().unwrap(),
        ],
        "contains the input",
    );
}

/// A user's file tree: relative paths and contents.
fn user_tree() -> impl Strategy<Value = Vec<(String, Vec<u8>)>> {
    let name = prop::sample::select(vec![
        "notes.txt",
        "results.csv",
        "summary.md",
        "a.svg",
        "b.png",
        "x.json",
        "thesis.tex",
        ".hidden",
        MANIFEST,
        "table1.md",
    ]);
    let dir = prop::sample::select(vec!["", "sub/", "figures/", "sub/deep/", "models/"]);
    prop::collection::vec(((dir, name), prop::collection::vec(any::<u8>(), 0..16)), 1..6).prop_map(|files| {
        files
            .into_iter()
            .map(|((d, n), bytes)| (format!("{d}{n}"), bytes))
            .collect()
    })
}

fn write_set(out: &Path, names: &[&str]) -> gundamq::Result<()> {
    let mut set = OutputSet::create(out, &[])?;
    for n in names {
        set.write(n, b"ours")?;
    }
    set.commit()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// For random trees of user files under an output folder, fresh or
    /// holding an earlier set, every user file is still there, byte for
    /// byte, after a run that writes the set (committed or refused).
    #[test]
    fn every_user_file_survives_any_run(files in user_tree(), earlier in any::<bool>()) {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let names = ["results.csv", "summary.md", "sub/a.svg"];
        if earlier {
            write_set(&out, &names).unwrap();
        }
        let mut user = Vec::new();
        for (rel, bytes) in &files {
            let path = out.join(rel);
            if path.is_dir() || path.parent().is_some_and(|p| p.is_file()) {
                continue;
            }
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, bytes).unwrap();
            user.retain(|(r, _): &(String, Vec<u8>)| r != rel);
            user.push((rel.clone(), bytes.clone()));
        }
        let _ = write_set(&out, &names);
        for (rel, bytes) in &user {
            let now = std::fs::read(out.join(rel)).ok();
            // The one exception: an old-style file under a name gundamq writes,
            // alone in a folder without a manifest, is adopted and replaced.
            let adopted = !earlier && user.iter().all(|(r, _)| gundamq::io::ADOPTABLE_NAMES.contains(&r.as_str()));
            if !adopted {
                prop_assert_eq!(now.as_ref(), Some(bytes), "{} lost", rel);
            }
        }
        // Nothing is left beside the folder.
        let beside: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        prop_assert_eq!(beside.len(), 1, "{:?}", beside);
    }
}

/// A copy of a shipped world in `dir` with its robot path made absolute.
fn world_copy(dir: &Path, name: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("worlds").join(format!("{name}.toml"))).unwrap();
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text.replace("../robots", root.join("robots").to_str().unwrap())).unwrap();
    file
}

fn shard_run(world: &Path, out: &Path, shard: &str) {
    ok(&[
        "compare",
        world.to_str().unwrap(),
        "--algos",
        "bfs,astar",
        "--modes",
        "grid",
        "--seeds",
        "2",
        "--shard",
        shard,
        "--out",
        out.to_str().unwrap(),
    ]);
}

#[test]
fn merges_refuse_shards_of_other_inputs_and_tampered_records() {
    let dir = tempfile::tempdir().unwrap();
    let world = world_copy(dir.path(), "simple");
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    shard_run(&world, &a, "0/2");
    // The goal moves between the two shards.
    let text = std::fs::read_to_string(&world).unwrap();
    let goal_line = text.lines().find(|l| l.starts_with("position")).unwrap().to_string();
    std::fs::write(&world, text.replace(&goal_line, "position = [17.0, 17.0]")).unwrap();
    shard_run(&world, &b, "1/2");
    let out = dir.path().join("merged");
    let (sa, sb, so) = (a.to_str().unwrap(), b.to_str().unwrap(), out.to_str().unwrap());
    let err = fails_with(&["merge", sa, sb, "--out", so], "not shards of the same run");
    assert!(err.contains("simple.toml"), "names the world: {err}");
    // Both shards of the edited world, then the world edited again: refused too.
    shard_run(&world, &a, "0/2");
    ok(&["merge", sa, sb, "--out", so]);
    std::fs::write(&world, &text).unwrap();
    fails_with(&["merge", sa, sb, "--out", so], "changed since");
    std::fs::write(&world, text.replace(&goal_line, "position = [17.0, 17.0]")).unwrap();
    // A record whose scenario and seed were edited.
    let episodes = b.join("episodes.json");
    let original = std::fs::read_to_string(&episodes).unwrap();
    let mut records: serde_json::Value = serde_json::from_str(&original).unwrap();
    records[0]["seed"] = serde_json::json!(7);
    records[0]["scenario"] = serde_json::json!("elsewhere");
    std::fs::write(&episodes, records.to_string()).unwrap();
    fails_with(&["merge", sa, sb, "--out", so], "record 0 is elsewhere");
    std::fs::write(&episodes, &original).unwrap();
    // Counts that used to panic or overflow: refused, naming the field.
    let manifest_file = b.join("shard.json");
    let manifest = std::fs::read_to_string(&manifest_file).unwrap();
    for (shard, needle) in [
        (r#"{"index": 0, "count": 0}"#, "field `shard`: N must be in 1..="),
        (r#"{"index": 5, "count": 18446744073709551615}"#, "N must be in 1..="),
        (r#"{"index": 9, "count": 2}"#, "K must be in 0..N"),
    ] {
        let mut v: serde_json::Value = serde_json::from_str(&manifest).unwrap();
        v["shard"] = serde_json::from_str(shard).unwrap();
        std::fs::write(&manifest_file, v.to_string()).unwrap();
        fails_with(&["merge", sa, sb, "--out", so], needle);
    }
    // A seed count past every bound, in both shards alike.
    for (file, text) in [(a.join("shard.json"), None), (manifest_file.clone(), Some(&manifest))] {
        let text = text.cloned().unwrap_or_else(|| std::fs::read_to_string(&file).unwrap());
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["args"]["seeds"] = serde_json::json!(u64::MAX);
        std::fs::write(&file, v.to_string()).unwrap();
    }
    fails_with(&["merge", sa, sb, "--out", so], "seeds");
    fails_with(
        &["compare", "empty", "--shard", "5/18446744073709551615"],
        "N must be in 1..=1000000",
    );
}

/// Runs `args`, killing it after `limit`: the inputs of this test must be
/// refused or run at once, never hang.
fn within(limit: std::time::Duration, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().unwrap();
            panic!("{args:?} still ran after {limit:?}");
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn no_input_hangs_or_blows_up() {
    // Generous for a loaded CI machine: each case answers at once.
    let limit = std::time::Duration::from_secs(5);
    let dir = tempfile::tempdir().unwrap();
    let o = within(
        limit,
        &[
            "compare",
            "empty",
            "--algos",
            "bfs",
            "--modes",
            "grid",
            "--seeds",
            "1",
            "--jobs",
            "100000",
            "--out",
            dir.path().join("jobs").to_str().unwrap(),
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && err.contains("--jobs 100000: capped at"), "{err}");
    // A YAML alias bomb in the controller parameters.
    let bomb = dir.path().join("bomb.yaml");
    let mut text = String::from("a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1]\n");
    for k in 1..9 {
        let refs = vec![format!("*a{}", k - 1); 9].join(", ");
        text += &format!("a{k}: &a{k} [{refs}]\n");
    }
    text += "wheel_separation: 0.3\n";
    std::fs::write(&bomb, text).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = root.join("robots/kobuki.urdf");
    let o = within(
        limit,
        &[
            "robot",
            urdf.to_str().unwrap(),
            "--controller-params",
            bomb.to_str().unwrap(),
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("bomb.yaml") && err.contains("aliases expand"),
        "{err}"
    );
    // Scripts too slow to move, or turning more often than a physics step.
    let world = world_copy(dir.path(), "crossing");
    let text = std::fs::read_to_string(&world).unwrap();
    let base = text.split("[[moving]]").next().unwrap().to_string();
    for (script, needle) in [
        (
            "{ kind = \"waypoints\", points = [[2.0, 3.0], [18.0, 3.0]], speed = 1e-12, mode = \"loop\" }",
            "moving[0].script.speed: 1e-12 is less than 0.001",
        ),
        (
            "{ kind = \"random-walk\", start = [5.0, 3.0], speed = 0.5, turn_every = 1e-9 }",
            "moving[0].script.turn_every: 1e-9 is less than 0.01",
        ),
    ] {
        let file = dir.path().join("slow.toml");
        std::fs::write(
            &file,
            format!("{base}[[moving]]\nshape = {{ kind = \"circle\", radius = 0.3 }}\nscript = {script}\n"),
        )
        .unwrap();
        let o = within(
            limit,
            &["run", file.to_str().unwrap(), "--phases", "seeded", "--seed", "3"],
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(needle), "{needle}: {err}");
    }
    // The slowest speed allowed, with a cycle of hours: the seeded phase is
    // computed in closed form, so the episode starts at once.
    let file = dir.path().join("slowest.toml");
    std::fs::write(
        &file,
        format!("{base}[[moving]]\nshape = {{ kind = \"circle\", radius = 0.3 }}\nscript = {{ kind = \"waypoints\", points = [[2.0, 3.0], [18.0, 3.0]], speed = 0.001, mode = \"loop\" }}\n"),
    )
    .unwrap();
    let o = within(
        limit,
        &["run", file.to_str().unwrap(), "--phases", "seeded", "--seed", "3"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn nan_settings_are_refused_where_they_enter() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (flag, value) in [
        ("--collision", "nan"),
        ("--collision", "inf"),
        ("--gamma", "nan"),
        ("--lr", "nan"),
    ] {
        let err = fails_with(&["train", "--steps", "10", "--out", out, flag, value], flag);
        assert!(!err.contains("panicked"), "{err}");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "nothing written");
}

#[test]
fn a_controller_file_names_its_bad_field() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = dir.path().join("ctl.yaml");
    std::fs::write(&yaml, "wheel_separation_multiplier: 0\n").unwrap();
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/kobuki.urdf");
    fails_with(
        &[
            "robot",
            urdf.to_str().unwrap(),
            "--controller-params",
            yaml.to_str().unwrap(),
        ],
        "ctl.yaml:1: wheel_separation_multiplier: must be a finite number > 0, got 0",
    );
}
