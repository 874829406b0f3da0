//! The physics world against analytic kinematics and its own scripts.

mod common;

use common::worlds::world;
use gundamq::robot::WheelSpeeds;
use gundamq::scenario::script::waypoint_position;
use gundamq::scenario::WaypointMode;
use gundamq::sim::RobotState;

fn drive(w: &mut gundamq::sim::PhysicsWorld, wheels: WheelSpeeds, seconds: f64) -> Vec<RobotState> {
    w.set_wheel_speeds(wheels);
    let n = (seconds / w.scenario.timing.control_period).round() as usize;
    (0..n).map(|_| w.control_step()).collect()
}

#[test]
fn unequal_wheel_speeds_drive_the_analytic_circle() {
    for (robot, wheels) in [
        ("turtlebot3_burger.urdf", WheelSpeeds { left: 4.0, right: 6.0 }),
        ("kobuki.urdf", WheelSpeeds { left: 8.0, right: 12.0 }),
        ("kobuki.urdf", WheelSpeeds { left: 12.0, right: 3.0 }),
        ("platform_600.urdf", WheelSpeeds { left: 3.0, right: 5.0 }),
    ] {
        let mut w = world(robot, [10.0, 10.0, 0.3], "");
        let states = drive(&mut w, wheels, 40.0);
        let b = w.robot.wheel_separation;
        let expected = (b / 2.0) * (wheels.right + wheels.left) / (wheels.right - wheels.left);
        // Skip the acceleration transient (2 s).
        let pts: Vec<[f64; 2]> = states.iter().skip(20).map(|s| [s.x, s.y]).collect();
        let (_, radius) = common::fit_circle(&pts);
        assert!(
            (radius - expected.abs()).abs() < 0.02 * expected.abs(),
            "{robot}: radius {radius}, expected {expected}"
        );
        // Turning left for right > left.
        let turn = states.last().unwrap().omega;
        assert_eq!(turn > 0.0, wheels.right > wheels.left, "{robot}: ω = {turn}");
    }
}

#[test]
fn equal_speeds_drive_straight_at_r_omega_and_opposite_speeds_spin_in_place() {
    let mut w = world("kobuki.urdf", [5.0, 10.0, 0.0], "");
    let states = drive(
        &mut w,
        WheelSpeeds {
            left: 10.0,
            right: 10.0,
        },
        10.0,
    );
    let expected = w.robot.wheel_radius * 10.0;
    let last = states.last().unwrap();
    assert!(
        (last.v - expected).abs() < 1e-3 * expected,
        "v {} vs {expected}",
        last.v
    );
    assert!(
        (last.y - 10.0).abs() < 1e-4 && last.theta.abs() < 1e-4,
        "drifted: {last:?}"
    );
    // Distance over the last 5 s at full speed.
    let mid = &states[49];
    assert!(((last.x - mid.x) / 5.0 - expected).abs() < 1e-3 * expected);

    let mut w = world("kobuki.urdf", [5.0, 10.0, 0.0], "");
    let states = drive(&mut w, WheelSpeeds { left: -6.0, right: 6.0 }, 6.0);
    let last = states.last().unwrap();
    let spin = 2.0 * w.robot.wheel_radius * 6.0 / w.robot.wheel_separation;
    assert!((last.x - 5.0).hypot(last.y - 10.0) < 1e-3, "moved: {last:?}");
    assert!((last.omega - spin).abs() < 1e-3 * spin, "ω {} vs {spin}", last.omega);
}

#[test]
fn measured_accelerations_respect_the_limits() {
    for robot in ["turtlebot3_burger.urdf", "kobuki.urdf", "platform_600.urdf"] {
        let mut w = world(robot, [10.0, 10.0, 0.0], "");
        let lim = w.robot.limits;
        let mut states = drive(
            &mut w,
            WheelSpeeds {
                left: 30.0,
                right: 30.0,
            },
            3.0,
        );
        states.extend(drive(
            &mut w,
            WheelSpeeds {
                left: -30.0,
                right: 30.0,
            },
            3.0,
        ));
        states.extend(drive(&mut w, WheelSpeeds { left: 0.0, right: 0.0 }, 3.0));
        for s in &states {
            assert!(
                s.a.abs() <= lim.max_linear_acceleration * 1.01 + 1e-3,
                "{robot}: a = {}",
                s.a
            );
            assert!(
                s.alpha.abs() <= lim.max_angular_acceleration * 1.01 + 1e-3,
                "{robot}: α = {}",
                s.alpha
            );
            assert!(s.v.abs() <= lim.max_linear_speed * 1.001 + 1e-4, "{robot}: v = {}", s.v);
            assert!(s.v_lateral.abs() < 1e-3, "{robot}: lateral slip {}", s.v_lateral);
        }
        // The limit is reached, not just respected (a fast-accelerating robot
        // reaches top speed within one 0.1 s control period).
        let reachable = lim.max_linear_acceleration.min(lim.max_linear_speed / 0.1);
        assert!(states.iter().any(|s| s.a > 0.9 * reachable), "{robot}");
    }
}

