//! D* Lite (S. Koenig & M. Likhachev, "D* Lite", AAAI 2002), the optimized
//! formulation's keys with the basic version's vertex update.
//!
//! Searches backward from the goal, keeping `g` and the one-step lookahead
//! `rhs` for every cell. When cells change, only the affected part of the
//! search is repaired, and the robot replans from its current cell: the key
//! modifier `km` grows by `h(s_last, s_start)` so old queue keys stay lower
//! bounds without re-sorting the queue.
//!
//! Invariants after [`DStarLite::compute`]: the start is locally consistent
//! (`g = rhs`) and `g(start)` is the optimal cost on the current grid;
//! following the neighbour that minimises `c(s, s') + g(s')` from the start
//! yields an optimal path. The queue uses lazy deletion: an entry whose key
//! is stale or whose cell became consistent is skipped when it surfaces.
//!
//! ```
//! use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
//! use gundamq::plan::dstar_lite::DStarLite;
//!
//! let mut grid = OccupancyGrid::new(10, 10, 1.0).unwrap();
//! let mut planner = DStarLite::new(&grid, Cell::new(0, 0), Cell::new(9, 9), Connectivity::Eight).unwrap();
//! let first = planner.replan(&grid).unwrap();
//! assert!((first.cost - 9.0 * 2f64.sqrt()).abs() < 1e-9);
//! // The robot moves one cell; a wall appears; replan from the new cell.
//! planner.move_start(first.cells[1]);
//! let wall: Vec<Cell> = (0..9).map(|x| Cell::new(x, 5)).collect();
//! for &c in &wall { grid.set_blocked(c, true); }
//! planner.update(&grid, &wall);
//! let second = planner.replan(&grid).unwrap();
//! assert!(second.cells.iter().all(|&c| grid.is_free(c)));
//! ```

use super::{astar::heuristic, check_endpoints, GridPlanner, Plan, PlanError};
use crate::grid::{Cell, Connectivity, OccupancyGrid};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

/// Keys whose first components differ by less than this are ties.
const KEY_TIE: f64 = 1e-9;

#[derive(Clone, Copy, Debug, PartialEq)]
struct Key(f64, f64);

impl Key {
    fn cmp(&self, other: &Key) -> Ordering {
        self.0.total_cmp(&other.0).then(self.1.total_cmp(&other.1))
    }
}

#[derive(Clone, Copy, Debug)]
struct QueueEntry {
    key: Key,
    index: u32,
}

impl PartialEq for QueueEntry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for QueueEntry {}
impl PartialOrd for QueueEntry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for QueueEntry {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on (key, index).
        other.key.cmp(&self.key).then_with(|| other.index.cmp(&self.index))
    }
}

/// Incremental D* Lite state for one goal on one grid size.
#[derive(Clone, Debug)]
pub struct DStarLite {
    pub connectivity: Connectivity,
    width: usize,
    height: usize,
    start: Cell,
    last: Cell,
    goal: Cell,
    km: f64,
    g: Vec<f64>,
    rhs: Vec<f64>,
    queue: BinaryHeap<QueueEntry>,
    expansions: usize,
    /// True once `update` has been called since the last fresh search.
    incremental: bool,
    restarts: usize,
}

impl DStarLite {
    /// A fresh search toward `goal` from `start` on `grid`.
    pub fn new(grid: &OccupancyGrid, start: Cell, goal: Cell, connectivity: Connectivity) -> Result<Self, PlanError> {
        check_endpoints(grid, start, goal)?;
        let n = grid.len();
        let mut planner = DStarLite {
            connectivity,
            width: grid.width(),
            height: grid.height(),
            start,
            last: start,
            goal,
            km: 0.0,
            g: vec![f64::INFINITY; n],
            rhs: vec![f64::INFINITY; n],
            queue: BinaryHeap::new(),
            expansions: 0,
            incremental: false,
            restarts: 0,
        };
        let gi = grid.index(goal);
        planner.rhs[gi] = 0.0;
        let key = planner.key(gi);
        planner.queue.push(QueueEntry { key, index: gi as u32 });
        Ok(planner)
    }

