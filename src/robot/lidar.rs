//! A robot's laser scanner as its description states it: the frame it is
//! mounted on and its settings ([`LidarConfig`]; the scanning itself is
//! [`crate::sim::lidar`]).
//!
//! **The frame.** A Gazebo `<gazebo reference="LINK">` block holding a
//! `<sensor>` of type `ray`, `gpu_ray`, `lidar` or `gpu_lidar` names it;
//! else the first link (in the file's order) whose name is `base_scan`,
//! starts with `laser` or `lidar`, or holds `_laser` or `_lidar`
//! (`base_laser`, `front_laser_link`, `lidar_link`). Its offset is its
//! pose relative to the wheel axle, yaw kept, roll and pitch dropped.
//!
//! **The numbers.** From that sensor block's `<update_rate>`,
//! `<horizontal><samples>`, `<min_angle>`, `<max_angle>`, `<range><min>`,
//! `<max>` and `<noise><stddev>` (the `<ray>` or `<lidar>` element of
//! Gazebo Classic and Gazebo Sim alike); where there is none, a TurtleBot3
//! LDS-01-like default ([`LidarConfig::default`]). `sources` says which.
//! Beam angles are centred on the frame's x axis (a full circle starts at
//! −π), whatever the block's `min_angle`.

use crate::{Error, Result};
use serde::Serialize;
use std::f64::consts::{PI, TAU};
use std::path::Path;

/// A scanner's settings (a LaserScan's header, and its noise).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LidarConfig {
    pub beams: usize,
    /// Field of view, rad (2π: all round).
    pub fov: f64,
    pub range_min: f64,
    pub range_max: f64,
    /// Scans per second.
    pub rate: f64,
    /// Standard deviation of the Gaussian range noise, m.
    pub noise_std: f64,
    /// Chance that a beam returns nothing (`+inf`).
    pub dropout: f64,
    /// The scanner's pose in the robot's base frame: x, y (m), yaw (rad).
    pub mount: [f64; 3],
}

impl Default for LidarConfig {
    /// A TurtleBot3 LDS-01-like scanner on the base's centre.
    fn default() -> Self {
        LidarConfig {
            beams: 360,
            fov: TAU,
            range_min: 0.12,
            range_max: 3.5,
            rate: 5.0,
            noise_std: 0.01,
            dropout: 0.0,
            mount: [0.0; 3],
        }
    }
}

/// The most beams one scanner may have.
pub const MAX_BEAMS: usize = 100_000;

impl LidarConfig {
    /// Every setting finite and in range; the error names the field.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, why: String| Err(Error::invalid(format!("lidar.{field}"), why));
        if !(1..=MAX_BEAMS).contains(&self.beams) {
            return bad("beams", format!("must be in 1..={MAX_BEAMS}, got {}", self.beams));
        }
        if !(self.fov > 0.0 && self.fov <= TAU + 1e-9) {
            return bad("fov", format!("must be in (0, 2π] rad, got {}", self.fov));
        }
        if !(self.range_min >= 0.0 && self.range_min < self.range_max && self.range_max <= 1e4) {
            return bad(
                "range_max",
                format!(
                    "needs 0 ≤ range_min < range_max ≤ 10000 m, got {} and {}",
                    self.range_min, self.range_max
                ),
            );
        }
        if !(self.rate > 0.0 && self.rate <= 1e4) {
            return bad("rate", format!("must be in (0, 10000] Hz, got {}", self.rate));
        }
        if !(self.noise_std >= 0.0 && self.noise_std <= self.range_max) {
            return bad(
                "noise_std",
                format!("must be in [0, range_max], got {}", self.noise_std),
            );
        }
        if !(0.0..=1.0).contains(&self.dropout) {
            return bad("dropout", format!("must be in [0, 1], got {}", self.dropout));
        }
        if !self.mount.iter().all(|v| v.is_finite()) {
            return bad("mount", format!("must be finite, got {:?}", self.mount));
        }
        Ok(())
    }

    /// The scanner's pose (x, y, heading) in the world for the robot's
    /// base at `base` (x, y, heading).
    pub fn origin(&self, base: [f64; 3]) -> [f64; 3] {
        let [mx, my, myaw] = self.mount;
        let (sin, cos) = base[2].sin_cos();
        [
            base[0] + cos * mx - sin * my,
            base[1] + sin * mx + cos * my,
            base[2] + myaw,
        ]
    }

    /// The first beam's angle and the step between beams, rad.
    pub fn angles(&self) -> (f64, f64) {
        if self.fov >= TAU - 1e-9 {
            (-PI, TAU / self.beams as f64)
        } else if self.beams == 1 {
            (0.0, 0.0)
        } else {
            (-self.fov / 2.0, self.fov / (self.beams - 1) as f64)
        }
    }
}

