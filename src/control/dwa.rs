//! The Dynamic Window Approach local planner (Fox, Burgard & Thrun, "The
//! Dynamic Window Approach to Collision Avoidance", IEEE Robotics &
//! Automation Magazine 4(1), 1997), following a global path.
//!
//! Each control period it samples body velocities (v, ω) inside the
//! *dynamic window*: those the acceleration limits can reach from the
//! **measured** velocity within one period, and within the robot's speed
//! limits (a little reverse included). Each sample is rolled out as a
//! constant-velocity arc over `horizon` seconds and checked against the
//! static obstacles (a distance field of the bare static grid) and the
//! moving obstacles extrapolated at their tracked velocity. Admissible
//! rollouts keep `margin` of clearance throughout; among them the score
//! weighs the cost to go along the global path from the rollout's end,
//! its distance from the path, its heading to the path ahead, its
//! clearance and its speed (the critics of Nav2's DWB, after the paper's
//! heading, distance and velocity terms).
//!
//! A moving obstacle is its observed outline (disc, box or polygon) moved
//! at its estimated velocity, measured by exact signed distance. While one
//! can reach the robot within the horizon, each (v, ω) is also rolled out
//! held for a while and then braked to a stand (`brake_after`): the side
//! step that waits for a walker to pass.
//!
//! When the path ahead lies behind the robot (`rotate_first`), nothing
//! moving is near and the robot is all but stopped, it first turns in
//! place at its full turn rate, braking to end on the bearing (as Nav2's
//! rotation shim does): a constant arc that ends on the bearing turns at
//! only the error over the horizon. A disc turning in place touches no
//! wall.
//!
//! When no rollout from the window is admissible, it also rolls out
//! targets at the top speed forward, at each sampled turn rate, each
//! reached by accelerating at the limits from the measured velocity and
//! then held, and sends the first period's step toward the best one
//! (`ramped_escape`). Held constant, the window's arcs cannot express a
//! robot that speeds up: standing in a walker's lane, the only arcs within
//! one period's reach back off at the reverse limit (0.21 m/s for a
//! Kobuki), which a 0.6 m/s walker catches; speeding up into a turn gets
//! out of the lane.
//!
//! When no rollout of either kind is admissible and something is coming,
//! the robot gets out of the way: it takes the rollout that stays clear
//! longest (then the one with the most clearance), which may back off or
//! turn aside, instead of waiting to be hit.
//!
//! ```
//! use gundamq::control::dwa::{Dwa, DwaConfig, Track};
//! use gundamq::sim::RobotState;
//! let robot = gundamq::robot::shipped::load("kobuki.urdf".as_ref(), &Default::default()).unwrap();
//! let dwa = Dwa::new(DwaConfig::default());
//! let path = [[0.0, 0.0], [5.0, 0.0]];
//! let here = RobotState::default();
//! // Open space, path straight ahead: drive forward.
//! let open = |_: [f64; 2]| 10.0;
//! let (v, w) = dwa.choose(&here, &robot, 0.1, &path, &open, &[]);
//! assert!(v > 0.0 && w.abs() < 0.2);
//! // A walker coming head-on: the chosen arc avoids it.
//! let walker = Track::disc([1.2, 0.0], [-0.5, 0.0], 0.3);
//! let (v2, w2) = dwa.choose(&here, &robot, 0.1, &path, &open, &[walker]);
//! assert!(v2 < v || w2.abs() > 0.1);
//! ```

use super::periodic::Replay;
use super::pure_pursuit::{dist, project};
use crate::robot::DiffDrive;
use crate::scenario::Shape;
use crate::sim::RobotState;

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

