//! The lidar scan of the Gymnasium observation (`observation="lidar"` or
//! `"both"`): the robot's scanner ([`crate::sim::lidar`]) cast once per
//! step at the state after it, in both modes.
//!
//! Continuous mode casts against the physics world's colliders; grid mode
//! against the same shapes placed by hand (the scenario's static shapes,
//! the border walls, the active moving obstacles where the grid world has
//! them) from the robot's cell centre and the heading of its last move.
//!
//! A Gymnasium `Box` must be bounded for a network to read it, so the
//! ranges are clipped to `[range_min, range_max]`: a beam that returns
//! nothing (no hit within `range_max`, or a dropout) reads `range_max`,
//! the box's high, and one nearer than `range_min` reads `range_min`
//! (the trace keeps REP 117's infinities). The scanner's noise is seeded
//! by the episode's seed, so a reset with the same seed repeats it.

use crate::env::AnyEnv;
use crate::robot::lidar::{LidarConfig, LidarSource, LidarSources, RobotLidar};
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::sim::geometry::{placed_pose, shared_shape};
use crate::sim::lidar::Lidar;
use crate::sim::physics::border_walls;
use crate::{Error, Result};
use rapier2d::math::Pose;
use rapier2d::parry::shape::SharedShape;

/// What the observation holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ObservationKind {
    /// The rasterized windows, velocity and goal (GundamQ's inputs).
    #[default]
    Grid,
    /// The scan, velocity and goal.
    Lidar,
    /// Every field.
    Both,
}

impl ObservationKind {
    pub const ALL: [ObservationKind; 3] = [ObservationKind::Grid, ObservationKind::Lidar, ObservationKind::Both];

    pub fn name(self) -> &'static str {
        match self {
            ObservationKind::Grid => "grid",
            ObservationKind::Lidar => "lidar",
            ObservationKind::Both => "both",
        }
    }

    /// Whether the windows (`window`, `coarse`) are observed.
    pub fn has_windows(self) -> bool {
        self != ObservationKind::Lidar
    }

    /// Whether the scan is observed.
    pub fn has_scan(self) -> bool {
        self != ObservationKind::Grid
    }
}

impl std::str::FromStr for ObservationKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        ObservationKind::ALL.into_iter().find(|k| k.name() == s).ok_or_else(|| {
            Error::invalid(
                "observation",
                format!("unknown observation `{s}`; expected grid, lidar or both"),
            )
        })
    }
}

/// The scanner a scan observation uses: the robot's own, else the default
/// scanner on the axle (`sources` says so). A robot whose scenario
/// switches its lidar off (`[robot.lidar] enabled = false`) has none to give.
pub fn observed_lidar(robot: &DiffDrive, scenario: &Scenario) -> Result<RobotLidar> {
    if let Some(l) = &robot.lidar {
        return Ok(l.clone());
    }
    if scenario.robot.options.lidar.enabled == Some(false) {
        return Err(Error::invalid(
            "observation",
            format!(
                "the scenario `{}` switches the robot's lidar off ([robot.lidar] enabled = false): \
                 use observation=\"grid\" or drop that line",
                scenario.name
            ),
        ));
    }
    Ok(RobotLidar {
        frame: "base (the axle)".into(),
        config: LidarConfig::default(),
        sources: LidarSources {
            frame: LidarSource::Default,
            numbers: LidarSource::Default,
        },
    })
}

/// The scanner, the fixed shapes grid mode casts against, and the last
/// scan's clipped ranges.
#[derive(Clone, Debug)]
pub struct ScanObserver {
    pub lidar: RobotLidar,
    scanner: Lidar,
    /// Grid mode: the scenario's static shapes and border walls, then the
    /// moving obstacles of the last scan.
    shapes: Vec<(SharedShape, Pose)>,
    /// How many of `shapes` are static.
    statics: usize,
    /// The last scan, clipped to the box.
    pub ranges: Vec<f32>,
}

impl ScanObserver {
    pub fn new(lidar: RobotLidar, scenario: &Scenario) -> Result<Self> {
        let scanner = Lidar::new(lidar.config, 0)?;
        let beams = lidar.config.beams;
        let mut observer = ScanObserver {
            lidar,
            scanner,
            shapes: Vec::new(),
            statics: 0,
            ranges: vec![0.0; beams],
        };
        observer.set_scenario(scenario);
        Ok(observer)
    }

    /// The fixed shapes of a new scenario (grid mode's casts).
    pub fn set_scenario(&mut self, scenario: &Scenario) {
        self.shapes = scenario
            .statics
            .iter()
            .chain(border_walls(scenario.size).iter())
            .map(|s| (shared_shape(&s.shape), placed_pose(s)))
            .collect();
        self.statics = self.shapes.len();
    }

    /// A new episode: the noise restarts from `seed`.
    pub fn reset(&mut self, seed: u64) -> Result<()> {
        self.scanner = Lidar::new(self.lidar.config, seed)?;
        Ok(())
    }

    /// Scans `env` as it is now; `pose` is the robot's (grid mode's cell
    /// centre and heading).
    pub fn scan(&mut self, env: &AnyEnv, pose: [f64; 3], moving: &[crate::scenario::PlacedShape]) {
        let scan = match env {
            AnyEnv::Continuous(e) => self.scanner.scan(e.world()),
            AnyEnv::Grid(e) => {
                self.shapes.truncate(self.statics);
                self.shapes
                    .extend(moving.iter().map(|s| (shared_shape(&s.shape), placed_pose(s))));
                let origin = self.lidar.config.origin(pose);
                self.scanner.scan_shapes(origin, &self.shapes, e.world().time())
            }
        };
        let c = self.lidar.config;
        let (lo, hi) = (c.range_min as f32, c.range_max as f32);
        for (out, r) in self.ranges.iter_mut().zip(&scan.ranges) {
            // +inf (nothing, or a dropout) is the box's high; −inf its low.
            *out = r.clamp(lo, hi);
        }
    }
}
