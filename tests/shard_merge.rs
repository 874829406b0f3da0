//! Sharded runs merged: the deterministic outputs of `compare --shard K/N`
//! for every K, merged, are byte-identical to one unsharded run (N = 1, 3
//! and 7), and shard sets that are not one whole run are refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SUITE: [&str; 10] = [
    "compare",
    "simple",
    "dynamic:0.15",
    "--algos",
    "astar,dstar-lite,rrt,gundamq",
    "--modes",
    "grid,continuous",
    "--seeds",
    "2",
    "--json",
];

fn gundamq(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gundamq")).args(args).output().unwrap()
}

fn ok(args: &[&str]) {
    let o = gundamq(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

fn compare(out: &Path, shard: Option<String>) {
    let mut args: Vec<String> = SUITE.iter().map(|s| s.to_string()).collect();
    args.extend(["--out".into(), out.display().to_string()]);
    if let Some(s) = shard {
        args.extend(["--shard".into(), s]);
    }
    ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
}

fn shards(dir: &Path, n: usize) -> Vec<PathBuf> {
    (0..n)
        .map(|k| {
            let d = dir.join(format!("n{n}-k{k}"));
            compare(&d, Some(format!("{k}/{n}")));
            d
        })
        .collect()
}

fn merge(dirs: &[PathBuf], out: &Path) -> Output {
    let mut args = vec!["merge".to_string()];
    args.extend(dirs.iter().map(|d| d.display().to_string()));
    args.extend(["--out".into(), out.display().to_string()]);
    gundamq(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

const DETERMINISTIC: [&str; 5] = [
    "results.csv",
    "results.json",
    "summary.md",
    "simple.svg",
    "dynamic-15_.svg",
];

#[test]
fn merged_shards_are_byte_identical_to_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    compare(&whole, None);
    for n in [1, 3, 7] {
        let parts = shards(dir.path(), n);
        let merged = dir.path().join(format!("merged-{n}"));
        let o = merge(&parts, &merged);
        assert!(o.status.success(), "N = {n}: {}", String::from_utf8_lossy(&o.stderr));
        for f in DETERMINISTIC {
            let (a, b) = (
                std::fs::read(whole.join(f)).unwrap(),
                std::fs::read(merged.join(f)).unwrap(),
            );
            assert!(a == b, "N = {n}: {f} differs from the unsharded run");
        }
        // Timings: one row per episode, like the unsharded run's.
        let rows = |p: &Path| std::fs::read_to_string(p.join("timings.csv")).unwrap().lines().count();
        assert_eq!(rows(&merged), rows(&whole));
    }
}

#[test]
fn bad_shard_sets_are_refused_naming_the_folders() {
    let dir = tempfile::tempdir().unwrap();
    let parts = shards(dir.path(), 3);
    let out = dir.path().join("out");
    let err = |o: Output| {
        assert!(!o.status.success());
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let e = err(merge(&[parts[0].clone(), parts[2].clone()], &out));
    assert!(e.contains("shard 1/3 is missing"), "{e}");
    let e = err(merge(
        &[parts[0].clone(), parts[1].clone(), parts[1].clone(), parts[2].clone()],
        &out,
    ));
    assert!(e.contains("shard 1/3 is given twice"), "{e}");
    // A shard of another run (one more seed) is foreign.
    let foreign = dir.path().join("foreign");
    let mut args: Vec<String> = SUITE.iter().map(|s| s.to_string()).collect();
    args[8] = "3".into();
    args.extend([
        "--shard".into(),
        "1/3".into(),
        "--out".into(),
        foreign.display().to_string(),
    ]);
    ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let e = err(merge(&[parts[0].clone(), foreign.clone(), parts[2].clone()], &out));
    assert!(e.contains("not shards of the same run") && e.contains("foreign"), "{e}");
    // A shard whose episode list was tampered with: one episode held twice.
    let tampered = dir.path().join("tampered");
    std::fs::create_dir_all(&tampered).unwrap();
    let manifest = std::fs::read_to_string(parts[2].join("shard.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&manifest).unwrap();
    let first_of_k0: serde_json::Value =
        serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(parts[0].join("shard.json")).unwrap())
            .unwrap()["episodes"][0]
            .clone();
    v["episodes"][0] = first_of_k0;
    std::fs::write(tampered.join("shard.json"), v.to_string()).unwrap();
    std::fs::copy(parts[2].join("episodes.json"), tampered.join("episodes.json")).unwrap();
    let e = err(merge(&[parts[0].clone(), parts[1].clone(), tampered.clone()], &out));
    // Its records no longer match the list: refused for that first.
    assert!(e.contains("but shard.json lists episode"), "{e}");
    // The records edited to match: the episode is now held twice.
    let records = std::fs::read_to_string(parts[0].join("episodes.json")).unwrap();
    let first_record = serde_json::from_str::<serde_json::Value>(&records).unwrap()[0].clone();
    let mut mine: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(parts[2].join("episodes.json")).unwrap()).unwrap();
    mine[0] = first_record;
    std::fs::write(tampered.join("episodes.json"), mine.to_string()).unwrap();
    let e = err(merge(&[parts[0].clone(), parts[1].clone(), tampered], &out));
    assert!(e.contains("is in both") || e.contains("is in no shard"), "{e}");
    // Not a shard folder at all.
    let e = err(merge(&[dir.path().to_path_buf()], &out));
    assert!(e.contains("shard.json"), "{e}");
    // A bad K/N.
    let e = err(gundamq(&["compare", "simple", "--shard", "3/3"]));
    assert!(e.contains("K must be in 0..N"), "{e}");
}

#[test]
fn seeded_phase_shards_merge_into_the_seeded_run() {
    let dir = tempfile::tempdir().unwrap();
    let run = |out: &Path, shard: Option<&str>| {
        let out = out.display().to_string();
        let mut args = vec![
            "compare",
            "crossing",
            "--algos",
            "astar,rrt",
            "--seeds",
            "3",
            "--phases",
            "seeded",
        ];
        args.extend(["--out", &out]);
        if let Some(k) = shard {
            args.extend(["--shard", k]);
        }
        ok(&args);
    };
    let whole = dir.path().join("whole");
    run(&whole, None);
    let parts: Vec<PathBuf> = (0..2)
        .map(|k| {
            let d = dir.path().join(format!("k{k}"));
            run(&d, Some(&format!("{k}/2")));
            d
        })
        .collect();
    let merged = dir.path().join("merged");
    let o = merge(&parts, &merged);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["results.csv", "results.json", "summary.md", "crossing.svg"] {
        assert!(
            std::fs::read(whole.join(f)).unwrap() == std::fs::read(merged.join(f)).unwrap(),
            "{f} differs from the unsharded seeded run"
        );
    }
    let summary = std::fs::read_to_string(merged.join("summary.md")).unwrap();
    assert!(summary.contains("`--phases seeded`"), "{summary}");
}

#[test]
fn eval_shards_merge_into_the_unsharded_evaluation() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "eval",
        "--map",
        "random",
        "--seeds",
        "0..4",
        "--mode",
        "grid,continuous",
    ];
    let whole = dir.path().join("whole");
    let mut args: Vec<&str> = base.to_vec();
    let w = whole.display().to_string();
    args.extend(["--out", &w]);
    ok(&args);
    let parts: Vec<PathBuf> = (0..2)
        .map(|k| {
            let d = dir.path().join(format!("k{k}"));
            let (ds, ks) = (d.display().to_string(), format!("{k}/2"));
            let mut a: Vec<&str> = base.to_vec();
            a.extend(["--out", &ds, "--shard", &ks]);
            ok(&a);
            d
        })
        .collect();
    let merged = dir.path().join("merged");
    let o = merge(&parts, &merged);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["results.csv", "results.json", "summary.md"] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(merged.join(f)).unwrap(),
            "{f}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("eval.json")).unwrap()).unwrap();
    assert_eq!(summary["episodes"], 8);
}
