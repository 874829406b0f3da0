//! Where the continuous stack's knowledge of moving obstacles comes from.
//!
//! [`Perception::GroundTruth`] (the default) reads the physics world's
//! obstacles: their shapes and poses now, their velocities estimated by
//! the tracker. [`Perception::Lidar`] reads only the robot's scanner, as a
//! real robot would: at the scanner's rate, the scan's points that are not
//! on the static map are split into clusters where consecutive beams'
//! points lie apart ([`ClusterConfig::gap`]) and cut into pieces that
//! span at most [`ClusterConfig::max_piece`] (a barrier arm is a row of
//! pieces, not one disc that covers the road). A piece whose nearest
//! point bulges from the line of its outermost ones by half its width or
//! more is a disc (its radius half that width widened by a beam's arc, its
//! centre that far behind the nearest point: exact for a disc seen from
//! outside; then grown to cover every point); a flatter one is a thin box
//! along its points, its near side on them (a cart's side, a barrier arm);
//! the pieces are matched to the previous scan's by nearest neighbour
//! within a gate, and the unchanged [`Tracker`] estimates their
//! velocities and periodic paths. Between scans the tracks are carried
//! forward at their forecast.
//!
//! What a real robot lacks follows: nothing is seen beyond the scanner's
//! range or behind a wall, a mover against a wall loses the points the map
//! explains, two movers side by side may merge into one disc, and a
//! cluster's identity can swap when two cross.

pub use super::clusters::{blobs, Blob, ClusterConfig};
use crate::control::track::Track;
use crate::control::tracker::{Sighting, Tracker};
use crate::robot::lidar::LidarConfig;
use crate::robot::DiffDrive;
use crate::scenario::Shape;
use crate::sim::lidar::{Lidar, Scan};
use crate::sim::physics::ObstacleView;
use crate::sim::PhysicsWorld;
use crate::{Error, Result};
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::shape::SharedShape;

/// Where the stack's moving obstacles come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Perception {
    /// The physics world's obstacles as they are (shape and pose).
    #[default]
    GroundTruth,
    /// Clusters of the robot's lidar scan ([`ScanPerception`]).
    Lidar,
}

impl Perception {
    pub const ALL: [Perception; 2] = [Perception::GroundTruth, Perception::Lidar];

    pub fn name(self) -> &'static str {
        match self {
            Perception::GroundTruth => "ground-truth",
            Perception::Lidar => "lidar",
        }
    }
}

impl std::str::FromStr for Perception {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Perception::ALL.into_iter().find(|p| p.name() == s).ok_or_else(|| {
            Error::invalid(
                "perception",
                format!("unknown perception `{s}`; expected ground-truth or lidar"),
            )
        })
    }
}

/// A perceived obstacle in the form the stack's geometry reads.
#[derive(Clone, Debug)]
pub struct Perceived {
    shape: Shape,
    collider: SharedShape,
    position: [f64; 2],
    angle: f64,
    velocity: [f64; 2],
}

impl Perceived {
    fn of(track: &Track) -> Self {
        Perceived {
            collider: crate::sim::geometry::shared_shape(&track.shape),
            shape: track.shape.clone(),
            position: track.position,
            angle: track.angle,
            velocity: track.velocity,
        }
    }

    pub fn view(&self) -> ObstacleView<'_> {
        ObstacleView {
            shape: &self.shape,
            collider_shape: &self.collider,
            position: self.position,
            angle: self.angle,
            velocity: self.velocity,
            active: true,
        }
    }
}

/// A track's identity between scans.
#[derive(Clone, Copy, Debug)]
struct Identity {
    position: [f64; 2],
    velocity: [f64; 2],
    seen: f64,
}

/// The lidar, the static map it is read against, and the tracks.
pub struct ScanPerception {
    pub config: ClusterConfig,
    lidar: Lidar,
    statics: Vec<(SharedShape, Pose, [f64; 4])>,
    tracker: Tracker,
    identities: Vec<Option<Identity>>,
    next_scan: f64,
    scan_time: f64,
    tracks: Vec<Track>,
    /// The last scan taken.
    latest: Option<Scan>,
}

impl ScanPerception {
    /// The robot's own scanner (or the default one on its axle, for a
    /// robot without one), seeded by `seed`.
    pub fn new(world: &PhysicsWorld, robot: &DiffDrive, tracker: Tracker, seed: u64) -> Result<Self> {
        let lidar = robot.lidar.as_ref().map_or_else(LidarConfig::default, |l| l.config);
        let mut config = ClusterConfig::default();
        config.static_tolerance += 3.0 * lidar.noise_std;
        let statics = world
            .static_shapes()
            .into_iter()
            .map(|(shape, pose)| {
                let b = shape.compute_aabb(&pose);
                (
                    shape,
                    pose,
                    [b.mins.x as f64, b.mins.y as f64, b.maxs.x as f64, b.maxs.y as f64],
                )
            })
            .collect();
        Ok(ScanPerception {
            config,
            lidar: Lidar::new(lidar, seed)?,
            statics,
            tracker,
            identities: Vec::new(),
            next_scan: 0.0,
            scan_time: 0.0,
            tracks: Vec::new(),
            latest: None,
        })
    }

