//! Plan-and-execute in both modes.

mod common;

use gundamq::episode::navigate::{run_navigation, Mode, NavConfig};
use gundamq::plan::Algorithm;
use gundamq::robot::DiffDrive;
use gundamq::scenario::Scenario;

fn load(name: &str) -> (Scenario, DiffDrive) {
    let s = Scenario::load(&common::worlds::repo().join("worlds").join(format!("{name}.toml"))).unwrap();
    let r = DiffDrive::from_urdf_with(&s.robot.urdf, &s.robot.options).unwrap();
    (s, r)
}

#[test]
fn astar_reaches_the_goal_in_every_static_world_in_both_modes() {
    for name in ["empty", "simple", "complex", "maze", "spiral"] {
        let (s, r) = load(name);
        for mode in [Mode::Grid, Mode::Continuous] {
            let e = run_navigation(&s, &r, Algorithm::Astar, mode, 0, &NavConfig::default()).unwrap();
            eprintln!(
                "{name} {mode:?}: success {} len {:.2} opt {:?} t {:.1} collisions {} wall {:.0} ms",
                e.success, e.length, e.optimal, e.sim_time, e.collisions, e.wall_ms
            );
            assert!(e.success, "{name} {mode:?}: {e:?}");
            let ratio = e.ratio.unwrap();
            assert!((0.95..1.6).contains(&ratio), "{name} {mode:?}: ratio {ratio}");
        }
    }
}
