//! A* search (Hart, Nilsson & Raphael, "A Formal Basis for the Heuristic
//! Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968).
//!
//! Heuristic: octile distance in 8-connected mode, Manhattan in 4-connected
//! mode; both are consistent, so the first time the goal is closed its cost
//! is optimal. Ties on `f` go to the larger `g`, then the smaller cell index,
//! which makes the returned path deterministic.
//!
//! ```
//! use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
//! use gundamq::plan::{astar::AStar, GridPlanner};
//!
//! let mut grid = OccupancyGrid::new(5, 5, 1.0).unwrap();
//! for y in 0..4 { grid.set_blocked(Cell::new(2, y), true); }
//! let plan = AStar::new(Connectivity::Eight).plan(&grid, Cell::new(0, 0), Cell::new(4, 0)).unwrap();
//! // Around the wall: up to row 4 and back down, diagonals only where no corner is cut.
//! assert!((plan.cost - (8.0 + 2.0 * 2f64.sqrt())).abs() < 1e-12);
//! ```

use super::best_first::SearchBuffers;
use super::fixed_cost;
use super::{GridPlanner, Plan, PlanError};
use crate::grid::{manhattan, octile, Cell, Connectivity, OccupancyGrid};

/// A* with reusable buffers: keep one instance for many queries.
#[derive(Clone, Debug, Default)]
pub struct AStar {
    pub connectivity: Connectivity,
    buffers: SearchBuffers,
}

impl AStar {
    pub fn new(connectivity: Connectivity) -> Self {
        AStar {
            connectivity,
            buffers: SearchBuffers::default(),
        }
    }
}

/// The admissible, consistent heuristic for a neighbourhood.
pub fn heuristic(connectivity: Connectivity, a: Cell, b: Cell) -> f64 {
    match connectivity {
        Connectivity::Four => manhattan(a, b),
        Connectivity::Eight => octile(a, b),
    }
}

impl GridPlanner for AStar {
    fn name(&self) -> &'static str {
        "astar"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let conn = self.connectivity;
        self.buffers.plan(grid, start, goal, conn, |x, y| {
            fixed_cost::heuristic(conn, Cell::new(x, y), goal)
        })
    }
}
