//! One 360-beam scan in a 20 m room with 20 moving obstacles (walkers and
//! carts) and the static shapes of `warehouse`, and then the real-time
//! factor of the same world stepped with a 10 Hz scan beside the same
//! world stepped without one (the reference measured in the same run),
//! printed. Targets (issue 43): a scan ≤ 50 µs on one core; the world with
//! its scanner ≥ 1 000× real time.

use criterion::{criterion_group, criterion_main, Criterion};
use gundamq::scenario::Scenario;
use gundamq::sim::lidar::{Lidar, LidarConfig};
use gundamq::sim::PhysicsWorld;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

/// A 20 m room with boxes, and 20 movers looping round it at 0.4–0.9 m/s.
fn twenty_movers() -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut text = format!(
        "name = \"twenty\"\n[world]\nsize = [20.0, 20.0]\nresolution = 0.1\n[timing]\ntime_limit = 600.0\n\
         [robot]\nurdf = {:?}\nstart = [10.0, 10.0, 0.0]\n[goal]\nposition = [18.0, 18.0]\n",
        root.join("robots/turtlebot3_burger.urdf").display().to_string()
    );
    for (x, y) in [
        (4.0, 4.0),
        (16.0, 4.0),
        (4.0, 16.0),
        (16.0, 16.0),
        (10.0, 3.0),
        (3.0, 10.0),
    ] {
        text += &format!("[[obstacles]]\nkind = \"box\"\ncenter = [{x}, {y}]\nsize = [1.5, 1.0]\n");
    }
    for k in 0..20 {
        let r = 2.0 + 0.3 * k as f64;
        let a = k as f64 * 0.9;
        let p = |t: f64| [10.0 + r * (a + t).cos(), 10.0 + r * (a + t).sin()];
        let pts: Vec<String> = (0..6).map(|i| format!("{:?}", p(i as f64 * 1.047))).collect();
        let shape = if k % 2 == 0 {
            "{ kind = \"circle\", radius = 0.3 }".to_string()
        } else {
            "{ kind = \"box\", size = [1.0, 0.6] }".to_string()
        };
        text += &format!(
            "[[moving]]\nshape = {shape}\nscript = {{ kind = \"waypoints\", points = [{}], speed = {}, mode = \"loop\" }}\n",
            pts.join(", "),
            0.4 + 0.025 * k as f64
        );
    }
    Scenario::from_toml(&text, Path::new("twenty.toml")).expect("the bench world loads")
}

fn scans(c: &mut Criterion) {
    let scenario = twenty_movers();
    let robot = scenario.robot.load().unwrap();
    let world = PhysicsWorld::new(&scenario, &robot, 0).unwrap();
    let config = LidarConfig {
        range_max: 12.0,
        ..LidarConfig::default()
    };
    let mut lidar = Lidar::new(config, 0).unwrap();
    c.bench_function("lidar: one 360-beam scan, 20 movers", |b| {
        b.iter(|| black_box(lidar.scan(&world)))
    });
    // The real-time factor of 60 simulated seconds, with and without a 10 Hz scanner.
    let run = |with_lidar: bool| {
        let mut world = PhysicsWorld::new(&scenario, &robot, 0).unwrap();
        let mut lidar = Lidar::new(LidarConfig { rate: 10.0, ..config }, 0).unwrap();
        let t0 = Instant::now();
        let mut next_scan = 0.0;
        while world.time() < 60.0 {
            world.control_step();
            if with_lidar && world.time() >= next_scan - 1e-9 {
                black_box(lidar.scan(&world));
                next_scan += lidar.period();
            }
        }
        world.time() / t0.elapsed().as_secs_f64()
    };
    let (without, with) = (run(false), run(true));
    println!(
        "real-time factor, 20 movers, 60 s: {without:.0}x without a scanner, {with:.0}x with a 10 Hz 360-beam scanner ({:.2} of the reference)",
        with / without
    );
}

criterion_group!(benches, scans);
criterion_main!(benches);
