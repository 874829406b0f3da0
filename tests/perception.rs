//! Lidar perception (`--perception lidar`): a scan's clusters against
//! analytic geometry, the tracks against the physics world's obstacles
//! they stand for, and a whole episode with them.

mod common;

use gundamq::control::tracker::{Forecast, Tracker};
use gundamq::env::Mode;
use gundamq::episode::navigate::{run_navigation, NavConfig};
use gundamq::nav::perception::{blobs, ClusterConfig, ScanPerception};
use gundamq::nav::Perception;
use gundamq::plan::Algorithm;
use gundamq::robot::DiffDrive;
use gundamq::scenario::Scenario;
use gundamq::sim::geometry::shared_shape;
use gundamq::sim::lidar::{Lidar, LidarConfig};
use gundamq::sim::PhysicsWorld;
use rapier2d::math::{Pose, Vector};

fn load(name: &str) -> (Scenario, DiffDrive) {
    let s = Scenario::load(&common::worlds::repo().join("worlds").join(format!("{name}.toml"))).unwrap();
    let r = DiffDrive::from_urdf_with(&s.robot.urdf, &s.robot.options).unwrap();
    (s, r)
}

/// A disc seen from outside: its cluster's disc is the disc itself, and
/// a box face-on gives its width and the centre half that behind the face.
#[test]
fn a_cluster_is_the_disc_it_sees() {
    let config = LidarConfig {
        beams: 720,
        noise_std: 0.0,
        range_max: 10.0,
        ..LidarConfig::default()
    };
    let mut lidar = Lidar::new(config, 0).unwrap();
    for (shape, at, want_r) in [
        (gundamq::scenario::Shape::Circle { radius: 0.2 }, [3.0, 1.0], 0.2),
        (gundamq::scenario::Shape::Circle { radius: 0.24 }, [-1.2, -1.5], 0.24),
    ] {
        let shapes = [(
            shared_shape(&shape),
            Pose::new(Vector::new(at[0] as f32, at[1] as f32), 0.0),
        )];
        let scan = lidar.scan_shapes([0.0, 0.0, 0.4], &shapes, 0.0);
        let found = blobs(&scan, |_| false, &ClusterConfig::default());
        assert_eq!(found.len(), 1, "{found:?}");
        let b = &found[0];
        assert!(b.outline.is_none(), "a disc is a disc: {b:?}");
        let err = (b.position[0] - at[0]).hypot(b.position[1] - at[1]);
        // Within one beam's arc at the disc's range: where the outermost
        // beams fall inside its edges.
        let arc = at[0].hypot(at[1]) * scan.angle_increment;
        assert!(
            err < arc,
            "{at:?}: centre {:?} ({err} m off, a beam's arc {arc})",
            b.position
        );
        assert!((b.radius - want_r).abs() < arc, "radius {} against {want_r}", b.radius);
    }
}

