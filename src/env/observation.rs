//! Observations (DESIGN.md): the last `history` egocentric frames of the
//! rasterized world — `CHANNELS` layers of `window × window` cells (7 with
//! the trail) — and a
//! per-frame vector of `VECTOR` numbers: the robot's measured velocity
//! `(v_x, v_y, ω)` and the goal's direction and distance (see
//! [`goal_vector`]). No planner output goes in.
//!
//! Layers: 0 static obstacles, 1 moving obstacles, 2 goal (projected onto
//! the border when outside), all at the scenario's resolution; then the
//! same static map and goal at `coarse`× the cell size (3: the share of
//! blocked cells of each `coarse × coarse` block, 4: the goal's block).
//! The coarse pair is our addition to the paper's inputs: at 0.25 m cells
//! a 16-cell window sees 4 m, too little to find the way round a 1 m-cell
//! wall or out of a maze's dead end; the coarse layers show 16 m at the
//! same input size. They are static map and goal only — no search result.
//! With `trail` on, layers 5 and 6 are the robot's own trail this episode
//! at both scales ([`super::trail`]); it is off by default, because it
//! did not help at our training budget (docs/model-log.md).
//!
//! Storage is flat and reused: `frames[t][c][y][x]`, oldest frame first;
//! pushing a frame shifts the history in place (no allocation per step).

/// Static, moving, goal, coarse static, coarse goal: the default frame.
pub const CHANNELS: usize = 5;

/// The frame with the trail pair (trail, coarse trail) after them.
pub const CHANNELS_WITH_TRAIL: usize = 7;

/// Per-frame vector: v_x, v_y (m/s, world frame), ω (rad/s), then the
/// goal's unit direction (world frame) and its distance over the coarse
/// window's reach, capped at 1.
pub const VECTOR: usize = 6;

/// The goal part of the per-frame vector for a goal `(dx, dy)` metres
/// away, `reach` metres being the coarse window's half-width: the one-hot
/// goal pixel is projected onto the window's border once the goal is out
/// of sight, and this keeps its exact direction and distance. It is the
/// goal the map already shows, not a search result: the network still has
/// to find the way.
pub fn goal_vector(dx: f64, dy: f64, reach: f64) -> [f32; 3] {
    let d = dx.hypot(dy);
    if d < 1e-9 {
        return [0.0; 3];
    }
    [(dx / d) as f32, (dy / d) as f32, (d / reach.max(1e-9)).min(1.0) as f32]
}

/// The whole per-frame vector.
pub fn frame_vector(velocity: [f32; 3], goal: [f32; 3]) -> [f32; VECTOR] {
    [velocity[0], velocity[1], velocity[2], goal[0], goal[1], goal[2]]
}

/// Window and history sizes; the paper's T = 10, a 16-cell window,
/// coarse layers of 4×4-cell blocks, and the trail layers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ObservationConfig {
    pub window: usize,
    pub history: usize,
    pub coarse: usize,
    /// Layers 5 and 6, the robot's trail ([`super::trail`]); off by
    /// default, and cards written before it existed read as `false`.
    #[serde(default)]
    pub trail: bool,
}

impl Default for ObservationConfig {
    fn default() -> Self {
        ObservationConfig {
            window: 16,
            history: 10,
            coarse: 4,
            trail: false,
        }
    }
}

impl ObservationConfig {
    /// Layers per frame.
    pub fn channels(&self) -> usize {
        if self.trail {
            CHANNELS_WITH_TRAIL
        } else {
            CHANNELS
        }
    }
}

/// A history of frames and velocities.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    pub window: usize,
    pub history: usize,
    pub coarse: usize,
    /// Layers per frame ([`ObservationConfig::channels`]).
    pub channels: usize,
    /// `history × channels × window × window`, oldest first, row 0 at the bottom.
    pub frames: Vec<f32>,
    /// `history × VECTOR`: each frame's [`frame_vector`].
    pub vector: Vec<f32>,
    /// The moves that stay out of the moving obstacles' predicted sweep
    /// (their cells now and where their velocities take them within the
    /// look-ahead the planners plan with), when the environment was asked
    /// to predict (`sweep_mask`, at evaluation); `None` in training. Not
    /// an input of the network: it narrows [`free_moves`].
    pub sweep_free: Option<[bool; crate::env::ACTIONS]>,
}

