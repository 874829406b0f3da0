//! The lidar scan of the Gymnasium observation: the fields each
//! observation kind has, grid mode's hand-placed shapes against the
//! physics world's colliders, the box's clipping and seeded noise.

use gundamq::env::Mode;
use gundamq::gym::fields::Fields;
use gundamq::gym::{Action, GymConfig, GymEnv, ObservationKind};
use gundamq::scenario::Scenario;
use gundamq::sim::lidar::Lidar;
use gundamq::sim::PhysicsWorld;
use std::path::{Path, PathBuf};

/// A 12 × 8 m room, a 1 m box 3 m ahead of the robot and a walker
/// crossing before it; `lidar` is the `[robot.lidar]` table.
fn room(dir: &Path, lidar: &str) -> PathBuf {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/kobuki.urdf");
    let text = format!(
        "[world]\nsize = [12.0, 8.0]\nresolution = 0.25\n[timing]\ntime_limit = 20.0\n[robot]\n\
         urdf = {:?}\nstart = [2.0, 4.0, 0.0]\n[robot.lidar]\n{lidar}\n[goal]\nposition = [10.0, 1.0]\n\
         [[obstacles]]\nkind = \"box\"\ncenter = [5.5, 4.0]\nsize = [1.0, 1.0]\n\
         [[moving]]\nshape = {{ kind = \"circle\", radius = 0.3 }}\n\
         script = {{ kind = \"bounce\", start = [3.5, 1.0], velocity = [0.0, 0.4] }}\n",
        urdf.display().to_string()
    );
    let file = dir.join("room.toml");
    std::fs::write(&file, text).unwrap();
    file
}

fn env(world: &Path, mode: Mode, observation: ObservationKind) -> GymEnv {
    GymEnv::new(GymConfig {
        scenario: world.to_str().unwrap().into(),
        mode,
        observation,
        ..Default::default()
    })
    .unwrap()
}

fn fields(env: &GymEnv) -> Fields {
    let mut f = Fields::new(env.field_sizes(), 1);
    env.write_fields(f.as_mut());
    f
}

#[test]
fn each_observation_kind_has_its_fields() {
    let dir = tempfile::tempdir().unwrap();
    let world = room(dir.path(), "beams = 90");
    for mode in [Mode::Grid, Mode::Continuous] {
        let mut grid = env(&world, mode, ObservationKind::Grid);
        let mut lidar = env(&world, mode, ObservationKind::Lidar);
        let mut both = env(&world, mode, ObservationKind::Both);
        for e in [&mut grid, &mut lidar, &mut both] {
            e.reset(4).unwrap();
            e.step(Action::Compass(0)).unwrap();
        }
        let (g, l, b) = (fields(&grid), fields(&lidar), fields(&both));
        assert!(g.scan.is_empty() && !g.window.is_empty());
        assert!(l.window.is_empty() && l.coarse.is_empty() && l.scan.len() == 90);
        assert_eq!(b.window, g.window, "{mode}");
        assert_eq!(b.coarse, g.coarse);
        assert_eq!((&b.velocity, &b.goal), (&l.velocity, &l.goal));
        assert_eq!((&b.velocity, &b.goal), (&g.velocity, &g.goal));
        assert_eq!(b.scan, l.scan, "{mode}: both and lidar scan alike for one seed");
    }
}

/// Grid mode casts against the scenario's shapes placed by hand; that
/// must read what the physics world's colliders read from the same pose.
#[test]
fn grid_mode_scans_what_the_physics_world_holds() {
    let dir = tempfile::tempdir().unwrap();
    let world = room(dir.path(), "beams = 360\nrange_max = 20.0\nnoise_std = 0.0");
    let mut gym = env(&world, Mode::Grid, ObservationKind::Lidar);
    gym.reset(0).unwrap();
    let pose = gym.pose();
    let s = Scenario::load(&world).unwrap();
    let mut at_cell = s.clone();
    at_cell.robot.start = pose;
    let robot = s.robot.load().unwrap();
    let physics = PhysicsWorld::new(&at_cell, &robot, 0).unwrap();
    let mut lidar = Lidar::of_robot(&robot, 0).unwrap().unwrap();
    let truth = lidar.scan(&physics);
    let got = fields(&gym).scan;
    for (j, (g, t)) in got.iter().zip(&truth.ranges).enumerate() {
        assert!((g - t.min(20.0)).abs() < 1e-5, "beam {j}: grid {g}, physics {t}");
    }
    // The box ahead, 3 m from the start cell's centre less its offset.
    assert!((got[180] - (5.0 - pose[0]) as f32).abs() < 1e-5, "{}", got[180]);
}

#[test]
fn ranges_are_clipped_to_the_box_and_the_noise_repeats_with_the_seed() {
    let dir = tempfile::tempdir().unwrap();
    let world = room(dir.path(), "range_max = 3.5\nnoise_std = 0.05\ndropout = 0.1");
    for mode in [Mode::Grid, Mode::Continuous] {
        let mut e = env(&world, mode, ObservationKind::Lidar);
        let l = e.lidar().unwrap().clone();
        let scans: Vec<Vec<f32>> = [7, 8, 7]
            .iter()
            .map(|&seed| {
                e.reset(seed).unwrap();
                e.step(Action::Compass(2)).unwrap();
                fields(&e).scan
            })
            .collect();
        assert_eq!(scans[0], scans[2], "{mode}: seed 7 twice");
        assert_ne!(scans[0], scans[1], "{mode}: seeds 7 and 8");
        let (lo, hi) = (l.config.range_min as f32, l.config.range_max as f32);
        assert!(scans[0].iter().all(|r| (lo..=hi).contains(r)), "{mode}");
        // Far walls and dropouts read the box's high.
        assert!(scans[0].iter().filter(|&&r| r == hi).count() > 20, "{mode}");
    }
}

#[test]
fn a_robot_without_a_lidar_gets_the_default_and_one_switched_off_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let world = room(dir.path(), "");
    let e = env(&world, Mode::Continuous, ObservationKind::Lidar);
    let l = e.lidar().unwrap();
    assert_eq!(l.config.beams, 360);
    assert_eq!(serde_json::to_value(l.sources).unwrap()["numbers"], "default");
    let off = room(dir.path(), "enabled = false");
    let err = GymEnv::new(GymConfig {
        scenario: off.to_str().unwrap().into(),
        observation: ObservationKind::Both,
        ..Default::default()
    })
    .err()
    .unwrap()
    .to_string();
    assert!(err.contains("enabled = false") && err.contains("observation"), "{err}");
    assert!("radar"
        .parse::<ObservationKind>()
        .unwrap_err()
        .to_string()
        .contains("grid, lidar or both"));
}
