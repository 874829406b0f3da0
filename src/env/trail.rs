//! The robot's own trail: how often it has entered each cell of the map
//! this episode, drawn into the observation as layers 5 (each window
//! cell's visits, capped at [`TRAIL_CAP`], over the cap) and 6 (the share
//! of each coarse block's cells entered at least once).
//!
//! Why: the greedy policy's failures on held-out maps were time-outs, not
//! collisions — the robot stuck in front of a concave obstacle, stepping
//! between two cells for hundreds of steps (one cell entered 200+ times).
//! Every pass through such a loop looks the same to the network, so its
//! choice never changes. With the trail the states of a loop differ, and
//! training can learn that a well-worn cell is worth less than a fresh one.
//! It is the robot's own odometry, the memory the paper gives its LSTMs
//! over 10 frames, kept for the whole episode; no planner output.

use crate::grid::Cell;

/// Visits at which a window cell's trail value saturates at 1.
pub const TRAIL_CAP: u16 = 4;

/// Per-cell entry counts over a `width × height` grid, reused across
/// episodes (no allocation after construction).
#[derive(Clone, Debug, Default)]
pub struct Trail {
    width: usize,
    height: usize,
    visits: Vec<u16>,
    last: Option<Cell>,
}

impl Trail {
    pub fn new(width: usize, height: usize) -> Self {
        Trail {
            width,
            height,
            visits: vec![0; width * height],
            last: None,
        }
    }

    /// Forgets every visit (a new episode).
    pub fn clear(&mut self) {
        self.visits.fill(0);
        self.last = None;
    }

    /// Records that the robot is in `cell`: counts an entry only when it
    /// differs from the cell of the previous call, so a robot that spends
    /// several control periods crossing one cell enters it once.
    pub fn visit(&mut self, cell: Cell) {
        if self.last == Some(cell) || cell.x >= self.width || cell.y >= self.height {
            return;
        }
        self.last = Some(cell);
        let v = &mut self.visits[cell.y * self.width + cell.x];
        *v = v.saturating_add(1);
    }

    /// Entries into cell `(x, y)`; 0 off the grid.
    pub fn visits(&self, x: i64, y: i64) -> u16 {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return 0;
        }
        self.visits[y as usize * self.width + x as usize]
    }
}

/// Writes the trail layers 5 and 6 of a frame centred on cell `here`, with
/// the window and coarse-block geometry of the other layers
/// ([`super::observation::fill_coarse`]).
pub fn fill_trail(frame: &mut [f32], window: usize, coarse: usize, trail: &Trail, here: Cell) {
    use super::observation::{cell_index, fill_block_shares};
    let half = (window / 2) as i64;
    let cap = TRAIL_CAP as f32;
    for j in 0..window {
        for i in 0..window {
            let (x, y) = (here.x as i64 + i as i64 - half, here.y as i64 + j as i64 - half);
            frame[cell_index(window, 5, i, j)] = trail.visits(x, y).min(TRAIL_CAP) as f32 / cap;
        }
    }
    fill_block_shares(frame, window, coarse, here, 6, |x, y| trail.visits(x, y) > 0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::observation::cell_index;
    use crate::env::CHANNELS_WITH_TRAIL;

    #[test]
    fn staying_in_a_cell_counts_one_entry() {
        let mut t = Trail::new(4, 4);
        for c in [(1, 1), (1, 1), (2, 1), (1, 1), (1, 1)] {
            t.visit(Cell::new(c.0, c.1));
        }
        assert_eq!((t.visits(1, 1), t.visits(2, 1), t.visits(0, 0)), (2, 1, 0));
        assert_eq!(t.visits(-1, 0) + t.visits(4, 0), 0);
        t.clear();
        assert_eq!(t.visits(1, 1), 0);
        t.visit(Cell::new(1, 1));
        assert_eq!(t.visits(1, 1), 1, "clear also forgets the last cell");
    }

    #[test]
    fn layers_match_a_brute_force_count() {
        // A 12×12 grid walked back and forth along y = 5 from x = 2 to 7.
        let mut t = Trail::new(12, 12);
        for _ in 0..3 {
            for x in (2..8).chain((2..7).rev()) {
                t.visit(Cell::new(x, 5));
            }
        }
        let (w, c, here) = (4, 2, Cell::new(6, 5));
        let mut frame = vec![0.0; CHANNELS_WITH_TRAIL * w * w];
        fill_trail(&mut frame, w, c, &t, here);
        // Brute force over the path: x = 3..=6 entered twice a lap, 7 once, 2 at the
        // start and at each lap's end (a lap's start at 2 is no new entry).
        let entered = |x: i64, y: i64| -> u16 {
            match (x, y) {
                (3..=6, 5) => 6,
                (2, 5) => 4,
                (7, 5) => 3,
                _ => 0,
            }
        };
        for j in 0..w {
            for i in 0..w {
                let (x, y) = (6 + i as i64 - 2, 5 + j as i64 - 2);
                let want = entered(x, y).min(TRAIL_CAP) as f32 / TRAIL_CAP as f32;
                assert_eq!(frame[cell_index(w, 5, i, j)], want, "cell ({i}, {j})");
                // Block origin: here − half·coarse − coarse/2, i.e. (1, 0).
                let (bx, by) = (1 + 2 * i as i64, 2 * j as i64);
                let n = [(0, 0), (1, 0), (0, 1), (1, 1)]
                    .iter()
                    .filter(|(dx, dy)| entered(bx + dx, by + dy) > 0)
                    .count();
                assert_eq!(frame[cell_index(w, 6, i, j)], n as f32 / 4.0, "block ({i}, {j})");
            }
        }
        assert!(frame[..5 * w * w].iter().all(|&v| v == 0.0), "other layers untouched");
    }
}