    /// The tracks now: from a fresh scan when one falls due, else the last
    /// scan's carried forward to the present.
    /// The last scan taken, and the scanner that took it.
    pub fn latest_scan(&self) -> Option<(&Scan, &LidarConfig)> {
        self.latest.as_ref().map(|s| (s, &self.lidar.config))
    }

    pub fn perceive(&mut self, world: &PhysicsWorld) -> Vec<Track> {
        let now = world.time();
        if now >= self.next_scan - 1e-9 {
            let scan = self.lidar.scan(world);
            while self.next_scan <= now + 1e-9 {
                self.next_scan += self.lidar.period();
            }
            let blobs = blobs(&scan, |p| self.on_map(p), &self.config);
            let sightings = self.associate(&blobs, scan.time);
            self.tracks = self.tracker.observe_sightings(scan.time, sightings.into_iter());
            self.scan_time = scan.time;
            self.latest = Some(scan);
        }
        let dt = now - self.scan_time;
        self.tracks.iter().map(|t| t.advanced(dt)).collect()
    }

    /// Whether a scan point lies on the static map (border included).
    fn on_map(&self, p: [f64; 2]) -> bool {
        let tol = self.config.static_tolerance;
        let v = Vector::new(p[0] as f32, p[1] as f32);
        self.statics.iter().any(|(shape, pose, b)| {
            p[0] >= b[0] - tol
                && p[0] <= b[2] + tol
                && p[1] >= b[1] - tol
                && p[1] <= b[3] + tol
                && (shape.distance_to_point(pose, v, true) as f64) <= tol
        })
    }

    /// Each track identity's sighting in this scan (`None`: not seen), by
    /// identity: every blob goes to the nearest unmatched identity whose
    /// forecast lies within the gate, closest pairs first, or to a new one.
    fn associate(&mut self, blobs: &[Blob], t: f64) -> Vec<Option<Sighting>> {
        let gate = self.config.gate;
        for slot in &mut self.identities {
            if slot.is_some_and(|id| t - id.seen > self.config.forget_after) {
                *slot = None;
            }
        }
        let mut pairs = Vec::new();
        for (b, blob) in blobs.iter().enumerate() {
            for (i, id) in self.identities.iter().enumerate() {
                if let Some(id) = id {
                    let dt = t - id.seen;
                    let guess = [
                        id.position[0] + id.velocity[0] * dt,
                        id.position[1] + id.velocity[1] * dt,
                    ];
                    let d = (guess[0] - blob.position[0]).hypot(guess[1] - blob.position[1]);
                    if d <= gate {
                        pairs.push((d, b, i));
                    }
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut blob_of = vec![None; self.identities.len()];
        let mut taken = vec![false; blobs.len()];
        for (_, b, i) in pairs {
            if !taken[b] && blob_of[i].is_none() {
                taken[b] = true;
                blob_of[i] = Some(b);
            }
        }
        for (b, _) in blobs.iter().enumerate().filter(|(b, _)| !taken[*b]) {
            let free = (0..self.identities.len()).find(|&i| self.identities[i].is_none() && blob_of[i].is_none());
            let i = free.unwrap_or_else(|| {
                self.identities.push(None);
                blob_of.push(None);
                self.identities.len() - 1
            });
            blob_of[i] = Some(b);
            // A new identity: a reused slot must not inherit a velocity.
            self.identities[i] = None;
        }
        let mut sightings = vec![None; self.identities.len()];
        for (i, b) in blob_of.iter().enumerate() {
            if let Some(&b) = b.as_ref() {
                let blob = &blobs[b];
                let velocity = self.identities[i].map_or([0.0, 0.0], |id| {
                    let dt = (t - id.seen).max(1e-9);
                    [
                        (blob.position[0] - id.position[0]) / dt,
                        (blob.position[1] - id.position[1]) / dt,
                    ]
                });
                self.identities[i] = Some(Identity {
                    position: blob.position,
                    velocity,
                    seen: t,
                });
                sightings[i] = Some((blob.position, blob.radius, blob.outline.clone()));
            }
        }
        sightings
    }
}

/// The obstacles `tracks` as the stack's geometry reads them.
pub fn perceived(tracks: &[Track]) -> Vec<Perceived> {
    tracks.iter().map(Perceived::of).collect()
}