/// Tuning of the local planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DwaConfig {
    /// Rollout length, s.
    pub horizon: f64,
    /// Rollout step, s.
    pub step: f64,
    /// Samples of v and of ω across the window.
    pub v_samples: usize,
    pub w_samples: usize,
    /// Reverse allowed, as a share of the top speed.
    pub reverse: f64,
    /// Clearance an admissible rollout keeps from every obstacle, m.
    pub margin: f64,
    /// Weight of the cost to go along the path (per m).
    pub cost_to_go: f64,
    /// Weight of the end's distance from the path (per m).
    pub path_distance: f64,
    /// Weight of the end heading's angle to the path ahead (per rad).
    pub heading: f64,
    /// Weight of the clearance (per m, up to `clearance_cap`).
    pub clearance: f64,
    pub clearance_cap: f64,
    /// Weight of the speed (per m/s).
    pub speed: f64,
    /// How far ahead of the end's projection the heading aims, m.
    pub lookahead: f64,
    /// When something moving is within reach of the horizon, or no
    /// constant arc stays clear, each (v, ω) is also rolled out
    /// held for each of these times, s, then braked to rest at the
    /// acceleration limits and stood for the rest of the horizon: the side
    /// step that waits at a wall for a walker to pass, which no constant
    /// arc can express (Fox et al.'s admissibility is itself about
    /// stopping in time). Negative: unused.
    pub brake_after: [f64; 2],
    /// Heading error to the path ahead, rad, above which a robot that can
    /// stop within one period turns in place first, when nothing moving
    /// is within reach: constant arcs scored where they end turn at only
    /// error / horizon, so a robot facing away from its path turned round
    /// at a fraction of its turn rate. Above π: never.
    pub rotate_first: f64,
    /// When no arc of the window stays clear, also roll out turns the
    /// robot accelerates into at its top speed (see the module doc).
    pub ramped_escape: bool,
}

impl Default for DwaConfig {
    fn default() -> Self {
        DwaConfig {
            horizon: 2.0,
            step: 0.15,
            v_samples: 7,
            w_samples: 11,
            reverse: 0.3,
            margin: 0.05,
            cost_to_go: 1.0,
            path_distance: 1.5,
            heading: 0.3,
            clearance: 0.4,
            clearance_cap: 0.5,
            speed: 0.3,
            lookahead: 0.6,
            brake_after: [0.5, 1.0],
            rotate_first: 1.75,
            ramped_escape: true,
        }
    }
}

/// The local planner (stateless between periods: everything it needs is
/// measured or tracked anew).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dwa {
    pub config: DwaConfig,
}

/// A rollout's velocities: from `from`, each step moved toward `target`
/// by at most `ramp` = (Δv, Δω), until `hold` s; then braked to rest by
/// `braking` per step.
#[derive(Clone, Copy, Debug)]
struct Motion {
    target: (f64, f64),
    from: (f64, f64),
    ramp: (f64, f64),
    hold: f64,
    braking: (f64, f64),
}

/// One rollout's verdict.
#[derive(Clone, Copy, Debug)]
struct Rollout {
    v: f64,
    w: f64,
    /// Time the rollout stays clear (the horizon when it stays clear).
    clear_for: f64,
    /// Smallest clearance along it, m.
    min_clearance: f64,
    score: f64,
}

/// The best rollouts offered so far: the best-scored of those that stay
/// clear over the horizon, and the one that stays clear longest (then
/// with the most clearance) of those that do not.
#[derive(Default)]
struct Best {
    safe: Option<Rollout>,
    escape: Option<Rollout>,
}

impl Best {
    fn offer(&mut self, r: Rollout, horizon: f64) {
        if r.clear_for >= horizon - 1e-9 {
            if self.safe.is_none_or(|b| r.score > b.score) {
                self.safe = Some(r);
            }
        } else if self
            .escape
            .is_none_or(|b| (r.clear_for, r.min_clearance) > (b.clear_for, b.min_clearance))
        {
            self.escape = Some(r);
        }
    }
}

impl Dwa {
    pub fn new(config: DwaConfig) -> Self {
        Dwa { config }
    }

    /// How far a static distance field must be exact for this planner, m:
    /// the clearance it scores (footprint `radius` plus the cap) plus two
    /// cells of `resolution` (a `DistanceField::clearance_within` limit).
    pub fn clearance_limit(&self, radius: f64, resolution: f64) -> f64 {
        radius + self.config.clearance_cap + 2.0 * resolution
    }

