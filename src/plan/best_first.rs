//! The shared best-first search core behind Dijkstra, A* and Adaptive A*.
//!
//! Flat arrays indexed by cell, no hashing, and buffers reused between
//! queries: a generation stamp marks which entries belong to the current
//! search, so starting a query costs O(1) instead of clearing O(cells).

use crate::grid::{Connectivity, OccupancyGrid};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// An open-list entry. The heap pops the smallest `f`; among equal `f` the
/// largest `g` (deepest node, fewer re-expansions), then the smallest index,
/// so the order of expansion — and the returned path — is deterministic.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Entry {
    pub f: f64,
    pub g: f64,
    pub index: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap is a max-heap: "greater" means "popped first".
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| self.g.total_cmp(&other.g))
            .then_with(|| other.index.cmp(&self.index))
    }
}

/// Reusable search state.
#[derive(Clone, Debug, Default)]
pub(crate) struct SearchBuffers {
    pub g: Vec<f64>,
    pub parent: Vec<u32>,
    seen: Vec<u32>,
    closed: Vec<u32>,
    generation: u32,
    heap: BinaryHeap<Entry>,
    /// Indices closed by the last search, in expansion order.
    pub closed_list: Vec<u32>,
}

/// What a finished search found.
pub(crate) struct SearchOutcome {
    pub cost: f64,
    pub expansions: usize,
}

impl SearchBuffers {
    fn begin(&mut self, cells: usize) {
        if self.g.len() != cells {
            self.g = vec![f64::INFINITY; cells];
            self.parent = vec![u32::MAX; cells];
            self.seen = vec![0; cells];
            self.closed = vec![0; cells];
            self.generation = 0;
        }
        if self.generation == u32::MAX {
            self.seen.fill(0);
            self.closed.fill(0);
            self.generation = 0;
        }
        self.generation += 1;
        self.heap.clear();
        self.closed_list.clear();
    }

    /// Best-first search from `start` to `goal` with heuristic `h` (which
    /// must be consistent for the result to be optimal). Returns `None` when
    /// the goal is unreachable. Start and goal must be valid free indices.
    pub fn search(
        &mut self,
        grid: &OccupancyGrid,
        start: usize,
        goal: usize,
        connectivity: Connectivity,
        h: impl Fn(usize) -> f64,
    ) -> Option<SearchOutcome> {
        self.begin(grid.len());
        let generation = self.generation;
        self.g[start] = 0.0;
        self.parent[start] = u32::MAX;
        self.seen[start] = generation;
        self.heap.push(Entry {
            f: h(start),
            g: 0.0,
            index: start as u32,
        });
        let mut expansions = 0;
        while let Some(Entry { g, index, .. }) = self.heap.pop() {
            let u = index as usize;
            if self.closed[u] == generation || g > self.g[u] {
                continue; // stale entry
            }
            self.closed[u] = generation;
            self.closed_list.push(index);
            expansions += 1;
            if u == goal {
                return Some(SearchOutcome { cost: g, expansions });
            }
            let (gs, parents, seen, closed, heap) = (
                &mut self.g,
                &mut self.parent,
                &mut self.seen,
                &self.closed,
                &mut self.heap,
            );
            grid.for_each_neighbour(u, connectivity, |v, cost| {
                if closed[v] == generation {
                    return;
                }
                let tentative = g + cost;
                if seen[v] != generation || tentative < gs[v] {
                    seen[v] = generation;
                    gs[v] = tentative;
                    parents[v] = index;
                    heap.push(Entry {
                        f: tentative + h(v),
                        g: tentative,
                        index: v as u32,
                    });
                }
            });
        }
        None
    }

    /// The cell indices from the last search's start to `goal`.
    pub fn path_to(&self, goal: usize) -> Vec<usize> {
        let mut path = vec![goal];
        let mut u = goal;
        while self.parent[u] != u32::MAX {
            u = self.parent[u] as usize;
            path.push(u);
        }
        path.reverse();
        path
    }
}
