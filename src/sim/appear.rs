//! When an obstacle scheduled to appear during an episode comes into
//! existence: at its `appear` time if its shape, grown by the robot's
//! stopping distance at its current speed, leaves the robot clear, else at
//! the first step after when it does (never on the robot: no robot could
//! have avoided it). It disappears at its `disappear` time as scheduled.
//! An obstacle present from the start (`appear = 0`) is not held back:
//! seeded phases keep those off the robot ([`crate::scenario::start`]).

use crate::scenario::MovingObstacle;
use rapier2d::math::Pose;
use rapier2d::parry::{query, shape::Shape};
use serde::Serialize;

/// An appearance later than its schedule.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct AppearDelay {
    pub name: String,
    /// The `appear` time the scenario gives, s.
    pub scheduled: f64,
    /// When it appeared, s; `None` if it never did within the episode.
    pub actual: Option<f64>,
}

/// Whether obstacle `m` exists at `t`; `appeared_at` holds when it came
/// into existence, and `clear()` says whether its spot leaves the robot
/// clear now (asked only while its appearance is due).
pub fn present(m: &MovingObstacle, appeared_at: &mut Option<f64>, t: f64, clear: impl FnOnce() -> bool) -> bool {
    if !m.active(t) {
        return false;
    }
    if m.appear <= 0.0 || appeared_at.is_some() {
        return true;
    }
    let now = clear();
    if now {
        *appeared_at = Some(t);
    }
    now
}

/// Whether an obstacle's shape at `at` lies farther than `stop` (the
/// robot's stopping distance, m) from the robot's `body` at `robot`: its
/// spot is clear for it to appear.
pub fn spot_clear(body: (&dyn Shape, &Pose), shape: &dyn Shape, at: &Pose, stop: f64) -> bool {
    query::distance(body.1, body.0, at, shape).is_ok_and(|d| d.distance as f64 > stop)
}

/// The robot's stopping distance at speed `v` with deceleration `a`, m.
pub fn stopping_distance(v: f64, a: f64) -> f64 {
    v * v / (2.0 * a.max(1e-9))
}

/// The appearances of `moving` that came later than scheduled (by more
/// than `step`, one step of the world's clock), or not at all.
pub fn delays<'a>(
    moving: impl Iterator<Item = (&'a MovingObstacle, Option<f64>)>,
    step: f64,
    now: f64,
) -> Vec<AppearDelay> {
    moving
        .filter(|(m, _)| m.appear > 0.0 && m.appear <= now)
        .filter(|(m, at)| at.is_none_or(|t| t > m.appear + step + 1e-9))
        .map(|(m, at)| AppearDelay {
            name: m.name.clone(),
            scheduled: m.appear,
            actual: at,
        })
        .collect()
}
