//! The cell-step controller: drives a grid-trained policy's move (one
//! cell in one of eight directions) on the physics robot, so that each
//! decision means in continuous mode what it meant in training.
//!
//! Turn rate `ω = k · e` for heading error `e` to the target point, capped
//! by the robot's limit and by `√(2·α·|e|)` for its angular acceleration
//! limit `α`, so that a turn on the spot stops on the heading instead of
//! swinging past it (the drive ramps its speed at `α`). The robot drives only once roughly aligned
//! (`|e| < align`, else it turns on the spot), at the cruise speed times
//! `cos e`; when told to stop at the target it brakes on the profile
//! `v ≤ √(2·a·d)` of its own acceleration limit `a`, so it halts there
//! without overshoot. The next decision falls due at the braking distance
//! `v²/2a` before the target (see
//! [`ActionMeaning::CellMove`](crate::env::ActionMeaning::CellMove)), so
//! the robot can still stop there if that decision turns it round.

use crate::metrics::wrap_angle;
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::sim::RobotState;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellStep {
    /// Forward speed when aligned, m/s (capped at the robot's limit; the
    /// default is the Kobuki's top speed, the speed grid mode's clock uses).
    pub cruise_speed: f64,
    /// Heading gain, 1/s.
    pub heading_gain: f64,
    /// Heading error above which the robot turns on the spot, rad.
    pub align: f64,
}

impl Default for CellStep {
    fn default() -> Self {
        CellStep {
            cruise_speed: 0.7,
            heading_gain: 4.0,
            align: 0.5,
        }
    }
}

impl CellStep {
    /// The cruise speed the robot's limits allow, m/s.
    pub fn speed(&self, robot: &DiffDrive) -> f64 {
        self.cruise_speed.min(robot.limits.max_linear_speed)
    }

    /// Distance from the target at which the robot, cruising, must start
    /// braking to stop on it (plus a 2 cm margin), m: where the next
    /// decision is taken.
    pub fn decision_distance(&self, robot: &DiffDrive) -> f64 {
        let v = self.speed(robot);
        v * v / (2.0 * robot.limits.max_linear_acceleration) + 0.02
    }

    /// Wheel speeds for the next control period toward `target`; with
    /// `stop` the robot brakes to rest on it.
    pub fn command(&self, s: &RobotState, target: [f64; 2], stop: bool, robot: &DiffDrive) -> WheelSpeeds {
        let (dx, dy) = (target[0] - s.x, target[1] - s.y);
        let d = dx.hypot(dy);
        let lim = robot.limits;
        let e = if d < 1e-3 {
            0.0
        } else {
            wrap_angle(dy.atan2(dx) - s.theta)
        };
        // 0.8 of the limits: the drive ramps toward the command one physics step late.
        let brake = (2.0 * 0.8 * lim.max_angular_acceleration * e.abs()).sqrt();
        let omega = e.signum() * (self.heading_gain * e.abs()).min(brake).min(lim.max_angular_speed);
        let mut v = if e.abs() < self.align {
            self.speed(robot) * e.cos()
        } else {
            0.0
        };
        if stop {
            v = v.min((2.0 * 0.8 * lim.max_linear_acceleration * d).sqrt());
        }
        let (v, omega) = robot.clamp_body(v, omega);
        robot.wheel_speeds(v, omega)
    }
}