    /// The robot's current cell.
    pub fn start(&self) -> Cell {
        self.start
    }

    pub fn goal(&self) -> Cell {
        self.goal
    }

    /// The robot moved to `cell`; the next [`Self::replan`] starts there.
    pub fn move_start(&mut self, cell: Cell) {
        self.start = cell;
    }

    fn cell(&self, i: usize) -> Cell {
        Cell::new(i % self.width, i / self.width)
    }

    fn h(&self, a: Cell, b: Cell) -> f64 {
        heuristic(self.connectivity, a, b)
    }

    fn key(&self, i: usize) -> Key {
        let m = self.g[i].min(self.rhs[i]);
        Key(m + self.h(self.start, self.cell(i)) + self.km, m)
    }

    fn update_vertex(&mut self, grid: &OccupancyGrid, i: usize) {
        if i != grid.index(self.goal) {
            let mut best = f64::INFINITY;
            if !grid.is_blocked_index(i) {
                let g = &self.g;
                grid.for_each_neighbour(i, self.connectivity, |n, c| best = best.min(c + g[n]));
            }
            self.rhs[i] = best;
        }
        if self.g[i] != self.rhs[i] {
            let key = self.key(i);
            self.queue.push(QueueEntry { key, index: i as u32 });
        }
    }

    /// The smallest valid queue entry, dropping consistent cells and stale keys.
    fn top(&mut self) -> Option<QueueEntry> {
        while let Some(&top) = self.queue.peek() {
            let i = top.index as usize;
            if self.g[i] == self.rhs[i] {
                self.queue.pop();
                continue;
            }
            let current = self.key(i);
            match top.key.cmp(&current) {
                Ordering::Equal => return Some(top),
                // Stale key: re-queue under the current one. A larger stored
                // key usually has a newer, smaller twin, but km sums in f64
                // can also land one ulp below an old key when the triangle
                // inequality is tight (the robot heading straight at a
                // cell); dropping the entry then would lose an inconsistent
                // cell, so it is re-queued too (a twin is popped as stale).
                Ordering::Less | Ordering::Greater => {
                    self.queue.pop();
                    self.queue.push(QueueEntry {
                        key: current,
                        index: top.index,
                    });
                }
            }
        }
        None
    }

    /// Repairs the search until the start is consistent (ComputeShortestPath).
    pub fn compute(&mut self, grid: &OccupancyGrid) {
        let si = grid.index(self.start);
        while let Some(top) = self.top() {
            let start_key = self.key(si);
            // Stop only once the queue's best key is beyond the start's by
            // more than float noise. The textbook test (stop at TopKey ≥
            // key(start)) leaves cells whose key *ties* the start's
            // inconsistent; on grids ties are everywhere, and the greedy
            // path extraction then walks into a stale g and loops.
            if top.key.0 > start_key.0 + KEY_TIE && self.rhs[si] == self.g[si] {
                break;
            }
            self.queue.pop();
            self.expansions += 1;
            let u = top.index as usize;
            let mut neighbours = [0usize; 8];
            let mut count = 0;
            if !grid.is_blocked_index(u) {
                grid.for_each_neighbour(u, self.connectivity, |n, _| {
                    neighbours[count] = n;
                    count += 1;
                });
            }
            if self.g[u] > self.rhs[u] {
                self.g[u] = self.rhs[u];
            } else {
                self.g[u] = f64::INFINITY;
                self.update_vertex(grid, u);
            }
            for &n in &neighbours[..count] {
                self.update_vertex(grid, n);
            }
        }
    }

