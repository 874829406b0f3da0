//! One DWA decision with 20 tracked moving obstacles on the `crossing`
//! world's static distance field, beside one regulated pure-pursuit
//! command on the same path (the reference measured in the same run).

use criterion::{criterion_group, criterion_main, Criterion};
use gundamq::control::dwa::{Dwa, DwaConfig, Track};
use gundamq::control::pure_pursuit::{PurePursuit, PurePursuitConfig};
use gundamq::experiment::suite::ScenarioSpec;
use gundamq::grid::DistanceField;
use gundamq::sim::{Rasterizer, RobotState};
use std::hint::black_box;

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
    // 20 walkers around the robot, crossing at 0.3–0.6 m/s.
    let tracks: Vec<Track> = (0..20)
        .map(|k| {
            let a = k as f64 * 0.314;
            Track {
                position: [4.0 + 3.0 * a.cos(), 3.0 + 2.5 * a.sin()],
                velocity: [-0.3 * a.sin(), 0.3 + 0.015 * k as f64],
                radius: 0.3,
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
    let mut pp = PurePursuit::new(PurePursuitConfig::default(), path.clone());
    group.bench_function("pure-pursuit command (reference)", |b| {
        b.iter(|| black_box(pp.command(&s, &robot)))
    });
    group.finish();
}

criterion_group!(benches, decisions);
criterion_main!(benches);
