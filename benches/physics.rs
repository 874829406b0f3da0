//! Physics stepping and rasterization speed.
//!
//! `cargo bench --bench physics`. Worlds are built in code: 20 m × 20 m at
//! 0.1 m cells, eight static boxes, the Kobuki-sized robot driving a curve,
//! and N moving obstacles (a third each waypoint loops, bouncers and random
//! walkers, kinematic). Reported per control period (0.1 s = 5 physics
//! steps of 0.02 s); the real-time factor is 0.1 s divided by that time.

use criterion::{criterion_group, criterion_main, Criterion};
use gundamq::robot::{DiffDrive, WheelSpeeds};
use gundamq::scenario::Scenario;
use gundamq::sim::{PhysicsWorld, Rasterizer, Window};
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

fn world_text(moving: usize) -> String {
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/kobuki.urdf");
    let mut t = format!(
        "[world]\nsize = [20.0, 20.0]\nresolution = 0.1\n[robot]\nurdf = {:?}\nstart = [10.0, 10.0, 0.0]\n\
         [goal]\nposition = [19.0, 19.0]\n",
        robot.display().to_string()
    );
    for (x, y) in [
        (3.0, 3.0),
        (3.0, 17.0),
        (17.0, 3.0),
        (17.0, 17.0),
        (6.0, 10.0),
        (14.0, 10.0),
        (10.0, 5.0),
        (10.0, 15.0),
    ] {
        t += &format!("[[obstacles]]\nkind = \"box\"\ncenter = [{x}, {y}]\nsize = [1.5, 0.8]\n");
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    for i in 0..moving {
        // Rings around the centre keep starts clear of the boxes and robot.
        let a = i as f64 * 2.39996;
        let r = 4.0 + 4.5 * (i as f64 / moving.max(1) as f64);
        let (x, y) = (10.0 + r * a.cos(), 10.0 + r * a.sin());
        let script = match i % 3 {
            0 => format!(
                "{{ kind = \"waypoints\", points = [[{x}, {y}], [{}, {y}]], speed = 0.5, mode = \"yoyo\" }}",
                (x + 1.5).min(19.5)
            ),
            1 => format!(
                "{{ kind = \"bounce\", start = [{x}, {y}], velocity = [{}, {}] }}",
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5)
            ),
            _ => format!("{{ kind = \"random-walk\", start = [{x}, {y}], speed = 0.4, turn_every = 1.5 }}"),
        };
        t += &format!("[[moving]]\nshape = {{ kind = \"circle\", radius = 0.25 }}\nscript = {script}\n");
    }
    t
}

fn build(moving: usize) -> PhysicsWorld {
    let s = Scenario::from_toml(&world_text(moving), Path::new("bench.toml")).unwrap();
    let r = DiffDrive::from_urdf(&s.robot.urdf).unwrap();
    let mut w = PhysicsWorld::new(&s, &r, 0).unwrap();
    w.set_wheel_speeds(WheelSpeeds { left: 8.0, right: 10.0 });
    w
}

fn physics(c: &mut Criterion) {
    let mut group = c.benchmark_group("physics control period (5 steps)");
    for n in [0, 20, 100] {
        let mut w = build(n);
        group.bench_function(format!("{n} moving"), |b| b.iter(|| black_box(w.control_step())));
    }
    group.finish();

    let mut group = c.benchmark_group("rasterize (20 moving)");
    let mut w = build(20);
    for _ in 0..10 {
        w.control_step();
    }
    let raster = Rasterizer::new(&w.scenario, 0.0).unwrap();
    group.bench_function("static layer (once per world)", |b| {
        b.iter(|| black_box(Rasterizer::new(&w.scenario, 0.0).unwrap()))
    });
    group.bench_function("full grid 200x200", |b| b.iter(|| black_box(raster.full_grid(&w))));
    let mut win = Window::default();
    for size in [16, 64] {
        group.bench_function(format!("window {size}x{size}"), |b| {
            b.iter(|| raster.window(&w, size, &mut win))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("real-time factor");
    group.bench_function("control period + 64x64 window, 20 moving", |b| {
        b.iter(|| {
            w.control_step();
            raster.window(&w, 64, &mut win);
        })
    });
    group.finish();

    // The headline figure, measured directly over 100 simulated seconds.
    let mut w = build(20);
    let t0 = Instant::now();
    for _ in 0..1000 {
        w.control_step();
        raster.window(&w, 64, &mut win);
    }
    let wall = t0.elapsed().as_secs_f64();
    eprintln!(
        "real-time factor (1 robot + 20 moving + 64x64 window per 0.1 s): {:.0}x ({:.1} s simulated in {:.3} s)",
        w.time() / wall,
        w.time(),
        wall
    );
}

criterion_group!(benches, physics);
criterion_main!(benches);
