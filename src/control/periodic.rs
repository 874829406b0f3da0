//! Periodic-motion forecast: an obstacle seen to repeat its own path is
//! forecast by replaying what it did one period ago.
//!
//! A forklift shuttling along an aisle, a trolley lapping a carousel, a
//! door sliding open and shut: after one cycle a tracker has seen their
//! future, where a constant-velocity extrapolation sends the forklift
//! through the end wall it is about to turn at. The detector compares the
//! obstacle's last observed poses (a window of `window` s, or half the
//! lag if longer) with its poses one lag earlier, for lags from
//! `min_period` to `max_period`; the shortest lag at which every pose
//! matches within `tolerance` (plus half the largest move between two
//! observations, the slack of interpolating between them), while the
//! obstacle moved at least `min_motion` in the window, is its period.
//! From then on its pose `t` s ahead is its observed pose at
//! `now + t − k·period`, with `k` the number of periods that brings that
//! time into the past (the idea of motion-pattern prediction, e.g.
//! Bennewitz et al., "Learning Motion Patterns of People", IJRR 2005, for
//! the simplest pattern: a repeating one).
//!
//! Invariants: only observed poses are used, never scripts. Every new
//! observation re-checks the match, and the first miss drops the period,
//! so an obstacle that breaks its pattern is extrapolated at constant
//! velocity again from that observation on (a script that changes is seen
//! one observation late, as without the forecast). A random walker never
//! matches and is never replayed; an obstacle that stands still is not
//! searched (nothing would tell its period).
//!
//! ```
//! use gundamq::control::periodic::{History, PeriodicConfig, Pose};
//! let cfg = PeriodicConfig::default();
//! let mut h = History::default();
//! // A shuttle between x = 0 and x = 4 at 1 m/s: period 8 s.
//! let x = |t: f64| { let u = t % 8.0; if u < 4.0 { u } else { 8.0 - u } };
//! let mut replay = None;
//! for i in 0..=300 {
//!     let t = i as f64 * 0.1;
//!     replay = h.observe(Pose { t, p: [x(t), 0.0], angle: 0.0 }, 0.3, &cfg);
//! }
//! let r = replay.expect("seen to repeat");
//! assert!((r.period - 8.0).abs() < 0.05);
//! // At t = 30 it is at x = 2 going back west; 3 s on it has turned at x = 0.
//! let (p, _) = r.pose_at(3.0);
//! assert!((p[0] - x(33.0)).abs() < 0.05, "{p:?}");
//! ```

use std::sync::Arc;

use crate::metrics::wrap_angle as wrap;

/// Tuning of the period detector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicConfig {
    /// Shortest period looked for, s.
    pub min_period: f64,
    /// Longest period looked for, s (the history kept is 1.5 × this).
    pub max_period: f64,
    /// Shortest stretch of poses that must match one period earlier, s.
    pub window: f64,
    /// How far a pose may lie from the one a period earlier, m (an angle
    /// counts as the arc it swings at the obstacle's bounding radius).
    pub tolerance: f64,
    /// How far the obstacle must have moved in the window, m.
    pub min_motion: f64,
    /// How often an obstacle without a period is searched, s.
    pub search_every: f64,
}

impl Default for PeriodicConfig {
    fn default() -> Self {
        PeriodicConfig {
            min_period: 2.0,
            max_period: 60.0,
            window: 6.0,
            tolerance: 0.05,
            min_motion: 0.3,
            search_every: 1.0,
        }
    }
}

impl PeriodicConfig {
    /// The stretch that must match for a lag: `window`, or half the lag.
    fn window_for(&self, lag: f64) -> f64 {
        self.window.max(0.5 * lag)
    }
}

/// An observed pose: time, position, heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub t: f64,
    pub p: [f64; 2],
    pub angle: f64,
}

