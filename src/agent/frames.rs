//! Replay storage for observation frames: every frame is stored once, in a
//! ring, and a transition refers to its newest frame by a global index.
//! A window of `T` frames is rebuilt on sampling, so replaying sequences of
//! length `T` costs `T×` less memory than storing each observation.
//!
//! Frames are kept as `u8` in units of 1/240: the layers hold 0, 1 and the
//! coarse and trail layers' shares k/16 (4×4 blocks) or k/4 (2×2) and the
//! trail's visits k/4, all exact in
//! that unit; other block sizes are rounded to the nearest 1/240.
//!
//! A window that reaches back past its episode's first frame repeats that
//! frame, exactly as [`Observation::repeat_latest`] fills the history after
//! a reset, so the rebuilt window equals the observation the agent saw.
//!
//! [`Observation::repeat_latest`]: crate::env::Observation::repeat_latest

use super::replay_file::{Reader, Writer};
use crate::env::VECTOR;
use crate::Result;

const UNIT: f32 = 240.0;

/// A ring of frames and their per-frame vectors.
#[derive(Clone, Debug)]
pub struct FrameRing {
    frame_len: usize,
    capacity: usize,
    frames: Vec<u8>,
    vector: Vec<f32>,
    /// Global index of the first frame of each stored frame's episode.
    episode_start: Vec<u64>,
    /// Global index of the next frame.
    next: u64,
    current_start: u64,
}

impl FrameRing {
    pub fn new(capacity: usize, frame_len: usize) -> Self {
        FrameRing {
            frame_len,
            capacity,
            frames: vec![0; capacity * frame_len],
            vector: vec![0.0; capacity * VECTOR],
            episode_start: vec![0; capacity],
            next: 0,
            current_start: 0,
        }
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Frames pushed so far.
    pub fn pushed(&self) -> u64 {
        self.next
    }

    /// Stores a frame; `episode_start` marks the first frame of an episode.
    /// Returns its global index.
    pub fn push(&mut self, frame: &[f32], vector: &[f32], episode_start: bool) -> u64 {
        debug_assert_eq!(frame.len(), self.frame_len);
        let g = self.next;
        if episode_start {
            self.current_start = g;
        }
        let slot = (g % self.capacity as u64) as usize;
        let dst = &mut self.frames[slot * self.frame_len..(slot + 1) * self.frame_len];
        for (d, &x) in dst.iter_mut().zip(frame) {
            *d = (x.clamp(0.0, 1.0) * UNIT).round() as u8;
        }
        self.vector[slot * VECTOR..(slot + 1) * VECTOR].copy_from_slice(&vector[..VECTOR]);
        self.episode_start[slot] = self.current_start;
        self.next += 1;
        g
    }

    /// Appends the ring to a checkpoint's replay memory.
    pub(crate) fn write(&self, w: &mut Writer) {
        w.u64(self.frame_len as u64);
        w.u64(self.capacity as u64);
        w.u64(self.next);
        w.u64(self.current_start);
        w.raw(&self.frames);
        w.f32s(&self.vector);
        w.u64s(&self.episode_start);
    }

    /// Reads back what [`Self::write`] wrote into this ring, which must
    /// have the same frame length and capacity.
    pub(crate) fn read(&mut self, r: &mut Reader) -> Result<()> {
        r.size("the frame length", self.frame_len)?;
        r.size("the frame ring's capacity", self.capacity)?;
        self.next = r.u64()?;
        self.current_start = r.u64()?;
        r.raw_into(&mut self.frames)?;
        r.f32s_into(&mut self.vector)?;
        r.u64s_into(&mut self.episode_start)
    }

    /// Whether frame `g` is still stored.
    pub fn holds(&self, g: u64) -> bool {
        g < self.next && g + self.capacity as u64 >= self.next
    }

    /// Whether every frame of the `len`-frame window ending at `last` is stored.
    pub fn holds_window(&self, last: u64, len: usize) -> bool {
        if !self.holds(last) {
            return false;
        }
        let start = self.episode_start[(last % self.capacity as u64) as usize];
        self.holds((last + 1).saturating_sub(len as u64).max(start))
    }

    /// Writes the `len` frames ending at `last` (oldest first) into
    /// `frames` (`len × frame_len`) and `vector` (`len × VECTOR`).
    pub fn window_into(&self, last: u64, len: usize, frames: &mut [f32], vector: &mut [f32]) {
        debug_assert!(self.holds_window(last, len));
        let start = self.episode_start[(last % self.capacity as u64) as usize];
        for k in 0..len {
            let g = (last + k as u64 + 1).saturating_sub(len as u64).max(start);
            let slot = (g % self.capacity as u64) as usize;
            let src = &self.frames[slot * self.frame_len..(slot + 1) * self.frame_len];
            for (d, &x) in frames[k * self.frame_len..(k + 1) * self.frame_len].iter_mut().zip(src) {
                *d = x as f32 / UNIT;
            }
            vector[k * VECTOR..(k + 1) * VECTOR].copy_from_slice(&self.vector[slot * VECTOR..(slot + 1) * VECTOR]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::{Observation, ObservationConfig};

    #[test]
    fn windows_equal_the_observations_the_agent_saw() {
        let cfg = ObservationConfig {
            window: 2,
            history: 4,
            coarse: 4,
            trail: false,
        };
        let n = Observation::new(cfg).frame_len();
        let mut ring = FrameRing::new(9, n);
        let mut seen = Vec::new();
        for episode in 0..3 {
            let mut obs = Observation::new(cfg);
            for step in 0..(3 + episode * 2) {
                let v = (episode * 10 + step) as f32;
                obs.push([v, -v, 0.5, 0.6, 0.8, v], |f| {
                    f[step % n] = 1.0;
                    f[(step + 1) % n] = (step % 16) as f32 / 16.0;
                });
                if step == 0 {
                    obs.repeat_latest();
                }
                let g = ring.push(obs.latest(), obs.latest_vector(), step == 0);
                seen.push((g, obs.clone()));
            }
        }
        let (mut f, mut v) = (vec![0.0; 4 * n], vec![0.0; 4 * VECTOR]);
        for (g, obs) in &seen {
            if ring.holds_window(*g, 4) {
                ring.window_into(*g, 4, &mut f, &mut v);
                assert_eq!(f, obs.frames, "frame {g}");
                assert_eq!(v, obs.vector, "frame {g}");
            }
        }
        assert!(!ring.holds(0) && ring.holds(ring.pushed() - 9));
    }
}