impl Observation {
    pub fn new(cfg: ObservationConfig) -> Self {
        Observation {
            window: cfg.window,
            history: cfg.history,
            coarse: cfg.coarse.max(1),
            channels: cfg.channels(),
            frames: vec![0.0; cfg.history * cfg.channels() * cfg.window * cfg.window],
            vector: vec![0.0; cfg.history * VECTOR],
            sweep_free: None,
        }
    }

    /// Half the coarse window's side in metres at cell size `resolution`:
    /// the distance the goal vector is measured against.
    pub fn reach(&self, resolution: f64) -> f64 {
        (self.window * self.coarse) as f64 * resolution / 2.0
    }

    /// Floats per frame.
    pub fn frame_len(&self) -> usize {
        self.channels * self.window * self.window
    }

    /// Frame `t` (0 = oldest).
    pub fn frame(&self, t: usize) -> &[f32] {
        let n = self.frame_len();
        &self.frames[t * n..(t + 1) * n]
    }

    /// The newest frame.
    pub fn latest(&self) -> &[f32] {
        self.frame(self.history - 1)
    }

    /// Frame `t`'s vector (velocity and goal; 0 = oldest).
    pub fn vector_at(&self, t: usize) -> &[f32] {
        &self.vector[t * VECTOR..(t + 1) * VECTOR]
    }

    /// The newest frame's vector.
    pub fn latest_vector(&self) -> &[f32] {
        self.vector_at(self.history - 1)
    }

    /// Drops the oldest frame and writes a new one through `fill` (handed
    /// a zeroed frame).
    pub fn push(&mut self, vector: [f32; VECTOR], fill: impl FnOnce(&mut [f32])) {
        let n = self.frame_len();
        self.frames.copy_within(n.., 0);
        self.vector.copy_within(VECTOR.., 0);
        let last = self.history - 1;
        let frame = &mut self.frames[last * n..];
        frame.fill(0.0);
        fill(frame);
        self.vector[last * VECTOR..].copy_from_slice(&vector);
    }

    /// Makes every frame of the history a copy of the newest one (after a reset).
    pub fn repeat_latest(&mut self) {
        let n = self.frame_len();
        let last = self.history - 1;
        let (head, tail) = self.frames.split_at_mut(last * n);
        for chunk in head.chunks_mut(n) {
            chunk.copy_from_slice(tail);
        }
        let (head, tail) = self.vector.split_at_mut(last * VECTOR);
        for chunk in head.chunks_mut(VECTOR) {
            chunk.copy_from_slice(tail);
        }
    }
}

use crate::grid::{Cell, OccupancyGrid};
use crate::sim::rasterizer::goal_in_window;

/// Index of channel `c`, cell `(x, y)` within a frame.
#[inline]
pub fn cell_index(window: usize, c: usize, x: usize, y: usize) -> usize {
    (c * window + y) * window + x
}

/// Writes the coarse layers 3 and 4 of a frame centred on cell `here` of
/// `grid`: each window cell covers a `coarse × coarse` block of grid cells
/// (cells off the grid count as blocked); the goal's block is marked, or
/// its projection onto the border.
pub fn fill_coarse(frame: &mut [f32], window: usize, coarse: usize, grid: &OccupancyGrid, here: Cell, goal: Cell) {
    let c = coarse as i64;
    fill_block_shares(frame, window, coarse, here, 3, |x, y| {
        grid.checked_cell(x, y).is_none_or(|cell| grid.is_blocked(cell))
    });
    let block = |d: i64| (d + c / 2).div_euclid(c);
    let (gx, gy) = goal_in_window(
        block(goal.x as i64 - here.x as i64),
        block(goal.y as i64 - here.y as i64),
        window,
    );
    frame[cell_index(window, 4, gx, gy)] = 1.0;
}

