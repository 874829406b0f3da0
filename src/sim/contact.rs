//! Who hit whom: each contact the robot makes, with what it touched and
//! how fast each side was closing the gap when it began.
//!
//! A contact starts when the robot touches something it was not touching.
//! Its **closing speeds** are the robot's own velocity and the obstacle's
//! own (its script's) velocity, just before the contact, along the unit
//! normal `n` from the robot toward the obstacle: `robot = v_robot · n`,
//! `obstacle = −v_obstacle · n`. The robot **drove in** when it closed
//! faster than the obstacle did; the two **met** when both closed and the
//! obstacle faster (head-on with a faster walker); otherwise the robot
//! **was struck**: standing, or moving and caught from the side or behind.
//! A static obstacle never closes, so touching one is always driving in.
//! One kind comes before these: an obstacle that **appeared on** the robot
//! (the contact began within a step of its `appear` time, where the robot
//! stood or drove), which nothing could have seen coming.
//! Crowd-navigation benchmarks draw the same line between collisions the
//! robot causes and the ones it suffers; success counts both. The robot's
//! closing speed is its linear velocity only: a box-shaped footprint that
//! turns in place sweeps its corners into things without closing.
//! Success, which counts every contact, does not depend on the kinds.

use serde::{Deserialize, Serialize};

/// What a contact touched: something static (an obstacle or the world's
/// border) or a moving obstacle by its name. Written as the name, or
/// `static`; the validator keeps `static` from naming a moving obstacle.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Touched {
    Static,
    Moving(String),
}

impl Touched {
    /// What the records and pictures call it.
    pub fn name(&self) -> &str {
        match self {
            Touched::Static => STATIC_NAME,
            Touched::Moving(name) => name,
        }
    }
}

pub use crate::scenario::world_file::STATIC_NAME;

impl std::fmt::Display for Touched {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Touched {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl From<&str> for Touched {
    fn from(name: &str) -> Self {
        Touched::from(name.to_string())
    }
}

impl From<String> for Touched {
    fn from(name: String) -> Self {
        if name == STATIC_NAME {
            Touched::Static
        } else {
            Touched::Moving(name)
        }
    }
}

/// Below this closing speed the robot counts as not closing, m/s (the
/// same as a standing robot's [`crate::sim::physics::STILL_SPEED`]).
const CLOSING: f64 = 0.01;

/// Who closed the gap of a contact (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactKind {
    Appeared,
    DroveIn,
    Met,
    Struck,
}

/// One contact's start.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Contact {
    /// Where the robot was, m.
    pub at: [f64; 2],
    /// What it touched.
    pub with: Touched,
    /// How fast the robot closed the gap, m/s (negative: moving away).
    pub robot_closing: f64,
    /// How fast the obstacle closed it, m/s.
    pub obstacle_closing: f64,
    /// The obstacle came into existence on the robot (see the module doc).
    pub appeared: bool,
}

impl Contact {
    /// A contact at `at` with `with`, from the two velocities and the unit
    /// normal `n` from the robot toward what it touched.
    pub fn new(
        at: [f64; 2],
        with: Touched,
        robot_velocity: [f64; 2],
        obstacle_velocity: [f64; 2],
        n: [f64; 2],
    ) -> Self {
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        Contact {
            at,
            with,
            // + 0.0 turns a still side's −0 into 0.
            robot_closing: dot(robot_velocity, n) + 0.0,
            obstacle_closing: -dot(obstacle_velocity, n) + 0.0,
            appeared: false,
        }
    }

    /// True when the robot closed faster than what it touched.
    pub fn robot_drove_in(&self) -> bool {
        self.robot_closing > self.obstacle_closing
    }

    /// Appeared on the robot, drove in, met, or struck.
    pub fn kind(&self) -> ContactKind {
        if self.appeared {
            ContactKind::Appeared
        } else if self.robot_drove_in() {
            ContactKind::DroveIn
        } else if self.robot_closing > CLOSING {
            ContactKind::Met
        } else {
            ContactKind::Struck
        }
    }
}

/// The unit vector from `from` toward `to`, or `fallback` when they
/// coincide.
pub fn unit_toward(from: [f64; 2], to: [f64; 2], fallback: [f64; 2]) -> [f64; 2] {
    let d = [to[0] - from[0], to[1] - from[1]];
    let n = d[0].hypot(d[1]);
    if n > 1e-9 {
        [d[0] / n, d[1] / n]
    } else {
        fallback
    }
}

