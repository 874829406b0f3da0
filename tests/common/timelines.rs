//! A timeline at the scale of a long crowded episode, built directly.

use gundamq::env::Mode;
use gundamq::episode::{run_episode_observed, Episode};
use gundamq::replay::timeline::{Frame, Header, Metrics, RobotBody};
use gundamq::replay::{Recorder, Timeline};
use gundamq::scenario::{Scenario, Shape};
use gundamq::sim::PhysicsWorld;

/// The Kobuki in `worlds/empty.toml` driven backwards at full wheel speed
/// into the border wall, recorded: its contacts are collision events.
pub fn wall_hit() -> (Episode, Timeline) {
    let s = Scenario::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/empty.toml")).unwrap();
    let robot = s.robot.load().unwrap();
    let mut world = PhysicsWorld::new(&s, &robot, 0).unwrap();
    let mut controller = gundamq::control::parse_controller("wheels:-8,-8").unwrap();
    let mut rec = Recorder::new(&s, &robot, ("wheels", Mode::Continuous, 0));
    let episode = run_episode_observed(&mut world, controller.as_mut(), &mut |w| {
        rec.physics(w, &w.state(), None)
    });
    let timeline = rec.close(Metrics::of_summary(&episode.summary));
    (episode, timeline)
}

/// A 200 s episode at 10 Hz among 100 moving obstacles circling a 40 m world.
pub fn crowded() -> Timeline {
    let movers = 100;
    let mut t = Timeline::new(Header {
        scenario: "crowd".into(),
        method: "astar".into(),
        mode: Mode::Continuous,
        seed: 0,
        size: [40.0, 40.0],
        resolution: 0.25,
        statics: Vec::new(),
        movers: vec![Shape::Circle { radius: 0.3 }; movers],
        robot: RobotBody {
            name: "r".into(),
            radius: 0.2,
        },
        goal: [39.0, 39.0],
        goal_tolerance: 0.3,
    });
    for k in 0..2000 {
        let s = k as f32 * 0.1;
        let circling = |i: usize| {
            let a = s * 0.1 + i as f32;
            Some([20.0 + 15.0 * a.cos(), 20.0 + 15.0 * a.sin(), s])
        };
        t.frames.push(Frame {
            t: s,
            pose: [0.1 * s + 0.5, 0.1 * s + 0.5, 0.3 * s.sin()],
            v: 0.5,
            omega: 0.1,
            wheels: Some([3.1, 3.3]),
            movers: (0..movers).map(circling).collect(),
            decision: None,
        });
    }
    t
}
