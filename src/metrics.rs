//! Path metrics: pure functions over polylines (DESIGN.md, "Metrics").
//!
//! - **length**: the polyline's Euclidean length (cells in grid mode).
//! - **ratio to optimal**: length / optimal, where the caller supplies the
//!   optimum (the 8-connected octile A* cost on the same grid). Any-angle
//!   sampling paths (RRT, RRT*) may beat the 8-connected optimum, so their
//!   ratio can be below 1; that is not an error.
//! - **smoothness**: the sum of absolute heading changes between consecutive
//!   segments, in radians (each wrapped to [−π, π]), and the count of
//!   direction changes (vertices where the heading changes at all).
//! - **planning time** in milliseconds.

use crate::grid::Cell;
use serde::Serialize;
use std::time::Duration;

/// Headings closer than this (radians) count as the same direction.
pub const HEADING_EPS: f64 = 1e-9;

/// Euclidean length of a polyline.
pub fn polyline_length(points: &[[f64; 2]]) -> f64 {
    points
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// How much a polyline turns.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Smoothness {
    /// Sum of absolute heading changes, radians.
    pub total_turn: f64,
    /// Vertices where the heading changes by more than [`HEADING_EPS`].
    pub direction_changes: usize,
}

/// The heading changes along a polyline; zero-length segments are skipped.
///
/// ```
/// use gundamq::metrics::smoothness;
/// // An L: one right-angle turn.
/// let s = smoothness(&[[0.0, 0.0], [2.0, 0.0], [2.0, 3.0]]);
/// assert!((s.total_turn - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// assert_eq!(s.direction_changes, 1);
/// ```
pub fn smoothness(points: &[[f64; 2]]) -> Smoothness {
    let mut out = Smoothness::default();
    let mut previous: Option<f64> = None;
    for w in points.windows(2) {
        let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
        if dx == 0.0 && dy == 0.0 {
            continue;
        }
        let heading = dy.atan2(dx);
        if let Some(p) = previous {
            let turn = wrap_angle(heading - p).abs();
            if turn > HEADING_EPS {
                out.total_turn += turn;
                out.direction_changes += 1;
            }
        }
        previous = Some(heading);
    }
    out
}

/// Wraps an angle to [−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = (a + PI).rem_euclid(TAU) - PI;
    if r == -PI && a > 0.0 {
        PI
    } else {
        r
    }
}

/// Cell centres as points, in cell units.
pub fn cell_points(cells: &[Cell]) -> Vec<[f64; 2]> {
    cells.iter().map(|c| [c.x as f64, c.y as f64]).collect()
}

/// The metrics of one planned path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PathMetrics {
    /// Polyline length, cells.
    pub length: f64,
    /// The optimum the ratio is taken against, cells.
    pub optimal: Option<f64>,
    /// `length / optimal`; `None` without an optimum.
    pub ratio_to_optimal: Option<f64>,
    pub total_turn_rad: f64,
    pub direction_changes: usize,
    pub planning_ms: f64,
    pub expansions: usize,
    pub waypoints: usize,
}

impl PathMetrics {
    /// Metrics of a path through cell centres.
    pub fn from_cells(cells: &[Cell], planning_time: Duration, expansions: usize, optimal: Option<f64>) -> Self {
        let points = cell_points(cells);
        let length = polyline_length(&points);
        let s = smoothness(&points);
        PathMetrics {
            length,
            optimal,
            ratio_to_optimal: optimal.filter(|&o| o > 0.0).map(|o| length / o),
            total_turn_rad: s.total_turn,
            direction_changes: s.direction_changes,
            planning_ms: planning_time.as_secs_f64() * 1e3,
            expansions,
            waypoints: cells.len(),
        }
    }
}

/// Mean ‖Δ²a‖ over a sequence of acceleration vectors,
/// `Δ²a_t = a_t − 2a_{t−1} + a_{t−2}` (the reward's smoothness term); 0
/// with fewer than three samples.
///
/// ```
/// use gundamq::metrics::mean_second_difference;
/// // A linear ramp has no second difference.
/// assert_eq!(mean_second_difference(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]), 0.0);
/// assert_eq!(mean_second_difference(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]), 2.0);
/// ```
pub fn mean_second_difference(a: &[[f64; 2]]) -> f64 {
    if a.len() < 3 {
        return 0.0;
    }
    let sum: f64 = a
        .windows(3)
        .map(|w| (w[2][0] - 2.0 * w[1][0] + w[0][0]).hypot(w[2][1] - 2.0 * w[1][1] + w[0][1]))
        .sum();
    sum / (a.len() - 2) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn square_loop_turns_three_right_angles() {
        let s = smoothness(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]);
        assert!((s.total_turn - 1.5 * PI).abs() < 1e-12);
        assert_eq!(s.direction_changes, 3);
    }

    #[test]
    fn collinear_and_repeated_points_do_not_turn() {
        let s = smoothness(&[[0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [3.0, 3.0]]);
        assert_eq!(s, Smoothness::default());
        assert!((polyline_length(&[[0.0, 0.0], [3.0, 4.0], [3.0, 4.0]]) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn a_u_turn_counts_pi_and_wrapping_is_symmetric() {
        let s = smoothness(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]);
        assert!((s.total_turn - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn ratio_against_the_optimum() {
        let cells = [Cell::new(0, 0), Cell::new(1, 0), Cell::new(2, 0)];
        let m = PathMetrics::from_cells(&cells, Duration::from_millis(3), 5, Some(1.0));
        assert_eq!(m.length, 2.0);
        assert_eq!(m.ratio_to_optimal, Some(2.0));
        assert_eq!(m.planning_ms, 3.0);
    }
}
