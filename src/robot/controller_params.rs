//! A robot's stated base limits and kinematics from its controller
//! configuration: a ros2_control `diff_drive_controller` parameter file
//! (ROS 2: `NAME: ros__parameters: {…}` with dotted keys such as
//! `linear.x.max_velocity`, or the same nested), or a ROS 1
//! `diff_drive_controller` configuration (`linear: x: max_velocity`).
//!
//! Read: `linear.x.max_velocity`, `linear.x.max_acceleration`,
//! `angular.z.max_velocity`, `angular.z.max_acceleration` (a
//! `has_velocity_limits` / `has_acceleration_limits: false` beside them
//! turns them off, as in the controller), `wheel_separation`,
//! `wheel_radius` and their multipliers (`wheel_separation_multiplier`;
//! ROS 1 `wheel_radius_multiplier`, ROS 2 `left_/right_wheel_radius_multiplier`).
//! The controller's other parameters are known and ignored; any other key
//! is an error, so a misspelt limit is not silently dropped.

use super::limits::LimitOverrides;
use crate::{Error, Result};
use std::path::Path;
use yaml_rust2::Yaml;

/// What a controller file states.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ControllerParams {
    pub limits: LimitOverrides,
    pub wheel_separation: Option<f64>,
    pub wheel_radius: Option<f64>,
    /// Multipliers the controller applies to them (1 when not given).
    pub wheel_separation_multiplier: f64,
    pub wheel_radius_multiplier: f64,
    /// What was read but changes nothing, for the robot's notes.
    pub notes: Vec<String>,
}

/// Parameters of `diff_drive_controller` (ROS 1 and ROS 2) that do not
/// bear on the simulated base; known, so they are not errors.
const IGNORED: [&str; 36] = [
    "type",
    "left_wheel",
    "right_wheel",
    "left_wheel_names",
    "right_wheel_names",
    "wheels_per_side",
    "publish_rate",
    "update_rate",
    "odom_frame_id",
    "base_frame_id",
    "pose_covariance_diagonal",
    "twist_covariance_diagonal",
    "open_loop",
    "position_feedback",
    "enable_odom_tf",
    "cmd_vel_timeout",
    "publish_limited_velocity",
    "velocity_rolling_window_size",
    "use_stamped_vel",
    "tf_frame_prefix_enable",
    "tf_frame_prefix",
    "estimate_velocity_from_position",
    "allow_multiple_cmd_vel_publishers",
    "publish_cmd",
    "publish_wheel_joint_controller_state",
    "odom_publish_rate",
    "has_jerk_limits",
    "max_jerk",
    "min_jerk",
    "min_velocity",
    "min_acceleration",
    "max_deceleration",
    "max_deceleration_reverse",
    "max_acceleration_reverse",
    "use_sim_time",
    "preserve_turning_velocity",
];

/// The dotted keys and scalar values of a YAML mapping, nested mappings
/// flattened (`linear: x: max_velocity` → `linear.x.max_velocity`;
/// ROS 1 `linear/x/max_velocity` the same).
fn flatten(prefix: &str, y: &Yaml, out: &mut Vec<(String, Yaml)>) {
    match y {
        Yaml::Hash(h) => {
            for (k, v) in h {
                let key = match k {
                    Yaml::String(s) => s.replace('/', "."),
                    other => format!("{other:?}"),
                };
                let full = if prefix.is_empty() {
                    key
                } else {
                    format!("{prefix}.{key}")
                };
                flatten(&full, v, out);
            }
        }
        other => out.push((prefix.to_string(), other.clone())),
    }
}

/// The mapping that holds the diff-drive parameters: the one with a
/// `ros__parameters` beside a `type`-less controller name, or the one
/// that names wheel separation or limits.
fn parameters(doc: &Yaml) -> Option<&Yaml> {
    let looks_like = |y: &Yaml| {
        let Yaml::Hash(h) = y else { return false };
        [
            "wheel_separation",
            "wheel_radius",
            "wheel_separation_multiplier",
            "wheel_radius_multiplier",
            "left_wheel_radius_multiplier",
            "right_wheel_radius_multiplier",
            "linear",
            "angular",
            "left_wheel_names",
            "left_wheel",
        ]
        .iter()
        .any(|k| h.contains_key(&Yaml::String(k.to_string())))
            || h.keys()
                .any(|k| matches!(k, Yaml::String(s) if s.starts_with("linear.") || s.starts_with("angular.")))
    };
    if looks_like(doc) {
        return Some(doc);
    }
    let Yaml::Hash(top) = doc else { return None };
    top.values().find_map(|v| {
        let inner = &v["ros__parameters"];
        if looks_like(inner) {
            Some(inner)
        } else if looks_like(v) {
            Some(v)
        } else {
            None
        }
    })
}

