//! Regulated pure pursuit (S. Macenski et al., "Regulated Pure Pursuit for
//! Robot Path Tracking", Autonomous Robots 2023; after R. C. Coulter, "Implementation
//! of the Pure Pursuit Path Tracking Algorithm", CMU-RI-TR-92-01).
//!
//! Each control period: find the path point closest to the robot (never
//! moving backwards along the path), walk `lookahead` metres further to the
//! carrot, and steer on the arc through it: curvature `κ = 2 sin α / L`
//! with `α` the carrot's bearing and `L` its distance. The speed is
//! *regulated*: scaled down on tight arcs (below `min_turn_radius`) and near
//! the path's end and before sharp corners. The carrot never passes a
//! vertex where the path turns by more than `corner_angle`: the robot
//! drives to that corner, turns, and goes on, instead of cutting it (paths
//! keep only a small clearance from walls). When the carrot is more than
//! `rotate_threshold` off the heading the robot turns in place first.
//! Commands stay within the limits.

use crate::metrics::wrap_angle;
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::sim::RobotState;

/// Tuning of the follower.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PurePursuitConfig {
    /// Lookahead distance, m.
    pub lookahead: f64,
    /// Arcs tighter than this slow the robot proportionally, m.
    pub min_turn_radius: f64,
    /// Distance from the path's end where slowing starts, m.
    pub approach_distance: f64,
    /// Turn in place when the carrot is further off the heading, rad.
    pub rotate_threshold: f64,
    /// Vertices turning by more than this are driven to, not cut, rad.
    pub corner_angle: f64,
    /// A corner counts as reached within this distance, m.
    pub corner_tolerance: f64,
}

impl Default for PurePursuitConfig {
    fn default() -> Self {
        PurePursuitConfig {
            lookahead: 0.45,
            min_turn_radius: 0.5,
            approach_distance: 0.6,
            rotate_threshold: 0.9,
            corner_angle: 1.0,
            corner_tolerance: 0.08,
        }
    }
}

/// A follower bound to one path.
#[derive(Clone, Debug)]
pub struct PurePursuit {
    pub config: PurePursuitConfig,
    path: Vec<[f64; 2]>,
    /// Index of the segment the robot is on.
    progress: usize,
}

impl PurePursuit {
    pub fn new(config: PurePursuitConfig, path: Vec<[f64; 2]>) -> Self {
        PurePursuit {
            config,
            path,
            progress: 0,
        }
    }

    pub fn path(&self) -> &[[f64; 2]] {
        &self.path
    }

    /// The segment index the robot has reached.
    pub fn progress(&self) -> usize {
        self.progress
    }

    /// Advances `progress` to the segment nearest the robot at `p`, looking
    /// a few segments ahead only, so a path that doubles back is not skipped
    /// (also for a local planner that follows this path).
    pub fn update_progress(&mut self, p: [f64; 2]) {
        let n = self.path.len();
        if n < 2 {
            return;
        }
        let mut best = (f64::INFINITY, self.progress);
        for i in self.progress..(self.progress + 8).min(n - 1) {
            let d = point_segment_distance(p, self.path[i], self.path[i + 1]);
            if d < best.0 - 1e-12 {
                best = (d, i);
            }
        }
        self.progress = best.1;
        if self.progress + 2 < n
            && self.is_corner(self.progress + 1)
            && dist(p, self.path[self.progress + 1]) < self.config.corner_tolerance
        {
            self.progress += 1;
        }
    }

    /// True when the path turns sharply at vertex `i` (0 < i < n − 1).
    fn is_corner(&self, i: usize) -> bool {
        let (a, b, c) = (self.path[i - 1], self.path[i], self.path[i + 1]);
        let h1 = (b[1] - a[1]).atan2(b[0] - a[0]);
        let h2 = (c[1] - b[1]).atan2(c[0] - b[0]);
        wrap_angle(h2 - h1).abs() > self.config.corner_angle
    }

    /// The carrot: `lookahead` metres along the path from the robot's
    /// projection, stopping at the next sharp corner; `true` when it is one.
    #[cfg(test)]
    fn carrot(&self, p: [f64; 2]) -> ([f64; 2], bool) {
        self.carrot_at(p, self.config.lookahead)
    }

