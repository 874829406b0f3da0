//! Configuration-space inflation of an occupancy grid by a disc radius.

use super::OccupancyGrid;
use crate::{Error, Result};

impl OccupancyGrid {
    /// The C-space grid for a disc robot of `radius` metres centred on cell
    /// centres: a cell is blocked when a disc of that radius around its centre
    /// overlaps the square of any blocked cell (distance < radius; a disc
    /// that only touches fits, so a robot one cell wide passes a one-cell
    /// corridor). A radius of 0 returns a copy; a negative, infinite or NaN
    /// radius is an error. Cells outside the grid
    /// are not treated as obstacles; callers that want walls at the border
    /// add them to the grid first.
    ///
    /// The disc–square test is exact: the distance from the disc centre to
    /// the square `[dx−½, dx+½] × [dy−½, dy+½]` (in cells) is
    /// `hypot(max(|dx|−½, 0), max(|dy|−½, 0))`.
    pub fn inflate(&self, radius: f64) -> Result<OccupancyGrid> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(Error::invalid(
                "inflation radius",
                format!("must be a finite non-negative number of metres, got {radius}"),
            ));
        }
        let mut out = self.clone();
        if radius == 0.0 {
            return Ok(out);
        }
        let r = radius / self.resolution();
        let reach = (r + 0.5).ceil() as i64;
        let mut offsets = Vec::new();
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let gx = ((dx.abs() as f64) - 0.5).max(0.0);
                let gy = ((dy.abs() as f64) - 0.5).max(0.0);
                if gx.hypot(gy) < r {
                    offsets.push((dx, dy));
                }
            }
        }
        let (w, h) = (self.width() as i64, self.height() as i64);
        for (i, &b) in self.blocked_flags().iter().enumerate() {
            if !b {
                continue;
            }
            let (x, y) = (i as i64 % w, i as i64 / w);
            for &(dx, dy) in &offsets {
                let (nx, ny) = (x + dx, y + dy);
                if nx >= 0 && ny >= 0 && nx < w && ny < h {
                    out.set_blocked(super::Cell::new(nx as usize, ny as usize), true);
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Cell;
    use rand::{Rng, SeedableRng};

    /// Distance from a cell centre to another cell's square, brute force.
    fn centre_to_square(c: Cell, b: Cell, res: f64) -> f64 {
        let (px, py) = ((c.x as f64 + 0.5) * res, (c.y as f64 + 0.5) * res);
        let qx = px.clamp(b.x as f64 * res, (b.x + 1) as f64 * res);
        let qy = py.clamp(b.y as f64 * res, (b.y + 1) as f64 * res);
        (px - qx).hypot(py - qy)
    }

    #[test]
    fn inflation_matches_brute_force_distances() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..30 {
            let res = rng.random_range(0.05..0.5);
            let blocked = (0..20 * 15).map(|_| rng.random_bool(0.05)).collect();
            let g = OccupancyGrid::from_blocked(20, 15, res, blocked).unwrap();
            let radius = rng.random_range(0.0..4.0) * res;
            let inflated = g.inflate(radius).unwrap();
            for i in 0..g.len() {
                let c = g.cell(i);
                let near = (0..g.len())
                    .filter(|&j| g.is_blocked_index(j))
                    .any(|j| centre_to_square(c, g.cell(j), res) < radius - 1e-9);
                let far = (0..g.len())
                    .filter(|&j| g.is_blocked_index(j))
                    .all(|j| centre_to_square(c, g.cell(j), res) > radius + 1e-9);
                if near || g.is_blocked(c) {
                    assert!(inflated.is_blocked(c), "{c} r={radius}");
                } else if far {
                    assert!(!inflated.is_blocked(c), "{c} r={radius}");
                }
            }
        }
    }

    #[test]
    fn bad_radius_is_an_error() {
        let g = OccupancyGrid::new(3, 3, 0.1).unwrap();
        for r in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(g.inflate(r).unwrap_err().to_string().contains("inflation radius"));
        }
        assert_eq!(g.inflate(0.0).unwrap(), g);
    }
}
