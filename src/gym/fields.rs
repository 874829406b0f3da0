//! The observation as named fields, the Python package's `Dict` space.
//!
//! [`Observation`] keeps `history × channels × window × window` floats
//! and `history × VECTOR`; Gymnasium users want each input by name:
//!
//! | field | shape | what |
//! |---|---|---|
//! | `window` | `[history, 3, w, w]` | static obstacles, moving obstacles, goal at the scenario's resolution (1 = yes) |
//! | `coarse` | `[history, 2, w, w]` | the share of blocked cells of each `coarse × coarse` block, and the goal's block |
//! | `velocity` | `[history, 3]` | measured `v_x`, `v_y` (m/s, world frame), `ω` (rad/s) |
//! | `goal` | `[history, 3]` | the goal's unit direction (world frame) and distance over the coarse window's half-width, capped at 1 |
//!
//! Frames are oldest first and row 0 is the bottom row, as in Rust. The
//! values are the Rust observation's, copied; only the velocity is
//! clipped to its declared bound ([`velocity_bound`]), which a body shoved
//! by a contact can pass in the period the episode ends.

use crate::env::{Observation, VECTOR};
use crate::robot::DiffDrive;

// The vector is velocity (3) then goal (3).
const _: () = assert!(VECTOR == 6);

/// Window layers: static, moving, goal.
pub const WINDOW_LAYERS: usize = 3;
/// Coarse layers: blocked share, goal block.
pub const COARSE_LAYERS: usize = 2;

/// The floats of each field for one observation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FieldSizes {
    pub history: usize,
    pub window: usize,
}

impl FieldSizes {
    pub fn of(obs: &Observation) -> Self {
        FieldSizes {
            history: obs.history,
            window: obs.window,
        }
    }

    pub fn window_len(&self) -> usize {
        self.history * WINDOW_LAYERS * self.window * self.window
    }

    pub fn coarse_len(&self) -> usize {
        self.history * COARSE_LAYERS * self.window * self.window
    }

    /// `velocity` and `goal` each.
    pub fn vector_len(&self) -> usize {
        self.history * 3
    }
}

/// The bound of `|v_x|`, `|v_y|`, `|ω|` in the observation space: twice
/// the robot's speed limits (the physics ramps commands within them; the
/// margin covers overshoot).
pub fn velocity_bound(robot: &DiffDrive) -> [f32; 3] {
    let v = (2.0 * robot.limits.max_linear_speed) as f32;
    [v, v, (2.0 * robot.limits.max_angular_speed) as f32]
}

/// Borrowed output slices, one observation's worth each.
pub struct FieldsMut<'a> {
    pub window: &'a mut [f32],
    pub coarse: &'a mut [f32],
    pub velocity: &'a mut [f32],
    pub goal: &'a mut [f32],
}

/// Copies `obs` into the fields.
///
/// # Panics
/// When a slice's length is not [`FieldSizes`]' (a caller's bug).
pub fn split(obs: &Observation, bound: [f32; 3], out: FieldsMut) {
    let sizes = FieldSizes::of(obs);
    assert_eq!(out.window.len(), sizes.window_len(), "window field size");
    assert_eq!(out.coarse.len(), sizes.coarse_len(), "coarse field size");
    assert_eq!(out.velocity.len(), sizes.vector_len(), "velocity field size");
    assert_eq!(out.goal.len(), sizes.vector_len(), "goal field size");
    let layer = obs.window * obs.window;
    let (wn, cn) = (WINDOW_LAYERS * layer, COARSE_LAYERS * layer);
    for t in 0..obs.history {
        let frame = obs.frame(t);
        out.window[t * wn..(t + 1) * wn].copy_from_slice(&frame[..wn]);
        out.coarse[t * cn..(t + 1) * cn].copy_from_slice(&frame[wn..wn + cn]);
        let v = obs.vector_at(t);
        for k in 0..3 {
            out.velocity[t * 3 + k] = v[k].clamp(-bound[k], bound[k]);
            out.goal[t * 3 + k] = v[3 + k];
        }
    }
}

/// Owned fields of one observation (tests, single environments).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Fields {
    pub window: Vec<f32>,
    pub coarse: Vec<f32>,
    pub velocity: Vec<f32>,
    pub goal: Vec<f32>,
}

impl Fields {
    pub fn new(sizes: FieldSizes) -> Self {
        Fields {
            window: vec![0.0; sizes.window_len()],
            coarse: vec![0.0; sizes.coarse_len()],
            velocity: vec![0.0; sizes.vector_len()],
            goal: vec![0.0; sizes.vector_len()],
        }
    }

    pub fn as_mut(&mut self) -> FieldsMut<'_> {
        FieldsMut {
            window: &mut self.window,
            coarse: &mut self.coarse,
            velocity: &mut self.velocity,
            goal: &mut self.goal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::ObservationConfig;

    #[test]
    fn every_float_lands_in_its_field_once() {
        let mut obs = Observation::new(ObservationConfig {
            window: 4,
            history: 2,
            coarse: 2,
            trail: false,
        });
        // Each frame float is its own index; each vector float too.
        for (i, f) in obs.frames.iter_mut().enumerate() {
            *f = i as f32;
        }
        for (i, f) in obs.vector.iter_mut().enumerate() {
            *f = i as f32;
        }
        let sizes = FieldSizes::of(&obs);
        let mut out = Fields::new(sizes);
        split(&obs, [100.0; 3], out.as_mut());
        // frame t = 1, channel 4 (coarse goal), row 2, column 3.
        let (t, c, y, x) = (1, 4, 2, 3);
        let flat = ((t * 5 + c) * 4 + y) * 4 + x;
        let coarse = ((t * 2 + (c - 3)) * 4 + y) * 4 + x;
        assert_eq!(out.coarse[coarse], flat as f32);
        let window = ((t * 3 + 1) * 4 + y) * 4 + x;
        assert_eq!(out.window[window], (((t * 5 + 1) * 4 + y) * 4 + x) as f32);
        assert_eq!(out.velocity, vec![0.0, 1.0, 2.0, 6.0, 7.0, 8.0]);
        assert_eq!(out.goal, vec![3.0, 4.0, 5.0, 9.0, 10.0, 11.0]);
        let mut all: Vec<f32> = out.window.iter().chain(&out.coarse).copied().collect();
        all.sort_by(f32::total_cmp);
        let expected: Vec<f32> = (0..obs.frames.len()).map(|i| i as f32).collect();
        assert_eq!(all, expected);
    }

    #[test]
    fn velocity_is_clipped_to_its_bound() {
        let mut obs = Observation::new(ObservationConfig::default());
        let n = obs.vector.len();
        obs.vector[n - 6] = 9.0;
        obs.vector[n - 4] = -9.0;
        let mut out = Fields::new(FieldSizes::of(&obs));
        split(&obs, [1.0, 1.0, 2.0], out.as_mut());
        let v = &out.velocity[out.velocity.len() - 3..];
        assert_eq!(v, [1.0, 0.0, -2.0]);
    }
}