fn number(y: &Yaml) -> Option<f64> {
    match y {
        Yaml::Real(s) => s.parse().ok(),
        Yaml::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl ControllerParams {
    /// Reads a controller parameter file.
    pub fn load(path: &Path) -> Result<ControllerParams> {
        let text = crate::io::read_text(path)?;
        Self::parse(&text, path)
    }

    /// Parses controller parameters; `path` names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<ControllerParams> {
        let docs = crate::io::load_yaml(text, path)?;
        let params = docs.iter().find_map(parameters).ok_or_else(|| {
            Error::format(
                path,
                0,
                "diff_drive_controller",
                "no diff_drive_controller parameters found (wheel_separation, wheel_radius or linear/angular limits)",
            )
        })?;
        let mut entries = Vec::new();
        flatten("", params, &mut entries);
        let mut p = ControllerParams {
            wheel_separation_multiplier: 1.0,
            wheel_radius_multiplier: 1.0,
            ..Default::default()
        };
        let mut radius_multipliers = Vec::new();
        let off = |flag: &str| entries.iter().any(|(k, v)| k == flag && *v == Yaml::Boolean(false));
        for (key, value) in &entries {
            let positive = || match number(value) {
                Some(v) if v.is_finite() && v > 0.0 => Ok(v),
                _ => Err(Error::format(
                    path,
                    line_of(text, key),
                    key.as_str(),
                    format!("must be a finite number > 0, got {}", scalar_text(value)),
                )),
            };
            match key.as_str() {
                "wheel_separation" => p.wheel_separation = Some(positive()?),
                "wheel_radius" => p.wheel_radius = Some(positive()?),
                "wheel_separation_multiplier" => p.wheel_separation_multiplier = positive()?,
                "wheel_radius_multiplier" | "left_wheel_radius_multiplier" | "right_wheel_radius_multiplier" => {
                    radius_multipliers.push(positive()?)
                }
                k if k.ends_with(".max_velocity") || k.ends_with(".max_acceleration") => {
                    let axis = &k[..k.rfind('.').unwrap_or(0)];
                    let kind = if k.ends_with("velocity") {
                        "velocity"
                    } else {
                        "acceleration"
                    };
                    let v = positive()?;
                    if off(&format!("{axis}.has_{kind}_limits")) {
                        p.notes.push(format!("{k} = {v} is off (has_{kind}_limits: false)"));
                    } else if !p.limits.set(k, v) {
                        return Err(unknown(path, text, key));
                    }
                }
                k if k.ends_with(".has_velocity_limits") || k.ends_with(".has_acceleration_limits") => {}
                k if IGNORED.contains(&k.rsplit('.').next().unwrap_or(k)) => {}
                _ => return Err(unknown(path, text, key)),
            }
        }
        if !radius_multipliers.is_empty() {
            let n = radius_multipliers.len() as f64;
            p.wheel_radius_multiplier = radius_multipliers.iter().sum::<f64>() / n;
            if radius_multipliers
                .iter()
                .any(|&m| (m - p.wheel_radius_multiplier).abs() > 1e-12)
            {
                p.notes.push(format!(
                    "left and right wheel radius multipliers differ ({radius_multipliers:?}): their mean {} is used",
                    p.wheel_radius_multiplier
                ));
            }
        }
        Ok(p)
    }
}

/// A scalar as the file writes it, for messages.
fn scalar_text(y: &Yaml) -> String {
    match y {
        Yaml::Real(s) | Yaml::String(s) => s.clone(),
        Yaml::Integer(i) => i.to_string(),
        Yaml::Boolean(b) => b.to_string(),
        Yaml::Null => "nothing (null)".into(),
        Yaml::Array(_) => "a list".into(),
        Yaml::Hash(_) => "a mapping".into(),
        other => format!("{other:?}"),
    }
}

/// The first line (1-based) that names the dotted key's last part, 0 when
/// none does.
fn line_of(text: &str, key: &str) -> usize {
    let last = key.rsplit(['.', '/']).next().unwrap_or(key);
    text.lines()
        .position(|l| {
            let l = l.trim_start().trim_start_matches("- ");
            l.starts_with(&format!("{last}:")) || l.contains(&format!(".{last}:")) || l.contains(&format!("/{last}:"))
        })
        .map_or(0, |i| i + 1)
}

fn unknown(path: &Path, text: &str, key: &str) -> Error {
    Error::format(
        path,
        line_of(text, key),
        key,
        "not a diff_drive_controller parameter gundamq knows (limits: linear.x.max_velocity, \
         linear.x.max_acceleration, angular.z.max_velocity, angular.z.max_acceleration; kinematics: \
         wheel_separation, wheel_radius and their multipliers)",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ros2_parameters_with_dotted_keys() {
        let text = "controller_manager:\n  ros__parameters:\n    update_rate: 30\n    diff_drive_controller:\n      type: diff_drive_controller/DiffDriveController\n\
                    diff_drive_controller:\n  ros__parameters:\n    left_wheel_names: [\"wheel_left_joint\"]\n    right_wheel_names: [\"wheel_right_joint\"]\n\
                    \x20   wheel_separation: 0.160\n    wheel_radius: 0.033\n    wheel_separation_multiplier: 1.0\n    left_wheel_radius_multiplier: 1.0\n\
                    \x20   right_wheel_radius_multiplier: 1.0\n    publish_rate: 50.0\n    linear.x.has_velocity_limits: true\n    linear.x.max_velocity: 0.22\n\
                    \x20   linear.x.max_acceleration: 2.5\n    angular.z.max_velocity: 2.84\n    angular.z.has_acceleration_limits: false\n    angular.z.max_acceleration: 3.2\n";
        let p = ControllerParams::parse(text, Path::new("c.yaml")).unwrap();
        assert_eq!((p.wheel_separation, p.wheel_radius), (Some(0.160), Some(0.033)));
        assert_eq!(p.limits.max_linear_speed, Some(0.22));
        assert_eq!(p.limits.max_linear_acceleration, Some(2.5));
        assert_eq!(p.limits.max_angular_speed, Some(2.84));
        assert_eq!(
            p.limits.max_angular_acceleration, None,
            "turned off by has_acceleration_limits"
        );
        assert_eq!(p.notes.len(), 1);
    }

    #[test]
    fn ros1_nested_keys() {
        let text = "mobile_base_controller:\n  type: diff_drive_controller/DiffDriveController\n  left_wheel: wheel_left_joint\n  right_wheel: wheel_right_joint\n\
                    \x20 wheel_separation: 0.287\n  wheel_radius_multiplier: 1.02\n  linear:\n    x:\n      has_velocity_limits: true\n      max_velocity: 0.26\n      min_velocity: -0.26\n\
                    \x20 angular:\n    z:\n      max_velocity: 1.82\n";
        let p = ControllerParams::parse(text, Path::new("c.yaml")).unwrap();
        assert_eq!(p.wheel_separation, Some(0.287));
        assert_eq!(p.wheel_radius_multiplier, 1.02);
        assert_eq!(
            (p.limits.max_linear_speed, p.limits.max_angular_speed),
            (Some(0.26), Some(1.82))
        );
    }

    #[test]
    fn misspelt_and_malformed_keys_are_errors_naming_file_and_key() {
        let bad = |text: &str, needle: &str| {
            let e = ControllerParams::parse(text, Path::new("ctl.yaml"))
                .unwrap_err()
                .to_string();
            assert!(e.contains("ctl.yaml") && e.contains(needle), "{e}");
        };
        bad(
            "d:\n  ros__parameters:\n    linear.x.max_velocty: 0.2\n    wheel_radius: 0.03\n",
            "linear.x.max_velocty",
        );
        bad(
            "d:\n  ros__parameters:\n    wheel_radius: fast\n",
            "ctl.yaml:3: wheel_radius: must be a finite number > 0, got fast",
        );
        bad(
            "d:\n  ros__parameters:\n    wheel_separation: -0.2\n",
            "wheel_separation: must be a finite number > 0, got -0.2",
        );
        // A file whose only parameter is bad names it, not "no parameters".
        bad(
            "wheel_separation_multiplier: 0\n",
            "ctl.yaml:1: wheel_separation_multiplier: must be a finite number > 0, got 0",
        );
        bad("a: [1, 2\n", "yaml");
        bad("just: text\n", "no diff_drive_controller parameters");
    }
}
