//! Seeded script phases: each seed starts the scripted traffic at another
//! moment of its cycle, the same in the physics and the grid world, and
//! the episode runs on from there; seed 0 and `as-written` keep the file's.

mod common;

use gundamq::robot::DiffDrive;
use gundamq::scenario::script::waypoint_position;
use gundamq::scenario::{script_phase, Phases, Scenario, Script, WaypointMode};
use gundamq::sim::{GridWorld, PhysicsWorld};
use std::path::Path;

/// Traffic with the quirks of real scenes: a loop whose last point is not
/// its first (the loop closes itself), a back-and-forth door, a cart that
/// bounces between shelves, a random walker, a parked cart, a one-way
/// walker and a person who comes in after 3 s.
const TRAFFIC: &str = r#"
[[obstacles]]
kind = "box"
center = [10.0, 4.0]
size = [6.0, 1.0]

[[moving]]
name = "runner"
shape = { kind = "circle", radius = 0.25 }
script = { kind = "waypoints", points = [[3.0, 8.0], [15.0, 8.0], [15.0, 12.0]], speed = 0.7, mode = "loop" }

[[moving]]
name = "door"
shape = { kind = "box", size = [0.15, 1.2] }
script = { kind = "waypoints", points = [[18.0, 6.0], [18.0, 4.0]], speed = 0.25, mode = "yoyo" }

[[moving]]
name = "cart"
shape = { kind = "box", size = [0.7, 0.5] }
script = { kind = "bounce", start = [2.0, 2.0], velocity = [0.3, 0.2] }

[[moving]]
name = "wanderer"
shape = { kind = "circle", radius = 0.3 }
script = { kind = "random-walk", start = [10.0, 15.0], speed = 0.5 }

[[moving]]
name = "parked"
shape = { kind = "box", size = [1.0, 0.6] }
script = { kind = "still", position = [5.0, 17.0] }

[[moving]]
name = "leaver"
shape = { kind = "circle", radius = 0.25 }
script = { kind = "waypoints", points = [[12.0, 17.0], [17.0, 17.0]], speed = 0.5, mode = "once" }

[[moving]]
name = "latecomer"
shape = { kind = "circle", radius = 0.25 }
script = { kind = "waypoints", points = [[6.0, 12.0], [6.0, 15.0]], speed = 0.4, mode = "yoyo" }
appear = 3.0
"#;

fn traffic(phases: Phases) -> Scenario {
    let mut s = common::worlds::scenario("kobuki.urdf", [1.0, 10.0, 0.0], TRAFFIC);
    s.phases = phases;
    s
}

fn physics(s: &Scenario, seed: u64) -> PhysicsWorld {
    let r = DiffDrive::from_urdf_with(&s.robot.urdf, &s.robot.options).unwrap();
    PhysicsWorld::new(s, &r, seed).unwrap()
}

/// A cycle worked out here from the points: a loop's perimeter with the
/// closing leg, or a yoyo's length there and back, over the speed.
fn cycle(points: &[[f64; 2]], speed: f64, mode: WaypointMode) -> f64 {
    let leg = |a: [f64; 2], b: [f64; 2]| (b[0] - a[0]).hypot(b[1] - a[1]);
    let open: f64 = points.windows(2).map(|w| leg(w[0], w[1])).sum();
    match mode {
        WaypointMode::Loop => (open + leg(points[points.len() - 1], points[0])) / speed,
        WaypointMode::Yoyo => 2.0 * open / speed,
        WaypointMode::Once => 0.0,
    }
}

fn close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol
}

#[test]
fn seeded_phases_shift_only_cyclic_scripts_within_one_cycle() {
    let s = traffic(Phases::Seeded);
    let limit = s.timing.time_limit;
    let mut seen = vec![Vec::new(); s.moving.len()];
    for seed in 1..=20 {
        for (i, m) in s.moving.iter().enumerate() {
            let phase = script_phase(&m.script, Phases::Seeded, seed, i, limit);
            assert_eq!(
                phase,
                script_phase(&m.script, Phases::Seeded, seed, i, limit),
                "seeded draws repeat"
            );
            match &m.script {
                Script::Waypoints { points, speed, mode } if *mode != WaypointMode::Once => {
                    let c = cycle(points, *speed, *mode);
                    assert!((0.0..c).contains(&phase), "{}: phase {phase} outside [0, {c})", m.name);
                    // The cycle is one: a whole one later the script is where it was.
                    let at = |t| waypoint_position(points, *speed, *mode, t);
                    assert!(close(at(phase), at(phase + c), 1e-9), "{}", m.name);
                }
                Script::Bounce { .. } => assert!((0.0..limit).contains(&phase), "bounce phase {phase}"),
                _ => assert_eq!(
                    phase, 0.0,
                    "{}: a script with no cycle (or a random one) is not shifted",
                    m.name
                ),
            }
            seen[i].push(phase);
        }
    }
    for (m, phases) in s.moving.iter().zip(&seen) {
        let distinct = phases.iter().filter(|&&p| p != phases[0]).count();
        let cyclic = matches!(&m.script, Script::Bounce { .. })
            || matches!(&m.script, Script::Waypoints { mode, .. } if *mode != WaypointMode::Once);
        assert_eq!(distinct > 0, cyclic, "{}: phases over 20 seeds {phases:?}", m.name);
    }
    for (i, m) in s.moving.iter().enumerate() {
        assert_eq!(
            script_phase(&m.script, Phases::Seeded, 0, i, limit),
            0.0,
            "seed 0 is as written"
        );
        assert_eq!(script_phase(&m.script, Phases::AsWritten, 7, i, limit), 0.0);
    }
}

