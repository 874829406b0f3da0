//! Speed and acceleration limits of the robot's base.
//!
//! Where each limit comes from, first match wins:
//! 1. the scenario's `[robot.limits]` table (ros2_control `diff_drive_controller`
//!    names: `linear.x.max_velocity`, `linear.x.max_acceleration`,
//!    `angular.z.max_velocity`, `angular.z.max_acceleration`);
//! 2. the robot's controller parameter file
//!    ([`super::controller_params`]: scenario `[robot] controller`,
//!    `gundamq robot --controller-params`);
//! 3. the URDF's `<gundamq>` element with `<limit name="…" value="…"/>`
//!    children of the same names (URDF readers ignore unknown top-level
//!    elements, as they do `<gazebo>`);
//! 4. the driven wheel joints' `<limit velocity=… acceleration=…>`
//!    (rad/s, rad/s²): linear `r·ω_max`, angular `2·r·ω_max / b`;
//! 5. the defaults of [`Limits::default`].
//!
//! [`DiffDrive::sources`](super::DiffDrive::sources) says which one each came from.

use super::Source;
use serde::{Deserialize, Serialize};

/// Base limits in SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Limits {
    /// m/s
    pub max_linear_speed: f64,
    /// rad/s
    pub max_angular_speed: f64,
    /// m/s²
    pub max_linear_acceleration: f64,
    /// rad/s²
    pub max_angular_acceleration: f64,
}

impl Default for Limits {
    /// 0.5 m/s, 2 rad/s, 1 m/s², 3 rad/s²: a small indoor robot.
    fn default() -> Self {
        Limits {
            max_linear_speed: 0.5,
            max_angular_speed: 2.0,
            max_linear_acceleration: 1.0,
            max_angular_acceleration: 3.0,
        }
    }
}

/// Optional values of each limit; `None` defers to the next source.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LimitOverrides {
    pub max_linear_speed: Option<f64>,
    pub max_angular_speed: Option<f64>,
    pub max_linear_acceleration: Option<f64>,
    pub max_angular_acceleration: Option<f64>,
}

impl LimitOverrides {
    /// Fills what `self` leaves open from `fallback`.
    pub fn or(self, fallback: LimitOverrides) -> LimitOverrides {
        LimitOverrides {
            max_linear_speed: self.max_linear_speed.or(fallback.max_linear_speed),
            max_angular_speed: self.max_angular_speed.or(fallback.max_angular_speed),
            max_linear_acceleration: self.max_linear_acceleration.or(fallback.max_linear_acceleration),
            max_angular_acceleration: self.max_angular_acceleration.or(fallback.max_angular_acceleration),
        }
    }

    /// The limits, defaults where still open.
    pub fn resolve(self) -> Limits {
        let d = Limits::default();
        Limits {
            max_linear_speed: self.max_linear_speed.unwrap_or(d.max_linear_speed),
            max_angular_speed: self.max_angular_speed.unwrap_or(d.max_angular_speed),
            max_linear_acceleration: self.max_linear_acceleration.unwrap_or(d.max_linear_acceleration),
            max_angular_acceleration: self.max_angular_acceleration.unwrap_or(d.max_angular_acceleration),
        }
    }

    /// The limits from `layers`, first match per limit wins (defaults
    /// where none sets it), with the source of each.
    pub fn layered(layers: &[(Source, LimitOverrides)]) -> (Limits, [Source; 4]) {
        let d = Limits::default();
        let pick = |f: fn(&LimitOverrides) -> Option<f64>, default: f64| {
            layers
                .iter()
                .find_map(|(src, l)| f(l).map(|v| (v, *src)))
                .unwrap_or((default, Source::Default))
        };
        let (v, sv) = pick(|l| l.max_linear_speed, d.max_linear_speed);
        let (w, sw) = pick(|l| l.max_angular_speed, d.max_angular_speed);
        let (a, sa) = pick(|l| l.max_linear_acceleration, d.max_linear_acceleration);
        let (al, sal) = pick(|l| l.max_angular_acceleration, d.max_angular_acceleration);
        let limits = Limits {
            max_linear_speed: v,
            max_angular_speed: w,
            max_linear_acceleration: a,
            max_angular_acceleration: al,
        };
        (limits, [sv, sw, sa, sal])
    }

    /// Sets one limit by its ros2_control name; `false` for an unknown name.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        let slot = match name {
            "linear.x.max_velocity" => &mut self.max_linear_speed,
            "angular.z.max_velocity" => &mut self.max_angular_speed,
            "linear.x.max_acceleration" => &mut self.max_linear_acceleration,
            "angular.z.max_acceleration" => &mut self.max_angular_acceleration,
            _ => return false,
        };
        *slot = Some(value);
        true
    }
}

/// The ros2_control names, for error messages.
pub const LIMIT_NAMES: [&str; 4] = [
    "linear.x.max_velocity",
    "linear.x.max_acceleration",
    "angular.z.max_velocity",
    "angular.z.max_acceleration",
];

/// `[robot.limits]` as TOML spells it: `linear.x.max_velocity = 0.22` is a
/// dotted key, i.e. nested tables.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RosLimitsTable {
    pub linear: Option<LinearTable>,
    pub angular: Option<AngularTable>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearTable {
    pub x: Option<AxisTable>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AngularTable {
    pub z: Option<AxisTable>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisTable {
    pub max_velocity: Option<f64>,
    pub max_acceleration: Option<f64>,
}

impl RosLimitsTable {
    pub fn overrides(&self) -> LimitOverrides {
        let x = self.linear.and_then(|l| l.x).unwrap_or_default();
        let z = self.angular.and_then(|a| a.z).unwrap_or_default();
        LimitOverrides {
            max_linear_speed: x.max_velocity,
            max_angular_speed: z.max_velocity,
            max_linear_acceleration: x.max_acceleration,
            max_angular_acceleration: z.max_acceleration,
        }
    }
}
