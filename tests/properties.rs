//! Property tests (proptest) for the invariants fuzzing cannot check,
//! each over generated inputs:
//!
//! - any scenario that loads (and whose robot fits at its start, which
//!   building the world checks) can be stepped for 100 control periods in
//!   the physics world and in both environments without a panic, and the
//!   robot's state and the rewards stay finite;
//! - rasterizing and inflating never frees an occupied cell;
//! - every planner's path on a generated map is collision-free, moves by
//!   the 8-connected rule (or, for sampling planners, by segments whose
//!   supercover is free), and its cost equals its length.

mod common;

use common::worlds::robot_path;
use gundamq::env::{ContinuousEnv, Env, GridEnv, ObservationConfig, RewardConfig, ACTIONS};
use gundamq::grid::{supercover, Cell, Connectivity, OccupancyGrid};
use gundamq::plan::Algorithm;
use gundamq::robot::WheelSpeeds;
use gundamq::scenario::{random_map, RandomMapConfig, Scenario};
use gundamq::sim::{PhysicsWorld, Rasterizer};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell as Counter;
use std::path::Path;

/// `cases` cases from a fixed seed: every run tests the same inputs (a
/// failure names its minimal case; no persistence files are written).
fn seeded(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261216),
        ..Config::default()
    }
}

const ROBOTS: [&str; 3] = ["turtlebot3_burger.urdf", "kobuki.urdf", "platform_600.urdf"];

/// One obstacle as TOML, at a fraction (fx, fy) of a `w` × `h` world.
fn obstacle(kind: u8, (fx, fy): (f64, f64), size: f64, angle: f64, (w, h): (f64, f64)) -> String {
    let (x, y) = (fx * w, fy * h);
    match kind % 3 {
        0 => format!(
            "[[obstacles]]\nkind = \"circle\"\ncenter = [{x}, {y}]\nradius = {}\n",
            size / 2.0
        ),
        1 => format!(
            "[[obstacles]]\nkind = \"box\"\ncenter = [{x}, {y}]\nsize = [{size}, {}]\nangle = {angle}\n",
            size / 2.0
        ),
        _ => {
            // A convex pentagon, counter-clockwise.
            let points: Vec<String> = (0..5)
                .map(|k| {
                    let a = angle + k as f64 * std::f64::consts::TAU / 5.0;
                    format!("[{}, {}]", x + size / 2.0 * a.cos(), y + size / 2.0 * a.sin())
                })
                .collect();
            format!("[[obstacles]]\nkind = \"polygon\"\npoints = [{}]\n", points.join(", "))
        }
    }
}

/// One moving obstacle as TOML with one of the script kinds.
fn moving(i: usize, kind: u8, (fx, fy): (f64, f64), speed: f64, (w, h): (f64, f64)) -> String {
    let (x, y) = (fx * w, fy * h);
    let script = match kind % 4 {
        0 => format!(
            "{{ kind = \"waypoints\", points = [[{x}, {y}], [{}, {}]], speed = {speed}, mode = \"yoyo\" }}",
            w - x,
            h - y
        ),
        1 => format!(
            "{{ kind = \"bounce\", start = [{x}, {y}], velocity = [{speed}, {}] }}",
            speed / 2.0
        ),
        2 => format!("{{ kind = \"random-walk\", start = [{x}, {y}], speed = {speed}, turn_every = 1.5 }}"),
        _ => format!("{{ kind = \"still\", position = [{x}, {y}] }}"),
    };
    format!("[[moving]]\nname = \"m{i}\"\nshape = {{ kind = \"circle\", radius = 0.25 }}\nscript = {script}\n")
}

type Placed = ((f64, f64), f64, f64);

