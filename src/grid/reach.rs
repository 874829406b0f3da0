//! Reachability: a breadth-first flood counting moves, used by the map
//! generators to guarantee a path exists without depending on the planners.

use super::{Cell, Connectivity, OccupancyGrid};
use std::collections::VecDeque;

impl OccupancyGrid {
    /// The fewest moves from `from` to `to` under `connectivity` (every move
    /// counts 1, diagonals included), or `None` when either cell is blocked
    /// or outside the grid, or no path exists.
    pub fn hops(&self, from: Cell, to: Cell, connectivity: Connectivity) -> Option<usize> {
        if self.is_blocked(from) || self.is_blocked(to) {
            return None;
        }
        let target = self.index(to);
        let depth = self.flood(from, connectivity, Some(target));
        (depth[target] != usize::MAX).then_some(depth[target])
    }

    /// The fewest moves from every cell to `to` under `connectivity`
    /// (`usize::MAX` where no path exists, and everywhere when `to` is
    /// blocked or outside the grid), indexed like the grid. Moves are
    /// symmetric, so this is also the field from `to`.
    pub fn hop_field(&self, to: Cell, connectivity: Connectivity) -> Vec<usize> {
        if !self.contains(to) || self.is_blocked(to) {
            return vec![usize::MAX; self.len()];
        }
        self.flood(to, connectivity, None)
    }

    /// Breadth-first depths from the free cell `from`, stopping once `stop`
    /// is reached.
    fn flood(&self, from: Cell, connectivity: Connectivity, stop: Option<usize>) -> Vec<usize> {
        let source = self.index(from);
        let mut depth = vec![usize::MAX; self.len()];
        let mut queue = VecDeque::from([source]);
        depth[source] = 0;
        while let Some(i) = queue.pop_front() {
            if Some(i) == stop {
                break;
            }
            let d = depth[i] + 1;
            self.for_each_neighbour(i, connectivity, |j, _| {
                if depth[j] == usize::MAX {
                    depth[j] = d;
                    queue.push_back(j);
                }
            });
        }
        depth
    }

    /// The free cell nearest to `cell` in 4-connected steps (through blocked
    /// cells too), `cell` itself when free; `None` outside the grid or when
    /// every cell is blocked.
    pub fn nearest_free(&self, cell: Cell) -> Option<Cell> {
        if !self.contains(cell) {
            return None;
        }
        let mut seen = vec![false; self.len()];
        let mut queue = VecDeque::from([self.index(cell)]);
        seen[self.index(cell)] = true;
        while let Some(i) = queue.pop_front() {
            if !self.is_blocked_index(i) {
                return Some(self.cell(i));
            }
            let c = self.cell(i);
            for (dx, dy) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
                if let Some(n) = self.checked_cell(c.x as i64 + dx, c.y as i64 + dy) {
                    let j = self.index(n);
                    if !seen[j] {
                        seen[j] = true;
                        queue.push_back(j);
                    }
                }
            }
        }
        None
    }

    /// True when a path from `from` to `to` exists.
    pub fn connected(&self, from: Cell, to: Cell, connectivity: Connectivity) -> bool {
        self.hops(from, to, connectivity).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hops_count_moves_around_a_wall() {
        let mut g = OccupancyGrid::new(3, 3, 1.0).unwrap();
        assert_eq!(g.hops(Cell::new(0, 0), Cell::new(2, 2), Connectivity::Eight), Some(2));
        assert_eq!(g.hops(Cell::new(0, 0), Cell::new(2, 2), Connectivity::Four), Some(4));
        // A wall at x = 1 for y = 0..=1: no corner cutting means the path
        // walks round the wall's top end, 6 moves either way.
        g.set_blocked(Cell::new(1, 0), true);
        g.set_blocked(Cell::new(1, 1), true);
        assert_eq!(g.hops(Cell::new(0, 0), Cell::new(2, 0), Connectivity::Eight), Some(6));
        assert_eq!(g.hops(Cell::new(0, 0), Cell::new(2, 0), Connectivity::Four), Some(6));
        g.set_blocked(Cell::new(1, 2), true);
        assert!(!g.connected(Cell::new(0, 0), Cell::new(2, 0), Connectivity::Eight));
    }
}