    /// The body velocity (v, ω) for the next control period of length
    /// `period`, from the measured state `s`, following `path` (world
    /// waypoints, the robot's position first or near), with
    /// `static_clearance(p)` the distance from `p` to the nearest static
    /// obstacle and `tracks` the moving ones.
    pub fn choose(
        &self,
        s: &RobotState,
        robot: &DiffDrive,
        period: f64,
        path: &[[f64; 2]],
        static_clearance: &dyn Fn([f64; 2]) -> f64,
        tracks: &[Track],
    ) -> (f64, f64) {
        self.choose_guided(s, robot, period, &PathGuide::new(path), static_clearance, tracks)
    }

    fn choose_guided(
        &self,
        s: &RobotState,
        robot: &DiffDrive,
        period: f64,
        guide: &PathGuide,
        static_clearance: &dyn Fn([f64; 2]) -> f64,
        tracks: &[Track],
    ) -> (f64, f64) {
        let c = &self.config;
        let lim = robot.limits;
        let (v_lo, v_hi) = window(
            s.v,
            lim.max_linear_acceleration * period,
            -c.reverse * lim.max_linear_speed,
            lim.max_linear_speed,
        );
        let (w_lo, w_hi) = window(
            s.omega,
            lim.max_angular_acceleration * period,
            -lim.max_angular_speed,
            lim.max_angular_speed,
        );
        let radius = robot.footprint_radius;
        let mut best = Best::default();
        let braking = (
            lim.max_linear_acceleration * c.step,
            lim.max_angular_acceleration * c.step,
        );
        let holds = std::iter::once(f64::INFINITY).chain(c.brake_after.into_iter().filter(|&h| h >= 0.0));
        // Braking variants matter when something moving can reach the
        // robot within the horizon, or when no constant arc stays clear.
        let reach = c.horizon * lim.max_linear_speed;
        let threatened = tracks.iter().any(|o| {
            let gap = (o.position[0] - s.x).hypot(o.position[1] - s.y) - o.radius - radius;
            gap < reach + c.horizon * o.speed_bound()
        });
        let stoppable = s.v.abs() <= lim.max_linear_acceleration * period;
        if !threatened && stoppable {
            let (_, _, ahead) = guide.cost_to_go([s.x, s.y], c.lookahead);
            let error = wrap(guide.bearing([s.x, s.y], ahead) - s.theta);
            if error.abs() > c.rotate_first {
                // The fastest turn that can still stop on the bearing.
                let rate = (2.0 * lim.max_angular_acceleration * error.abs()).sqrt();
                let w = (error.signum() * rate.min(lim.max_angular_speed)).clamp(w_lo, w_hi);
                return (0.0f64.clamp(v_lo, v_hi), w);
            }
        }
        for hold in holds {
            if best.safe.is_some() && !threatened && hold.is_finite() {
                break;
            }
            for i in 0..c.v_samples {
                let v = lerp(v_lo, v_hi, i, c.v_samples);
                for j in 0..c.w_samples {
                    let w = lerp(w_lo, w_hi, j, c.w_samples);
                    let motion = Motion {
                        target: (v, w),
                        from: (v, w),
                        ramp: (0.0, 0.0),
                        hold,
                        braking,
                    };
                    best.offer(
                        self.roll_out(s, motion, radius, guide, static_clearance, tracks),
                        c.horizon,
                    );
                }
            }
        }
        if best.safe.is_none() && c.ramped_escape {
            // Nothing reachable in one period and held stays clear. Arcs
            // the robot accelerates into may: one backing off at its
            // reverse limit from a walker that is faster loses, a turn
            // that speeds up out of the walker's lane gets away. So ramp
            // from the measured velocity toward the top speed forward, at
            // every sampled turn rate, at the acceleration limits, and
            // send the first period's step toward the best target. Only
            // the top speed: a target that slows to a stand or backs off
            // is the window's braking or reverse rollout again, and one
            // that stops or creeps back in a faster walker's lane looks
            // clear over the horizon only because the walker has not
            // arrived.
            let (a, alpha) = (lim.max_linear_acceleration, lim.max_angular_acceleration);
            let v = lim.max_linear_speed;
            for j in 0..c.w_samples {
                let w = lerp(-lim.max_angular_speed, lim.max_angular_speed, j, c.w_samples);
                let motion = Motion {
                    target: (v, w),
                    from: (s.v, s.omega),
                    ramp: (a * c.step, alpha * c.step),
                    hold: f64::INFINITY,
                    braking: (0.0, 0.0),
                };
                let mut r = self.roll_out(s, motion, radius, guide, static_clearance, tracks);
                (r.v, r.w) = (toward(s.v, v, a * period), toward(s.omega, w, alpha * period));
                best.offer(r, c.horizon);
            }
        }
        best.safe.or(best.escape).map_or((0.0, 0.0), |r| (r.v, r.w))
    }