/// Writes layer `layer` of a frame centred on cell `here`: window cell
/// `(i, j)` gets the share of the `coarse × coarse` block of grid cells it
/// covers for which `hit(x, y)` holds. Block `(window/2, window/2)` holds
/// the robot's cell near its centre.
pub fn fill_block_shares(
    frame: &mut [f32],
    window: usize,
    coarse: usize,
    here: Cell,
    layer: usize,
    hit: impl Fn(i64, i64) -> bool,
) {
    let c = coarse as i64;
    let half = (window / 2) as i64;
    let x0 = here.x as i64 - half * c - c / 2;
    let y0 = here.y as i64 - half * c - c / 2;
    let share = 1.0 / (c * c) as f32;
    for j in 0..window {
        for i in 0..window {
            let (bx, by) = (x0 + i as i64 * c, y0 + j as i64 * c);
            let mut n = 0usize;
            for y in by..by + c {
                for x in bx..bx + c {
                    n += hit(x, y) as usize;
                }
            }
            frame[cell_index(window, layer, i, j)] = n as f32 * share;
        }
    }
}

/// The moves of `MOVES_8` (action order) that the newest frame of `obs`
/// shows free: the target cell neither static nor moving obstacle, and
/// for a diagonal both side cells free too (the grid's corner rule). It
/// reads only what the agent sees, so masking actions by it is the agent
/// declining moves into what is in front of it, not planning.
///
/// With [`Observation::sweep_free`] set, only the moves that also stay out
/// of the moving obstacles' predicted sweep, the layer the planners plan
/// on; when the sweep leaves no move, the frame's free moves (the robot
/// must move, and the safety layer under the move still guards it).
pub fn free_moves(obs: &Observation) -> [bool; crate::env::ACTIONS] {
    let frame = free_moves_in(obs.latest(), obs.window);
    let Some(sweep) = obs.sweep_free else {
        return frame;
    };
    let both: [bool; crate::env::ACTIONS] = std::array::from_fn(|a| frame[a] && sweep[a]);
    match both.contains(&true) {
        true => both,
        false => frame,
    }
}

/// The moves from `here` whose target cell, and for a diagonal both side
/// cells (the grid's corner rule), `blocked` leaves free.
pub fn moves_clear_of(here: Cell, blocked: impl Fn(i64, i64) -> bool) -> [bool; crate::env::ACTIONS] {
    let (x, y) = (here.x as i64, here.y as i64);
    let free = |dx: i64, dy: i64| !blocked(x + dx, y + dy);
    std::array::from_fn(|a| {
        let m = crate::grid::MOVES_8[a];
        let (dx, dy) = (m.dx as i64, m.dy as i64);
        free(dx, dy) && (dx == 0 || dy == 0 || (free(dx, 0) && free(0, dy)))
    })
}

/// [`moves_clear_of`] the blocked cells of `grid` (off the grid counts as blocked).
pub fn moves_clear_in(grid: &OccupancyGrid, here: Cell) -> [bool; crate::env::ACTIONS] {
    moves_clear_of(here, |x, y| grid.checked_cell(x, y).is_none_or(|c| grid.is_blocked(c)))
}

