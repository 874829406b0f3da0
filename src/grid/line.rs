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
