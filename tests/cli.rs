//! The real `gundamq` binary: outputs, exit codes and error messages.

mod common;

use std::process::{Command, Output};

fn gundamq(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn fails_with(args: &[&str], needle: &str) {
    let o = gundamq(args);
    assert!(!o.status.success(), "{args:?} should fail");
    assert!(
        stderr(&o).contains(needle),
        "{args:?}: stderr `{}` lacks `{needle}`",
        stderr(&o)
    );
}

#[test]
fn plan_json_on_every_generated_map_and_algorithm() {
    for map in ["maze", "simple", "complex", "spiral", "random"] {
        for algo in [
            "bfs",
            "dijkstra",
            "astar",
            "adaptive-astar",
            "dstar-lite",
            "rrt",
            "rrt-star",
        ] {
            let o = gundamq(&["plan", "--map", map, "--algo", algo, "--json"]);
            assert!(o.status.success(), "{map} {algo}: {}", stderr(&o));
            let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("one JSON object");
            let m = &v["metrics"];
            let ratio = m["ratio_to_optimal"].as_f64().unwrap();
            if ["dijkstra", "astar", "adaptive-astar", "dstar-lite"].contains(&algo) {
                assert!((ratio - 1.0).abs() < 1e-12, "{map} {algo}: ratio {ratio}");
            }
            // 8-connected optimum in the paper's 20–30 cell range (±).
            let optimal = m["optimal"].as_f64().unwrap();
            assert!((18.0..=36.0).contains(&optimal), "{map}: optimal {optimal}");
            assert_eq!(v["path"][0], v["start"]);
        }
    }
}

#[test]
fn plan_text_draws_the_map_and_svg_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("p.svg");
    let o = gundamq(&[
        "plan",
        "--map",
        "maze",
        "--seed",
        "2",
        "--algo",
        "astar",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("ratio 1.000") && text.contains('S') && text.contains('G') && text.contains('*'),
        "{text}"
    );
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.starts_with("<svg") && picture.contains("<polyline"));
}

