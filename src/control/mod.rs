//! Controllers: what turns the robot's measured state into wheel commands.

pub mod cell_step;
pub mod dwa;
mod goal_seek;
pub mod heading;
pub mod periodic;
pub mod pure_pursuit;
pub mod safety;
pub mod shield;
pub mod track;
pub mod tracker;

pub use goal_seek::GoalSeek;

use crate::robot::{DiffDrive, WheelSpeeds};
use crate::sim::RobotState;
use crate::{Error, Result};

/// What drives the robot along a global path in continuous mode. The DWA
/// is the default: every grid planner succeeds more often with it on the
/// default suite (docs/design-log.md, "Why the defaults are what they are").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Follower {
    /// Regulated pure pursuit ([`pure_pursuit`]) with the emergency stop.
    PurePursuit,
    /// The Dynamic Window Approach ([`dwa`]) against tracked obstacles.
    #[default]
    Dwa,
}

impl Follower {
    pub const ALL: [Follower; 2] = [Follower::PurePursuit, Follower::Dwa];

    pub fn name(self) -> &'static str {
        match self {
            Follower::PurePursuit => "pure-pursuit",
            Follower::Dwa => "dwa",
        }
    }
}

impl std::str::FromStr for Follower {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Follower::ALL.into_iter().find(|f| f.name() == s).ok_or_else(|| {
            Error::invalid(
                "follower",
                format!("unknown follower `{s}`; expected pure-pursuit or dwa"),
            )
        })
    }
}

/// A feedback controller for a differential-drive robot.
pub trait Controller {
    fn name(&self) -> String;
    /// The wheel speeds to hold for the next control period.
    fn command(&mut self, state: &RobotState, goal: [f64; 2], robot: &DiffDrive) -> WheelSpeeds;
}

/// Holds constant wheel speeds (rad/s), for checking kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantWheels(pub WheelSpeeds);

impl Controller for ConstantWheels {
    fn name(&self) -> String {
        format!("wheels:{},{}", self.0.left, self.0.right)
    }
    fn command(&mut self, _: &RobotState, _: [f64; 2], _: &DiffDrive) -> WheelSpeeds {
        self.0
    }
}

/// Parses `goal-seek` or `wheels:LEFT,RIGHT`.
pub fn parse_controller(s: &str) -> Result<Box<dyn Controller>> {
    if s == "goal-seek" {
        return Ok(Box::new(GoalSeek::default()));
    }
    if let Some(rest) = s.strip_prefix("wheels:") {
        let parts: Vec<&str> = rest.split(',').map(str::trim).collect();
        if let [l, r] = parts.as_slice() {
            if let (Ok(left), Ok(right)) = (l.parse::<f64>(), r.parse::<f64>()) {
                if left.is_finite() && right.is_finite() {
                    return Ok(Box::new(ConstantWheels(WheelSpeeds { left, right })));
                }
            }
        }
        return Err(Error::invalid(
            "controller",
            format!("`{s}`: expected wheels:LEFT,RIGHT in rad/s, e.g. wheels:5,6"),
        ));
    }
    Err(Error::invalid(
        "controller",
        format!("unknown controller `{s}`; expected goal-seek or wheels:LEFT,RIGHT"),
    ))
}
