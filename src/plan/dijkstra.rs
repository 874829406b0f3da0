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
use super::fixed_cost::path_cost;
use super::{check_endpoints, GridPlanner, Plan, PlanError};
use crate::grid::{Cell, Connectivity, OccupancyGrid};
use std::time::Instant;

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
        let t0 = Instant::now();
        check_endpoints(grid, start, goal)?;
        let (s, g) = (grid.index(start), grid.index(goal));
        let outcome = self
            .buffers
            .search(grid, s, g, self.connectivity, |_, _, _| 0)
            .ok_or(PlanError::NoPath { start, goal })?;
        let cells: Vec<Cell> = self.buffers.path_to(g).into_iter().map(|i| grid.cell(i)).collect();
        Ok(Plan {
            cost: path_cost(&cells),
            cells,
            expansions: outcome.expansions,
            time: t0.elapsed(),
        })
    }
}