/// A periodic obstacle's forecast: its observed poses and period.
#[derive(Clone, PartialEq)]
pub struct Replay {
    poses: Arc<Vec<Pose>>,
    pub period: f64,
    /// Its fastest observed speed over the last period, m/s.
    pub max_speed: f64,
    /// How far its last pose may lie from the one a period earlier, m
    /// (the match tolerance): with `max_speed`, a bound on how far the
    /// replay `t` s ahead lies from where it is now.
    pub mismatch: f64,
    /// How long after the last observation "now" is, s (a track carried
    /// forward between observations, [`super::track::Track::advanced`]).
    pub since: f64,
}

impl std::fmt::Debug for Replay {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Replay")
            .field("period", &self.period)
            .field("max_speed", &self.max_speed)
            .field("mismatch", &self.mismatch)
            .field("since", &self.since)
            .field("poses", &self.poses.len())
            .finish()
    }
}

impl Replay {
    /// Position and heading `dt` s after now (the last observation, or
    /// `since` after it).
    pub fn pose_at(&self, dt: f64) -> ([f64; 2], f64) {
        let dt = dt + self.since;
        let last = self.poses[self.poses.len() - 1];
        if dt <= 0.0 {
            return (last.p, last.angle);
        }
        let back = (dt / self.period).ceil() * self.period;
        let q = interpolate(&self.poses, last.t + dt - back);
        (q.p, q.angle)
    }
}

/// One obstacle's observation history and, once found, its period.
#[derive(Clone, Debug, Default)]
pub struct History {
    poses: Arc<Vec<Pose>>,
    period: Option<(f64, f64)>,
    next_search: f64,
    /// The largest [`gap`] between consecutive kept poses: kept up to date
    /// as poses come and recomputed only when old ones are trimmed (this
    /// runs for every obstacle at every observation).
    largest_step: f64,
    /// The match tolerance at the last observation, m.
    tolerance: f64,
}

impl History {
    /// Records `pose` (times must increase) of an obstacle of bounding
    /// radius `radius`; returns its replay while it repeats its path.
    pub fn observe(&mut self, pose: Pose, radius: f64, cfg: &PeriodicConfig) -> Option<Replay> {
        let poses = Arc::make_mut(&mut self.poses);
        if poses.last().is_some_and(|q| q.t >= pose.t) {
            return self.replay();
        }
        if let Some(previous) = poses.last() {
            self.largest_step = self.largest_step.max(gap(&pose, previous, radius));
        }
        poses.push(pose);
        // Keep what the longest lag and its window need, trimmed in chunks.
        let keep = cfg.max_period + cfg.window_for(cfg.max_period) + 1.0;
        if poses[0].t < pose.t - keep - cfg.max_period {
            let from = poses.partition_point(|q| q.t < pose.t - keep);
            poses.drain(..from);
            self.largest_step = largest_step(poses, radius);
        }
        self.tolerance = cfg.tolerance + 0.5 * self.largest_step;
        if let Some((lag, _)) = self.period {
            let back = interpolate(poses, pose.t - lag);
            if poses[0].t > pose.t - lag || gap(&pose, &back, radius) > self.tolerance {
                self.period = None;
                self.next_search = pose.t;
            }
        }
        if self.period.is_none() && pose.t >= self.next_search {
            self.next_search = pose.t + cfg.search_every;
            self.period = find_period(poses, radius, self.tolerance, cfg);
        }
        self.replay()
    }

    fn replay(&self) -> Option<Replay> {
        self.period.map(|(period, max_speed)| Replay {
            poses: Arc::clone(&self.poses),
            period,
            max_speed,
            mismatch: self.tolerance,
            since: 0.0,
        })
    }
}

