//! [`OccupancyGrid`]: the flat, row-major occupancy grid every planner reads.

use super::{Cell, Connectivity};
use crate::{Error, Result};

/// A 2D occupancy grid.
///
/// Invariant: `blocked.len() == width * height`, both dimensions ≥ 1, and
/// `resolution` is finite and positive. Cell `(x, y)` lives at index
/// `y * width + x` and covers `[x·r, (x+1)·r) × [y·r, (y+1)·r)` metres.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution: f64,
    blocked: Vec<bool>,
}

impl OccupancyGrid {
    /// An obstacle-free grid. Fails on a zero dimension, a grid too large to
    /// index with `u32`, or a resolution that is not finite and positive.
    pub fn new(width: usize, height: usize, resolution: f64) -> Result<Self> {
        if width == 0 || height == 0 {
            return Err(Error::invalid(
                "grid size",
                format!("width and height must be at least 1, got {width}×{height}"),
            ));
        }
        if width.checked_mul(height).is_none_or(|n| n >= u32::MAX as usize) {
            return Err(Error::invalid(
                "grid size",
                format!("{width}×{height} cells is too large (at most 2^32 − 1 cells)"),
            ));
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(Error::invalid(
                "resolution",
                format!("must be a finite positive number of metres per cell, got {resolution}"),
            ));
        }
        Ok(OccupancyGrid {
            width,
            height,
            resolution,
            blocked: vec![false; width * height],
        })
    }

    /// A grid from row-major blocked flags (row 0 is the bottom row).
    pub fn from_blocked(width: usize, height: usize, resolution: f64, blocked: Vec<bool>) -> Result<Self> {
        let mut grid = Self::new(width, height, resolution)?;
        if blocked.len() != width * height {
            return Err(Error::invalid(
                "grid cells",
                format!(
                    "expected {} flags for {width}×{height}, got {}",
                    width * height,
                    blocked.len()
                ),
            ));
        }
        grid.blocked = blocked;
        Ok(grid)
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.blocked.len()
    }

