//! A timeline at the scale of a long crowded episode, built directly.

use gundamq::env::Mode;
use gundamq::replay::timeline::{Frame, Header, RobotBody};
use gundamq::replay::Timeline;
use gundamq::scenario::Shape;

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
