//! What the navigation stack may know of moving obstacles: where each is
//! now (shape, pose) and a velocity **estimated from its observed
//! positions** (the finite difference over the last control period), never
//! its script. A script that turns is therefore seen one period late, as a
//! real tracker would see it.

use super::dwa::Track;
use crate::sim::PhysicsWorld;

/// One obstacle as seen now: position, outline and heading (`None` for
/// a disc of the given bounding radius, as grid mode observes them).
type Sighting = ([f64; 2], f64, Option<(crate::scenario::Shape, f64)>);

/// Finite-difference velocity estimates of the world's moving obstacles.
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    /// Each obstacle's last observed position and time, by index.
    last: Vec<Option<([f64; 2], f64)>>,
}

impl Tracker {
    /// Observes the world now; returns the active obstacles as tracks (the
    /// observed outline and heading, a disc bounding it, the velocity
    /// estimated from the previous observation: zero on the first).
    pub fn observe(&mut self, world: &PhysicsWorld) -> Vec<Track> {
        let seen = world.obstacles().map(|o| {
            o.active
                .then(|| (o.position, o.shape.bounding_radius(), Some((o.shape.clone(), o.angle))))
        });
        self.observe_sightings(world.time(), seen)
    }

    /// The same from bare observations at time `t`: by obstacle index, its
    /// position and bounding radius, `None` while it is absent (grid mode's
    /// [`crate::sim::GridWorld::observed`]).
    pub fn observe_positions(&mut self, t: f64, seen: impl Iterator<Item = Option<([f64; 2], f64)>>) -> Vec<Track> {
        self.observe_sightings(t, seen.map(|o| o.map(|(p, r)| (p, r, None))))
    }

    /// The same from sightings with their outlines.
    fn observe_sightings(&mut self, t: f64, seen: impl Iterator<Item = Option<Sighting>>) -> Vec<Track> {
        let mut tracks = Vec::new();
        for (i, o) in seen.enumerate() {
            if self.last.len() <= i {
                self.last.resize(i + 1, None);
            }
            let velocity = match (self.last[i], &o) {
                (Some((p, t0)), Some((q, ..))) if t > t0 => [(q[0] - p[0]) / (t - t0), (q[1] - p[1]) / (t - t0)],
                _ => [0.0, 0.0],
            };
            self.last[i] = o.as_ref().map(|(q, ..)| (*q, t));
            if let Some((position, radius, outline)) = o {
                let disc = Track::disc(position, velocity, radius);
                tracks.push(match outline {
                    Some((shape, angle)) => Track { shape, angle, ..disc },
                    None => disc,
                });
            }
        }
        tracks
    }
}