    fn carrot_at(&self, p: [f64; 2], lookahead: f64) -> ([f64; 2], bool) {
        let n = self.path.len();
        if n == 1 {
            return (self.path[0], false);
        }
        let (a, b) = (self.path[self.progress], self.path[self.progress + 1]);
        let proj = project(p, a, b);
        let mut left = lookahead;
        let mut from = proj;
        for i in self.progress..n - 1 {
            let to = self.path[i + 1];
            let len = dist(from, to);
            if len >= left {
                let t = left / len.max(1e-12);
                return (
                    [from[0] + t * (to[0] - from[0]), from[1] + t * (to[1] - from[1])],
                    false,
                );
            }
            if i + 2 < n && self.is_corner(i + 1) {
                return (to, true);
            }
            left -= len;
            from = to;
        }
        (self.path[n - 1], false)
    }

    /// Remaining path length from the robot's projection to the end, m.
    pub fn remaining(&self, p: [f64; 2]) -> f64 {
        let n = self.path.len();
        if n < 2 {
            return self.path.first().map_or(0.0, |&q| dist(p, q));
        }
        let proj = project(p, self.path[self.progress], self.path[self.progress + 1]);
        let mut total = dist(proj, self.path[self.progress + 1]);
        for i in self.progress + 1..n - 1 {
            total += dist(self.path[i], self.path[i + 1]);
        }
        total
    }

    /// The wheel command for this control period.
    pub fn command(&mut self, s: &RobotState, robot: &DiffDrive) -> WheelSpeeds {
        self.command_checked(s, robot, &|_, _| true)
    }

    /// [`Self::command`] with a collision check: while the straight drive
    /// from the robot to the carrot is not `free`, the lookahead is halved
    /// (down to 5 cm), so the robot does not cut a corner into a wall.
    pub fn command_checked(
        &mut self,
        s: &RobotState,
        robot: &DiffDrive,
        free: &dyn Fn([f64; 2], [f64; 2]) -> bool,
    ) -> WheelSpeeds {
        let p = [s.x, s.y];
        self.update_progress(p);
        let mut lookahead = self.config.lookahead;
        let mut found = self.carrot_at(p, lookahead);
        while lookahead > 0.05 && !free(p, found.0) {
            lookahead *= 0.5;
            found = self.carrot_at(p, lookahead);
        }
        let (carrot, corner) = found;
        let (dx, dy) = (carrot[0] - p[0], carrot[1] - p[1]);
        let l = dx.hypot(dy);
        let lim = robot.limits;
        if l < 1e-6 {
            return WheelSpeeds::default();
        }
        let alpha = wrap_angle(dy.atan2(dx) - s.theta);
        if alpha.abs() > self.config.rotate_threshold {
            let w = lim.max_angular_speed.min(2.0 * alpha.abs()) * alpha.signum();
            return robot.wheel_speeds(0.0, w);
        }
        let kappa = 2.0 * alpha.sin() / l;
        let mut v = lim.max_linear_speed;
        let radius = 1.0 / kappa.abs().max(1e-9);
        if radius < self.config.min_turn_radius {
            v *= radius / self.config.min_turn_radius;
        }
        let remaining = if corner { l } else { self.remaining(p) };
        if remaining < self.config.approach_distance {
            v *= (remaining / self.config.approach_distance).max(0.2);
        }
        let (v, w) = robot.clamp_body(v, v * kappa);
        robot.wheel_speeds(v, w)
    }
}

/// Distance between two points (a plain square root: `hypot` costs
/// several times as much, and the local planner's path critic calls this
/// for every segment of every rollout; coordinates are metres, far from
/// overflow).
pub(crate) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    (dx * dx + dy * dy).sqrt()
}

/// The nearest point of segment a–b to p.
pub(crate) fn project(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return a;
    }
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0);
    [a[0] + t * dx, a[1] + t * dy]
}

/// Distance from a point to a segment.
pub fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    dist(p, project(p, a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn carrot_and_remaining_along_an_l() {
        let path = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]];
        let mut f = PurePursuit::new(
            PurePursuitConfig {
                lookahead: 1.0,
                ..Default::default()
            },
            path,
        );
        f.update_progress([1.5, 0.1]);
        // The L's vertex is a sharp corner: the carrot stops there.
        let (c, corner) = f.carrot([1.5, 0.1]);
        assert!(corner && (c[0] - 2.0).abs() < 1e-12 && c[1].abs() < 1e-12, "{c:?}");
        f.config.corner_angle = 2.0;
        let (c, corner) = f.carrot([1.5, 0.1]);
        assert!(
            !corner && (c[0] - 2.0).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12,
            "{c:?}"
        );
        assert!((f.remaining([1.5, 0.1]) - 2.5).abs() < 1e-12);
        assert!((point_segment_distance([1.0, 1.0], [0.0, 0.0], [2.0, 0.0]) - 1.0).abs() < 1e-12);
    }
}
