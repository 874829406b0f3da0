//! Clearance to the nearest blocked cell, for local planners: a
//! nearest-site distance transform (each cell keeps the blocked cell whose
//! centre is nearest, propagated from the obstacles outward in order of
//! distance, as in Danielsson's "Euclidean distance mapping", CGIP 1980),
//! then the exact distance from a query point to that cell's square. The
//! outside of the grid counts as blocked, as [`OccupancyGrid::is_blocked`]
//! says: the world's border is a wall (`sim::physics::border_walls`), and
//! a grid without a blocked cell would otherwise report no obstacle up to
//! its edge.

use super::{Cell, OccupancyGrid};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Per cell, the nearest blocked cell of an occupancy grid.
#[derive(Clone, Debug)]
pub struct DistanceField {
    width: usize,
    height: usize,
    resolution: f64,
    /// Index of the nearest blocked cell, or `usize::MAX` when none is.
    site: Vec<usize>,
}

impl DistanceField {
    /// The field of `grid`'s blocked cells.
    pub fn new(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let mut site = vec![usize::MAX; w * h];
        let mut best = vec![u64::MAX; w * h];
        let mut heap = BinaryHeap::new();
        for i in 0..w * h {
            if grid.is_blocked_index(i) {
                site[i] = i;
                best[i] = 0;
                heap.push(Reverse((0u64, i)));
            }
        }
        let d2 = |a: usize, b: usize| {
            let (dx, dy) = ((a % w) as i64 - (b % w) as i64, (a / w) as i64 - (b / w) as i64);
            (dx * dx + dy * dy) as u64
        };
        while let Some(Reverse((d, i))) = heap.pop() {
            if d > best[i] {
                continue;
            }
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                    continue;
                }
                let n = ny as usize * w + nx as usize;
                let nd = d2(n, site[i]);
                if nd < best[n] {
                    best[n] = nd;
                    site[n] = site[i];
                    heap.push(Reverse((nd, n)));
                }
            }
        }
        DistanceField {
            width: w,
            height: h,
            resolution: grid.resolution(),
            site,
        }
    }

    /// Distance from the world point `p` (m) to the nearest of the blocked
    /// squares kept by its cell and the 8 around it, or to the grid's
    /// border if that is nearer, m (0 inside one or outside the grid). The
    /// neighbours' sites cover a point near its cell's edge, whose nearest
    /// square may differ from the centre's.
    pub fn clearance(&self, p: [f64; 2]) -> f64 {
        self.clearance_within(p, f64::INFINITY)
    }

    /// [`clearance`](Self::clearance), exact only below `limit`: a point
    /// whose own cell's obstacle is `limit` or more away gets that distance
    /// (the neighbours' sites can be at most about two cells nearer).
    pub fn clearance_within(&self, p: [f64; 2], limit: f64) -> f64 {
        let r = self.resolution;
        let (w, h) = (self.width as f64 * r, self.height as f64 * r);
        let border = p[0].min(p[1]).min(w - p[0]).min(h - p[1]).max(0.0);
        let cx = ((p[0] / r).floor().max(0.0) as i64).min(self.width as i64 - 1);
        let cy = ((p[1] / r).floor().max(0.0) as i64).min(self.height as i64 - 1);
        let own = self.site[cy as usize * self.width + cx as usize];
        if own == usize::MAX {
            return border;
        }
        let d = square_distance(p, Cell::new(own % self.width, own / self.width), r).min(border);
        if d >= limit {
            return d;
        }
        let mut best = d;
        for y in (cy - 1).max(0)..=(cy + 1).min(self.height as i64 - 1) {
            for x in (cx - 1).max(0)..=(cx + 1).min(self.width as i64 - 1) {
                let s = self.site[y as usize * self.width + x as usize];
                if s != usize::MAX {
                    best = best.min(square_distance(p, Cell::new(s % self.width, s / self.width), r));
                }
            }
        }
        best
    }
}

/// Distance from `p` to the square of `cell` (side `r`), m. (A plain
/// square root: `hypot`'s overflow care costs several times as much, and
/// the local planner asks this for every rollout step.)
fn square_distance(p: [f64; 2], cell: Cell, r: f64) -> f64 {
    let gap = |v: f64, lo: f64| (lo - v).max(v - (lo + r)).max(0.0);
    let (gx, gy) = (gap(p[0], cell.x as f64 * r), gap(p[1], cell.y as f64 * r));
    (gx * gx + gy * gy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Against the brute-force minimum over every blocked square, on
    /// seeded random grids: the nearest-centre site is the nearest square
    /// to within a small share of a cell.
    #[test]
    fn clearance_matches_brute_force_within_a_tenth_of_a_cell() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut worst: f64 = 0.0;
        for _ in 0..30 {
            let (w, h, r) = (rng.random_range(3..30), rng.random_range(3..30), 0.1);
            let mut grid = OccupancyGrid::new(w, h, r).unwrap();
            for _ in 0..rng.random_range(1..(w * h / 4).max(2)) {
                grid.set_blocked(Cell::new(rng.random_range(0..w), rng.random_range(0..h)), true);
            }
            let field = DistanceField::new(&grid);
            for _ in 0..200 {
                let p = [rng.random_range(0.0..w as f64 * r), rng.random_range(0.0..h as f64 * r)];
                let border = p[0].min(p[1]).min(w as f64 * r - p[0]).min(h as f64 * r - p[1]);
                let exact = (0..w * h)
                    .filter(|&i| grid.is_blocked_index(i))
                    .map(|i| square_distance(p, Cell::new(i % w, i / w), r))
                    .fold(border, f64::min);
                let got = field.clearance(p);
                assert!(got >= exact - 1e-12, "the field can only overestimate: {got} < {exact}");
                worst = worst.max(got - exact);
            }
        }
        assert!(worst <= 0.1 * 0.1, "worst overestimate {worst} m");
    }

    #[test]
    fn the_border_is_a_wall_and_a_blocked_cell_has_no_clearance() {
        // 8 × 8 cells of 0.5 m, nothing blocked: the border is the obstacle
        // (the world's border walls), at 1 m from (1, 1.5) and 0 outside.
        let mut grid = OccupancyGrid::new(8, 8, 0.5).unwrap();
        let empty = DistanceField::new(&grid);
        assert!((empty.clearance([1.0, 1.5]) - 1.0).abs() < 1e-12);
        assert!((empty.clearance([3.75, 2.0]) - 0.25).abs() < 1e-12);
        assert_eq!(empty.clearance([-0.5, 2.0]), 0.0);
        grid.set_blocked(Cell::new(2, 2), true);
        let f = DistanceField::new(&grid);
        assert_eq!(f.clearance([1.25, 1.25]), 0.0);
        // 1 m right of the blocked square, 1.25 m from the nearest border.
        assert!((f.clearance([2.5, 1.25]) - 1.0).abs() < 1e-12);
    }
}
