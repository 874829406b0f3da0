//! Configuration-space inflation of an occupancy grid by a disc radius.

use super::OccupancyGrid;

impl OccupancyGrid {
    /// The C-space grid for a disc robot of `radius` metres centred on cell
    /// centres: a cell is blocked when a disc of that radius around its centre
    /// intersects (touches or overlaps) the square of any blocked cell. A
    /// radius of 0 (or less, or NaN) returns a copy. Cells outside the grid
    /// are not treated as obstacles; callers that want walls at the border
    /// add them to the grid first.
    ///
    /// The disc–square test is exact: the distance from the disc centre to
    /// the square `[dx−½, dx+½] × [dy−½, dy+½]` (in cells) is
    /// `hypot(max(|dx|−½, 0), max(|dy|−½, 0))`.
    pub fn inflate(&self, radius: f64) -> OccupancyGrid {
        let mut out = self.clone();
        if !(radius > 0.0) {
            return out;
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
        out
    }
}
