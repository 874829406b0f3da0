//! The global path as the DWA's critics read it: the cost to go from any
//! point, its distance off the path and the point it should head for.

use crate::control::pure_pursuit::{dist, project};

/// A global path with the length left after each vertex, for the cost to
/// go from any point: its distance to the nearest point of the path plus
/// the path's length from there to the end.
pub(super) struct PathGuide<'a> {
    path: &'a [[f64; 2]],
    /// `left[i]`: length from vertex i to the end.
    left: Vec<f64>,
    /// The heading to hold, rad, in place of the bearing of the path ahead.
    pub(super) facing: Option<f64>,
}

impl<'a> PathGuide<'a> {
    pub(super) fn new(path: &'a [[f64; 2]]) -> Self {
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
    pub(super) fn cost_to_go(&self, p: [f64; 2], lookahead: f64) -> (f64, f64, [f64; 2]) {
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
    pub(super) fn bearing(&self, p: [f64; 2], ahead: [f64; 2]) -> f64 {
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
