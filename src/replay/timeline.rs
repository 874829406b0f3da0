//! An episode's timeline: the static world once, then per control step
//! (continuous mode), tick (grid mode) or decision (GundamQ and its
//! baselines) the robot's pose, speed and wheel command, every moving
//! obstacle's pose, the plans as they were made and the events. The file
//! format is documented in `docs/timelines.md`; [`VERSION`] changes
//! whenever a field's meaning does.

use crate::env::Mode;
use crate::episode::EpisodeRecord;
use crate::scenario::{PlacedShape, Shape};
use serde::{Deserialize, Serialize};

/// The `format` field of every timeline.
pub const FORMAT: &str = "gundamq-timeline";
/// The version this build writes and reads.
pub const VERSION: u32 = 1;

/// One recorded episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timeline {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] of the writer.
    pub version: u32,
    pub header: Header,
    /// In time order; the first is the episode's start.
    pub frames: Vec<Frame>,
    /// Every plan the robot made, in time order.
    pub plans: Vec<Plan>,
    /// In time order.
    pub events: Vec<Event>,
    /// The robot's laser scans, when it has a lidar and something scanned
    /// (`run`), in time order.
    #[serde(default)]
    pub scans: Vec<ScanRecord>,
    /// The episode's numbers, once it ended.
    pub metrics: Option<Metrics>,
}

/// What does not change during the episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub scenario: String,
    /// `astar`, `gundamq`, … ([`crate::episode::Method::name`]).
    pub method: String,
    pub mode: Mode,
    pub seed: u64,
    /// World extent, m; the origin is the lower-left corner and the
    /// border walls run around it.
    pub size: [f64; 2],
    /// The world's grid cell, m.
    pub resolution: f64,
    /// Static obstacles (map boxes included, border walls not).
    pub statics: Vec<PlacedShape>,
    /// The moving obstacles' shapes, in the order of every frame's `movers`.
    pub movers: Vec<Shape>,
    pub robot: RobotBody,
    pub goal: [f64; 2],
    pub goal_tolerance: f64,
}

/// The robot as the viewer draws it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotBody {
    pub name: String,
    /// Footprint radius, m.
    pub radius: f64,
}

/// The world at one instant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Simulated time, s.
    pub t: f32,
    /// `[x, y, θ]`, m and rad.
    pub pose: [f32; 3],
    /// Forward speed, m/s, and turn rate, rad/s.
    pub v: f32,
    pub omega: f32,
    /// The wheel command for the next period, rad/s (continuous mode).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheels: Option<[f32; 2]>,
    /// Every moving obstacle's `[x, y, θ]`; `None` while it is inactive.
    pub movers: Vec<Option<[f32; 3]>>,
    /// The decision made here (GundamQ and its baselines).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decision: Option<Decision>,
}

/// A learned method's move and the values it chose it by.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// The action index (the eight moves, then staying, as DESIGN.md lists them).
    pub action: u8,
    /// The network's Q-values (the greedy baseline's scores), one per action.
    pub q: Vec<f32>,
}

/// A plan made at `t`: the path it will follow, m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub t: f32,
    pub points: Vec<[f32; 2]>,
}

/// One laser scan: beam `i` points `angle_min + i · angle_increment` off
/// the scanner's heading; an infinite range is a beam that hit nothing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScanRecord {
    pub t: f32,
    /// The scanner's `[x, y, θ]` in the world.
    pub origin: [f32; 3],
    pub angle_min: f32,
    pub angle_increment: f32,
    pub range_min: f32,
    pub range_max: f32,
    pub ranges: Vec<f32>,
}

/// Something that happened at `t`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    pub t: f32,
    pub kind: EventKind,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum EventKind {
    /// A plan was made (the plan of the same time in `plans`), or none
    /// was found.
    Replan { found: bool },
    /// The emergency stop zeroed the wheel command.
    EmergencyStop,
    /// A contact started: where the robot was and what it touched.
    Collision { at: [f32; 2], with: String },
    /// Within the goal tolerance.
    Goal,
}

/// The episode's numbers, as `results.csv` has them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub success: bool,
    pub reached: bool,
    pub collisions: usize,
    pub length: f64,
    pub optimal: Option<f64>,
    pub ratio: Option<f64>,
    pub sim_time: f64,
    pub plans: usize,
    pub planning_ms: f64,
}

impl Metrics {
    /// A controller episode's numbers (`run`: no plans, no optimum).
    pub fn of_summary(s: &crate::episode::EpisodeSummary) -> Self {
        Metrics {
            success: s.success,
            reached: s.reached,
            collisions: s.collisions,
            length: s.path_length,
            optimal: None,
            ratio: None,
            sim_time: s.sim_time,
            plans: 0,
            planning_ms: 0.0,
        }
    }

    pub fn of(r: &EpisodeRecord) -> Self {
        Metrics {
            success: r.success,
            reached: r.reached,
            collisions: r.collisions,
            length: r.length,
            optimal: r.optimal,
            ratio: r.ratio,
            sim_time: r.sim_time,
            plans: r.plans,
            planning_ms: r.planning_ms,
        }
    }
}

impl Timeline {
    /// An empty timeline of `header`.
    pub fn new(header: Header) -> Self {
        Timeline {
            format: FORMAT.to_string(),
            version: VERSION,
            header,
            frames: Vec::new(),
            plans: Vec::new(),
            events: Vec::new(),
            scans: Vec::new(),
            metrics: None,
        }
    }

    /// The last frame's time, s.
    pub fn duration(&self) -> f64 {
        self.frames.last().map_or(0.0, |f| f64::from(f.t))
    }

    /// The frames either side of `t` and how far between them `t` lies
    /// (clamped to the recording); the viewer interpolates the same way.
    fn bracket(&self, t: f64) -> Option<(&Frame, &Frame, f64)> {
        let first = self.frames.first()?;
        let after = self.frames.partition_point(|f| f64::from(f.t) <= t);
        if after == 0 {
            return Some((first, first, 0.0));
        }
        let a = &self.frames[after - 1];
        let Some(b) = self.frames.get(after) else {
            return Some((a, a, 0.0));
        };
        let span = f64::from(b.t - a.t);
        let u = if span > 0.0 { (t - f64::from(a.t)) / span } else { 0.0 };
        Some((a, b, u.clamp(0.0, 1.0)))
    }

    /// The robot's `[x, y, θ]` at `t`, linearly between frames (the
    /// heading along the shorter turn).
    pub fn pose_at(&self, t: f64) -> Option<[f64; 3]> {
        let (a, b, u) = self.bracket(t)?;
        Some(lerp_pose(a.pose, b.pose, u))
    }

    /// Moving obstacle `i`'s `[x, y, θ]` at `t`: between frames where it is
    /// active in both, else as the earlier frame has it.
    pub fn mover_at(&self, i: usize, t: f64) -> Option<[f64; 3]> {
        let (a, b, u) = self.bracket(t)?;
        match (a.movers.get(i)?, b.movers.get(i)?) {
            (Some(p), Some(q)) => Some(lerp_pose(*p, *q, u)),
            (Some(p), None) => Some(lerp_pose(*p, *p, 0.0)),
            (None, _) => None,
        }
    }
}

fn lerp_pose(a: [f32; 3], b: [f32; 3], u: f64) -> [f64; 3] {
    let [ax, ay, at] = a.map(f64::from);
    let [bx, by, bt] = b.map(f64::from);
    let turn = crate::metrics::wrap_angle(bt - at);
    [
        ax + u * (bx - ax),
        ay + u * (by - ay),
        crate::metrics::wrap_angle(at + u * turn),
    ]
}