    /// The body velocity that keeps the robot at `at` (where it stands
    /// when it has no path), turned towards `face` (the goal: where the
    /// next path most likely leads), unless something comes at it:
    /// `choose` toward the single point with no reward for speed (which
    /// would otherwise pay for circling it at full speed). The heading is
    /// scored against `face`'s bearing, not the bearing of `at` from the
    /// rollout's end: that one is noise when the end is on `at`, and chasing
    /// it spun the robot in place at full turn rate.
    pub fn hold(
        &self,
        s: &RobotState,
        robot: &DiffDrive,
        period: f64,
        (at, face): ([f64; 2], [f64; 2]),
        static_clearance: &dyn Fn([f64; 2]) -> f64,
        tracks: &[Track],
    ) -> (f64, f64) {
        let still = Dwa::new(DwaConfig {
            speed: 0.0,
            ..self.config
        });
        let path = [at];
        let mut guide = PathGuide::new(&path);
        if dist(face, at) > 1e-9 {
            guide.facing = Some((face[1] - at[1]).atan2(face[0] - at[0]));
        }
        still.choose_guided(s, robot, period, &guide, static_clearance, tracks)
    }

    /// Rolls `motion` out from `s` and scores it.
    fn roll_out(
        &self,
        s: &RobotState,
        Motion {
            target: (v, w),
            from,
            ramp,
            hold,
            braking,
        }: Motion,
        radius: f64,
        guide: &PathGuide,
        static_clearance: &dyn Fn([f64; 2]) -> f64,
        tracks: &[Track],
    ) -> Rollout {
        let c = &self.config;
        let steps = (c.horizon / c.step).round().max(1.0) as usize;
        let (mut x, mut y, mut th) = (s.x, s.y, s.theta);
        let mut min_clearance = f64::INFINITY;
        let mut clear_for = c.horizon;
        let (mut v_now, mut w_now) = from;
        for k in 1..=steps {
            let t = k as f64 * c.step;
            if t > hold + 1e-9 {
                v_now = toward(v_now, 0.0, braking.0);
                w_now = toward(w_now, 0.0, braking.1);
            } else {
                v_now = toward(v_now, v, ramp.0);
                w_now = toward(w_now, w, ramp.1);
            }
            (x, y, th) = arc(x, y, th, v_now, w_now, c.step);
            let mut clearance = static_clearance([x, y]) - radius;
            for o in tracks {
                // Past the clearance cap an obstacle changes nothing.
                if let Some(d) = o.distance_at([x, y], t, radius + c.clearance_cap) {
                    clearance = clearance.min(d - radius);
                }
            }
            min_clearance = min_clearance.min(clearance);
            if clearance < c.margin {
                clear_for = t - c.step;
                break;
            }
        }
        let (to_go, off_path, ahead) = guide.cost_to_go([x, y], c.lookahead);
        let heading_error = wrap(guide.bearing([x, y], ahead) - th).abs();
        let score = -c.cost_to_go * to_go - c.path_distance * off_path - c.heading * heading_error
            + c.clearance * min_clearance.min(c.clearance_cap)
            + c.speed * v;
        Rollout {
            v,
            w,
            clear_for,
            min_clearance,
            score,
        }
    }
}