#[test]
fn plan_on_a_file_with_explicit_endpoints() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("m.map");
    std::fs::write(&map, "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n").unwrap();
    let m = map.to_str().unwrap();
    let o = gundamq(&["plan", "--map", m, "--start", "0,1", "--goal", "3,1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    // Round the two-cell wall: no corner cutting forbids every diagonal
    // past its ends, so 5 straight moves (corner cutting would give 1 + 2√2).
    let len = v["metrics"]["length"].as_f64().unwrap();
    assert!((len - 5.0).abs() < 1e-9, "{len}");
    fails_with(&["plan", "--map", m], "marks no start; pass --start X,Y");
    fails_with(
        &["plan", "--map", m, "--start", "9,1", "--goal", "3,1"],
        "start (9, 1) is outside the 4×3 grid",
    );
    fails_with(
        &["plan", "--map", m, "--start", "1,1", "--goal", "3,1"],
        "start (1, 1) is on a blocked cell",
    );
    fails_with(&["plan", "--map", m, "--start", "1;1", "--goal", "3,1"], "expected X,Y");
}

#[test]
fn plan_rejects_bad_input_clearly() {
    fails_with(&["plan", "--map", "/no/such.map"], "/no/such.map");
    fails_with(
        &["plan", "--map", "random", "--density", "1.0"],
        "density: must be in [0, 1)",
    );
    fails_with(
        &["plan", "--map", "simple", "--algo", "a-star"],
        "unknown algorithm `a-star`",
    );
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.map");
    std::fs::write(&bad, "type octile\nheight 2\nwidth 3\nmap\n...\n..\n").unwrap();
    fails_with(
        &["plan", "--map", bad.to_str().unwrap()],
        "row 2 has 2 characters, the header says width 3",
    );
    // No path: walled-off goal.
    let walled = dir.path().join("walled.txt");
    std::fs::write(&walled, "S.#.\n..#G\n").unwrap();
    fails_with(&["plan", "--map", walled.to_str().unwrap()], "no path from");
    // A failed run leaves no picture behind.
    let svg = dir.path().join("never.svg");
    let o = gundamq(&[
        "plan",
        "--map",
        walled.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(!o.status.success() && !svg.exists());
}

/// Writes `gen.map` (a seeded random 30×20 MovingAI map) and `gen.scen`
/// (every 7th reachable cell from the start, with its brute-force optimal
/// length) into `dir`; returns the scen file, its text and its problem count.
fn generated_benchmark(dir: &std::path::Path) -> (std::path::PathBuf, String, usize) {
    let map = gundamq::scenario::random_map(&gundamq::scenario::RandomMapConfig {
        width: 30,
        height: 20,
        density: 0.2,
        seed: 4,
        ..Default::default()
    })
    .unwrap();
    let g = &map.grid;
    let mut text = String::from("version 1\n");
    let dist = common::brute_force_distances(g, map.start, gundamq::grid::Connectivity::Eight);
    let mut lines = 0;
    for (i, d) in dist.iter().enumerate() {
        if d.is_finite() && i % 7 == 0 {
            let c = g.cell(i);
            // MovingAI y counts down from the top row.
            let (sy, gy) = (g.height() - 1 - map.start.y, g.height() - 1 - c.y);
            text += &format!("0\tgen.map\t30\t20\t{}\t{sy}\t{}\t{gy}\t{d:.8}\n", map.start.x, c.x);
            lines += 1;
        }
    }
    let mut movingai = String::from("type octile\nheight 20\nwidth 30\nmap\n");
    for line in gundamq::scenario::map_io::to_ascii(g, None, None).lines() {
        movingai += &line.replace('#', "@");
        movingai.push('\n');
    }
    std::fs::write(dir.join("gen.map"), movingai).unwrap();
    let scen = dir.join("gen.scen");
    std::fs::write(&scen, &text).unwrap();
    (scen, text, lines)
}

/// The binary with its standard output a pipe whose reader is gone before
/// anything is written (`gundamq … | head -0`).
fn with_closed_stdout(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary runs");
    drop(child.stdout.take());
    child.wait_with_output().expect("the binary ends")
}

/// A reader that closes the pipe early ends the program quietly, with
/// status 0 and nothing on stderr, as ripgrep does (a panic exits 101).
#[test]
fn a_closed_stdout_pipe_ends_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let (scen, _, _) = generated_benchmark(dir.path());
    let out = dir.path().join("compare");
    for args in [
        vec!["scen", scen.to_str().unwrap()],
        vec!["scen", scen.to_str().unwrap(), "--json"],
        vec![
            "compare",
            "simple",
            "--algos",
            "astar,bfs",
            "--seeds",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
        vec!["plan", "--map", "maze", "--algo", "astar"],
    ] {
        let o = with_closed_stdout(&args);
        assert!(o.status.success(), "{args:?}: {:?} {}", o.status, stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}: {}", stderr(&o));
    }
    // The comparison's files are written before its table is printed.
    assert!(out.join("results.csv").exists());
}

/// A full disk is an error with a message, not a panic.
#[test]
fn a_failing_stdout_is_an_error() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("skipped: no /dev/full on this machine");
        return;
    };
    let o = Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(["plan", "--map", "maze", "--algo", "astar"])
        .stdout(full)
        .output()
        .expect("the binary runs");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("writing to standard output"), "{}", stderr(&o));
}

