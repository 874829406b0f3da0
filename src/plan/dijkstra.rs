//! Dijkstra's algorithm (E. W. Dijkstra, "A Note on Two Problems in
//! Connexion with Graphs", Numerische Mathematik 1, 1959), with a binary
//! heap and early exit when the goal is closed.
//!
//! Optimal for the non-negative move costs of the grid (1 and √2). It is
//! A* with a zero heuristic, so it expands every cell cheaper than the goal.
//!
//! ```
//! use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
//! use gundamq::plan::{dijkstra::Dijkstra, GridPlanner};
//!
//! let grid = OccupancyGrid::new(4, 3, 1.0).unwrap();
//! let plan = Dijkstra::new(Connectivity::Eight).plan(&grid, Cell::new(0, 0), Cell::new(3, 2)).unwrap();
//! assert!((plan.cost - (1.0 + 2.0 * 2f64.sqrt())).abs() < 1e-12);
//! ```

use super::best_first::SearchBuffers;
use super::{GridPlanner, Plan, PlanError};
use crate::grid::{Cell, Connectivity, OccupancyGrid};

/// Dijkstra with reusable buffers.
#[derive(Clone, Debug, Default)]
pub struct Dijkstra {
    pub connectivity: Connectivity,
    buffers: SearchBuffers,
}

impl Dijkstra {
    pub fn new(connectivity: Connectivity) -> Self {
        Dijkstra {
            connectivity,
            buffers: SearchBuffers::default(),
        }
    }
}

impl GridPlanner for Dijkstra {
    fn name(&self) -> &'static str {
        "dijkstra"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        self.buffers.plan(grid, start, goal, self.connectivity, |_, _| 0)
    }
}
