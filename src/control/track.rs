//! A moving obstacle as the tracker reports it and the local planner,
//! SIPP and the safety layer read it: its outline, pose and estimated
//! velocity, forecast ahead ([`Track::pose_at`]).

use super::periodic::Replay;
use crate::scenario::Shape;

/// A moving obstacle as a tracker reports it: its observed outline and
/// pose, its estimated velocity and a disc that bounds the outline.
/// Extrapolated, it translates at `velocity` and keeps its heading (no
/// turn rate is estimated), unless the tracker has seen it repeat its
/// path: then `replay` forecasts its pose ([`super::periodic`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    pub position: [f64; 2],
    pub velocity: [f64; 2],
    /// The outline in its own frame, placed at `position` turned by `angle`.
    pub shape: Shape,
    pub angle: f64,
    /// Radius of the disc around `position` that bounds `shape`.
    pub radius: f64,
    /// Its observed path, replayed, while it repeats it.
    pub replay: Option<Replay>,
}

impl Track {
    /// A disc-shaped track (what grid mode's observations give).
    pub fn disc(position: [f64; 2], velocity: [f64; 2], radius: f64) -> Self {
        Track {
            position,
            velocity,
            shape: Shape::Circle { radius },
            angle: 0.0,
            radius,
            replay: None,
        }
    }

    /// Position and heading forecast `t` s ahead.
    pub fn pose_at(&self, t: f64) -> ([f64; 2], f64) {
        match &self.replay {
            Some(r) => r.pose_at(t),
            None => (
                [
                    self.position[0] + self.velocity[0] * t,
                    self.position[1] + self.velocity[1] * t,
                ],
                self.angle,
            ),
        }
    }

    /// The track as forecast `t` s ahead (its outline at that pose).
    pub fn at(&self, t: f64) -> Track {
        let (position, angle) = self.pose_at(t);
        Track {
            position,
            angle,
            replay: None,
            ..self.clone()
        }
    }

    /// The track carried `dt` s forward at its forecast, its replay
    /// (if any) kept and counted from then.
    pub fn advanced(&self, dt: f64) -> Track {
        if dt <= 0.0 {
            return self.clone();
        }
        let (position, angle) = self.pose_at(dt);
        Track {
            position,
            angle,
            replay: self.replay.as_ref().map(|r| {
                let mut r = r.clone();
                r.since += dt;
                r
            }),
            ..self.clone()
        }
    }

    /// A bound on its speed over the forecast, m/s.
    pub fn speed_bound(&self) -> f64 {
        let v = self.velocity[0].hypot(self.velocity[1]);
        self.replay.as_ref().map_or(v, |r| r.max_speed.max(v))
    }

    /// Discs that together cover the outline: `(centre, radius)` in world
    /// coordinates. A circle is itself; a box is split along its long side
    /// into squares' worth of discs (a 3 m × 0.15 m barrier arm is 20 discs
    /// of 0.1 m rather than one of 1.5 m); a polygon is covered as its box
    /// in its own frame. For planners that think in discs (SIPP).
    pub fn covering_discs(&self) -> Vec<([f64; 2], f64)> {
        let (centre, half) = match &self.shape {
            Shape::Circle { radius } => return vec![(self.position, *radius)],
            Shape::Box { half } => ([0.0, 0.0], *half),
            Shape::Polygon { points } => {
                let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                for p in points {
                    for k in 0..2 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
                (
                    [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0],
                    [(hi[0] - lo[0]) / 2.0, (hi[1] - lo[1]) / 2.0],
                )
            }
        };
        let along_x = half[0] >= half[1];
        let (long, short) = if along_x {
            (half[0], half[1])
        } else {
            (half[1], half[0])
        };
        // One disc per square of side 2·short, at most 32.
        let n = ((long / short.max(1e-9)).ceil() as usize).clamp(1, 32);
        let piece = long / n as f64;
        let radius = piece.hypot(short);
        let (sin, cos) = self.angle.sin_cos();
        (0..n)
            .map(|i| {
                let a = -long + (2 * i + 1) as f64 * piece;
                let local = if along_x {
                    [centre[0] + a, centre[1]]
                } else {
                    [centre[0], centre[1] + a]
                };
                let world = [
                    self.position[0] + cos * local[0] - sin * local[1],
                    self.position[1] + sin * local[0] + cos * local[1],
                ];
                (world, radius)
            })
            .collect()
    }

    /// Distance from `p` to the outline extrapolated `t` s ahead (negative
    /// inside), or `None` when `p` lies farther than `reach` from its
    /// bounding disc: the outline is then farther than `reach` too.
    pub fn distance_at(&self, p: [f64; 2], t: f64, reach: f64) -> Option<f64> {
        if let Some(r) = &self.replay {
            // A replay starts within `mismatch` of where the obstacle is
            // now and moves no faster than its fastest speed seen when the
            // period was found: far enough away, `p` is out of reach without
            // looking the pose up (the DWA asks at every rollout step). Each
            // later cycle matches that one within the tolerance, so the bound
            // can be short by about one more `mismatch` (~0.1 m); the DWA's
            // reach holds its 0.5 m clearance cap, so only the clearance
            // score near the cap can differ, never an admissibility check.
            let (dx, dy) = (p[0] - self.position[0], p[1] - self.position[1]);
            let bound = self.radius + reach + r.mismatch + r.max_speed * t;
            if dx * dx + dy * dy >= bound * bound {
                return None;
            }
        }
        let (at, angle) = self.pose_at(t);
        let (dx, dy) = (p[0] - at[0], p[1] - at[1]);
        let bound = self.radius + reach;
        if dx * dx + dy * dy >= bound * bound {
            return None;
        }
        let (sin, cos) = angle.sin_cos();
        Some(self.shape.distance_local([cos * dx + sin * dy, -sin * dx + cos * dy]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::pure_pursuit::dist;

    /// The covering discs hold every point of the outline, and an
    /// elongated box needs far smaller ones than its bounding disc.
    #[test]
    fn covering_discs_cover_the_outline() {
        let shapes = [
            Shape::Box { half: [1.5, 0.075] },
            Shape::Box { half: [0.3, 0.5] },
            Shape::Polygon {
                points: vec![[-0.35, -0.3], [0.4, 0.0], [-0.35, 0.3]],
            },
        ];
        for (k, shape) in shapes.into_iter().enumerate() {
            let track = Track {
                shape,
                angle: 0.4 + k as f64,
                ..Track::disc([2.0, -1.0], [0.0, 0.0], 0.0)
            };
            let discs = track.covering_discs();
            let (sin, cos) = track.angle.sin_cos();
            // A grid of local points; those inside the outline must be in a disc.
            for i in 0..=60 {
                for j in 0..=60 {
                    let local = [-1.6 + 3.2 * i as f64 / 60.0, -1.6 + 3.2 * j as f64 / 60.0];
                    if !track.shape.contains_local(local) {
                        continue;
                    }
                    let w = [
                        track.position[0] + cos * local[0] - sin * local[1],
                        track.position[1] + sin * local[0] + cos * local[1],
                    ];
                    assert!(
                        discs.iter().any(|(c, r)| dist(*c, w) <= r + 1e-9),
                        "{:?}: {local:?} uncovered",
                        track.shape
                    );
                }
            }
        }
        let arm = Track {
            shape: Shape::Box { half: [1.5, 0.075] },
            ..Track::disc([0.0, 0.0], [0.0, 0.0], 1.5)
        };
        let discs = arm.covering_discs();
        assert_eq!(discs.len(), 20);
        assert!(discs.iter().all(|(_, r)| *r < 0.11), "{discs:?}");
    }
}
