//! Observations (DESIGN.md): the last `history` egocentric frames of the
//! rasterized world — `CHANNELS` layers of `window × window` cells, static
//! obstacles, moving obstacles, goal — and the robot's measured velocity
//! `(v_x, v_y, ω)` per frame. No planner output goes in.
//!
//! Storage is flat and reused: `frames[t][c][y][x]`, oldest frame first;
//! pushing a frame shifts the history in place (no allocation per step).

/// Static, moving, goal.
pub const CHANNELS: usize = 3;

/// Window and history sizes; the paper's T = 10, a 16-cell window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObservationConfig {
    pub window: usize,
    pub history: usize,
}

impl Default for ObservationConfig {
    fn default() -> Self {
        ObservationConfig {
            window: 16,
            history: 10,
        }
    }
}

/// A history of frames and velocities.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    pub window: usize,
    pub history: usize,
    /// `history × CHANNELS × window × window`, oldest first, row 0 at the bottom.
    pub frames: Vec<f32>,
    /// `history × 3`: v_x, v_y (m/s, world frame), ω (rad/s).
    pub velocity: Vec<f32>,
}

impl Observation {
    pub fn new(cfg: ObservationConfig) -> Self {
        Observation {
            window: cfg.window,
            history: cfg.history,
            frames: vec![0.0; cfg.history * Self::frame_len_of(cfg.window)],
            velocity: vec![0.0; cfg.history * 3],
        }
    }

    fn frame_len_of(window: usize) -> usize {
        CHANNELS * window * window
    }

    /// Floats per frame.
    pub fn frame_len(&self) -> usize {
        Self::frame_len_of(self.window)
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

    /// Drops the oldest frame and writes a new one through `fill` (handed
    /// a zeroed frame).
    pub fn push(&mut self, velocity: [f32; 3], fill: impl FnOnce(&mut [f32])) {
        let n = self.frame_len();
        self.frames.copy_within(n.., 0);
        self.velocity.copy_within(3.., 0);
        let last = self.history - 1;
        let frame = &mut self.frames[last * n..];
        frame.fill(0.0);
        fill(frame);
        self.velocity[last * 3..].copy_from_slice(&velocity);
    }

    /// Makes every frame of the history a copy of the newest one (after a reset).
    pub fn repeat_latest(&mut self) {
        let n = self.frame_len();
        let last = self.history - 1;
        let (head, tail) = self.frames.split_at_mut(last * n);
        for chunk in head.chunks_mut(n) {
            chunk.copy_from_slice(tail);
        }
        let v = [
            self.velocity[last * 3],
            self.velocity[last * 3 + 1],
            self.velocity[last * 3 + 2],
        ];
        for chunk in self.velocity.chunks_mut(3) {
            chunk.copy_from_slice(&v);
        }
    }
}

/// Index of channel `c`, cell `(x, y)` within a frame.
#[inline]
pub fn cell_index(window: usize, c: usize, x: usize, y: usize) -> usize {
    (c * window + y) * window + x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_shifts_oldest_first() {
        let mut o = Observation::new(ObservationConfig { window: 2, history: 3 });
        for k in 0..4 {
            o.push([k as f32, 0.0, 0.0], |f| f[0] = k as f32);
        }
        assert_eq!((o.frame(0)[0], o.frame(1)[0], o.frame(2)[0]), (1.0, 2.0, 3.0));
        assert_eq!(&o.velocity[..], &[1.0, 0.0, 0.0, 2.0, 0.0, 0.0, 3.0, 0.0, 0.0]);
        o.repeat_latest();
        assert!((0..3).all(|t| o.frame(t)[0] == 3.0));
        assert_eq!(o.frames.len(), 3 * CHANNELS * 4);
    }
}
