//! The lidar in the physics world and on the command line: a robot in a
//! room reads its walls where geometry puts them, `run --trace` writes the
//! scans beside the trace at the scanner's rate, `run --svg` draws the last
//! scan's hits, and the same seed gives the same noisy scans.

use gundamq::scenario::Scenario;
use gundamq::sim::lidar::Lidar;
use gundamq::sim::PhysicsWorld;
use std::path::Path;
use std::process::Command;

/// A 12 × 8 m room with a 1 m box 3 m ahead of the robot, and a lidar.
fn room(dir: &Path, lidar: &str) -> std::path::PathBuf {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/turtlebot3_burger.urdf");
    let text = format!(
        "[world]\nsize = [12.0, 8.0]\nresolution = 0.05\n[timing]\ntime_limit = 3.0\n[robot]\nurdf = {:?}\n\
         start = [2.0, 4.0, 0.0]\n[robot.lidar]\n{lidar}\n[goal]\nposition = [10.0, 1.0]\n\
         [[obstacles]]\nkind = \"box\"\ncenter = [5.5, 4.0]\nsize = [1.0, 1.0]\n",
        urdf.display().to_string()
    );
    let file = dir.join("room.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn a_robot_in_a_room_reads_its_walls_and_the_box_ahead() {
    let dir = tempfile::tempdir().unwrap();
    let s = Scenario::load(&room(dir.path(), "beams = 360\nrange_max = 20.0\nnoise_std = 0.0")).unwrap();
    let robot = s.robot.load().unwrap();
    let world = PhysicsWorld::new(&s, &robot, 0).unwrap();
    let mut lidar = Lidar::of_robot(&robot, 0).unwrap().expect("the scenario adds one");
    let scan = lidar.scan(&world);
    // Beams: 0 → −π (behind), 90 → −π/2 (right), 180 → ahead, 270 → left.
    let at = |deg: usize| scan.ranges[deg] as f64;
    assert!((at(0) - 2.0).abs() < 1e-4, "the wall behind: {}", at(0));
    assert!(
        (at(90) - 4.0).abs() < 1e-4 && (at(270) - 4.0).abs() < 1e-4,
        "the side walls"
    );
    assert!((at(180) - 3.0).abs() < 1e-4, "the box's face, 3 m ahead: {}", at(180));
    // 20° left of ahead passes over the box (its face spans ±9.5° at 3 m)
    // and meets the far wall, x = 12, 10 m on.
    let want = 10.0 / 20f64.to_radians().cos();
    assert!((at(200) - want).abs() < 1e-3, "20° left: {} against {want}", at(200));
}

#[test]
fn run_writes_the_scans_beside_the_trace_and_draws_the_hits() {
    let dir = tempfile::tempdir().unwrap();
    let world = room(dir.path(), "rate = 5.0\nnoise_std = 0.02");
    let trace = dir.path().join("t.csv");
    let svg = dir.path().join("t.svg");
    let run = |seed: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_gundamq"))
            .args([
                "run",
                world.to_str().unwrap(),
                "--seed",
                seed,
                "--trace",
                trace.to_str().unwrap(),
                "--svg",
                svg.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(dir.path().join("t.scans.csv")).unwrap()
    };
    let scans = run("3");
    let rows: Vec<&str> = scans.lines().collect();
    assert!(rows[0].starts_with("t,x,y,heading,angle_min,angle_increment,r0,r1,"));
    assert_eq!(rows[0].split(',').count(), 6 + 360);
    // 3 s at 5 Hz: scans at 0, 0.2, …, 3.0 s.
    assert_eq!(rows.len() - 1, 16, "one header and a row per scan");
    assert!(
        rows[1].split(',').skip(6).any(|r| r == "inf"),
        "the default 3.5 m range misses the far walls"
    );
    assert_eq!(run("3"), scans, "the same seed, the same noise");
    assert_ne!(run("4"), scans);
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(
        picture.matches(r##"r="1.5" fill="#d62728""##).count() > 50,
        "the last scan's hits are drawn"
    );
}