/// Scenario files over the fields' ranges: world size and resolution,
/// physics step and control period, robot, start and goal, static
/// obstacles of every shape and moving ones of every script kind.
fn scenario_text() -> impl Strategy<Value = String> {
    let world = (
        4.0..30.0f64,
        4.0..30.0f64,
        prop::sample::select(vec![0.05, 0.1, 0.2, 0.25, 0.5]),
    );
    let timing = (prop::sample::select(vec![0.005, 0.01, 0.02, 0.05]), 1..6u32);
    let pose = (0.05..0.25f64, 0.05..0.25f64, -3.2..3.2f64, 0.75..0.95f64, 0.75..0.95f64);
    let placed = ((0.3..0.7f64, 0.1..0.9f64), 0.2..2.0f64, -1.6..1.6f64);
    let statics = prop::collection::vec((any::<u8>(), placed), 0..6);
    let movers = prop::collection::vec((any::<u8>(), (0.3..0.7f64, 0.2..0.8f64), 0.05..1.0f64), 0..4);
    (world, timing, 0..ROBOTS.len(), pose, statics, movers, any::<u64>()).prop_map(
        |((w, h, res), (dt, per), robot, (sx, sy, st, gx, gy), statics, movers, seed)| {
            let mut text = format!(
                "name = \"generated\"\nseed = {seed}\n[world]\nsize = [{w}, {h}]\nresolution = {res}\n\
                 [timing]\ndt = {dt}\ncontrol_period = {}\ntime_limit = 60.0\n\
                 [robot]\nurdf = {:?}\nstart = [{}, {}, {st}]\n[goal]\nposition = [{}, {}]\ntolerance = 0.3\n",
                dt * per as f64,
                robot_path(ROBOTS[robot]).display().to_string(),
                sx * w,
                sy * h,
                gx * w,
                gy * h
            );
            for (kind, (at, size, angle)) in statics.into_iter().map(|(k, p): (u8, Placed)| (k, p)) {
                text += &obstacle(kind, at, size, angle, (w, h));
            }
            for (i, (kind, at, speed)) in movers.into_iter().enumerate() {
                text += &moving(i, kind, at, speed, (w, h));
            }
            text
        },
    )
}

fn finite_state(world: &PhysicsWorld) -> bool {
    let s = world.state();
    [s.t, s.x, s.y, s.theta, s.v, s.omega].iter().all(|v| v.is_finite())
}

#[test]
fn every_scenario_that_loads_steps_100_control_periods() {
    let loaded = Counter::new(0);
    let mut runner = TestRunner::new(seeded(64));
    runner
        .run(&(scenario_text(), any::<u64>()), |(text, seed)| {
            let Ok(s) = Scenario::from_toml(&text, Path::new("generated.toml")) else {
                return Ok(());
            };
            let robot = s.robot.load().expect("a scenario that loads has a robot that loads");
            // Where the robot's footprint meets the border or an obstacle
            // at the start, building the world is the clean refusal.
            let Ok(mut world) = PhysicsWorld::new(&s, &robot, seed) else {
                return Ok(());
            };
            loaded.set(loaded.get() + 1);
            let mut draw = seed;
            for _ in 0..100 {
                // Wheel speeds anywhere in (and past) the robot's range.
                draw = draw.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let (l, r) = (
                    (draw >> 40) as f64 / 8388608.0 - 1.0,
                    (draw >> 16 & 0xffffff) as f64 / 8388608.0 - 1.0,
                );
                world.set_wheel_speeds(WheelSpeeds {
                    left: 30.0 * l,
                    right: 30.0 * r,
                });
                world.control_step();
                prop_assert!(finite_state(&world), "non-finite state\n{text}");
            }
            let obs = ObservationConfig::default();
            let mut grid = GridEnv::new(&s, &robot, obs, RewardConfig::default()).expect("grid env");
            let mut cont = ContinuousEnv::new(&s, &robot, obs, RewardConfig::default()).expect("continuous env");
            grid.reset(seed);
            cont.reset(seed);
            for k in 0..100u64 {
                let a = ((seed >> (k % 60)) as usize + k as usize) % ACTIONS;
                let gi = grid.step(a).1;
                let ci = cont.step(a).1;
                prop_assert!(
                    gi.reward.is_finite() && ci.reward.is_finite(),
                    "non-finite reward\n{text}"
                );
                if gi.terminated || gi.truncated || gi.reached {
                    grid.reset(seed);
                }
                if ci.terminated || ci.truncated || ci.reached {
                    cont.reset(seed);
                }
            }
            Ok(())
        })
        .unwrap();
    eprintln!("{} of 64 generated scenarios loaded and stepped", loaded.get());
    // Most generated files must load, or the property is empty.
    assert!(
        loaded.get() >= 40,
        "only {} of 64 generated scenarios loaded",
        loaded.get()
    );
}