/// A generated benchmark: our own map and `.scen` whose optimal lengths come
/// from the brute-force reference, plus one deliberately wrong line.
#[test]
fn scen_json_summary_is_exactly_the_documented_object() {
    let dir = tempfile::tempdir().unwrap();
    let (scen, text, lines) = generated_benchmark(dir.path());
    let o = gundamq(&["scen", scen.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).expect("exactly one JSON object");
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    let mut sorted = keys.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        [
            "max_abs_error",
            "mean_ms",
            "median_ms",
            "problems",
            "solved",
            "total_expansions"
        ]
    );
    assert_eq!(v["problems"], lines);
    assert_eq!(v["solved"], lines);
    assert!(v["max_abs_error"].as_f64().unwrap() < 1e-6);
    // --limit, and a wrong optimal: exit 0, the numbers say so.
    let wrong = dir.path().join("wrong.scen");
    std::fs::write(&wrong, text.replacen(&format!("{:.8}\n", 0.0), "5.00000000\n", 1)).unwrap();
    let o = gundamq(&["scen", wrong.to_str().unwrap(), "--json", "--limit", "1"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(v["problems"], 1);
    assert!((v["max_abs_error"].as_f64().unwrap() - 5.0).abs() < 1e-9, "{v}");
    // Maps elsewhere need --map-dir.
    let moved = tempfile::tempdir().unwrap();
    let lonely = moved.path().join("gen.scen");
    std::fs::write(&lonely, &text).unwrap();
    fails_with(&["scen", lonely.to_str().unwrap()], "pass --map-dir");
    let o = gundamq(&[
        "scen",
        lonely.to_str().unwrap(),
        "--map-dir",
        dir.path().to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn scen_rejects_unreadable_input() {
    fails_with(&["scen", "/no/such.scen"], "/no/such.scen");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.scen");
    std::fs::write(&bad, "version 1\n0 m.map 4 4 0 0\n").unwrap();
    fails_with(
        &["scen", bad.to_str().unwrap()],
        "bad.scen:2: problem: expected 9 fields",
    );
    std::fs::write(
        dir.path().join("m.map"),
        "type octile\nheight 4\nwidth 3\nmap\n...\n...\n...\n...\n",
    )
    .unwrap();
    std::fs::write(&bad, "0 m.map 4 4 0 0 1 1 1.41421356\n").unwrap();
    fails_with(
        &["scen", bad.to_str().unwrap()],
        "the problem says 4×4, map `m.map` is 3×4",
    );
}

/// Closed standard output *and* error (`gundamq train … 2>&1 | head -1`)
/// silence the progress lines; the run still ends with its model written.
#[test]
fn training_survives_closed_stdout_and_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args([
            "train",
            "--steps",
            "150",
            "--validate-every",
            "0",
            "--checkpoint-every",
            "50",
            "--out",
        ])
        .arg(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    drop(child.stderr.take());
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    assert!(dir.path().join("gundamq-full.bpk").exists() && dir.path().join("gundamq-full.json").exists());
    // An error with stderr closed exits 1, not 101.
    let mut child = Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(["plan", "--map", "/no/such.map"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    assert_eq!(child.wait().unwrap().code(), Some(1));
}

/// SIGINT during training: a checkpoint at the next episode end, exit
/// 130, and `--resume` continues the run's episodes without a gap.
#[test]
fn an_interrupted_training_checkpoints_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let args = [
        "train",
        "--validate-every",
        "0",
        "--checkpoint-every",
        "100000",
        "--out",
        out,
    ];
    let child = Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(args)
        .args(["--steps", "100000"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Signal once the first episode is logged: the handler is set by then.
    let log = dir.path().join("gundamq-full.episodes.csv");
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&log).map_or(0, |t| t.lines().count()) < 2 {
        assert!(t0.elapsed().as_secs() < 120, "no episode logged in 2 minutes");
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted at step") && err.contains("--resume"), "{err}");
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("gundamq-full.checkpoint/state.json")).unwrap())
            .unwrap();
    let step = state["state"]["step"].as_u64().unwrap();
    assert!(step > 0 && step < 100_000, "{step}");
    let episodes = state["state"]["episode"].as_u64().unwrap();
    // Resume to a few steps further: the log continues from the checkpoint's episodes.
    let more = (step + 30).to_string();
    let o = Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(args)
        .args(["--steps", &more, "--resume"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let log = std::fs::read_to_string(dir.path().join("gundamq-full.episodes.csv")).unwrap();
    let numbers: Vec<u64> = log
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(numbers, (1..=numbers.len() as u64).collect::<Vec<_>>());
    assert!(numbers.len() as u64 > episodes);
}

#[test]
fn observe_prints_one_json_line_per_step_until_the_episode_ends() {
    // Maze, grid mode: east twice, then north into the wall.
    let o = gundamq(&["observe", "maze", "--actions", "0,0,2,2,2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect();
    assert_eq!(lines.len(), 4, "reset, two moves, then the collision ends it");
    for (k, l) in lines.iter().enumerate() {
        assert_eq!(l["steps"], k);
        assert_eq!(l["shape"], serde_json::json!([10, 5, 16, 16]));
        assert_eq!(l["frames"].as_array().unwrap().len(), 10 * 5 * 16 * 16);
        assert_eq!(l["vector"].as_array().unwrap().len(), 10 * 6);
    }
    assert_eq!(lines[3]["collision"], true);
    assert_eq!(lines[3]["terminated"], true);
    fails_with(&["observe", "maze", "--actions", "0,8"], "8 is not a compass action");
    fails_with(&["observe", "atlantis"], "neither a file nor a shipped world");
}
