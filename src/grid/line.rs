//! Supercover line traversal: every cell a segment between two cell centres
//! touches, including both side cells where it passes exactly through a
//! corner (the conservative reading used for edge validity checks).

use super::Cell;

/// Calls `visit` for every cell touched by the segment from the centre of
/// `a` to the centre of `b`, in order from `a` to `b`; stops early and
/// returns `false` as soon as `visit` returns `false`.
///
/// ```
/// use gundamq::grid::{supercover, Cell};
/// let mut cells = Vec::new();
/// supercover(Cell::new(0, 0), Cell::new(2, 2), |c| { cells.push(c); true });
/// // Passing exactly through corners adds both side cells.
/// assert_eq!(cells.len(), 7);
/// ```
pub fn supercover(a: Cell, b: Cell, mut visit: impl FnMut(Cell) -> bool) -> bool {
    let (mut x, mut y) = (a.x as i64, a.y as i64);
    let dx = b.x as i64 - x;
    let dy = b.y as i64 - y;
    let (nx, ny) = (dx.abs(), dy.abs());
    let (sx, sy) = (dx.signum(), dy.signum());
    let cell = |x: i64, y: i64| Cell::new(x as usize, y as usize);
    if !visit(cell(x, y)) {
        return false;
    }
    let (mut ix, mut iy) = (0i64, 0i64);
    while ix < nx || iy < ny {
        // Compare the parametric times of the next vertical and horizontal
        // boundary crossings: (0.5 + ix) / nx versus (0.5 + iy) / ny.
        let decision = (1 + 2 * ix) * ny - (1 + 2 * iy) * nx;
        if decision == 0 {
            if !visit(cell(x + sx, y)) || !visit(cell(x, y + sy)) {
                return false;
            }
            x += sx;
            y += sy;
            ix += 1;
            iy += 1;
        } else if decision < 0 {
            x += sx;
            ix += 1;
        } else {
            y += sy;
            iy += 1;
        }
        if !visit(cell(x, y)) {
            return false;
        }
    }
    true
}

/// The 8-connected walk along the segment from `a` to `b` (both included):
/// Bresenham's cells, each inside the segment's [`supercover`], with a
/// diagonal step split into two straight ones through the free side cell
/// when the other side cell is blocked (no corner cutting: the move rule
/// of grid search). A robot that walks it one cell per tick therefore
/// visits every cell between two waypoints of a sampling planner.
///
/// ```
/// use gundamq::grid::{walk, Cell};
/// let free = |_: Cell| true;
/// let cells = walk(Cell::new(0, 0), Cell::new(3, 1), free);
/// assert_eq!(cells, [Cell::new(0, 0), Cell::new(1, 0), Cell::new(2, 1), Cell::new(3, 1)]);
/// // With (1, 1) blocked the diagonal (1, 0) → (2, 1) keeps to (2, 0).
/// let cells = walk(Cell::new(0, 0), Cell::new(3, 1), |c: Cell| c != Cell::new(1, 1));
/// assert_eq!(cells[1..4], [Cell::new(1, 0), Cell::new(2, 0), Cell::new(2, 1)]);
/// ```
pub fn walk(a: Cell, b: Cell, is_free: impl Fn(Cell) -> bool) -> Vec<Cell> {
    let (x0, y0) = (a.x as i64, a.y as i64);
    let (dx, dy) = (b.x as i64 - x0, b.y as i64 - y0);
    let (nx, ny) = (dx.abs(), dy.abs());
    let (sx, sy) = (dx.signum(), dy.signum());
    let cell = |x: i64, y: i64| Cell::new(x as usize, y as usize);
    let steps = nx.max(ny);
    let mut cells = Vec::with_capacity(steps as usize * 2 + 1);
    cells.push(a);
    let (mut x, mut y) = (x0, y0);
    for i in 1..=steps {
        // Bresenham along the major axis: the minor coordinate nearest the
        // line at step i (ties rounded toward the start).
        let (nx1, ny1) = if nx >= ny {
            (x0 + sx * i, y0 + sy * ((2 * i * ny + nx - 1) / (2 * nx)))
        } else {
            (x0 + sx * ((2 * i * nx + ny - 1) / (2 * ny)), y0 + sy * i)
        };
        if nx1 != x && ny1 != y {
            let (side_x, side_y) = (cell(nx1, y), cell(x, ny1));
            match (is_free(side_x), is_free(side_y)) {
                (true, true) => {}
                (true, false) => cells.push(side_x),
                (false, true) => cells.push(side_y),
                // Not a valid segment: keep the diagonal, the caller's
                // occupancy check sees it.
                (false, false) => {}
            }
        }
        x = nx1;
        y = ny1;
        cells.push(cell(x, y));
    }
    cells
}