/// Where a robot's lidar frame or numbers came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LidarSource {
    /// The URDF: a link named as a lidar frame is.
    Urdf,
    /// A Gazebo `<sensor>` block in the URDF.
    Gazebo,
    /// The scenario's `[robot.lidar]` table.
    Scenario,
    /// gundamq's default (a TurtleBot3 LDS-01-like scanner).
    Default,
}

/// Where each part of a [`RobotLidar`] came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct LidarSources {
    pub frame: LidarSource,
    pub numbers: LidarSource,
}

/// A robot's scanner: its frame's name, settings (mount included) and
/// where they came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotLidar {
    pub frame: String,
    pub config: LidarConfig,
    pub sources: LidarSources,
}

/// Whether a link's name marks a lidar frame (see the module doc).
pub fn is_lidar_frame(name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    n == "base_scan" || n.starts_with("laser") || n.starts_with("lidar") || n.contains("_laser") || n.contains("_lidar")
}

/// The scanner a URDF describes, if any: `doc` is the URDF, `links` its
/// links in file order, `offset(link)` a link's pose relative to the
/// wheel axle (x, y, yaw). Default numbers are said by the sources, not
/// in the robot's notes.
pub fn detect(
    doc: &roxmltree::Document,
    path: &Path,
    links: &[&str],
    offset: impl Fn(&str) -> Option<[f64; 3]>,
) -> Result<Option<RobotLidar>> {
    let block = gazebo_sensor(doc, path)?;
    let (frame, frame_source) = match &block {
        Some((reference, _)) if links.contains(&reference.as_str()) => (reference.clone(), LidarSource::Gazebo),
        _ => match links.iter().find(|l| is_lidar_frame(l)) {
            Some(l) => (l.to_string(), LidarSource::Urdf),
            None => return Ok(None),
        },
    };
    let mount = offset(&frame).unwrap_or([0.0; 3]);
    let (mut config, numbers) = match block {
        Some((_, numbers)) => (numbers, LidarSource::Gazebo),
        None => (LidarConfig::default(), LidarSource::Default),
    };
    config.mount = mount;
    config
        .validate()
        .map_err(|e| Error::format(path, 0, "gazebo sensor", e.to_string()))?;
    Ok(Some(RobotLidar {
        frame,
        config,
        sources: LidarSources {
            frame: frame_source,
            numbers,
        },
    }))
}

/// The first Gazebo ray sensor in the URDF: the link its `<gazebo>` block
/// references and its numbers.
fn gazebo_sensor(doc: &roxmltree::Document, path: &Path) -> Result<Option<(String, LidarConfig)>> {
    let sensor = doc.descendants().find(|n| {
        n.has_tag_name("sensor") && matches!(n.attribute("type"), Some("ray" | "gpu_ray" | "lidar" | "gpu_lidar"))
    });
    let Some(sensor) = sensor else { return Ok(None) };
    let reference = sensor
        .ancestors()
        .find(|n| n.has_tag_name("gazebo"))
        .and_then(|g| g.attribute("reference"))
        .unwrap_or_default()
        .to_string();
    let line = doc.text_pos_at(sensor.range().start).row as usize;
    let number = |path_in: &[&str]| -> Result<Option<f64>> {
        let mut node = Some(sensor);
        for tag in path_in {
            node = node.and_then(|n| n.children().find(|c| c.has_tag_name(*tag)));
        }
        match node.and_then(|n| n.text()) {
            None => Ok(None),
            Some(t) => t.trim().parse::<f64>().map(Some).map_err(|_| {
                Error::format(
                    path,
                    line,
                    format!("sensor <{}>", path_in.join("><")),
                    format!("`{}` is not a number", t.trim()),
                )
            }),
        }
    };
    let d = LidarConfig::default();
    // Gazebo adds no noise unless the block asks for it.
    let mut c = LidarConfig { noise_std: 0.0, ..d };
    for ray in ["ray", "lidar"] {
        let beams = number(&[ray, "scan", "horizontal", "samples"])?;
        let (lo, hi) = (
            number(&[ray, "scan", "horizontal", "min_angle"])?,
            number(&[ray, "scan", "horizontal", "max_angle"])?,
        );
        if let Some(b) = beams {
            c.beams = if b.is_finite() && b >= 1.0 && b <= MAX_BEAMS as f64 {
                b as usize
            } else {
                0
            };
        }
        if let (Some(lo), Some(hi)) = (lo, hi) {
            let fov = hi - lo;
            // 0 … 6.28319 is a full circle written to five digits.
            c.fov = if (fov - TAU).abs() < 1e-3 { TAU } else { fov };
        }
        c.range_min = number(&[ray, "range", "min"])?.unwrap_or(c.range_min);
        c.range_max = number(&[ray, "range", "max"])?.unwrap_or(c.range_max);
        c.noise_std = number(&[ray, "noise", "stddev"])?.unwrap_or(c.noise_std);
    }
    c.rate = number(&["update_rate"])?.unwrap_or(d.rate);
    Ok(Some((reference, c)))
}