/// `x` moved toward `to` by `step`, not past it.
pub(crate) fn toward(x: f64, to: f64, step: f64) -> f64 {
    if (to - x).abs() <= step {
        to
    } else {
        x + step * (to - x).signum()
    }
}

/// `[now − reach, now + reach] ∩ [lo, hi]`, never empty.
fn window(now: f64, reach: f64, lo: f64, hi: f64) -> (f64, f64) {
    let a = (now - reach).clamp(lo, hi);
    let b = (now + reach).clamp(lo, hi);
    (a.min(b), a.max(b))
}

fn lerp(lo: f64, hi: f64, i: usize, n: usize) -> f64 {
    if n <= 1 {
        return 0.5 * (lo + hi);
    }
    lo + (hi - lo) * i as f64 / (n - 1) as f64
}

/// The pose after driving (v, ω) for `dt` along the exact arc.
fn arc(x: f64, y: f64, th: f64, v: f64, w: f64, dt: f64) -> (f64, f64, f64) {
    if w.abs() < 1e-9 {
        return (x + v * dt * th.cos(), y + v * dt * th.sin(), th);
    }
    let th1 = th + w * dt;
    (
        x + v / w * (th1.sin() - th.sin()),
        y - v / w * (th1.cos() - th.cos()),
        th1,
    )
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// A global path with the length left after each vertex, for the cost to
/// go from any point: its distance to the nearest point of the path plus
/// the path's length from there to the end.
struct PathGuide<'a> {
    path: &'a [[f64; 2]],
    /// `left[i]`: length from vertex i to the end.
    left: Vec<f64>,
    /// The heading to hold, rad, in place of the bearing of the path ahead.
    facing: Option<f64>,
}

impl<'a> PathGuide<'a> {
    fn new(path: &'a [[f64; 2]]) -> Self {
        let mut left = vec![0.0; path.len()];
        for i in (0..path.len().saturating_sub(1)).rev() {
            left[i] = left[i + 1] + dist(path[i], path[i + 1]);
        }
        PathGuide {
            path,
            left,
            facing: None,
        }
    }

    /// (cost to go, distance off the path, the point `lookahead` metres
    /// further along the path) for `p`.
    fn cost_to_go(&self, p: [f64; 2], lookahead: f64) -> (f64, f64, [f64; 2]) {
        let n = self.path.len();
        match n {
            0 => return (0.0, 0.0, p),
            1 => return (dist(p, self.path[0]), dist(p, self.path[0]), self.path[0]),
            _ => {}
        }
        // The nearest segment (the later one on ties), not the one with the
        // least cost to go: that would pull the robot across corners.
        let mut best = (f64::INFINITY, 0usize, [0.0; 2]);
        for i in 0..n - 1 {
            let q = project(p, self.path[i], self.path[i + 1]);
            let d = dist(p, q);
            if d <= best.0 + 1e-12 {
                best = (d, i, q);
            }
        }
        let (off, i, q) = best;
        let to_go = off + dist(q, self.path[i + 1]) + self.left[i + 1];
        (to_go, off, self.along(i, q, lookahead))
    }

    /// The heading to aim at from `p`, with `ahead` the path point ahead.
    fn bearing(&self, p: [f64; 2], ahead: [f64; 2]) -> f64 {
        self.facing.unwrap_or_else(|| (ahead[1] - p[1]).atan2(ahead[0] - p[0]))
    }

