//! The cell-step controller: drives a grid-trained policy's move (one
//! cell in one of eight directions) on the physics robot, so that each
//! decision means in continuous mode what it meant in training.
//!
//! The moves decided so far and not yet driven make a route: the polyline
//! through the centres of their target cells (a fast robot on small cells
//! decides a few cells ahead of where it is: a Kobuki at 0.7 m/s brakes
//! over 2.5 cells of 0.1 m). The robot steers at a carrot `lookahead`
//! ahead of its projection on the route (pure pursuit on the grid's
//! polyline, never a beeline across the cells in between). A bend the
//! route takes is turned into while driving as far as the heading error to
//! the carrot stays under `align`: the carrot slides round the corner
//! ahead of the robot, which slows to `cos e` of its speed and turns,
//! instead of braking to rest to turn on the spot (a 45° turn on the spot
//! costs a TurtleBot3 Burger a second, two cells' driving). Turn rate `ω = k · e` for heading error `e`,
//! capped by the robot's limit and by `√(2·α·|e|)` for its angular
//! acceleration limit `α`, so that a turn on the spot stops on the heading
//! instead of swinging past it (the drive ramps its speed at `α`). Above
//! `align` the robot turns on the spot; when told to stop at the target it
//! brakes on the profile `v ≤ √(2·a·d)` of its own acceleration limit `a`,
//! so it halts there without overshoot. The next decision falls due at
//! the braking distance `v²/2a` before the target along the segment (see
//! [`ActionMeaning::CellMove`](crate::env::ActionMeaning::CellMove)), so
//! the robot can still stop there if that decision turns it round.

use super::pure_pursuit::{dist, project};
use crate::metrics::wrap_angle;
use crate::robot::DiffDrive;
use crate::sim::RobotState;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellStep {
    /// Forward speed when aligned, m/s (capped at the robot's limit; the
    /// default is the Kobuki's top speed, the speed grid mode's clock uses).
    pub cruise_speed: f64,
    /// Heading gain, 1/s.
    pub heading_gain: f64,
    /// Heading error to the carrot above which the robot turns on the
    /// spot, rad. Measured on the default suite (seeds 0–4) and checked on
    /// seeds 5–24: 0.3 (with a 1.5-cell / 0.4 s carrot) beats 0.5, 0.8 and
    /// 1.0, which drive more of each bend and meet more walls and walkers.
    pub align: f64,
    /// The carrot's distance ahead on the route: the larger of this many
    /// cells and `lookahead_time` seconds at the cruise speed.
    pub lookahead_cells: f64,
    pub lookahead_time: f64,
}

impl Default for CellStep {
    fn default() -> Self {
        CellStep {
            cruise_speed: 0.7,
            heading_gain: 4.0,
            align: 0.3,
            lookahead_cells: 1.5,
            lookahead_time: 0.4,
        }
    }
}

/// The route of decided moves: the polyline from the start of the leg the
/// robot is on through the target cells' centres. Legs behind the robot
/// are dropped as it passes their ends.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Route {
    points: Vec<[f64; 2]>,
}

impl Route {
    /// A route from `p` with no leg yet.
    pub fn from(p: [f64; 2]) -> Self {
        Route { points: vec![p] }
    }

    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// The last target (the route's end).
    pub fn end(&self) -> [f64; 2] {
        *self.points.last().expect("a route has a start")
    }

    /// Appends a target.
    pub fn push(&mut self, target: [f64; 2]) {
        self.points.push(target);
    }

    /// Drops the legs whose end `p` has passed (the last leg stays).
    pub fn advance(&mut self, p: [f64; 2]) {
        while self.points.len() > 2 {
            let (a, b) = (self.points[0], self.points[1]);
            // Passed the leg's end, or nearer the next leg than this one.
            let next = dist(p, project(p, b, self.points[2]));
            if along(p, a, b) >= dist(a, b) || next < dist(p, project(p, a, b)) {
                self.points.remove(0);
            } else {
                break;
            }
        }
    }

    /// How far `p`, projected on the first leg, is from the route's end
    /// along the route, m (0 for a route without a leg: it is there).
    pub fn remaining(&self, p: [f64; 2]) -> f64 {
        match self.points.as_slice() {
            [] | [_] => 0.0,
            [a, b, rest @ ..] => {
                let mut left = dist(*a, *b) - along(p, *a, *b);
                let mut prev = *b;
                for &q in rest {
                    left += dist(prev, q);
                    prev = q;
                }
                left
            }
        }
    }

    /// `p`'s distance from the first leg, m.
    pub fn offset(&self, p: [f64; 2]) -> f64 {
        match self.points.as_slice() {
            [] => 0.0,
            [a] => dist(p, *a),
            [a, b, ..] => dist(p, project(p, *a, *b)),
        }
    }