/// A scenario's `[robot.lidar]` table: every field optional. `enabled =
/// false` takes the description's lidar away; any other field adds a
/// lidar to a robot whose description has none, or overrides the
/// description's numbers (then `sources.numbers` is the scenario).
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LidarOverrides {
    pub enabled: Option<bool>,
    /// The link the scanner is mounted on (its offset from the axle is
    /// the mount unless `mount` is given).
    pub frame: Option<String>,
    pub beams: Option<usize>,
    /// Field of view, rad.
    pub fov: Option<f64>,
    pub range_min: Option<f64>,
    pub range_max: Option<f64>,
    pub rate: Option<f64>,
    pub noise_std: Option<f64>,
    pub dropout: Option<f64>,
    /// x, y (m), yaw (rad) in the robot's base frame.
    pub mount: Option<[f64; 3]>,
}

impl LidarOverrides {
    /// Whether the table sets any number (beyond switching on or off).
    fn sets_numbers(&self) -> bool {
        self.beams.is_some()
            || self.fov.is_some()
            || self.range_min.is_some()
            || self.range_max.is_some()
            || self.rate.is_some()
            || self.noise_std.is_some()
            || self.dropout.is_some()
            || self.mount.is_some()
    }

    /// `config` with this table's numbers over it.
    pub fn over(&self, config: LidarConfig) -> LidarConfig {
        LidarConfig {
            beams: self.beams.unwrap_or(config.beams),
            fov: self.fov.unwrap_or(config.fov),
            range_min: self.range_min.unwrap_or(config.range_min),
            range_max: self.range_max.unwrap_or(config.range_max),
            rate: self.rate.unwrap_or(config.rate),
            noise_std: self.noise_std.unwrap_or(config.noise_std),
            dropout: self.dropout.unwrap_or(config.dropout),
            mount: self.mount.unwrap_or(config.mount),
        }
    }

    /// The robot's lidar with this table applied to the `described` one;
    /// `offset` gives a link's pose from the axle (`None`: no such link).
    pub fn apply(
        &self,
        described: Option<RobotLidar>,
        offset: impl Fn(&str) -> Option<[f64; 3]>,
        path: &Path,
    ) -> Result<Option<RobotLidar>> {
        if self.enabled == Some(false) {
            return Ok(None);
        }
        let adds = self.enabled == Some(true) || self.frame.is_some() || self.sets_numbers();
        let Some(mut lidar) = described.or_else(|| {
            adds.then(|| RobotLidar {
                frame: String::new(),
                config: LidarConfig::default(),
                sources: LidarSources {
                    frame: LidarSource::Scenario,
                    numbers: LidarSource::Default,
                },
            })
        }) else {
            return Ok(None);
        };
        if let Some(frame) = &self.frame {
            lidar.config.mount = offset(frame).ok_or_else(|| {
                Error::invalid("robot.lidar.frame", format!("no link `{frame}` in {}", path.display()))
            })?;
            (lidar.frame, lidar.sources.frame) = (frame.clone(), LidarSource::Scenario);
        }
        if self.sets_numbers() {
            lidar.config = self.over(lidar.config);
            lidar.sources.numbers = LidarSource::Scenario;
        }
        if lidar.frame.is_empty() {
            lidar.frame = "base (the axle)".into();
        }
        Ok(Some(lidar))
    }
}
