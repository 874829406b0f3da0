//! `gundamq robot` and `gundamq run` through the real binary.

use std::process::{Command, Output};

fn gundamq(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(String::from_utf8_lossy(&o.stdout).trim()).expect("exactly one JSON object")
}

fn fails_with(args: &[&str], needle: &str) {
    let o = gundamq(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains(needle), "{args:?}: {err}");
}

#[test]
fn robot_json_has_the_spec() {
    let v = json(&gundamq(&["robot", "robots/kobuki.urdf", "--json"]));
    for key in [
        "wheel_radius",
        "wheel_separation",
        "footprint_radius",
        "max_linear_speed",
        "max_angular_speed",
        "mass",
    ] {
        assert!(v[key].is_number(), "{key} missing in {v}");
    }
    assert_eq!(v["wheel_separation"], 0.23);
    fails_with(&["robot", "robots/none.urdf"], "robots/none.urdf");
}

#[test]
fn run_json_trace_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("t.csv");
    let svg = dir.path().join("w.svg");
    let v = json(&gundamq(&[
        "run",
        "worlds/empty.toml",
        "--json",
        "--trace",
        trace.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]));
    for key in [
        "reached",
        "collisions",
        "sim_time",
        "path_length",
        "steps",
        "wall_ms",
        "mean_jerk",
    ] {
        assert!(!v[key].is_null(), "{key} missing in {v}");
    }
    assert_eq!(v["reached"], true);
    assert_eq!(v["collisions"], 0);
    // Straight-line distance (2,2)→(18,18) is 22.6 m; the goal tolerance is 0.2 m.
    let len = v["path_length"].as_f64().unwrap();
    assert!((22.3..22.9).contains(&len), "{len}");
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("t,x,y,theta,v,omega,a,collision"));
    assert_eq!(lines.count(), v["steps"].as_u64().unwrap() as usize + 1);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<polyline"));
}

#[test]
fn run_is_reproducible_by_seed_and_takes_wheels() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    for p in [&a, &b] {
        let o = gundamq(&[
            "run",
            "worlds/warehouse.toml",
            "--seed",
            "4",
            "--trace",
            p.to_str().unwrap(),
        ]);
        assert!(o.status.success());
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    // `crossing` has no random walks: its seeds differ only with seeded phases.
    let path = |seed: &str, phases: &str| {
        json(&gundamq(&[
            "run",
            "worlds/crossing.toml",
            "--seed",
            seed,
            "--phases",
            phases,
            "--json",
        ]))["path_length"]
            .clone()
    };
    assert_eq!(path("1", "as-written"), path("2", "as-written"));
    assert_ne!(path("1", "seeded"), path("2", "seeded"));
    assert_eq!(path("0", "seeded"), path("0", "as-written"));
    // The picture marks every contact, naming what it touched.
    let svg = dir.path().join("crossing.svg");
    let v = json(&gundamq(&[
        "run",
        "worlds/crossing.toml",
        "--json",
        "--svg",
        svg.to_str().unwrap(),
    ]));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(v["collisions"].as_u64().unwrap() > 0, "{v}");
    assert_eq!(
        text.matches("<title>").count() as u64,
        v["collisions"].as_u64().unwrap(),
        "{text}"
    );
    let v = json(&gundamq(&[
        "run",
        "worlds/empty.toml",
        "--controller",
        "wheels:5,5",
        "--json",
    ]));
    assert_eq!(v["reached"], false);
}

#[test]
fn run_rejects_bad_input() {
    fails_with(&["run", "worlds/nowhere.toml"], "worlds/nowhere.toml");
    fails_with(
        &["run", "worlds/empty.toml", "--controller", "wheels:1"],
        "expected wheels:LEFT,RIGHT",
    );
    fails_with(
        &["run", "worlds/empty.toml", "--controller", "dance"],
        "unknown controller `dance`",
    );
    let dir = tempfile::tempdir().unwrap();
    let xacro = dir.path().join("r.urdf");
    std::fs::write(
        &xacro,
        "<robot name=\"r\" xmlns:xacro=\"http://ros.org/wiki/xacro\"><xacro:include filename=\"x\"/></robot>",
    )
    .unwrap();
    // Unexpanded xacro in a file is expanded with xacrodoc; here the
    // include names no file, so that fails (or xacrodoc is missing), and
    // the error names the robot file.
    fails_with(
        &["run", "worlds/empty.toml", "--robot", xacro.to_str().unwrap()],
        "r.urdf:1: xacro: `<xacro:include>` in robot is unexpanded xacro",
    );
}