/// Standing in `crossing` for 40 s: every walker and the cart the scanner
/// sees is tracked by a disc or box on its body (within its bounding
/// radius and 10 cm of its centre: one side of a box does not show its
/// centre), at its speed, and no track stands where nothing is.
#[test]
fn the_tracks_stand_where_the_obstacles_are() {
    let (mut s, robot) = load("crossing");
    // In the corridor's middle, where walkers pass on both sides.
    s.robot.start = [9.5, 3.0, 0.0];
    let mut world = PhysicsWorld::new(&s, &robot, 0).unwrap();
    let mut p = ScanPerception::new(&world, &robot, Tracker::new(Forecast::ConstantVelocity), 0).unwrap();
    // What the scanner could see: hits of a noise-free scan on each
    // obstacle, away from the static map.
    let mut clean = Lidar::new(
        LidarConfig {
            noise_std: 0.0,
            ..LidarConfig::default()
        },
        0,
    )
    .unwrap();
    let statics = world.static_shapes();
    let (mut matched, mut phantom, mut speed_err, mut speeds) = (0, 0, 0.0, 0);
    while world.time() < 40.0 {
        world.control_step();
        let tracks = p.perceive(&world);
        let truth: Vec<_> = world.obstacles().filter(|o| o.active).collect();
        let hits = clean.scan(&world).points();
        for o in &truth {
            let pose = Pose::new(Vector::new(o.position[0] as f32, o.position[1] as f32), o.angle as f32);
            let on = |p: &[f64; 2], shape: &dyn rapier2d::parry::shape::Shape, at: &Pose, d: f32| {
                shape.distance_to_point(at, Vector::new(p[0] as f32, p[1] as f32), true) <= d
            };
            let seen = hits
                .iter()
                .filter(|p| on(p, o.collider_shape.as_ref(), &pose, 0.02))
                .filter(|p| !statics.iter().any(|(sh, at)| on(p, sh.as_ref(), at, 0.15)))
                .count();
            if seen < 4 {
                continue;
            }
            let near = tracks
                .iter()
                .map(|t| ((t.position[0] - o.position[0]).hypot(t.position[1] - o.position[1]), t))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let (err, t) = near.unwrap_or_else(|| panic!("t {:.1}: nothing tracked at {:?}", world.time(), o.position));
            // A box's side does not show its centre: the track lies on the body.
            let tol = o.shape.bounding_radius() + 0.1;
            assert!(
                err < tol,
                "t {:.1}: the nearest track is {err:.2} m from {:?}",
                world.time(),
                o.position
            );
            matched += 1;
            if world.time() > 5.0 {
                let (v, u) = (o.velocity[0].hypot(o.velocity[1]), t.velocity[0].hypot(t.velocity[1]));
                speed_err += (v - u).abs();
                speeds += 1;
            }
        }
        for t in &tracks {
            let real = truth.iter().any(|o| {
                (t.position[0] - o.position[0]).hypot(t.position[1] - o.position[1]) < o.shape.bounding_radius() + 0.3
            });
            phantom += usize::from(!real);
        }
    }
    eprintln!(
        "{matched} sightings matched, {phantom} phantom tracks, mean speed error {:.3} m/s",
        speed_err / speeds as f64
    );
    assert!(matched > 300, "{matched}");
    assert_eq!(phantom, 0);
    assert!(
        speed_err / (speeds as f64) < 0.1,
        "mean speed error {}",
        speed_err / speeds as f64
    );
}

/// A whole episode perceived by lidar reaches the goal of a world with
/// traffic, and the ground-truth stack's episode is what it was.
#[test]
fn an_episode_perceived_by_lidar_reaches_the_goal() {
    let (s, r) = load("crossing");
    let lidar = NavConfig {
        perception: Perception::Lidar,
        ..NavConfig::default()
    };
    let e = run_navigation(&s, &r, Algorithm::Astar, Mode::Continuous, 0, &lidar).unwrap();
    assert!(
        e.success,
        "collisions {} end {:.2} m from goal",
        e.collisions, e.final_distance
    );
    let truth = run_navigation(&s, &r, Algorithm::Astar, Mode::Continuous, 0, &NavConfig::default()).unwrap();
    assert!(truth.success);
    assert!(
        (e.length - truth.length).abs() > 1e-9 || e.sim_time != truth.sim_time,
        "the lidar's tracks changed nothing at all"
    );
}

/// `compare --perception lidar` says so in its summary; an unknown
/// perception is refused with the choices named.
#[test]
fn compare_takes_the_perception_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let run = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gundamq"))
            .args([
                "compare",
                "crossing",
                "--algos",
                "astar",
                "--modes",
                "continuous",
                "--seeds",
                "1",
                "--out",
            ])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&["--perception", "lidar"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("--perception lidar"), "{summary}");
    let o = run(&["--perception", "radar"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("ground-truth or lidar"), "{err}");
}
