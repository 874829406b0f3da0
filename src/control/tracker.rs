//! What the navigation stack may know of moving obstacles: where each is
//! now (shape, pose) and a velocity **estimated from its observed
//! positions** (the finite difference over the last control period), never
//! its script. A script that turns is therefore seen one period late, as a
//! real tracker would see it.
//!
//! With [`Forecast::Periodic`] the tracker also keeps each obstacle's
//! observed poses, and an obstacle seen to repeat its own path is
//! forecast by replaying it ([`super::periodic`]); the rest are still
//! extrapolated at their estimated velocity.

use super::periodic::{History, PeriodicConfig, Pose};
use super::track::Track;
use crate::sim::PhysicsWorld;
use crate::{Error, Result};

/// One obstacle as seen now: position, outline and heading (`None` for
/// a disc of the given bounding radius, as grid mode observes them).
pub type Sighting = ([f64; 2], f64, Option<(crate::scenario::Shape, f64)>);

/// How the tracker forecasts a moving obstacle. The periodic forecast is
/// the default: against constant velocity it gained on the held-out worlds
/// and changed no outcome on the default suite (docs/design-log.md, "Why
/// the defaults are what they are").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Forecast {
    /// At its estimated velocity, heading held.
    ConstantVelocity,
    /// By replaying its observed path once it has been seen to repeat it;
    /// otherwise at its estimated velocity.
    #[default]
    Periodic,
}

impl Forecast {
    pub const ALL: [Forecast; 2] = [Forecast::ConstantVelocity, Forecast::Periodic];

    pub fn name(self) -> &'static str {
        match self {
            Forecast::ConstantVelocity => "constant-velocity",
            Forecast::Periodic => "periodic",
        }
    }
}

impl std::str::FromStr for Forecast {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Forecast::ALL.into_iter().find(|f| f.name() == s).ok_or_else(|| {
            Error::invalid(
                "forecast",
                format!("unknown forecast `{s}`; expected constant-velocity or periodic"),
            )
        })
    }
}

/// Velocity estimates (and, with [`Forecast::Periodic`], observed paths)
/// of the world's moving obstacles.
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    /// Each obstacle's last observed position and time, by index.
    last: Vec<Option<([f64; 2], f64)>>,
    /// Each obstacle's observed poses while it has been present, by index
    /// (empty unless the forecast is periodic).
    histories: Vec<History>,
    forecast: Forecast,
    periodic: PeriodicConfig,
}

impl Tracker {
    /// A tracker forecasting with `forecast` (the default config of
    /// [`PeriodicConfig`] for the periodic one).
    pub fn new(forecast: Forecast) -> Self {
        Tracker {
            forecast,
            ..Tracker::default()
        }
    }

    /// Forgets every track (a new episode), keeping the forecast.
    pub fn reset(&mut self) {
        *self = Tracker::new(self.forecast);
    }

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

    /// The same from sightings with their outlines (a disc of the
    /// bounding radius where the outline is `None`).
    pub fn observe_sightings(&mut self, t: f64, seen: impl Iterator<Item = Option<Sighting>>) -> Vec<Track> {
        let mut tracks = Vec::new();
        for (i, o) in seen.enumerate() {
            if self.last.len() <= i {
                self.last.resize(i + 1, None);
                self.histories.resize(i + 1, History::default());
            }
            let velocity = match (self.last[i], &o) {
                (Some((p, t0)), Some((q, ..))) if t > t0 => [(q[0] - p[0]) / (t - t0), (q[1] - p[1]) / (t - t0)],
                _ => [0.0, 0.0],
            };
            self.last[i] = o.as_ref().map(|(q, ..)| (*q, t));
            let Some((position, radius, outline)) = o else {
                // Gone: what it did before says nothing of its return.
                self.histories[i] = History::default();
                continue;
            };
            let angle = outline.as_ref().map_or(0.0, |(_, a)| *a);
            let replay = (self.forecast == Forecast::Periodic)
                .then(|| self.histories[i].observe(Pose { t, p: position, angle }, radius, &self.periodic))
                .flatten();
            let disc = Track::disc(position, velocity, radius);
            tracks.push(match outline {
                Some((shape, angle)) => Track {
                    shape,
                    angle,
                    replay,
                    ..disc
                },
                None => Track { replay, ..disc },
            });
        }
        tracks
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shuttle observed in grid mode's bare sightings: constant velocity
    /// forecasts it through its turn, the periodic forecast turns with it
    /// once it has repeated, and both agree before that.
    #[test]
    fn the_periodic_forecast_turns_with_a_shuttle() {
        let x = |t: f64| {
            let u = t % 8.0;
            if u < 4.0 {
                u
            } else {
                8.0 - u
            }
        };
        let mut cv = Tracker::new(Forecast::ConstantVelocity);
        let mut pf = Tracker::new(Forecast::Periodic);
        for i in 0..=300 {
            let t = i as f64 * 0.1;
            let seen = || std::iter::once(Some(([x(t), 1.0], 0.3)));
            let a = cv.observe_positions(t, seen()).remove(0);
            let b = pf.observe_positions(t, seen()).remove(0);
            assert!(a.replay.is_none());
            if t < 8.0 {
                assert!(b.replay.is_none(), "t {t}: replayed before one period was seen");
            }
            if i == 300 {
                // t = 30, x = 2 going west; 3 s on it has turned at 0 and is at 1.
                let (p, _) = b.pose_at(3.0);
                assert!((p[0] - 1.0).abs() < 0.05, "{p:?}");
                let (q, _) = a.pose_at(3.0);
                assert!((q[0] + 1.0).abs() < 0.05, "{q:?}");
            }
        }
    }

    #[test]
    fn forecast_names_parse() {
        for f in Forecast::ALL {
            assert_eq!(f.name().parse::<Forecast>().unwrap(), f);
        }
        let e = "replay".parse::<Forecast>().unwrap_err().to_string();
        assert!(e.contains("constant-velocity or periodic"), "{e}");
    }
}