    /// The point `ahead` metres along the path from `q` on segment `i`.
    fn along(&self, mut i: usize, mut q: [f64; 2], mut ahead: f64) -> [f64; 2] {
        while i + 1 < self.path.len() {
            let to = self.path[i + 1];
            let len = dist(q, to);
            if len >= ahead {
                let t = ahead / len.max(1e-12);
                return [q[0] + t * (to[0] - q[0]), q[1] + t * (to[1] - q[1])];
            }
            ahead -= len;
            q = to;
            i += 1;
        }
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> DiffDrive {
        crate::robot::shipped::load("kobuki.urdf".as_ref(), &Default::default()).unwrap()
    }

    #[test]
    fn the_arc_of_constant_v_and_w_has_radius_v_over_w() {
        // A quarter circle of radius 2 from the origin heading +x.
        let (v, w) = (1.0, 0.5);
        let (mut x, mut y, mut th) = (0.0, 0.0, 0.0);
        let steps = 100;
        let dt = std::f64::consts::FRAC_PI_2 / w / steps as f64;
        for _ in 0..steps {
            (x, y, th) = arc(x, y, th, v, w, dt);
        }
        assert!((x - 2.0).abs() < 1e-9 && (y - 2.0).abs() < 1e-9, "({x}, {y})");
        assert!((th - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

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

    /// Holding without a path (nothing coming), the robot stays where it
    /// stands and turns to face the goal's bearing, then stops turning:
    /// it does not spin in place (it did, at full turn rate, when the
    /// heading aimed at the point it stood on).
    #[test]
    fn holding_turns_to_face_the_goal_and_stays_put() {
        let r = robot();
        let dwa = Dwa::default();
        let (at, goal): ([f64; 2], [f64; 2]) = ([1.0, 1.0], [-3.0, 5.0]);
        let bearing = (goal[1] - at[1]).atan2(goal[0] - at[0]);
        let mut s = RobotState {
            x: at[0],
            y: at[1],
            ..Default::default()
        };
        let period = 0.1;
        // The heading is scored at the rollouts' 2 s end, so the turn
        // closes in on the bearing with a 2 s time constant.
        for _ in 0..100 {
            let (v, w) = dwa.hold(&s, &r, period, (at, goal), &|_| 10.0, &[]);
            (s.x, s.y, s.theta) = arc(s.x, s.y, s.theta, v, w, period);
            (s.v, s.omega) = (v, w);
        }
        assert!(
            wrap(s.theta - bearing).abs() < 0.1,
            "heading {} against {bearing}",
            s.theta
        );
        assert!(
            s.omega.abs() < 0.2 && s.v.abs() < 0.02,
            "still moving: v {} ω {}",
            s.v,
            s.omega
        );
        assert!(dist([s.x, s.y], at) < 0.05, "drifted to ({}, {})", s.x, s.y);
    }

    /// A robot at rest facing away from its path turns round at close to
    /// its turn rate: within the time a bang-bang turn of π takes (speed
    /// up, cruise at the top rate, slow down) and half a second. Constant
    /// arcs alone, scored where they end, took 3.4 s (error / horizon).
    #[test]
    fn a_robot_facing_away_from_its_path_turns_round_at_its_turn_rate() {
        let r = robot();
        let (w_max, a) = (r.limits.max_angular_speed, r.limits.max_angular_acceleration);
        let bang_bang = std::f64::consts::PI / w_max + w_max / a;
        let dwa = Dwa::default();
        let path = [[0.0, 0.0], [-5.0, 0.0]];
        let mut s = RobotState::default();
        let period = 0.1;
        let mut t = 0.0;
        while wrap(std::f64::consts::PI - s.theta).abs() > 0.3 && t < 30.0 {
            let (v, w) = dwa.choose(&s, &r, period, &path, &|_| 10.0, &[]);
            (s.x, s.y, s.theta) = arc(s.x, s.y, s.theta, v, w, period);
            (s.v, s.omega) = (v, w);
            t += period;
        }
        assert!(
            t <= bang_bang + 0.5,
            "faced the path after {t:.1} s (a bang-bang turn: {bang_bang:.1} s)"
        );
    }

    #[test]
    fn the_window_is_what_one_period_of_acceleration_reaches() {
        let r = robot();
        let s = RobotState {
            v: 0.2,
            ..Default::default()
        };
        let dwa = Dwa::default();
        let path = [[0.0, 0.0], [10.0, 0.0]];
        let (v, w) = dwa.choose(&s, &r, 0.1, &path, &|_| 10.0, &[]);
        let dv = r.limits.max_linear_acceleration * 0.1;
        let dw = r.limits.max_angular_acceleration * 0.1;
        assert!((v - 0.2).abs() <= dv + 1e-12 && w.abs() <= dw + 1e-12, "({v}, {w})");
        // Open road: it speeds up as far as the window allows.
        assert!((v - (0.2 + dv).min(r.limits.max_linear_speed)).abs() < 1e-9, "{v}");
    }

    #[test]
    fn a_wall_ahead_is_never_driven_into() {
        let r = robot();
        let s = RobotState {
            v: r.limits.max_linear_speed,
            ..Default::default()
        };
        // A wall across x = 0.6: the static distance field of a half plane.
        let wall = |p: [f64; 2]| 0.6 - p[0];
        let path = [[0.0, 0.0], [5.0, 0.0]];
        let (v, _) = Dwa::default().choose(&s, &r, 0.1, &path, &wall, &[]);
        assert!(v < s.v, "it must brake, got v = {v}");
    }

    #[test]
    fn with_no_safe_arc_the_robot_backs_away_from_what_comes() {
        let r = robot();
        let s = RobotState::default();
        // A cart coming head-on fast in a corridor 1 m wide.
        let corridor = |p: [f64; 2]| 0.5 - p[1].abs();
        let cart = Track::disc([0.9, 0.0], [-0.6, 0.0], 0.25);
        let path = [[0.0, 0.0], [5.0, 0.0]];
        let (v, _) = Dwa::default().choose(&s, &r, 0.1, &path, &corridor, &[cart]);
        assert!(v < 0.0, "it should back off, got v = {v}");
    }

    /// A walker comes head-on at 0.6 m/s at a robot standing in its lane,
    /// in the open: backing off at the reverse limit (0.21 m/s for a
    /// Kobuki) only delays the contact, and no arc reachable in one period
    /// gets out of the lane in time. The robot must accelerate into a turn
    /// out of the walker's way and never touch it.
    #[test]
    fn a_walker_faster_than_the_robot_reverses_is_stepped_aside_from() {
        let r = robot();
        let dwa = Dwa::default();
        let path = [[0.0, 0.0], [8.0, 0.0]];
        let (walker_radius, walker_v) = (0.3, [-0.6, 0.0]);
        let mut walker = [1.6, 0.0];
        let mut s = RobotState::default();
        let period = 0.1;
        let mut closest = f64::INFINITY;
        let mut backed = 0.0f64;
        for _ in 0..60 {
            let track = Track::disc(walker, walker_v, walker_radius);
            let (v, w) = dwa.choose(&s, &r, period, &path, &|_| 10.0, &[track]);
            // The robot and the walker move through the period in small steps.
            for _ in 0..10 {
                (s.x, s.y, s.theta) = arc(s.x, s.y, s.theta, v, w, period / 10.0);
                walker = [
                    walker[0] + walker_v[0] * period / 10.0,
                    walker[1] + walker_v[1] * period / 10.0,
                ];
                closest = closest.min(dist([s.x, s.y], walker));
            }
            (s.v, s.omega) = (v, w);
            backed = backed.min(s.x);
        }
        let contact = walker_radius + r.footprint_radius;
        assert!(
            closest > contact,
            "the walker came within {closest:.3} m of the robot's centre (contact at {contact:.3} m); the robot backed to x = {backed:.2}"
        );
    }

    #[test]
    fn the_cost_to_go_follows_the_path_not_the_crow() {
        // An L-shaped path: from (0, 1) the way is back to (0, 0) then on.
        let path = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]];
        let g = PathGuide::new(&path);
        let (to_go, off, ahead) = g.cost_to_go([1.0, 0.5], 0.5);
        assert!(
            (off - 0.5).abs() < 1e-12 && (to_go - 3.5).abs() < 1e-12,
            "{to_go} {off}"
        );
        assert_eq!(ahead, [1.5, 0.0]);
    }
}
