//! The distance `d` of the reward's progress term, in cells, as
//! [`ProgressDistance`] chooses it: Manhattan (the paper's), or the
//! 4-connected hop count to the goal on the static C-space grid, computed
//! once per environment by a breadth-first flood from the goal.

use super::ProgressDistance;
use crate::grid::{manhattan, Cell, Connectivity, OccupancyGrid};

/// `d` for every cell of one grid and goal.
#[derive(Clone, Debug)]
pub struct GoalDistance {
    pub kind: ProgressDistance,
    goal: Cell,
    /// Hops to the goal per cell (`usize::MAX`: no path); empty for Manhattan.
    hops: Vec<usize>,
    width: usize,
}

impl GoalDistance {
    pub fn new(kind: ProgressDistance, grid: &OccupancyGrid, goal: Cell) -> Self {
        let hops = match kind {
            ProgressDistance::Manhattan => Vec::new(),
            // A goal inside the C-space's padding floods from its nearest free cell.
            ProgressDistance::Geodesic => grid.hop_field(grid.nearest_free(goal).unwrap_or(goal), Connectivity::Four),
        };
        GoalDistance {
            kind,
            goal,
            hops,
            width: grid.width(),
        }
    }

    /// Rebuilds for `kind` when it is not this one's (the environments'
    /// `reward` is public, so it may change between episodes).
    pub fn follow(&mut self, kind: ProgressDistance, grid: &OccupancyGrid) {
        if self.kind != kind {
            *self = GoalDistance::new(kind, grid, self.goal);
        }
    }

    /// `d` at `cell`, in cells. Where the goal cannot be reached from
    /// `cell` (a blocked cell the continuous robot's centre grazes, or
    /// another component) the Manhattan distance stands in.
    pub fn cells(&self, cell: Cell) -> f64 {
        let i = (cell.x < self.width).then_some(cell.y * self.width + cell.x);
        match i.and_then(|i| self.hops.get(i)) {
            Some(&h) if h != usize::MAX => h as f64,
            _ => manhattan(cell, self.goal),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geodesic_is_manhattan_in_open_space_and_goes_round_a_wall() {
        let mut g = OccupancyGrid::new(7, 5, 1.0).unwrap();
        let goal = Cell::new(6, 2);
        let d = GoalDistance::new(ProgressDistance::Geodesic, &g, goal);
        for y in 0..5 {
            for x in 0..7 {
                assert_eq!(d.cells(Cell::new(x, y)), manhattan(Cell::new(x, y), goal));
            }
        }
        // A wall at x = 3, y = 0..=3: from (2, 2) the way round is through
        // (3, 4): 2 up, 4 right, 2 down = 8 hops against Manhattan 4.
        for y in 0..4 {
            g.set_blocked(Cell::new(3, y), true);
        }
        let d = GoalDistance::new(ProgressDistance::Geodesic, &g, goal);
        assert_eq!(d.cells(Cell::new(2, 2)), 8.0);
        assert_eq!(d.cells(Cell::new(2, 4)), 6.0);
        // A blocked cell falls back to Manhattan.
        assert_eq!(d.cells(Cell::new(3, 0)), 5.0);
        let m = GoalDistance::new(ProgressDistance::Manhattan, &g, goal);
        assert_eq!(m.cells(Cell::new(2, 2)), 4.0);
    }
}