    /// The point `ahead` metres along the route from `p`'s projection on
    /// the first leg; past the end, on along the last leg unless `clamp`.
    pub fn carrot(&self, p: [f64; 2], ahead: f64, clamp: bool) -> [f64; 2] {
        let pts = &self.points;
        if pts.len() < 2 {
            return self.end();
        }
        let mut s = along(p, pts[0], pts[1]).max(0.0) + ahead;
        for i in 0..pts.len() - 1 {
            let (a, b) = (pts[i], pts[i + 1]);
            let len = dist(a, b);
            let last = i + 2 == pts.len();
            if s <= len || (last && !clamp) {
                let t = s / len.max(1e-12);
                return [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
            }
            s -= len;
        }
        self.end()
    }
}

/// How far along the line from `a` toward `b` the point `p` projects, m
/// (negative behind `a`, beyond `|ab|` past `b`).
fn along(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / dist(a, b).max(1e-12)
}

impl CellStep {
    /// The cruise speed the robot's limits allow, m/s.
    pub fn speed(&self, robot: &DiffDrive) -> f64 {
        self.cruise_speed.min(robot.limits.max_linear_speed)
    }

    /// Distance from the target at which the robot, cruising, must start
    /// braking to stop on it (plus a 2 cm margin), m: where the next
    /// decision is taken.
    pub fn decision_distance(&self, robot: &DiffDrive) -> f64 {
        let v = self.speed(robot);
        v * v / (2.0 * robot.limits.max_linear_acceleration) + 0.02
    }

    /// The carrot's distance ahead on cells of `cell` metres, m.
    pub fn lookahead(&self, robot: &DiffDrive, cell: f64) -> f64 {
        (self.lookahead_cells * cell).max(self.lookahead_time * self.speed(robot))
    }

    /// The body velocity `(v, ω)` for the next control period along
    /// `route`, cells of `cell` metres; with `stop` the robot brakes to
    /// rest on the route's end.
    pub fn command(&self, s: &RobotState, route: &Route, cell: f64, stop: bool, robot: &DiffDrive) -> (f64, f64) {
        let here = [s.x, s.y];
        let carrot = route.carrot(here, self.lookahead(robot, cell), stop);
        let lim = robot.limits;
        let (dx, dy) = (carrot[0] - s.x, carrot[1] - s.y);
        let e = if dx.hypot(dy) < 1e-3 {
            0.0
        } else {
            wrap_angle(dy.atan2(dx) - s.theta)
        };
        // 0.8 of the limits: the drive ramps toward the command one physics step late.
        let brake = (2.0 * 0.8 * lim.max_angular_acceleration * e.abs()).sqrt();
        let omega = e.signum() * (self.heading_gain * e.abs()).min(brake).min(lim.max_angular_speed);
        let mut v = if e.abs() < self.align {
            self.speed(robot) * e.cos()
        } else {
            0.0
        };
        if stop {
            // The straight distance: once past the end (remaining < 0) the
            // robot must still be able to drive back onto it.
            let d = dist(here, route.end());
            v = v.min((2.0 * 0.8 * lim.max_linear_acceleration * d).sqrt());
        }
        robot.clamp_body(v, omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_route() -> Route {
        // (0,0) → (2,0) → (2,2): an L of two 2 m legs.
        let mut r = Route::from([0.0, 0.0]);
        r.push([2.0, 0.0]);
        r.push([2.0, 2.0]);
        r
    }

    #[test]
    fn the_carrot_rounds_the_corner_along_the_route() {
        let r = l_route();
        // 0.5 m before the corner, 1 m ahead: 0.5 m up the second leg.
        assert_eq!(r.carrot([1.5, 0.1], 1.0, false), [2.0, 0.5]);
        // Past the end it runs on along the last leg, unless clamped.
        assert_eq!(r.carrot([1.5, 0.0], 3.0, false), [2.0, 2.5]);
        assert_eq!(r.carrot([1.5, 0.0], 3.0, true), [2.0, 2.0]);
        // Behind the start it measures from the start.
        assert_eq!(r.carrot([-1.0, 0.0], 0.5, false), [0.5, 0.0]);
    }

    #[test]
    fn remaining_is_the_length_along_the_route_not_the_crow_line() {
        let r = l_route();
        assert!((r.remaining([0.5, 0.3]) - 3.5).abs() < 1e-12);
        assert!((r.offset([0.5, 0.3]) - 0.3).abs() < 1e-12);
        assert_eq!(Route::from([1.0, 1.0]).remaining([0.0, 0.0]), 0.0);
    }

    #[test]
    fn legs_behind_the_robot_are_dropped_and_the_last_stays() {
        let mut r = l_route();
        r.advance([1.0, 0.0]);
        assert_eq!(r.points().len(), 3);
        r.advance([2.05, 0.5]);
        assert_eq!(r.points(), &[[2.0, 0.0], [2.0, 2.0]]);
        r.advance([2.0, 5.0]);
        assert_eq!(r.points(), &[[2.0, 0.0], [2.0, 2.0]]);
        assert!((r.remaining([2.0, 1.5]) - 0.5).abs() < 1e-12);
    }
}
