//! The heading controller of continuous mode: turns a discrete action (one
//! of the eight compass headings of [`crate::grid::MOVES_8`]) into wheel
//! commands for one control period.
//!
//! Turn rate `ω = k · e` for heading error `e`, clamped to the robot's
//! limit; forward speed `v_nom · max(0, cos e)`, so the robot turns on the
//! spot when the new heading is far off and drives when aligned.

use crate::metrics::wrap_angle;
use crate::robot::{DiffDrive, WheelSpeeds};

/// The heading of action `a` (0 = E, 1 = NE, …, 7 = SE), radians.
pub fn action_heading(a: usize) -> f64 {
    (a % 8) as f64 * std::f64::consts::FRAC_PI_4
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingController {
    /// Heading gain, 1/s.
    pub gain: f64,
    /// Share of the robot's top speed driven when aligned.
    pub nominal_speed: f64,
}

impl Default for HeadingController {
    fn default() -> Self {
        HeadingController {
            gain: 4.0,
            nominal_speed: 1.0,
        }
    }
}

impl HeadingController {
    /// Wheel speeds steering the robot at heading `theta` toward `target`.
    pub fn command(&self, theta: f64, target: f64, robot: &DiffDrive) -> WheelSpeeds {
        let e = wrap_angle(target - theta);
        let lim = robot.limits;
        let w = (self.gain * e).clamp(-lim.max_angular_speed, lim.max_angular_speed);
        let v = self.nominal_speed * lim.max_linear_speed * e.cos().max(0.0);
        let (v, w) = robot.clamp_body(v, w);
        robot.wheel_speeds(v, w)
    }
}
