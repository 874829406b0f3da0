//! Goal seeking without a planner: turn toward the goal and drive.
//!
//! Turn rate `ω = k·e` for heading error `e` (clamped to the robot's limit);
//! forward speed `v_max · max(0, cos e) · min(1, d / slow_radius)`, so the
//! robot turns on the spot when facing away and slows near the goal. It
//! knows nothing of obstacles: it is the calibration baseline.

use super::Controller;
use crate::metrics::wrap_angle;
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::sim::RobotState;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalSeek {
    /// Heading gain, 1/s.
    pub heading_gain: f64,
    /// Distance below which the robot slows down, m.
    pub slow_radius: f64,
}

impl Default for GoalSeek {
    fn default() -> Self {
        GoalSeek {
            heading_gain: 3.0,
            slow_radius: 0.5,
        }
    }
}

impl Controller for GoalSeek {
    fn name(&self) -> String {
        "goal-seek".into()
    }

    fn command(&mut self, s: &RobotState, goal: [f64; 2], robot: &DiffDrive) -> WheelSpeeds {
        let (dx, dy) = (goal[0] - s.x, goal[1] - s.y);
        let d = dx.hypot(dy);
        let e = wrap_angle(dy.atan2(dx) - s.theta);
        let lim = robot.limits;
        let omega = (self.heading_gain * e).clamp(-lim.max_angular_speed, lim.max_angular_speed);
        let v = lim.max_linear_speed * e.cos().max(0.0) * (d / self.slow_radius).min(1.0);
        let (v, omega) = robot.clamp_body(v, omega);
        robot.wheel_speeds(v, omega)
    }
}
