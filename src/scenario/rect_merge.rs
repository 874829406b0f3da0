//! Merging blocked grid cells into few axis-aligned rectangles, so a grid
//! map becomes a handful of box colliders instead of one per cell.
//!
//! Greedy: scan cells bottom-up, left to right; from each blocked cell not
//! yet covered, grow a run to the right, then grow the run upward while the
//! whole row above is blocked and uncovered. The rectangles are disjoint and
//! cover exactly the blocked cells (tested against the grid).

use crate::grid::{Cell, OccupancyGrid};

/// A rectangle of cells: `x0..=x1` × `y0..=y1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellRect {
    pub x0: usize,
    pub y0: usize,
    pub x1: usize,
    pub y1: usize,
}

/// Disjoint rectangles covering exactly the blocked cells.
pub fn merge_blocked(grid: &OccupancyGrid) -> Vec<CellRect> {
    let (w, h) = (grid.width(), grid.height());
    let mut covered = vec![false; w * h];
    let free = |x: usize, y: usize, covered: &[bool]| grid.is_free(Cell::new(x, y)) || covered[y * w + x];
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if free(x, y, &covered) {
                continue;
            }
            let mut x1 = x;
            while x1 + 1 < w && !free(x1 + 1, y, &covered) {
                x1 += 1;
            }
            let mut y1 = y;
            while y1 + 1 < h && (x..=x1).all(|cx| !free(cx, y1 + 1, &covered)) {
                y1 += 1;
            }
            for cy in y..=y1 {
                for cx in x..=x1 {
                    covered[cy * w + cx] = true;
                }
            }
            out.push(CellRect { x0: x, y0: y, x1, y1 });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn rectangles_cover_exactly_the_blocked_cells_once() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        for _ in 0..50 {
            let (w, h) = (rng.random_range(1..30), rng.random_range(1..30));
            let blocked = (0..w * h).map(|_| rng.random_bool(0.4)).collect();
            let g = OccupancyGrid::from_blocked(w, h, 1.0, blocked).unwrap();
            let rects = merge_blocked(&g);
            let mut count = vec![0; w * h];
            for r in &rects {
                for y in r.y0..=r.y1 {
                    for x in r.x0..=r.x1 {
                        count[y * w + x] += 1;
                    }
                }
            }
            for (i, &n) in count.iter().enumerate() {
                assert_eq!(n, g.is_blocked_index(i) as i32);
            }
            assert!(rects.len() <= g.blocked_count());
        }
    }
}
