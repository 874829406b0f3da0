//! The shared best-first search core behind Dijkstra, A* and Adaptive A*.
//!
//! Flat arrays indexed by cell, no hashing, and buffers reused between
//! queries: a generation stamp marks which entries belong to the current
//! search, so starting a query costs O(1) instead of clearing O(cells).
//! Costs are fixed-point integers ([`super::fixed_cost`]) so that equal
//! lengths tie exactly.

use super::fixed_cost::{path_cost, Fixed, DIAGONAL, STRAIGHT};
use super::radix_heap::RadixHeap;
use super::{check_endpoints, Plan, PlanError};
use crate::grid::Cell;
use crate::grid::{Connectivity, OccupancyGrid};
use std::time::Instant;

/// Per-cell search state, kept together so one cache line serves a visit.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NodeState {
    pub g: Fixed,
    pub parent: u32,
    /// Generation in which `g` and `parent` were last written.
    seen: u32,
    /// Generation in which the cell was closed.
    closed: u32,
}

const UNSEEN: NodeState = NodeState {
    g: Fixed::MAX,
    parent: u32::MAX,
    seen: 0,
    closed: 0,
};

/// Reusable search state.
#[derive(Clone, Debug, Default)]
pub(crate) struct SearchBuffers {
    pub nodes: Vec<NodeState>,
    generation: u32,
    heap: RadixHeap<u32>,
    /// Open entries whose `f` equals the `f` being expanded: popped before
    /// the heap (they are minimal), which saves heap operations along the
    /// long runs of equal-`f` cells of open grids.
    ties: Vec<(Fixed, u32)>,
    /// Indices closed by the last search, in expansion order.
    pub closed_list: Vec<u32>,
}

/// What a finished search found.
pub(crate) struct SearchOutcome {
    pub cost: Fixed,
    pub expansions: usize,
}

impl SearchBuffers {
    fn begin(&mut self, cells: usize) {
        if self.nodes.len() != cells || self.generation == u32::MAX {
            self.nodes = vec![UNSEEN; cells];
            self.generation = 0;
        }
        self.generation += 1;
        self.heap.clear();
        self.ties.clear();
        self.closed_list.clear();
    }

    /// Best-first search from `start` to `goal` with heuristic `h(index, x,
    /// y)` (which must be consistent for the result to be optimal). Returns
    /// `None` when the goal is unreachable. Start and goal must be valid
    /// free indices.
    ///
    /// Expansion order: smallest `f`; among equal `f`, cells generated while
    /// expanding at that same `f` first, most recent first (deepest), then
    /// the radix heap's order (most recently pushed first). Deterministic.
    pub fn search(
        &mut self,
        grid: &OccupancyGrid,
        start: usize,
        goal: usize,
        connectivity: Connectivity,
        h: impl Fn(usize, usize, usize) -> Fixed,
    ) -> Option<SearchOutcome> {
        self.begin(grid.len());
        let generation = self.generation;
        let w = grid.width();
        self.nodes[start] = NodeState {
            g: 0,
            parent: u32::MAX,
            seen: generation,
            closed: 0,
        };
        self.heap.push(h(start, start % w, start / w), start as u32);
        let mut expansions = 0;
        loop {
            let (f, index) = self.ties.pop().or_else(|| self.heap.pop())?;
            let u = index as usize;
            let node = &mut self.nodes[u];
            // An improved cell was queued again with a lower f, which pops
            // first and closes it (consistent h), so any later entry of a
            // closed cell is stale.
            if node.closed == generation {
                continue;
            }
            let g = node.g;
            node.closed = generation;
            self.closed_list.push(index);
            expansions += 1;
            if u == goal {
                return Some(SearchOutcome { cost: g, expansions });
            }
            let (nodes, heap, ties) = (&mut self.nodes, &mut self.heap, &mut self.ties);
            grid.for_each_neighbour_xy(u % w, u / w, connectivity, |v, vx, vy, diagonal| {
                let n = &mut nodes[v];
                if n.closed == generation {
                    return;
                }
                let tentative = g + if diagonal { DIAGONAL } else { STRAIGHT };
                if n.seen != generation || tentative < n.g {
                    n.seen = generation;
                    n.g = tentative;
                    n.parent = index;
                    let fv = tentative + h(v, vx, vy);
                    if fv == f {
                        ties.push((fv, v as u32));
                    } else {
                        heap.push(fv, v as u32);
                    }
                }
            });
        }
    }

    /// A whole query for a planner without learning (A*, Dijkstra): checks
    /// the endpoints, searches with `h(x, y)`, and returns the [`Plan`].
    pub fn plan(
        &mut self,
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        connectivity: Connectivity,
        h: impl Fn(usize, usize) -> Fixed,
    ) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        check_endpoints(grid, start, goal)?;
        let outcome = self
            .search(grid, grid.index(start), grid.index(goal), connectivity, |_, x, y| {
                h(x, y)
            })
            .ok_or(PlanError::NoPath { start, goal })?;
        Ok(self.plan_from(grid, goal, outcome.expansions, t0))
    }

    /// The [`Plan`] to `goal` after a successful search begun at `t0`.
    pub fn plan_from(&self, grid: &OccupancyGrid, goal: Cell, expansions: usize, t0: Instant) -> Plan {
        let cells: Vec<Cell> = self
            .path_to(grid.index(goal))
            .into_iter()
            .map(|i| grid.cell(i))
            .collect();
        Plan {
            cost: path_cost(&cells),
            cells,
            expansions,
            time: t0.elapsed(),
        }
    }

    /// The cell indices from the last search's start to `goal`.
    pub fn path_to(&self, goal: usize) -> Vec<usize> {
        let mut path = vec![goal];
        let mut u = goal;
        while self.nodes[u].parent != u32::MAX {
            u = self.nodes[u].parent as usize;
            path.push(u);
        }
        path.reverse();
        path
    }
}