    /// Tells the planner that `changed` cells of `grid` flipped between free
    /// and blocked. Call [`Self::replan`] afterwards.
    pub fn update(&mut self, grid: &OccupancyGrid, changed: &[Cell]) {
        self.incremental = true;
        self.km += self.h(self.last, self.start);
        self.last = self.start;
        for &c in changed {
            // A changed cell alters its own edges and the diagonals between
            // its neighbours, so every cell within one step needs a new rhs.
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    if let Some(v) = grid.checked_cell(c.x as i64 + dx, c.y as i64 + dy) {
                        self.update_vertex(grid, grid.index(v));
                    }
                }
            }
        }
    }

    /// Follows argmin c(s, s′) + g(s′) from the start to the goal; `None`
    /// when it dead-ends or revisits a cell.
    fn extract(&self, grid: &OccupancyGrid) -> Option<(Vec<Cell>, f64)> {
        let mut u = grid.index(self.start);
        if !self.g[u].is_finite() {
            return None;
        }
        let goal = grid.index(self.goal);
        let mut cells = vec![self.start];
        let mut cost = 0.0;
        while u != goal {
            let mut best = (f64::INFINITY, usize::MAX, 0.0);
            let g = &self.g;
            grid.for_each_neighbour(u, self.connectivity, |n, c| {
                if c + g[n] < best.0 {
                    best = (c + g[n], n, c);
                }
            });
            if best.1 == usize::MAX || !best.0.is_finite() || cells.len() > grid.len() {
                return None;
            }
            u = best.1;
            cost += best.2;
            cells.push(grid.cell(u));
        }
        Some((cells, cost))
    }

    /// Forgets the search: the state [`Self::new`] starts from.
    fn restart(&mut self, grid: &OccupancyGrid) {
        self.g.iter_mut().for_each(|v| *v = f64::INFINITY);
        self.rhs.iter_mut().for_each(|v| *v = f64::INFINITY);
        self.queue.clear();
        self.km = 0.0;
        self.last = self.start;
        self.incremental = false;
        let gi = grid.index(self.goal);
        self.rhs[gi] = 0.0;
        let key = self.key(gi);
        self.queue.push(QueueEntry { key, index: gi as u32 });
    }

    /// `(g, rhs)` of a cell, for inspecting the search.
    #[doc(hidden)]
    pub fn values(&self, c: Cell) -> (f64, f64) {
        let i = c.y * self.width + c.x;
        (self.g[i], self.rhs[i])
    }

    /// How many times the from-scratch fallback of [`Self::replan`] found a
    /// path the incremental repair had missed (0 when the repair is sound).
    pub fn restarts(&self) -> usize {
        self.restarts
    }

    /// Brings the search up to date and extracts the path from the current
    /// start. `expansions` counts the cells expanded since the previous plan.
    pub fn replan(&mut self, grid: &OccupancyGrid) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        if grid.width() != self.width || grid.height() != self.height {
            return Err(PlanError::GridChanged {
                width: grid.width(),
                height: grid.height(),
                expected_width: self.width,
                expected_height: self.height,
            });
        }
        check_endpoints(grid, self.start, self.goal)?;
        self.expansions = 0;
        self.compute(grid);
        let mut found = self.extract(grid);
        if found.is_none() && self.incremental {
            // Safety net: a greedy descent over g can meet stale values it
            // cannot resolve; confirm "no path" (or find the path) with a
            // search from scratch instead of reporting a wrong answer.
            self.restart(grid);
            self.compute(grid);
            found = self.extract(grid);
            if found.is_some() {
                self.restarts += 1;
            }
        }
        let Some((cells, cost)) = found else {
            return Err(PlanError::NoPath {
                start: self.start,
                goal: self.goal,
            });
        };
        Ok(Plan {
            cells,
            cost,
            expansions: self.expansions,
            time: t0.elapsed(),
        })
    }
}

/// D* Lite as a one-shot [`GridPlanner`]: each call starts a fresh search,
/// because a plain `plan` call cannot say which cells changed. Keep a
/// [`DStarLite`] and call `update` / `replan` for incremental replanning.
#[derive(Clone, Debug, Default)]
pub struct DStarLitePlanner {
    pub connectivity: Connectivity,
}

impl DStarLitePlanner {
    pub fn new(connectivity: Connectivity) -> Self {
        DStarLitePlanner { connectivity }
    }
}

impl GridPlanner for DStarLitePlanner {
    fn name(&self) -> &'static str {
        "dstar-lite"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        let mut planner = DStarLite::new(grid, start, goal, self.connectivity)?;
        let mut plan = planner.replan(grid)?;
        plan.time = t0.elapsed();
        Ok(plan)
    }
}