    /// Never true: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        self.blocked.is_empty()
    }

    /// Row-major blocked flags.
    pub fn blocked_flags(&self) -> &[bool] {
        &self.blocked
    }

    /// Flat index of an in-bounds cell.
    #[inline]
    pub fn index(&self, cell: Cell) -> usize {
        debug_assert!(self.contains(cell));
        cell.y * self.width + cell.x
    }

    /// The cell at a flat index.
    #[inline]
    pub fn cell(&self, index: usize) -> Cell {
        Cell::new(index % self.width, index / self.width)
    }

    /// True when the cell lies inside the grid.
    #[inline]
    pub fn contains(&self, cell: Cell) -> bool {
        cell.x < self.width && cell.y < self.height
    }

    /// The cell at signed coordinates, if inside the grid.
    #[inline]
    pub fn checked_cell(&self, x: i64, y: i64) -> Option<Cell> {
        (x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height)
            .then(|| Cell::new(x as usize, y as usize))
    }

    /// True when the cell is blocked. Cells outside the grid count as blocked.
    #[inline]
    pub fn is_blocked(&self, cell: Cell) -> bool {
        !self.contains(cell) || self.blocked[self.index(cell)]
    }

    /// True when the cell is inside the grid and free.
    #[inline]
    pub fn is_free(&self, cell: Cell) -> bool {
        !self.is_blocked(cell)
    }

    /// Blocked flag by flat index (must be in range).
    #[inline]
    pub fn is_blocked_index(&self, index: usize) -> bool {
        self.blocked[index]
    }

    /// Marks a cell blocked or free; returns whether it changed. Out-of-grid
    /// cells are ignored.
    pub fn set_blocked(&mut self, cell: Cell, blocked: bool) -> bool {
        if !self.contains(cell) {
            return false;
        }
        let i = self.index(cell);
        let changed = self.blocked[i] != blocked;
        self.blocked[i] = blocked;
        changed
    }

    /// Number of blocked cells.
    pub fn blocked_count(&self) -> usize {
        self.blocked.iter().filter(|&&b| b).count()
    }

    /// Fraction of blocked cells.
    pub fn density(&self) -> f64 {
        self.blocked_count() as f64 / self.len() as f64
    }

    /// The cell containing a world point in metres, if inside the grid.
    pub fn world_to_cell(&self, x: f64, y: f64) -> Option<Cell> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let cx = (x / self.resolution).floor();
        let cy = (y / self.resolution).floor();
        self.checked_cell(cx as i64, cy as i64)
    }

    /// The cell holding a world point, clamped into the grid (points left
    /// of or below the grid, and NaN, map to row or column 0).
    pub fn clamped_cell(&self, p: [f64; 2]) -> Cell {
        Cell::new(
            ((p[0] / self.resolution) as usize).min(self.width - 1),
            ((p[1] / self.resolution) as usize).min(self.height - 1),
        )
    }

    /// The world position of a cell's centre in metres.
    pub fn cell_center(&self, cell: Cell) -> (f64, f64) {
        (
            (cell.x as f64 + 0.5) * self.resolution,
            (cell.y as f64 + 0.5) * self.resolution,
        )
    }

    /// Calls `f(neighbour_index, cost)` for every neighbour of the free or
    /// blocked cell at `index` that can be entered: inside the grid, free,
    /// and for diagonals both orthogonal side cells free (no corner cutting).
    /// Neighbours come in the fixed order of [`Connectivity::moves`].
    #[inline]
    pub fn for_each_neighbour(&self, index: usize, connectivity: Connectivity, mut f: impl FnMut(usize, f64)) {
        let (x, y) = (index % self.width, index / self.width);
        self.for_each_neighbour_xy(x, y, connectivity, |i, _, _, diagonal| {
            f(i, if diagonal { super::SQRT_2 } else { 1.0 })
        });
    }

    /// [`Self::for_each_neighbour`] for the cell `(x, y)`, calling
    /// `f(index, nx, ny, diagonal)`: search loops get the neighbour's
    /// coordinates without a division.
    #[inline]
    pub fn for_each_neighbour_xy(
        &self,
        x: usize,
        y: usize,
        connectivity: Connectivity,
        mut f: impl FnMut(usize, usize, usize, bool),
    ) {
        let w = self.width;
        let index = y * w + x;
        let (east, north, west, south) = (x + 1 < w, y + 1 < self.height, x > 0, y > 0);
        let free = |i: usize| !self.blocked[i];
        let e = east && free(index + 1);
        let n = north && free(index + w);
        let wf = west && free(index - 1);
        let s = south && free(index - w);
        let eight = connectivity == Connectivity::Eight;
        if e {
            f(index + 1, x + 1, y, false);
        }
        if eight && e && n && free(index + w + 1) {
            f(index + w + 1, x + 1, y + 1, true);
        }
        if n {
            f(index + w, x, y + 1, false);
        }
        if eight && wf && n && free(index + w - 1) {
            f(index + w - 1, x - 1, y + 1, true);
        }
        if wf {
            f(index - 1, x - 1, y, false);
        }
        if eight && wf && s && free(index - w - 1) {
            f(index - w - 1, x - 1, y - 1, true);
        }
        if s {
            f(index - w, x, y - 1, false);
        }
        if eight && e && s && free(index - w + 1) {
            f(index - w + 1, x + 1, y - 1, true);
        }
    }

    /// The enterable neighbours of a cell with their move costs (see
    /// [`Self::for_each_neighbour`]). Allocates; planners use the callback form.
    pub fn neighbours(&self, cell: Cell, connectivity: Connectivity) -> Vec<(Cell, f64)> {
        let mut out = Vec::with_capacity(8);
        if self.contains(cell) {
            self.for_each_neighbour(self.index(cell), connectivity, |i, c| out.push((self.cell(i), c)));
        }
        out
    }

    /// True when `to` is a neighbour of `from` that a single move may enter.
    pub fn can_move(&self, from: Cell, to: Cell, connectivity: Connectivity) -> bool {
        self.move_cost(from, to, connectivity).is_some()
    }

    /// The cost of one move from `from` to the adjacent cell `to`, or `None`
    /// when the move is not allowed (not adjacent, blocked, corner cutting).
    pub fn move_cost(&self, from: Cell, to: Cell, connectivity: Connectivity) -> Option<f64> {
        let dx = to.x as i64 - from.x as i64;
        let dy = to.y as i64 - from.y as i64;
        if !self.contains(from) || self.is_blocked(to) || (dx == 0 && dy == 0) || dx.abs() > 1 || dy.abs() > 1 {
            return None;
        }
        if dx != 0 && dy != 0 {
            if connectivity == Connectivity::Four {
                return None;
            }
            let side_a = Cell::new(to.x, from.y);
            let side_b = Cell::new(from.x, to.y);
            return (self.is_free(side_a) && self.is_free(side_b)).then_some(super::SQRT_2);
        }
        Some(1.0)
    }
}
