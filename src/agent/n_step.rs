//! n-step returns: one-step transitions turned into `n`-step ones as they
//! arrive, cut short (and closed without bootstrapping, when terminated)
//! at the episode's end.

use std::collections::VecDeque;

/// Where the episode stands after a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EpisodeStatus {
    /// It goes on.
    Running,
    /// It stops here without a terminal state (the time or step limit):
    /// its returns still bootstrap.
    Truncated,
    /// It ends in a terminal state (the goal, a collision that ends it):
    /// nothing follows to bootstrap from.
    Terminated,
}

impl EpisodeStatus {
    /// The status of a step that `terminated` and/or `ended` the episode.
    pub fn of(ended: bool, terminated: bool) -> Self {
        match (terminated, ended) {
            (true, _) => EpisodeStatus::Terminated,
            (false, true) => EpisodeStatus::Truncated,
            (false, false) => EpisodeStatus::Running,
        }
    }
}

/// One replayed transition: its state's newest frame is `frame` in the
/// [`FrameRing`], the state it bootstraps from is `horizon` frames later.
#[derive(Clone, Copy, Debug)]
pub struct StoredStep {
    pub frame: u64,
    pub action: u8,
    /// The discounted (scaled) return of the `horizon` steps.
    pub reward: f32,
    pub horizon: u8,
    /// The episode ended by goal or collision within the horizon.
    pub terminated: bool,
}

/// Turns one-step transitions into `n`-step ones as they arrive.
pub(super) struct NStep {
    n: usize,
    gamma: f64,
    pending: VecDeque<(u64, u8, f32)>,
}

impl NStep {
    pub(super) fn new(n: usize, gamma: f64) -> Self {
        NStep {
            n,
            gamma,
            pending: VecDeque::new(),
        }
    }

    /// The transition of the oldest pending step over all pending steps.
    fn emit(&self, terminated: bool) -> StoredStep {
        let (frame, action, _) = self.pending[0];
        let ret = self
            .pending
            .iter()
            .rev()
            .fold(0.0f64, |acc, &(_, _, r)| r as f64 + self.gamma * acc);
        StoredStep {
            frame,
            action,
            reward: ret as f32,
            horizon: self.pending.len() as u8,
            terminated,
        }
    }

    /// Adds a step; appends to `out` the transitions that are complete
    /// (all of the pending ones when the episode has ended).
    pub(super) fn push(&mut self, step: (u64, u8, f32), status: EpisodeStatus, out: &mut Vec<StoredStep>) {
        self.pending.push_back(step);
        if status != EpisodeStatus::Running {
            let terminated = status == EpisodeStatus::Terminated;
            while !self.pending.is_empty() {
                out.push(self.emit(terminated));
                self.pending.pop_front();
            }
        } else if self.pending.len() == self.n {
            out.push(self.emit(false));
            self.pending.pop_front();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn n_step_returns_discount_and_shorten_at_the_episode_end() {
        let mut n = NStep::new(3, 0.5);
        let mut out = Vec::new();
        for (k, r) in [1.0f32, 2.0, 4.0, 8.0].into_iter().enumerate() {
            n.push((10 + k as u64, k as u8, r), EpisodeStatus::Running, &mut out);
        }
        // Two complete 3-step returns: 1 + 0.5·2 + 0.25·4 and 2 + 0.5·4 + 0.25·8.
        assert_eq!(
            out.iter().map(|s| (s.frame, s.reward, s.horizon)).collect::<Vec<_>>(),
            [(10, 3.0, 3), (11, 6.0, 3)]
        );
        out.clear();
        // The episode ends at the goal: the rest are emitted, shorter, terminated.
        n.push((14, 4, 16.0), EpisodeStatus::Terminated, &mut out);
        let got: Vec<_> = out
            .iter()
            .map(|s| (s.frame, s.reward, s.horizon, s.terminated))
            .collect();
        assert_eq!(
            got,
            [
                (12, 4.0 + 4.0 + 4.0, 3, true),
                (13, 8.0 + 8.0, 2, true),
                (14, 16.0, 1, true)
            ]
        );
        assert!(n.pending.is_empty());
    }
}
