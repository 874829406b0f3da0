//! Occupancy grids: cells, neighbourhoods, C-space inflation and line traversal.
//!
//! Pure data, no physics: planners see only this module.
//!
//! Conventions (DESIGN.md): cell `(x, y)` covers `[x·r, (x+1)·r) × [y·r, (y+1)·r)`
//! in world metres for resolution `r`, origin at the world's lower-left
//! corner, `y` up. Storage is flat and row-major: index `y·width + x`.

mod cell;
mod distance;
mod inflate;
mod line;
mod occupancy;
mod reach;

pub use cell::{cells_to_points, move_ticks, Cell, Connectivity, Move, MOVES_4, MOVES_8, SQRT_2};
pub use distance::DistanceField;
pub use line::{supercover, walk};
pub use occupancy::OccupancyGrid;

/// Octile distance between two cells: the 8-connected path length on an
/// obstacle-free grid (straight step 1, diagonal √2). An admissible and
/// consistent heuristic for 8-connected search.
#[inline]
pub fn octile(a: Cell, b: Cell) -> f64 {
    let dx = a.x.abs_diff(b.x) as f64;
    let dy = a.y.abs_diff(b.y) as f64;
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    (hi - lo) + SQRT_2 * lo
}

/// Manhattan distance between two cells: the 4-connected obstacle-free optimum.
#[inline]
pub fn manhattan(a: Cell, b: Cell) -> f64 {
    (a.x.abs_diff(b.x) + a.y.abs_diff(b.y)) as f64
}

/// Euclidean distance between the centres of two cells, in cells.
#[inline]
pub fn euclidean(a: Cell, b: Cell) -> f64 {
    let dx = a.x as f64 - b.x as f64;
    let dy = a.y as f64 - b.y as f64;
    dx.hypot(dy)
}
