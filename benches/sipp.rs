//! One SIPP query across the `crossing` world's C-space grid with 20
//! tracked walkers predicted for 8 s (timeline included), beside one A*
//! query on the same grid with the same walkers marked where they are
//! (the reference measured in the same run).

use criterion::{criterion_group, criterion_main, Criterion};
use gundamq::experiment::suite::ScenarioSpec;
use gundamq::grid::{Cell, Connectivity};
use gundamq::plan::astar::AStar;
use gundamq::plan::sipp::{sipp, MovingDisc, SippConfig, Timeline};
use gundamq::plan::GridPlanner;
use gundamq::sim::Rasterizer;
use std::hint::black_box;

fn queries(c: &mut Criterion) {
    let scenario = ScenarioSpec::parse("crossing").unwrap().scenario(0).unwrap();
    let robot = scenario.robot.load().unwrap();
    let raster = Rasterizer::new(&scenario, robot.footprint_radius).unwrap();
    let grid = raster.static_grid().clone();
    let res = scenario.resolution;
    let cell = |p: [f64; 2]| grid.nearest_free(grid.clamped_cell(p)).unwrap();
    let (start, goal) = (
        cell([scenario.robot.start[0], scenario.robot.start[1]]),
        cell(scenario.goal.position),
    );
    // 20 walkers across the room, crossing at 0.3–0.6 m/s.
    let size = scenario.size;
    let discs: Vec<MovingDisc> = (0..20)
        .map(|k| {
            let a = k as f64 * 0.314;
            MovingDisc {
                position: [size[0] * (0.1 + 0.04 * k as f64), size[1] * (0.5 + 0.3 * a.sin())],
                velocity: [0.2 * a.cos(), if k % 2 == 0 { 0.3 } else { -0.3 } + 0.015 * k as f64],
                radius: 0.3 + robot.footprint_radius,
            }
        })
        .collect();
    let tick = res / robot.limits.max_linear_speed;
    let cfg = SippConfig::at_tick(tick);
    let mut group = c.benchmark_group("sipp");
    group.bench_function("sipp query, 20 walkers, timeline included", |b| {
        b.iter(|| {
            let timeline = Timeline::predict(&grid, &discs, 0.0, 8.0);
            black_box(sipp(&grid, &timeline, start, goal, 0.0, &cfg).ok())
        })
    });
    let mut marked = grid.clone();
    for i in 0..grid.len() {
        let c: Cell = grid.cell(i);
        let centre = [(c.x as f64 + 0.5) * res, (c.y as f64 + 0.5) * res];
        if discs
            .iter()
            .any(|d| (d.position[0] - centre[0]).hypot(d.position[1] - centre[1]) < d.radius)
        {
            marked.set_blocked(c, true);
        }
    }
    marked.set_blocked(start, false);
    marked.set_blocked(goal, false);
    let mut astar = AStar::new(Connectivity::Eight);
    group.bench_function("astar query, walkers where they are (reference)", |b| {
        b.iter(|| black_box(astar.plan(&marked, start, goal).ok()))
    });
    group.finish();
}

criterion_group!(benches, queries);
criterion_main!(benches);