proptest! {
    #![proptest_config(seeded(48))]

    #[test]
    fn rasterizing_and_inflating_never_free_an_occupied_cell(text in scenario_text(), radius in 0.0..1.0f64) {
        let Ok(s) = Scenario::from_toml(&text, Path::new("generated.toml")) else {
            return Ok(());
        };
        let bare = Rasterizer::new(&s, 0.0).unwrap();
        let inflated = Rasterizer::new(&s, radius).unwrap();
        let grown = bare.static_grid().inflate(radius).unwrap();
        let (b, i, g) = (bare.static_grid(), inflated.static_grid(), &grown);
        for idx in 0..b.blocked_flags().len() {
            if b.is_blocked_index(idx) {
                prop_assert!(i.is_blocked_index(idx), "rasterizing at {radius} m freed cell {idx}\n{text}");
                prop_assert!(g.is_blocked_index(idx), "inflating by {radius} m freed cell {idx}\n{text}");
            }
        }
    }

    #[test]
    fn every_planner_path_is_collision_free_and_costs_its_length(
        w in 2usize..40,
        h in 2usize..40,
        density in 0.0..0.45f64,
        seed in any::<u64>(),
    ) {
        let Ok(map) = random_map(&RandomMapConfig { width: w, height: h, density, seed, ..Default::default() }) else {
            return Ok(());
        };
        let grid = &map.grid;
        let (start, goal) = (Cell::new(0, 0), Cell::new(w - 1, h - 1));
        for algo in Algorithm::EVERY {
            let Ok(plan) = algo.planner(Connectivity::Eight, seed).plan(grid, start, goal) else {
                continue;
            };
            prop_assert_eq!(plan.cells.first(), Some(&start));
            prop_assert_eq!(plan.cells.last(), Some(&goal));
            let mut length = 0.0;
            for pair in plan.cells.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                if algo.is_sampling() {
                    prop_assert!(supercover(a, b, |c| grid.is_free(c)), "{}: segment {a}→{b} crosses an obstacle", algo.name());
                } else {
                    prop_assert!(legal_move(grid, a, b), "{}: {a}→{b} is not a legal 8-connected move", algo.name());
                }
                length += (a.x as f64 - b.x as f64).hypot(a.y as f64 - b.y as f64);
            }
            for c in &plan.cells {
                prop_assert!(grid.is_free(*c), "{}: the path enters blocked cell {c}", algo.name());
            }
            prop_assert!((plan.cost - length).abs() <= 1e-9 * length.max(1.0),
                "{}: cost {} but length {length}", algo.name(), plan.cost);
        }
    }
}

/// One step to an 8-neighbour, diagonals only past two free side cells.
fn legal_move(grid: &OccupancyGrid, a: Cell, b: Cell) -> bool {
    let (dx, dy) = (b.x as i64 - a.x as i64, b.y as i64 - a.y as i64);
    if dx.abs() > 1 || dy.abs() > 1 || (dx, dy) == (0, 0) {
        return false;
    }
    dx == 0 || dy == 0 || (grid.is_free(Cell::new(b.x, a.y)) && grid.is_free(Cell::new(a.x, b.y)))
}

proptest! {
    #![proptest_config(seeded(256))]

    /// `walk` against the segment's supercover: it starts and ends at the
    /// waypoints, moves by legal 8-connected steps and stays inside the
    /// supercover (free when the segment is).
    #[test]
    fn walking_a_free_segment_steps_through_its_supercover(
        w in 2usize..30, h in 2usize..30, density in 0.0..0.5f64, seed in any::<u64>(),
        a in (0usize..30, 0usize..30), b in (0usize..30, 0usize..30),
    ) {
        let Ok(map) = random_map(&RandomMapConfig { width: w, height: h, density, seed, ..Default::default() }) else {
            return Ok(());
        };
        let grid = &map.grid;
        let (a, b) = (Cell::new(a.0 % w, a.1 % h), Cell::new(b.0 % w, b.1 % h));
        let mut cover = Vec::new();
        let free_segment = supercover(a, b, |c| { cover.push(c); grid.is_free(c) });
        prop_assume!(free_segment);
        let cells = gundamq::grid::walk(a, b, |c| grid.is_free(c));
        prop_assert_eq!(cells.first(), Some(&a));
        prop_assert_eq!(cells.last(), Some(&b));
        for pair in cells.windows(2) {
            prop_assert!(legal_move(grid, pair[0], pair[1]), "{}→{} on {a}→{b}", pair[0], pair[1]);
        }
        for c in &cells {
            prop_assert!(cover.contains(c), "{c} is outside the supercover of {a}→{b}");
        }
    }
}
