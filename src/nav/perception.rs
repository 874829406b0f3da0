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

/// How scan points become obstacles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClusterConfig {
    /// A point this close to a static shape is the map's, m (beyond the
    /// scanner's own noise, added to it at three standard deviations).
    pub static_tolerance: f64,
    /// Consecutive points farther apart than this belong to different
    /// clusters, m.
    pub gap: f64,
    /// The radius of a cluster of one point, and the least of any, m.
    pub min_radius: f64,
    /// The least thickness of a flat piece's box, m.
    pub min_thickness: f64,
    /// A cluster whose points span more than this is split into pieces
    /// that do not, each its own disc (a barrier arm is a row of small
    /// discs, not one that covers the road), m.
    pub max_piece: f64,
    /// A disc matches the previous scan's nearest track within this, m.
    pub gate: f64,
    /// A track unseen this long is dropped, s.
    pub forget_after: f64,
}

impl Default for ClusterConfig {
    fn default() -> Self {
        ClusterConfig {
            static_tolerance: 0.06,
            gap: 0.3,
            min_radius: 0.1,
            min_thickness: 0.1,
            max_piece: 1.0,
            gate: 0.8,
            forget_after: 1.0,
        }
    }
}

/// One cluster of a scan as a disc.
#[derive(Clone, Debug, PartialEq)]
pub struct Blob {
    pub position: [f64; 2],
    /// A disc around `position` that bounds the outline.
    pub radius: f64,
    /// A flat piece's outline, a thin box along its points, and its
    /// angle (`None`: the disc).
    pub outline: Option<(Shape, f64)>,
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
        })
    }

    /// The tracks now: from a fresh scan when one falls due, else the last
    /// scan's carried forward to the present.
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

/// The clusters of `scan`'s points that `on_map` does not explain, as discs.
pub fn blobs(scan: &Scan, on_map: impl Fn([f64; 2]) -> bool, cfg: &ClusterConfig) -> Vec<Blob> {
    let [ox, oy, th] = scan.origin;
    let n = scan.ranges.len();
    let point = |j: usize| -> Option<([f64; 2], f64)> {
        let r = scan.ranges[j] as f64;
        if !r.is_finite() {
            return None;
        }
        let a = th + scan.angle_min + j as f64 * scan.angle_increment;
        let p = [ox + r * a.cos(), oy + r * a.sin()];
        (!on_map(p)).then_some((p, r))
    };
    let points: Vec<Option<([f64; 2], f64)>> = (0..n).map(point).collect();
    let apart = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) > cfg.gap;
    let mut clusters: Vec<Vec<([f64; 2], f64)>> = Vec::new();
    let mut current: Vec<([f64; 2], f64)> = Vec::new();
    for p in &points {
        match p {
            Some(q) if current.last().is_none_or(|l| !apart(l.0, q.0)) => current.push(*q),
            Some(q) => clusters.push(std::mem::replace(&mut current, vec![*q])),
            None if !current.is_empty() => clusters.push(std::mem::take(&mut current)),
            None => {}
        }
    }
    if !current.is_empty() {
        clusters.push(current);
    }
    // A full circle's last beam neighbours its first.
    let full = scan.angle_increment * n as f64 >= std::f64::consts::TAU - 1e-6;
    if full && clusters.len() > 1 {
        if let (Some(Some(a)), Some(Some(b))) = (points.first(), points.last()) {
            if !apart(a.0, b.0) {
                let first = clusters.remove(0);
                clusters.last_mut().expect("more than one").extend(first);
            }
        }
    }
    let pieces = clusters.iter().flat_map(|c| {
        let mut out: Vec<&[([f64; 2], f64)]> = Vec::new();
        let mut start = 0;
        for k in 1..c.len() {
            if (c[k].0[0] - c[start].0[0]).hypot(c[k].0[1] - c[start].0[1]) > cfg.max_piece {
                out.push(&c[start..k]);
                start = k;
            }
        }
        out.push(&c[start..]);
        out
    });
    pieces
        .map(|c| {
            let (first, last) = (c[0].0, c[c.len() - 1].0);
            let (near, nearest) = c
                .iter()
                .fold((f64::INFINITY, first), |b, q| if q.1 < b.0 { (q.1, q.0) } else { b });
            // The outermost beams fall on average half a beam's arc inside
            // the outline's edges.
            let span = (first[0] - last[0]).hypot(first[1] - last[1]);
            let chord = span + near * scan.angle_increment;
            let radius = (chord / 2.0).max(cfg.min_radius);
            // How far the nearest point bulges from the line of the two
            // outermost: about the radius for a disc, nothing for a face.
            let bulge = if span > 1e-9 {
                ((last[0] - first[0]) * (first[1] - nearest[1]) - (first[0] - nearest[0]) * (last[1] - first[1])).abs()
                    / span
            } else {
                radius
            };
            if bulge >= 0.5 * radius {
                let m = c.len() as f64;
                let centroid = c.iter().fold([0.0, 0.0], |s, q| [s[0] + q.0[0] / m, s[1] + q.0[1] / m]);
                let bearing = (centroid[1] - oy).atan2(centroid[0] - ox);
                let d = near + radius;
                let position = [ox + d * bearing.cos(), oy + d * bearing.sin()];
                // The disc grows to cover every point it was made from.
                let cover = c
                    .iter()
                    .map(|q| (q.0[0] - position[0]).hypot(q.0[1] - position[1]))
                    .fold(radius, f64::max);
                return Blob {
                    position,
                    radius: cover,
                    outline: None,
                };
            }
            // A face: a thin box along it, its near side on the points.
            let half = [chord / 2.0, (bulge / 2.0).max(cfg.min_thickness / 2.0)];
            let angle = (last[1] - first[1]).atan2(last[0] - first[0]);
            let mid = [(first[0] + last[0]) / 2.0, (first[1] + last[1]) / 2.0];
            // The side of the face away from the scanner.
            let (nx, ny) = (-angle.sin(), angle.cos());
            let away = if nx * (mid[0] - ox) + ny * (mid[1] - oy) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let position = [mid[0] + away * nx * half[1], mid[1] + away * ny * half[1]];
            Blob {
                position,
                radius: half[0].hypot(half[1]),
                outline: Some((Shape::Box { half }, angle)),
            }
        })
        .collect()
}
