//! Breadth-first search (E. F. Moore, "The Shortest Path Through a Maze",
//! 1959): a FIFO queue, each cell entered once.
//!
//! BFS minimises the number of moves. With 4-connectivity every move costs 1,
//! so its path is optimal; with 8-connectivity it treats diagonals as cost 1
//! and its path can be longer in octile length than A*'s. The reported
//! `cost` is always the true length (1 per straight move, √2 per diagonal).
//!
//! ```
//! use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
//! use gundamq::plan::{bfs::Bfs, GridPlanner};
//!
//! let grid = OccupancyGrid::new(5, 5, 1.0).unwrap();
//! let plan = Bfs::new(Connectivity::Four).plan(&grid, Cell::new(0, 0), Cell::new(4, 3)).unwrap();
//! assert_eq!(plan.cost, 7.0);
//! assert_eq!(plan.cells.len(), 8);
//! ```

use super::{check_endpoints, GridPlanner, Plan, PlanError};
use crate::grid::{Cell, Connectivity, OccupancyGrid};
use std::collections::VecDeque;
use std::time::Instant;

/// BFS with reusable buffers.
#[derive(Clone, Debug, Default)]
pub struct Bfs {
    pub connectivity: Connectivity,
    parent: Vec<u32>,
    cost: Vec<f64>,
    seen: Vec<u32>,
    generation: u32,
    queue: VecDeque<u32>,
}

impl Bfs {
    pub fn new(connectivity: Connectivity) -> Self {
        Bfs {
            connectivity,
            ..Default::default()
        }
    }
}

impl GridPlanner for Bfs {
    fn name(&self) -> &'static str {
        "bfs"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        check_endpoints(grid, start, goal)?;
        let n = grid.len();
        if self.seen.len() != n || self.generation == u32::MAX {
            self.parent = vec![u32::MAX; n];
            self.cost = vec![0.0; n];
            self.seen = vec![0; n];
            self.generation = 0;
        }
        self.generation += 1;
        let generation = self.generation;
        let (s, g) = (grid.index(start), grid.index(goal));
        self.queue.clear();
        self.queue.push_back(s as u32);
        self.seen[s] = generation;
        self.parent[s] = u32::MAX;
        self.cost[s] = 0.0;
        let mut expansions = 0;
        let mut found = false;
        while let Some(u) = self.queue.pop_front() {
            expansions += 1;
            let u = u as usize;
            if u == g {
                found = true;
                break;
            }
            let (seen, parent, cost, queue) = (&mut self.seen, &mut self.parent, &mut self.cost, &mut self.queue);
            let cu = cost[u];
            grid.for_each_neighbour(u, self.connectivity, |v, c| {
                if seen[v] != generation {
                    seen[v] = generation;
                    parent[v] = u as u32;
                    cost[v] = cu + c;
                    queue.push_back(v as u32);
                }
            });
        }
        if !found {
            return Err(PlanError::NoPath { start, goal });
        }
        let mut cells = vec![goal];
        let mut u = g;
        while self.parent[u] != u32::MAX {
            u = self.parent[u] as usize;
            cells.push(grid.cell(u));
        }
        cells.reverse();
        Ok(Plan {
            cells,
            cost: self.cost[g],
            expansions,
            time: t0.elapsed(),
        })
    }
}
