//! The differential-drive robot model and its kinematics.
//!
//! Wheel angular speeds `ω_l`, `ω_r` (rad/s) of radius `r` separated by `b`
//! give the body's forward speed and turn rate (no lateral slip):
//! `v = r (ω_r + ω_l) / 2`, `ω = r (ω_r − ω_l) / b`. Constant, unequal wheel
//! speeds drive a circle of radius `v / ω = (b/2)(ω_r + ω_l)/(ω_r − ω_l)`.
//! The body frame's origin is the midpoint of the wheel axle, x forward.

use super::Limits;
use serde::Serialize;

/// Left and right wheel angular speeds, rad/s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct WheelSpeeds {
    pub left: f64,
    pub right: f64,
}

/// A differential-drive robot as gundamq simulates it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiffDrive {
    pub name: String,
    /// Metres.
    pub wheel_radius: f64,
    /// Distance between the left and right wheel contact lines, metres.
    pub wheel_separation: f64,
    /// Driven wheel joints, left then right (several per side: skid steer).
    pub left_wheels: Vec<String>,
    pub right_wheels: Vec<String>,
    /// Convex footprint in the body frame, counter-clockwise, metres.
    pub footprint: Vec<[f64; 2]>,
    /// Largest distance from the body origin to the footprint, metres.
    pub footprint_radius: f64,
    /// Total mass of all links, kg.
    pub mass: f64,
    pub limits: Limits,
    /// Where the kinematics and each limit came from.
    pub sources: Sources,
    /// What the reader decided and the user should know (xacro expanded,
    /// wheel radii averaged, meshes skipped, controller and URDF disagreeing).
    pub notes: Vec<String>,
    /// Its laser scanner, when its description names one ([`super::lidar`]).
    pub lidar: Option<super::lidar::RobotLidar>,
}

/// Where one number of a [`DiffDrive`] came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Source {
    /// The scenario's `[robot]` table (`[robot.limits]`, `footprint_radius`).
    Scenario,
    /// The controller parameter file.
    Controller,
    /// The URDF: its geometry or its `<gundamq>` limits.
    Urdf,
    /// The URDF's wheel joint `<limit>`s.
    WheelJoints,
    /// gundamq's default.
    #[default]
    Default,
}

/// The source of each derived number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Sources {
    pub wheel_radius: Source,
    pub wheel_separation: Source,
    pub footprint: Source,
    pub max_linear_speed: Source,
    pub max_angular_speed: Source,
    pub max_linear_acceleration: Source,
    pub max_angular_acceleration: Source,
}

impl DiffDrive {
    /// Body forward speed (m/s) and turn rate (rad/s) for wheel speeds.
    pub fn body_velocity(&self, w: WheelSpeeds) -> (f64, f64) {
        let r = self.wheel_radius;
        (
            r * (w.right + w.left) / 2.0,
            r * (w.right - w.left) / self.wheel_separation,
        )
    }

    /// Wheel speeds for a body forward speed and turn rate.
    pub fn wheel_speeds(&self, v: f64, omega: f64) -> WheelSpeeds {
        let half = omega * self.wheel_separation / 2.0;
        WheelSpeeds {
            left: (v - half) / self.wheel_radius,
            right: (v + half) / self.wheel_radius,
        }
    }

    /// The radius of the circle constant wheel speeds drive (infinite when
    /// they are equal, 0 when opposite).
    pub fn arc_radius(&self, w: WheelSpeeds) -> f64 {
        (self.wheel_separation / 2.0) * (w.right + w.left) / (w.right - w.left)
    }

    /// Clamps a body command to the speed limits, keeping the arc (the
    /// ratio v/ω) when either limit binds.
    pub fn clamp_body(&self, v: f64, omega: f64) -> (f64, f64) {
        let sv = if v.abs() > self.limits.max_linear_speed {
            self.limits.max_linear_speed / v.abs()
        } else {
            1.0
        };
        let sw = if omega.abs() > self.limits.max_angular_speed {
            self.limits.max_angular_speed / omega.abs()
        } else {
            1.0
        };
        let s = sv.min(sw);
        (v * s, omega * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn burger() -> DiffDrive {
        DiffDrive {
            name: "t".into(),
            wheel_radius: 0.033,
            wheel_separation: 0.160,
            left_wheels: vec![],
            right_wheels: vec![],
            footprint: vec![],
            footprint_radius: 0.1,
            mass: 1.0,
            sources: Default::default(),
            notes: vec![],
            limits: Limits::default(),
            lidar: None,
        }
    }

    #[test]
    fn kinematics_round_trip_and_arc_radius() {
        let r = burger();
        let w = r.wheel_speeds(0.2, 1.0);
        let (v, om) = r.body_velocity(w);
        assert!((v - 0.2).abs() < 1e-12 && (om - 1.0).abs() < 1e-12);
        assert!((r.arc_radius(w) - 0.2).abs() < 1e-12);
        let spin = WheelSpeeds { left: -3.0, right: 3.0 };
        assert_eq!(r.body_velocity(spin).0, 0.0);
        assert_eq!(r.arc_radius(spin), 0.0);
    }

    #[test]
    fn clamping_keeps_the_arc() {
        let mut r = burger();
        r.limits.max_linear_speed = 0.2;
        r.limits.max_angular_speed = 1.0;
        let (v, om) = r.clamp_body(0.4, 0.4);
        assert!((v - 0.2).abs() < 1e-12 && (om - 0.2).abs() < 1e-12);
        let (v, om) = r.clamp_body(0.1, -4.0);
        assert!((v - 0.025).abs() < 1e-12 && (om + 1.0).abs() < 1e-12);
    }
}