/// The shortest lag at which the recent poses repeat within `tolerance`,
/// with the fastest speed seen over it; `None` when nothing repeats or
/// nothing moved.
fn find_period(poses: &[Pose], radius: f64, tolerance: f64, cfg: &PeriodicConfig) -> Option<(f64, f64)> {
    let n = poses.len();
    if n < 8 {
        return None;
    }
    let now = poses[n - 1].t;
    let span = now - poses[0].t;
    let spacing = span / (n - 1) as f64;
    let recent = &poses[poses.partition_point(|q| q.t < now - cfg.window)..];
    let moved: f64 = recent.windows(2).map(|w| gap(&w[1], &w[0], radius)).sum();
    if moved < cfg.min_motion || spacing <= 0.0 {
        return None;
    }
    // The worst gap over the lag's window, `None` past the tolerance.
    let worst = |lag: f64| {
        let from = poses.partition_point(|q| q.t < now - cfg.window_for(lag));
        // Newest first: a lag that fails usually fails at once.
        poses[from..].iter().rev().try_fold(0.0f64, |worst, q| {
            let e = gap(q, &interpolate(poses, q.t - lag), radius);
            (e <= tolerance).then_some(worst.max(e))
        })
    };
    // Lags a quarter of the observation spacing apart: periods are not
    // multiples of it, and the match must not depend on that.
    let step = 0.25 * spacing;
    let mut best: Option<(f64, f64)> = None;
    let mut k = 0usize;
    loop {
        let lag = cfg.min_period + k as f64 * step;
        if lag > cfg.max_period || lag + cfg.window_for(lag) > span {
            // A run of matching lags cut off by the history is not yet
            // known to hold its best lag: look again later.
            return None;
        }
        match (worst(lag), best) {
            (Some(e), Some((_, b))) if e < b => best = Some((lag, e)),
            (Some(e), None) => best = Some((lag, e)),
            // The first run of matching lags is over: its best is the period.
            (None, Some(_)) => break,
            _ => {}
        }
        k += 1;
    }
    let (coarse, _) = best?;
    // Refine between the neighbouring lags on the mean gap.
    let mean = |lag: f64| {
        let from = poses.partition_point(|q| q.t < now - cfg.window_for(lag));
        let window = &poses[from..];
        window
            .iter()
            .map(|q| gap(q, &interpolate(poses, q.t - lag), radius))
            .sum::<f64>()
            / window.len() as f64
    };
    let period = (-8..=8)
        .map(|i| coarse + i as f64 * step / 8.0)
        .filter(|&lag| lag + cfg.window_for(lag) <= span)
        .min_by(|a, b| mean(*a).total_cmp(&mean(*b)))
        .unwrap_or(coarse);
    // From the observation before the period's start: the replay
    // interpolates on that stretch too.
    let over = &poses[poses.partition_point(|q| q.t < now - period).saturating_sub(1)..];
    let max_speed = over
        .windows(2)
        .map(|w| (w[1].p[0] - w[0].p[0]).hypot(w[1].p[1] - w[0].p[1]) / (w[1].t - w[0].t))
        .fold(0.0, f64::max);
    Some((period, max_speed))
}

/// How far apart two poses are: the distance of their positions plus the
/// arc their headings' difference swings at `radius`.
fn gap(a: &Pose, b: &Pose, radius: f64) -> f64 {
    (a.p[0] - b.p[0]).hypot(a.p[1] - b.p[1]) + radius * wrap(a.angle - b.angle).abs()
}

/// The largest [`gap`] between consecutive poses.
fn largest_step(poses: &[Pose], radius: f64) -> f64 {
    poses.windows(2).map(|w| gap(&w[1], &w[0], radius)).fold(0.0, f64::max)
}