#[test]
fn both_worlds_start_the_traffic_at_its_phase_and_run_on_from_there() {
    let s = traffic(Phases::Seeded);
    let limit = s.timing.time_limit;
    for seed in [1, 2, 5] {
        let mut w = physics(&s, seed);
        let mut g = GridWorld::new(&s, 0.2, seed).unwrap();
        // Over 5 s, every 0.5 s: each waypoint script is where its closed
        // form puts it at the phase plus the episode's clock.
        for step in 0..=10 {
            let t = w.time();
            assert!((t - g.time()).abs() < 1e-9 && (t - 0.5 * step as f64).abs() < 1e-9);
            let views: Vec<_> = w.obstacles().collect();
            let grid = g.obstacle_positions();
            for (i, m) in s.moving.iter().enumerate() {
                if let Script::Waypoints { points, speed, mode } = &m.script {
                    let phase = script_phase(&m.script, Phases::Seeded, seed, i, limit);
                    let want = waypoint_position(points, *speed, *mode, phase + t);
                    // (An inactive body is disabled and goes unmoved till it appears.)
                    assert!(
                        !m.active(t) || close(views[i].position, want, 2e-4),
                        "seed {seed} {} t {t}: physics {:?}, script {want:?}",
                        m.name,
                        views[i].position
                    );
                    // Appear/disappear keep the episode's clock.
                    assert_eq!(views[i].active, m.active(t), "{} at {t}", m.name);
                    assert_eq!(grid[i].is_some(), m.active(t), "{} at {t}", m.name);
                    if let Some(p) = grid[i] {
                        assert!(
                            close(p, want, 1e-6),
                            "seed {seed} {} t {t}: grid {p:?}, script {want:?}",
                            m.name
                        );
                    }
                }
            }
            // The bounced-ahead cart stays in the world and out of the shelf.
            let cart = views[2].position;
            assert!(
                cart[0] > 0.0 && cart[0] < 20.0 && cart[1] > 0.0 && cart[1] < 20.0,
                "{cart:?}"
            );
            assert!(
                !s.in_static_obstacle(cart),
                "seed {seed}: cart inside the shelf at {cart:?}"
            );
            for _ in 0..5 {
                w.control_step();
            }
            g.advance(0.5);
        }
    }
    // The cart was run ahead, not left at its start, for some seed.
    let start = [2.0, 2.0];
    assert!((1..6).any(|seed| !close(physics(&s, seed).obstacles().nth(2).unwrap().position, start, 1e-3)));
}

#[test]
fn as_written_seeds_repeat_the_traffic_and_seeded_ones_do_not() {
    let positions = |s: &Scenario, seed| {
        let mut w = physics(s, seed);
        for _ in 0..20 {
            w.control_step();
        }
        // The scripted ones, not the random walker (index 3), which every seed varies anyway.
        w.obstacles()
            .enumerate()
            .filter(|(i, _)| *i != 3)
            .map(|(_, o)| o.position)
            .collect::<Vec<_>>()
    };
    let written = traffic(Phases::AsWritten);
    assert_eq!(positions(&written, 1), positions(&written, 4));
    let seeded = traffic(Phases::Seeded);
    assert_eq!(
        positions(&seeded, 0),
        positions(&written, 4),
        "seed 0 is the world as written"
    );
    assert_ne!(positions(&seeded, 1), positions(&seeded, 4));
    assert_eq!(
        positions(&seeded, 4),
        positions(&seeded, 4),
        "the same seed, the same episode"
    );
    // A reset grid world starts the same episode as a new one.
    let mut g = GridWorld::new(&seeded, 0.2, 1).unwrap();
    g.advance(3.0);
    g.reset(6);
    assert_eq!(
        g.obstacle_positions(),
        GridWorld::new(&seeded, 0.2, 6).unwrap().obstacle_positions()
    );
}

#[test]
fn scenario_files_choose_their_phases_and_bad_names_are_refused() {
    let text = |phases: &str| {
        format!(
            "{phases}[world]\nsize = [10.0, 10.0]\nresolution = 0.1\n[robot]\nurdf = {:?}\nstart = [1.0, 1.0, 0.0]\n\
             [goal]\nposition = [9.0, 9.0]\n",
            common::worlds::robot_path("kobuki.urdf").display().to_string()
        )
    };
    let load = |t: &str| Scenario::from_toml(t, Path::new("w.toml"));
    assert_eq!(load(&text("")).unwrap().phases, Phases::AsWritten);
    assert_eq!(load(&text("phases = \"seeded\"\n")).unwrap().phases, Phases::Seeded);
    assert_eq!(
        load(&text("phases = \"as-written\"\n")).unwrap().phases,
        Phases::AsWritten
    );
    let e = load(&text("phases = \"shuffled\"\n")).unwrap_err().to_string();
    assert!(e.starts_with("w.toml:1"), "{e}");
    assert!(e.contains("unknown variant `shuffled`") && e.contains("seeded"), "{e}");
    assert_eq!("seeded".parse::<Phases>().unwrap(), Phases::Seeded);
    let e = "random".parse::<Phases>().unwrap_err().to_string();
    assert!(
        e.contains("`random` is not a phase rule; use as-written or seeded"),
        "{e}"
    );
}
