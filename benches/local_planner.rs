//! One DWA decision with 20 tracked moving obstacles on the `crossing`
//! world's static distance field, beside one regulated pure-pursuit
//! command on the same path (the reference measured in the same run), and
//! the same decision with the 20 forecast by replaying their observed laps;
//! then the real-time factor of whole `crossing` episodes (A* + DWA, and
//! A* + pure pursuit as the reference), printed.

use criterion::{criterion_group, criterion_main, Criterion};
use gundamq::control::dwa::{Dwa, DwaConfig, PassiveSafety};
use gundamq::control::periodic::{History, PeriodicConfig, Pose};
use gundamq::control::pure_pursuit::{PurePursuit, PurePursuitConfig};
use gundamq::control::track::Track;
use gundamq::control::Follower;
use gundamq::env::Mode;
use gundamq::episode::navigate::{run_navigation, NavConfig};
use gundamq::experiment::suite::ScenarioSpec;
use gundamq::grid::DistanceField;
use gundamq::plan::Algorithm;
use gundamq::scenario::Shape;
use gundamq::sim::{Rasterizer, RobotState};
use std::hint::black_box;
use std::time::Instant;

fn decisions(c: &mut Criterion) {
    let scenario = ScenarioSpec::parse("crossing").unwrap().scenario(0).unwrap();
    let robot = scenario.robot.load().unwrap();
    let field = DistanceField::new(Rasterizer::new(&scenario, 0.0).unwrap().static_grid());
    let path: Vec<[f64; 2]> = (0..=36).map(|i| [1.0 + 0.5 * i as f64, 3.0]).collect();
    let s = RobotState {
        x: 4.0,
        y: 3.0,
        v: 0.3,
        ..Default::default()
    };
    // 20 obstacles around the robot, crossing at 0.3–0.6 m/s: walkers,
    // and every other one a 1 m × 0.6 m cart (a box outline).
    let tracks: Vec<Track> = (0..20)
        .map(|k| {
            let a = k as f64 * 0.314;
            let position = [4.0 + 3.0 * a.cos(), 3.0 + 2.5 * a.sin()];
            let walker = Track::disc(position, [-0.3 * a.sin(), 0.3 + 0.015 * k as f64], 0.3);
            let half = [0.5, 0.3];
            match k % 2 {
                0 => walker,
                _ => Track {
                    shape: Shape::Box { half },
                    angle: a,
                    radius: half[0].hypot(half[1]),
                    ..walker
                },
            }
        })
        .collect();
    let dwa = Dwa::new(DwaConfig::default());
    let limit = dwa.clearance_limit(robot.footprint_radius, scenario.resolution);
    let clearance = |p: [f64; 2]| field.clearance_within(p, limit);
    let mut group = c.benchmark_group("local planner");
    group.bench_function("dwa decision, 20 moving obstacles", |b| {
        b.iter(|| black_box(dwa.choose(&s, &robot, 0.1, &path, &clearance, &tracks)))
    });
    // The same with passive safety required: every sample's stop is rolled
    // out too.
    let passive = Dwa::new(DwaConfig {
        passive_safety: PassiveSafety::Required,
        ..DwaConfig::default()
    });
    group.bench_function("dwa decision, 20 moving obstacles, passive safety required", |b| {
        b.iter(|| black_box(passive.choose(&s, &robot, 0.1, &path, &clearance, &tracks)))
    });
    // The same 20 plus a walker 0.8 m ahead coming head-on at 0.6 m/s:
    // no arc of the window stays clear, so the ramped escape rollouts run too.
    let mut cornered = tracks.clone();
    cornered.push(Track::disc([4.8, 3.0], [-0.6, 0.0], 0.3));
    group.bench_function("dwa decision, 21 moving obstacles, nothing admissible", |b| {
        b.iter(|| black_box(dwa.choose(&s, &robot, 0.1, &path, &clearance, &cornered)))
    });
    // The same 20, each seen to lap a 0.5 m circle every 8 s: the DWA's
    // rollouts read their replayed forecast (a search and an interpolation
    // per look) instead of a constant velocity.
    let replayed: Vec<Track> = tracks
        .iter()
        .map(|t| {
            let cfg = PeriodicConfig::default();
            let mut h = History::default();
            let mut replay = None;
            for i in 0..=300 {
                let time = i as f64 * 0.1;
                let a = time * std::f64::consts::TAU / 8.0;
                let p = [t.position[0] + 0.5 * a.cos(), t.position[1] + 0.5 * a.sin()];
                replay = h.observe(
                    Pose {
                        t: time,
                        p,
                        angle: t.angle,
                    },
                    t.radius,
                    &cfg,
                );
            }
            Track {
                replay: Some(replay.expect("a lap repeats")),
                ..t.clone()
            }
        })
        .collect();
    group.bench_function("dwa decision, 20 replayed (periodic) obstacles", |b| {
        b.iter(|| black_box(dwa.choose(&s, &robot, 0.1, &path, &clearance, &replayed)))
    });
    let mut pp = PurePursuit::new(PurePursuitConfig::default(), path.clone());
    group.bench_function("pure-pursuit command (reference)", |b| {
        b.iter(|| black_box(pp.command(&s, &robot)))
    });
    group.finish();
    real_time_factor(&scenario, &robot);
}

/// Whole `crossing` episodes (A*, seeds 0–4): simulated seconds per wall
/// second, with the DWA and with pure pursuit, printed.
fn real_time_factor(scenario: &gundamq::scenario::Scenario, robot: &gundamq::robot::DiffDrive) {
    for (name, local) in [("dwa", Follower::Dwa), ("pure-pursuit", Follower::PurePursuit)] {
        let cfg = NavConfig {
            local,
            ..Default::default()
        };
        let (mut simulated, t0) = (0.0, Instant::now());
        for seed in 0..5 {
            let r = run_navigation(scenario, robot, Algorithm::Astar, Mode::Continuous, seed, &cfg).unwrap();
            simulated += r.sim_time;
        }
        let wall = t0.elapsed().as_secs_f64();
        eprintln!(
            "real-time factor, crossing, A* + {name}: {:.0}x ({simulated:.1} s simulated in {wall:.3} s)",
            simulated / wall
        );
    }
}

criterion_group!(benches, decisions);
criterion_main!(benches);