/// The pose at time `t`, linear between observations (clamped to the
/// first and last). Observations come about evenly spaced, so the index
/// is guessed from the spacing and then walked to: the DWA asks this for
/// every obstacle at every rollout step, and a binary search there cost
/// ten times the constant-velocity decision.
fn interpolate(poses: &[Pose], t: f64) -> Pose {
    let n = poses.len();
    let (first, last) = (poses[0], poses[n - 1]);
    if t <= first.t || n == 1 {
        return first;
    }
    if t >= last.t {
        return last;
    }
    // The first index whose time is at or after t.
    let guess = ((t - first.t) / (last.t - first.t) * (n - 1) as f64).ceil() as usize;
    let mut i = guess.clamp(1, n - 1);
    while i > 1 && poses[i - 1].t >= t {
        i -= 1;
    }
    while poses[i].t < t {
        i += 1;
    }
    let (a, b) = (poses[i - 1], poses[i]);
    if b.t == t {
        return b;
    }
    let u = (t - a.t) / (b.t - a.t);
    // Consecutive headings lie less than a turn apart: one wrap at most.
    let mut turn = b.angle - a.angle;
    if turn > std::f64::consts::PI {
        turn -= std::f64::consts::TAU;
    } else if turn < -std::f64::consts::PI {
        turn += std::f64::consts::TAU;
    }
    Pose {
        t,
        p: [a.p[0] + u * (b.p[0] - a.p[0]), a.p[1] + u * (b.p[1] - a.p[1])],
        angle: a.angle + u * turn,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn feed(h: &mut History, until: f64, dt: f64, f: impl Fn(f64) -> ([f64; 2], f64)) -> Option<Replay> {
        let cfg = PeriodicConfig::default();
        let mut out = None;
        let mut i = 0;
        loop {
            let t = i as f64 * dt;
            if t > until {
                return out;
            }
            let (p, angle) = f(t);
            out = h.observe(Pose { t, p, angle }, 0.3, &cfg);
            i += 1;
        }
    }

    /// A loop round a 4 m × 2 m rectangle at 0.7 m/s (period 12/0.7 s),
    /// sampled at 0.1 s (continuous mode) and at 0.43 s (a grid tick): the
    /// period is found, and the replay 0–20 s ahead is the loop itself,
    /// corners included, where constant velocity leaves it by metres.
    #[test]
    fn a_loop_is_found_and_replayed() {
        let period = 12.0 / 0.7;
        let at = |t: f64| {
            let s = (t * 0.7) % 12.0;
            let p = if s < 4.0 {
                [s, 0.0]
            } else if s < 6.0 {
                [4.0, s - 4.0]
            } else if s < 10.0 {
                [10.0 - s, 2.0]
            } else {
                [0.0, 12.0 - s]
            };
            (p, 0.0)
        };
        for dt in [0.1, 0.43] {
            let mut h = History::default();
            let r = feed(&mut h, 45.0, dt, at).expect("a loop repeats");
            assert!(
                (r.period - period).abs() < 0.02,
                "dt {dt}: {} against {period}",
                r.period
            );
            assert!((r.max_speed - 0.7).abs() < 0.02, "{}", r.max_speed);
            let now = (45.0 / dt).floor() * dt;
            for k in 0..=40 {
                let ahead = k as f64 * 0.5;
                let (p, _) = r.pose_at(ahead);
                let (q, _) = at(now + ahead);
                assert!(
                    (p[0] - q[0]).hypot(p[1] - q[1]) < 0.1,
                    "dt {dt}, {ahead} s ahead: {p:?} against {q:?}"
                );
                // The bound the DWA's early-out relies on.
                let (here, _) = r.pose_at(0.0);
                let moved = (p[0] - here[0]).hypot(p[1] - here[1]);
                assert!(
                    moved <= r.mismatch + r.max_speed * ahead + 1e-9,
                    "{ahead} s ahead: {moved} m"
                );
            }
        }
    }

    /// The guessed-index interpolation agrees with a plain binary search
    /// on unevenly spaced observations, at and between them and outside.
    #[test]
    fn interpolation_matches_a_binary_search() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut t = 0.0;
        let poses: Vec<Pose> = (0..200)
            .map(|_| {
                t += rng.random_range(0.01..0.5);
                Pose {
                    t,
                    p: [rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0)],
                    angle: 0.0,
                }
            })
            .collect();
        let reference = |t: f64| {
            let i = poses.partition_point(|q| q.t < t);
            if i == 0 {
                return poses[0].p;
            }
            if i == poses.len() {
                return poses[i - 1].p;
            }
            let (a, b) = (poses[i - 1], poses[i]);
            let u = (t - a.t) / (b.t - a.t);
            [a.p[0] + u * (b.p[0] - a.p[0]), a.p[1] + u * (b.p[1] - a.p[1])]
        };
        let end = poses[199].t;
        for k in 0..5000 {
            let t = -1.0 + (end + 2.0) * k as f64 / 5000.0;
            let (p, q) = (interpolate(&poses, t).p, reference(t));
            assert!(
                (p[0] - q[0]).abs() < 1e-9 && (p[1] - q[1]).abs() < 1e-9,
                "t {t}: {p:?} against {q:?}"
            );
        }
        for q in &poses {
            assert_eq!(interpolate(&poses, q.t).p, q.p);
        }
    }

    /// A turning box (a barrier arm swinging about a fixed pivot) repeats
    /// through its heading alone.
    #[test]
    fn a_swinging_arm_repeats_through_its_heading() {
        let mut h = History::default();
        let r = feed(&mut h, 40.0, 0.1, |t| {
            ([3.0, 3.0], 1.2 * (t * std::f64::consts::TAU / 7.0).sin())
        })
        .expect("the swing repeats");
        assert!((r.period - 7.0).abs() < 0.02, "{}", r.period);
    }

    /// Random walkers, constant-velocity movers and still obstacles are
    /// never replayed.
    #[test]
    fn nothing_aperiodic_is_replayed() {
        for seed in 0..20 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut h = History::default();
            let cfg = PeriodicConfig::default();
            let (mut p, mut heading) = ([5.0, 5.0], 0.0f64);
            for i in 0..1500 {
                if i % 20 == 0 {
                    heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                }
                p = [p[0] + 0.06 * heading.cos(), p[1] + 0.06 * heading.sin()];
                let replay = h.observe(
                    Pose {
                        t: i as f64 * 0.1,
                        p,
                        angle: 0.0,
                    },
                    0.25,
                    &cfg,
                );
                assert!(replay.is_none(), "seed {seed}: a random walk replayed at step {i}");
            }
        }
        let mut h = History::default();
        assert!(feed(&mut h, 60.0, 0.1, |t| ([0.5 * t, 1.0], 0.0)).is_none());
        let mut h = History::default();
        assert!(feed(&mut h, 60.0, 0.1, |_| ([1.0, 1.0], 0.0)).is_none());
    }

    /// A shuttle that changes its route is dropped at the first
    /// observation that misses, and found again once the new route has
    /// repeated.
    #[test]
    fn a_broken_pattern_is_dropped_at_once() {
        let cfg = PeriodicConfig::default();
        let shuttle = |t: f64, len: f64| {
            let u = t % (2.0 * len);
            if u < len {
                u
            } else {
                2.0 * len - u
            }
        };
        let mut h = History::default();
        let mut found_again = None;
        for i in 0..1200 {
            let t = i as f64 * 0.1;
            // 4 m legs until t = 40, then 3 m legs.
            let x = if t < 40.0 {
                shuttle(t, 4.0)
            } else {
                shuttle(t - 40.0, 3.0)
            };
            let r = h.observe(
                Pose {
                    t,
                    p: [x, 0.0],
                    angle: 0.0,
                },
                0.3,
                &cfg,
            );
            if (30.0..40.0).contains(&t) {
                assert!(
                    r.as_ref().is_some_and(|r| (r.period - 8.0).abs() < 0.02),
                    "t {t}: {r:?}"
                );
            }
            // At 40 the shuttle turns back at x = 0 as before, and the two
            // routes agree until x passes 3 m at t = 43.
            if (43.2..46.0).contains(&t) {
                assert!(r.is_none(), "t {t}: the old period survived the change");
            }
            if found_again.is_none() && r.as_ref().is_some_and(|r| (r.period - 6.0).abs() < 0.02) {
                found_again = Some(t);
            }
        }
        let t = found_again.expect("the new route is found");
        assert!(t < 40.0 + 6.0 + 6.0 + 1.5, "found again at {t}");
    }
}
