//! Fixed-point move costs for the best-first searches.
//!
//! Costs of 1 and √2 summed in `f64` drift in the last bits, so two paths of
//! equal length get slightly different `f` values and A*'s tie-breaking
//! (prefer the deeper node) stops working: on open maps it then expands
//! every cell whose `f` ties with the optimum. Counting in integers —
//! 1 = 10⁹, √2 = round(√2·10⁹) — makes equal lengths exactly equal.
//!
//! Invariant: the search is exact for paths of up to ~25 000 diagonal moves.
//! Two different lengths `a + b√2` and `a′ + b′√2` differ by at least about
//! `1/(3n)` for `n` moves (Pell bounds), while rounding √2 errs by at most
//! `n · 5·10⁻¹⁰`; beyond that size the path returned may exceed the
//! optimum by that rounding bound. Reported costs are summed in `f64` along
//! the returned path, not converted back from fixed point.

use crate::grid::{Cell, Connectivity, SQRT_2};

/// A path cost in units of 10⁻⁹ cells.
pub type Fixed = u64;

pub const STRAIGHT: Fixed = 1_000_000_000;
/// round(√2 · 10⁹).
pub const DIAGONAL: Fixed = 1_414_213_562;

/// The fixed-point cost of a move whose `f64` cost is 1 or √2.
#[inline]
pub fn of_move(cost: f64) -> Fixed {
    if cost == 1.0 {
        STRAIGHT
    } else {
        DIAGONAL
    }
}

/// Octile (8-connected) or Manhattan (4-connected) distance in fixed point:
/// exactly the fixed-point cost of an obstacle-free path, so it is consistent.
#[inline]
pub fn heuristic(connectivity: Connectivity, a: Cell, b: Cell) -> Fixed {
    let (dx, dy) = (a.x.abs_diff(b.x) as u64, a.y.abs_diff(b.y) as u64);
    match connectivity {
        Connectivity::Four => (dx + dy) * STRAIGHT,
        Connectivity::Eight => {
            let (lo, hi) = (dx.min(dy), dx.max(dy));
            (hi - lo) * STRAIGHT + lo * DIAGONAL
        }
    }
}

/// The length of a chain of adjacent cells (1 per straight move, √2 per
/// diagonal), summed in `f64`.
pub fn path_cost(cells: &[Cell]) -> f64 {
    cells
        .windows(2)
        .map(|w| {
            if w[0].x != w[1].x && w[0].y != w[1].y {
                SQRT_2
            } else {
                1.0
            }
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_point_equal_lengths_compare_equal() {
        // Two straight then one diagonal vs one diagonal then two straight.
        assert_eq!(STRAIGHT + STRAIGHT + DIAGONAL, DIAGONAL + STRAIGHT + STRAIGHT);
        assert!((DIAGONAL as f64 / 1e9 - SQRT_2).abs() < 5e-10);
        // The largest classic near-tie below the exactness bound is still ordered:
        // 19601 straight vs 13860 diagonal moves (19601 − 13860·√2 ≈ 2.6e-5).
        const { assert!(19_601 * STRAIGHT > 13_860 * DIAGONAL) };
    }
}