/// [`free_moves`] of one `window`-sized frame.
pub fn free_moves_in(frame: &[f32], w: usize) -> [bool; crate::env::ACTIONS] {
    let half = w / 2;
    moves_clear_of(Cell::new(half, half), |x, y| {
        if x < 0 || y < 0 || x >= w as i64 || y >= w as i64 {
            return true;
        }
        let (x, y) = (x as usize, y as usize);
        frame[cell_index(w, 0, x, y)] >= 0.5 || frame[cell_index(w, 1, x, y)] >= 0.5
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_narrows_the_frames_free_moves_unless_it_leaves_none() {
        use crate::env::ACTIONS;
        let cfg = ObservationConfig {
            window: 4,
            history: 1,
            coarse: 1,
            trail: false,
        };
        let mut o = Observation::new(cfg);
        // A static cell east of the centre (2, 2): E is blocked, and so
        // are the diagonals NE and SE by the corner rule.
        o.push([0.0; VECTOR], |f| f[cell_index(4, 0, 3, 2)] = 1.0);
        let frame = free_moves(&o);
        let east = |a: usize| crate::grid::MOVES_8[a].dx == 1;
        assert!((0..ACTIONS).all(|a| frame[a] != east(a)), "{frame:?}");
        // The sweep keeps only the moves with dx = -1 free.
        let west: [bool; ACTIONS] = std::array::from_fn(|a| crate::grid::MOVES_8[a].dx == -1);
        o.sweep_free = Some(west);
        assert_eq!(free_moves(&o), west);
        // A sweep that leaves no move the frame allows changes nothing.
        o.sweep_free = Some(std::array::from_fn(east));
        assert_eq!(free_moves(&o), frame);
        // moves_clear_in on a grid: the same corner rule, off-grid blocked.
        let mut g = OccupancyGrid::new(3, 3, 1.0).unwrap();
        g.set_blocked(Cell::new(2, 1), true);
        assert_eq!(moves_clear_in(&g, Cell::new(1, 1)), frame);
        // From the corner: N, E and NE; the rest leave the grid.
        assert_eq!(moves_clear_in(&g, Cell::new(0, 0)).iter().filter(|&&f| f).count(), 3);
    }

    #[test]
    fn history_shifts_oldest_first() {
        let mut o = Observation::new(ObservationConfig {
            window: 2,
            history: 3,
            coarse: 4,
            trail: false,
        });
        for k in 0..4 {
            o.push(frame_vector([k as f32, 0.0, 0.0], [0.0, 1.0, 0.5]), |f| f[0] = k as f32);
        }
        assert_eq!((o.frame(0)[0], o.frame(1)[0], o.frame(2)[0]), (1.0, 2.0, 3.0));
        let firsts: Vec<f32> = o.vector.chunks(VECTOR).map(|v| v[0]).collect();
        assert_eq!(firsts, [1.0, 2.0, 3.0]);
        assert_eq!(&o.vector[VECTOR..2 * VECTOR], &[2.0, 0.0, 0.0, 0.0, 1.0, 0.5]);
        o.repeat_latest();
        assert!((0..3).all(|t| o.frame(t)[0] == 3.0 && o.vector[t * VECTOR] == 3.0));
        assert_eq!(o.frames.len(), 3 * CHANNELS * 4);
    }

    #[test]
    fn goal_vector_is_the_unit_direction_and_the_capped_distance() {
        assert_eq!(goal_vector(3.0, 4.0, 10.0), [0.6, 0.8, 0.5]);
        assert_eq!(goal_vector(-30.0, 0.0, 10.0), [-1.0, 0.0, 1.0]);
        assert_eq!(goal_vector(0.0, 0.0, 10.0), [0.0; 3]);
    }

    #[test]
    fn coarse_layers_are_block_shares_and_the_goal_block() {
        // 16×16 grid, the column x = 5 blocked for y < 8.
        let mut g = OccupancyGrid::new(16, 16, 0.25).unwrap();
        for y in 0..8 {
            g.set_blocked(Cell::new(5, y), true);
        }
        let (w, c) = (4, 4);
        let here = Cell::new(8, 8);
        let mut frame = vec![0.0; CHANNELS * w * w];
        fill_coarse(&mut frame, w, c, &g, here, Cell::new(13, 9));
        // Brute force: block (i, j) covers x in 8 + (i − 2)·4 − 2 + [0, 4).
        for j in 0..w {
            for i in 0..w {
                let (x0, y0) = (i as i64 * 4 - 2, j as i64 * 4 - 2);
                let mut n = 0;
                for y in y0..y0 + 4 {
                    for x in x0..x0 + 4 {
                        let off = !(0..16).contains(&x) || !(0..16).contains(&y);
                        n += (off || (x == 5 && y < 8)) as usize;
                    }
                }
                assert_eq!(frame[cell_index(w, 3, i, j)], n as f32 / 16.0, "block ({i}, {j})");
            }
        }
        // The goal is 5 cells east, 1 north: block (2 + round(5/4), 2 + round(1/4)) = (3, 2).
        let marked: Vec<usize> = (0..w * w)
            .filter(|&k| frame[cell_index(w, 4, k % w, k / w)] == 1.0)
            .collect();
        assert_eq!(marked, vec![2 * w + 3]);
    }
}