#[test]
fn driving_into_a_wall_is_a_collision_and_the_wall_holds() {
    let mut w = world(
        "kobuki.urdf",
        [5.0, 10.0, 0.0],
        "[[obstacles]]\nkind = \"box\"\ncenter = [8.0, 10.0]\nsize = [1.0, 6.0]\n",
    );
    let states = drive(
        &mut w,
        WheelSpeeds {
            left: 15.0,
            right: 15.0,
        },
        10.0,
    );
    assert!(states.iter().any(|s| s.collision));
    assert!(w.collision_events() >= 1);
    let last = states.last().unwrap();
    // The wall's face is at x = 7.5; the kobuki's radius is 0.176 m.
    assert!(last.x < 7.5 - 0.17 && last.x > 7.0, "x = {}", last.x);
    assert!(last.v.abs() < 0.05, "still pushing through at {}", last.v);
    // And no collision in open space.
    let mut w = world("kobuki.urdf", [5.0, 10.0, 0.0], "");
    assert!(drive(
        &mut w,
        WheelSpeeds {
            left: 15.0,
            right: 15.0
        },
        5.0
    )
    .iter()
    .all(|s| !s.collision));
}

#[test]
fn the_robot_pushes_a_dynamic_obstacle_but_not_a_kinematic_one() {
    let cart = |body: &str| {
        format!(
            "[[moving]]\nshape = {{ kind = \"box\", size = [0.5, 0.5] }}\nscript = {{ kind = \"still\", position = [7.0, 10.0] }}\n{body}"
        )
    };
    let mut w = world(
        "platform_600.urdf",
        [5.0, 10.0, 0.0],
        &cart("body = \"dynamic\"\nmass = 5.0\n"),
    );
    drive(&mut w, WheelSpeeds { left: 8.0, right: 8.0 }, 6.0);
    let pushed = w.obstacles().next().unwrap().position;
    assert!(pushed[0] > 8.0, "cart at {pushed:?}");
    let mut w = world("platform_600.urdf", [5.0, 10.0, 0.0], &cart(""));
    drive(&mut w, WheelSpeeds { left: 8.0, right: 8.0 }, 6.0);
    let held = w.obstacles().next().unwrap().position;
    assert!((held[0] - 7.0).abs() < 1e-5, "kinematic cart moved to {held:?}");
    assert!(w.state().x < 7.0 - 0.25 - 0.39, "robot passed through: {}", w.state().x);
}

#[test]
fn scripted_obstacles_are_where_their_scripts_say_and_appear_on_time() {
    let body = "[[moving]]\nshape = { kind = \"circle\", radius = 0.3 }\n\
                script = { kind = \"waypoints\", points = [[2.0, 2.0], [8.0, 2.0], [8.0, 6.0]], speed = 0.7, mode = \"yoyo\" }\n\
                [[moving]]\nshape = { kind = \"circle\", radius = 0.3 }\nscript = { kind = \"still\", position = [15.0, 15.0] }\n\
                appear = 3.0\ndisappear = 7.5\n";
    let mut w = world("kobuki.urdf", [10.0, 10.0, 0.0], body);
    let pts = [[2.0, 2.0], [8.0, 2.0], [8.0, 6.0]];
    for _ in 0..200 {
        w.control_step();
        let t = w.time();
        let views: Vec<_> = w.obstacles().collect();
        let expected = waypoint_position(&pts, 0.7, WaypointMode::Yoyo, t);
        let p = views[0].position;
        assert!(
            (p[0] - expected[0]).hypot(p[1] - expected[1]) < 1e-4,
            "t = {t}: {p:?} vs {expected:?}"
        );
        assert_eq!(views[1].active, (3.0..7.5).contains(&t), "t = {t}");
    }
}

#[test]
fn same_seed_same_trace_and_another_seed_differs() {
    let body = "[[moving]]\nshape = { kind = \"circle\", radius = 0.4 }\n\
                script = { kind = \"random-walk\", start = [12.0, 10.0], speed = 0.8, turn_every = 0.7 }\n\
                body = \"dynamic\"\nmass = 3.0\n";
    let run = |seed: u64| {
        let s = common::worlds::scenario("kobuki.urdf", [10.0, 10.0, 0.0], body);
        let r = gundamq::robot::DiffDrive::from_urdf(&s.robot.urdf).unwrap();
        let mut w = gundamq::sim::PhysicsWorld::new(&s, &r, seed).unwrap();
        let mut c = gundamq::control::GoalSeek::default();
        let e = gundamq::episode::run_episode(&mut w, &mut c);
        let obstacle = w.obstacles().next().unwrap().position;
        (gundamq::episode::trace_csv(&e.states), obstacle)
    };
    assert_eq!(run(7), run(7));
    assert_ne!(run(7).1, run(8).1);
}