/// Records written before contacts said who they were with held only the
/// robot's position: read those as contacts with `unknown` at closing
/// speeds 0 (neither drove in).
impl<'de> Deserialize<'de> for Contact {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        struct Full {
            at: [f64; 2],
            with: String,
            robot_closing: f64,
            obstacle_closing: f64,
            #[serde(default)]
            appeared: bool,
        }
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Either {
            Full(Full),
            Position([f64; 2]),
        }
        Ok(match Either::deserialize(d)? {
            Either::Full(f) => Contact {
                at: f.at,
                with: f.with.into(),
                robot_closing: f.robot_closing,
                obstacle_closing: f.obstacle_closing,
                appeared: f.appeared,
            },
            Either::Position(at) => Contact {
                at,
                with: Touched::Moving("unknown".into()),
                robot_closing: 0.0,
                obstacle_closing: 0.0,
                appeared: false,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closing_speeds_say_who_drove_in() {
        // The robot at 0.5 m/s east into a walker standing east of it.
        let c = Contact::new(
            [0.0, 0.0],
            Touched::Moving("w".into()),
            [0.5, 0.0],
            [0.0, 0.0],
            [1.0, 0.0],
        );
        assert_eq!((c.robot_closing, c.obstacle_closing), (0.5, 0.0));
        assert!(c.robot_drove_in());
        assert_eq!(c.kind(), ContactKind::DroveIn);
        // A cyclist at 2 m/s from behind catching a robot at 0.3 m/s.
        let c = Contact::new(
            [0.0, 0.0],
            Touched::Moving("c".into()),
            [0.3, 0.0],
            [2.0, 0.0],
            [-1.0, 0.0],
        );
        assert!((c.robot_closing + 0.3).abs() < 1e-12 && (c.obstacle_closing - 2.0).abs() < 1e-12);
        assert!(!c.robot_drove_in());
        assert_eq!(c.kind(), ContactKind::Struck);
        // Head-on with a faster runner: they met.
        let c = Contact::new(
            [0.0, 0.0],
            Touched::Moving("r".into()),
            [0.2, 0.0],
            [-0.7, 0.0],
            [1.0, 0.0],
        );
        assert!(!c.robot_drove_in());
        assert_eq!(c.kind(), ContactKind::Met);
        // Head-on with a slower one: the robot drove in.
        let c = Contact::new(
            [0.0, 0.0],
            Touched::Moving("r".into()),
            [0.7, 0.0],
            [-0.2, 0.0],
            [1.0, 0.0],
        );
        assert_eq!(c.kind(), ContactKind::DroveIn);
        // A walker crossing square to the robot's heading, hit on its side:
        // its velocity is along the normal, the robot's is not.
        let c = Contact::new([0.0, 0.0], "x".into(), [0.4, 0.0], [0.0, -1.0], [0.0, 1.0]);
        assert!(c.robot_closing.abs() < 1e-12 && (c.obstacle_closing - 1.0).abs() < 1e-12);
        // Whatever the speeds, an obstacle that appeared on the robot comes first.
        let c = Contact {
            appeared: true,
            ..Contact::new([0.0, 0.0], "v".into(), [0.5, 0.0], [0.0, 0.0], [1.0, 0.0])
        };
        assert_eq!(c.kind(), ContactKind::Appeared);
        assert_eq!(unit_toward([1.0, 1.0], [1.0, 1.0], [0.0, 1.0]), [0.0, 1.0]);
        assert_eq!(unit_toward([0.0, 0.0], [3.0, 4.0], [1.0, 0.0]), [0.6, 0.8]);
    }

    #[test]
    fn old_records_read_as_positions() {
        let old: Vec<Contact> = serde_json::from_str("[[1.5, 2.0]]").unwrap();
        assert_eq!(old[0].at, [1.5, 2.0]);
        assert_eq!(old[0].with.name(), "unknown");
        let c = Contact::new([1.0, 2.0], "cart".into(), [0.5, 0.0], [0.0, 0.0], [1.0, 0.0]);
        let back: Contact = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
        assert_eq!(back, c);
    }
}
