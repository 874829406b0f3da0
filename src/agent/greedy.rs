//! The memoryless greedy baseline: at every decision, of the free moves
//! (GundamQ's action mask: what the newest frame shows), the one that ends
//! nearest the goal in straight-line distance; optionally lowered by the
//! same loop escape GundamQ's policy uses ([`LoopEscape`], at
//! [`GREEDY_REVISIT_PENALTY`] per earlier entry), in distance units (cells).
//!
//! Why it is here: an RL navigation result means little without the
//! one-line rule beside it; this is that rule, on the same observations,
//! the same mask, the same escape and the same cell moves.
//!
//! Invariants: deterministic (no ε); never picks a masked move while a
//! free one exists; with every move blocked it stays with the first
//! nearest move as the network's argmax would.

use super::escape::LoopEscape;
use super::explore::{argmax, masked};
use crate::env::observation::free_moves;
use crate::env::{Env, Observation, ACTIONS};
use crate::grid::{Cell, MOVES_8};

/// The loop escape's constant for the greedy baseline, tuned as a model's
/// is (`gundamq tune-escape --greedy`: the same candidates and tuning
/// maps, the most successes, the smaller on a tie; the scores per
/// candidate are in docs/design-log.md, "Why the defaults are what they are").
pub const GREEDY_REVISIT_PENALTY: f32 = 1.0;

/// The greedy rule for one episode.
#[derive(Clone, Debug)]
pub struct Greedy {
    pub goal: Cell,
    /// The loop escape, when the baseline uses it.
    pub escape: Option<LoopEscape>,
}

impl Greedy {
    /// For an episode of `env`, with the loop escape at this constant or without it.
    pub fn for_env(env: &impl Env, escape: Option<f32>) -> Self {
        Greedy {
            goal: env.goal_cell(),
            escape: escape.map(|c| LoopEscape::for_env(env, c)),
        }
    }

    /// Minus the straight-line distance (cells) from each move's target
    /// cell to the goal.
    pub fn scores(&self, here: Cell) -> [f32; ACTIONS] {
        let mut q = [0.0; ACTIONS];
        for (a, m) in MOVES_8.iter().enumerate() {
            let dx = here.x as f64 + m.dx as f64 - self.goal.x as f64;
            let dy = here.y as f64 + m.dy as f64 - self.goal.y as f64;
            q[a] = -(dx.hypot(dy) as f32);
        }
        q
    }

    /// The move from `here` seeing `obs`.
    pub fn act(&mut self, obs: &Observation, here: Cell) -> usize {
        self.act_scored(obs, here).0
    }

    /// [`act`](Self::act)'s move and the scores it ranked (before the mask
    /// and the escape).
    pub fn act_scored(&mut self, obs: &Observation, here: Cell) -> (usize, Vec<f32>) {
        let scores = self.scores(here);
        let mut q = masked(&scores, &free_moves(obs));
        if let Some(e) = &mut self.escape {
            e.lower(&mut q, here);
        }
        (argmax(&q), scores.to_vec())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scores_rank_moves_by_the_distance_they_leave() {
        let g = Greedy {
            goal: Cell::new(10, 4),
            escape: None,
        };
        let q = g.scores(Cell::new(4, 4));
        // East (action 0) ends 5 cells away; west (4) 7.
        assert_eq!(q[0], -5.0);
        assert_eq!(q[4], -7.0);
        assert_eq!(argmax(&q), 0);
        // From below-left the diagonal NE is best.
        let q = g.scores(Cell::new(6, 0));
        assert_eq!(argmax(&q), 1);
    }
}
