//! Seeded phases never start traffic on the robot (issue 47, decision 3):
//! a phase that would is redrawn, deterministically per seed and alike in
//! both modes; a seed whose first draw was clear, and seed 0, start as
//! before.

mod common;

use gundamq::robot::DiffDrive;
use gundamq::scenario::script::{obstacle_seed, script_phase};
use gundamq::scenario::start::START_CLEARANCE;
use gundamq::scenario::{Phases, Scenario, ScriptState};
use gundamq::sim::{GridWorld, PhysicsWorld};

/// A corridor whose shuttle and loop both pass over the robot's start.
const OVER_THE_START: &str = r#"
[[moving]]
name = "shuttle"
shape = { kind = "circle", radius = 0.3 }
script = { kind = "waypoints", points = [[0.5, 5.0], [19.5, 5.0]], speed = 0.6, mode = "yoyo" }

[[moving]]
name = "loop"
shape = { kind = "box", size = [0.8, 0.5] }
script = { kind = "waypoints", points = [[1.0, 2.0], [1.0, 8.0], [6.0, 8.0], [6.0, 2.0]], speed = 0.5, mode = "loop" }

[[moving]]
name = "far"
shape = { kind = "circle", radius = 0.3 }
script = { kind = "waypoints", points = [[15.0, 15.0], [18.0, 15.0]], speed = 0.4, mode = "yoyo" }
"#;

fn world(phases: Phases) -> (Scenario, DiffDrive) {
    let mut s = common::worlds::scenario("kobuki.urdf", [1.0, 5.0, 0.0], OVER_THE_START);
    s.phases = phases;
    let r = DiffDrive::from_urdf_with(&s.robot.urdf, &s.robot.options).unwrap();
    (s, r)
}

/// Each mover's gap to the robot's footprint at t = 0, m.
fn gaps(s: &Scenario, r: &DiffDrive, seed: u64) -> Vec<f64> {
    let w = PhysicsWorld::new(s, r, seed).unwrap();
    let [x, y, _] = s.robot.start;
    w.obstacles()
        .zip(&s.moving)
        .map(|(o, m)| (o.position[0] - x).hypot(o.position[1] - y) - m.shape.bounding_radius() - r.footprint_radius)
        .collect()
}

#[test]
fn no_seed_starts_traffic_on_the_robot_and_the_redraw_repeats() {
    let (s, r) = world(Phases::Seeded);
    let mut redrawn = 0;
    for seed in 1..=200 {
        let g = gaps(&s, &r, seed);
        for (m, gap) in s.moving.iter().zip(&g) {
            assert!(
                *gap >= START_CLEARANCE - 1e-9,
                "seed {seed}: {} starts {gap:.3} m from the robot",
                m.name
            );
        }
        assert_eq!(g, gaps(&s, &r, seed), "seed {seed} repeats");
        // Where the first draw was clear, the script starts where it did.
        for (i, m) in s.moving.iter().enumerate() {
            let phase = script_phase(&m.script, s.phases, seed, i, s.timing.time_limit);
            let mut first = ScriptState::new(&m.script, obstacle_seed(seed, i));
            first.preroll(&m.script, phase, s.timing.dt, &mut |_| false);
            let [x, y, _] = s.robot.start;
            let first_gap =
                (first.position[0] - x).hypot(first.position[1] - y) - m.shape.bounding_radius() - r.footprint_radius;
            if first_gap >= START_CLEARANCE {
                assert!(
                    (first_gap - g[i]).abs() < 1e-5,
                    "seed {seed} {}: moved from a clear start",
                    m.name
                );
            } else {
                redrawn += 1;
            }
        }
    }
    // The corridor's shuttle and loop cross the start: some draws land there.
    assert!(redrawn >= 5, "{redrawn} redraws over 200 seeds");
}

#[test]
fn both_modes_start_the_traffic_alike_and_seed_zero_as_written() {
    let (s, r) = world(Phases::Seeded);
    for seed in [0, 1, 2, 3, 17, 99] {
        let p = PhysicsWorld::new(&s, &r, seed).unwrap();
        let g = GridWorld::new(&s, r.footprint_radius, seed).unwrap();
        for (a, b) in p.obstacles().zip(g.obstacle_positions()) {
            let b = b.unwrap();
            assert!(
                (a.position[0] - b[0]).abs() < 1e-5 && (a.position[1] - b[1]).abs() < 1e-5,
                "seed {seed}"
            );
        }
    }
    // Seed 0 (and as-written) starts as the file writes it, on the robot or not.
    let (w, _) = world(Phases::AsWritten);
    for seed in [0, 5] {
        let p = PhysicsWorld::new(&w, &r, seed).unwrap();
        let first = p.obstacles().next().unwrap().position;
        assert!(
            (first[0] - 0.5).abs() < 1e-6 && (first[1] - 5.0).abs() < 1e-6,
            "{first:?}"
        );
    }
    let p = PhysicsWorld::new(&s, &r, 0).unwrap();
    assert!((p.obstacles().next().unwrap().position[0] - 0.5).abs() < 1e-6);
}
