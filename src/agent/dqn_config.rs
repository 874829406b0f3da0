//! Every hyperparameter of the GundamQ learner ([`super::dqn`]), with the
//! paper's value as default where the paper gives one.

use super::explore::{Epsilon, Exploration};
use super::lr_anneal::LrAnneal;
use super::network::{Architecture, NetworkConfig, Variant};
use super::replay::ReplayConfig;
use crate::env::ObservationConfig;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Every hyperparameter of the learner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DqnConfig {
    /// The network (GundamQ, an ablation or a baseline).
    pub variant: Variant,
    /// Its layer sizes; its input sizes are the observation's.
    pub architecture: Architecture,
    pub observation: ObservationConfig,
    /// Adam learning rate (paper: 1e-3).
    pub learning_rate: f64,
    /// Anneal the rate linearly to a final one over the end of training
    /// ([`LrAnneal`]); `None`, the paper's: constant.
    #[serde(default)]
    pub lr_anneal: Option<LrAnneal>,
    /// Discount γ (paper: 0.99).
    pub gamma: f64,
    /// Steps of the return before bootstrapping: 1, the paper's one-step
    /// targets. Longer returns are an option (a transition near an
    /// episode's end uses the steps left).
    pub n_step: usize,
    /// Sequences per learning step (paper: 64).
    pub batch_size: usize,
    /// Rewards are multiplied by this before learning (not in the paper):
    /// the goal's +200 would put targets far into Huber's linear range.
    pub reward_scale: f64,
    /// Huber loss threshold.
    pub huber_delta: f64,
    /// Global gradient-norm clip.
    pub max_grad_norm: f64,
    /// Steps of experience before the first learning step.
    pub learning_starts: usize,
    /// One learning step every this many environment steps.
    pub train_every: usize,
    /// Hard target-network update period, in learning steps.
    pub target_every: usize,
    /// Act only over the moves the newest frame shows free (invalid-action
    /// masking, [`free_moves`]), in exploration, in the greedy choice and
    /// in the Double-DQN target's argmax. Not in the paper: without it ε's
    /// random moves end most long training episodes against a wall.
    /// Recorded in the model card; the policy then acts masked in `eval`
    /// and `compare` too.
    pub action_mask: bool,
    /// Polyak averaging ([`super::polyak`]): after each learning step the
    /// averaged weights move this fraction of the way to the online ones,
    /// and snapshots (validation, the saved model) are the average. 0, the
    /// paper's: snapshots are the online weights. Acting in training and
    /// the targets always use the online network.
    #[serde(default)]
    pub polyak_tau: f64,
    /// Advantage learning (Bellemare, Ostrovski, Guez, Thomas & Munos,
    /// "Increasing the Action Gap: New Operators for Reinforcement
    /// Learning", AAAI 2016): the target is lowered by α times the target
    /// network's gap between the state's best free move and the move taken,
    /// `y − α (V̄(s_t) − Q̄(s_t, a_t))`. The optimal policy is unchanged
    /// and the gap between the best and the other moves grows by about
    /// 1 / (1 − α), so small weight changes flip fewer greedy choices. 0,
    /// the paper's Bellman target (Bellemare et al. use 0.9 on Atari).
    #[serde(default)]
    pub advantage_alpha: f64,
    pub replay: ReplayConfig,
    /// Whether a step explores.
    pub epsilon: Epsilon,
    /// How an exploring step picks its action.
    pub exploration: Exploration,
}

impl DqnConfig {
    /// The paper's settings for `variant`, scaled to `total_steps`: ε decays
    /// to ~0.1 by 60 % of training; A3 keeps ε fixed at 0.1 and explores
    /// uniformly.
    pub fn new(variant: Variant, total_steps: usize) -> Self {
        let (epsilon, exploration) = if variant == Variant::A3 {
            (Epsilon::Fixed(0.1), Exploration::Uniform)
        } else {
            let decay = 5.0 / (0.6 * total_steps.max(1) as f64);
            let epsilon = Epsilon::Exponential {
                start: 0.9,
                end: 0.1,
                decay,
            };
            (epsilon, Exploration::default())
        };
        DqnConfig {
            variant,
            architecture: Architecture::default(),
            observation: ObservationConfig::default(),
            learning_rate: 1e-3,
            lr_anneal: None,
            gamma: 0.99,
            n_step: 1,
            batch_size: 64,
            reward_scale: 0.1,
            huber_delta: 1.0,
            max_grad_norm: 10.0,
            learning_starts: 1_000.min(total_steps / 10).max(64),
            train_every: 4,
            target_every: 250,
            action_mask: true,
            polyak_tau: 0.0,
            advantage_alpha: 0.0,
            replay: ReplayConfig {
                capacity: 50_000,
                beta_steps: total_steps / 4,
                ..Default::default()
            },
            epsilon,
            exploration,
        }
    }

    /// The network this config trains: its layer sizes over the
    /// observation's frames.
    pub fn network(&self) -> NetworkConfig {
        NetworkConfig::new(self.variant, self.architecture, &self.observation)
    }

    /// Checks the values against their ranges; the error names the field.
    pub fn validate(&self) -> Result<()> {
        let bad = |f: &str, r: &str| Err(Error::invalid(f, r));
        self.network().validate()?;
        if self.n_step == 0 || self.n_step > 32 {
            return bad("n_step", "must be in 1..=32");
        }
        if self.batch_size == 0 || self.train_every == 0 || self.target_every == 0 {
            return bad("batch_size / train_every / target_every", "must be positive");
        }
        if !(0.0..=1.0).contains(&self.gamma) {
            return bad("gamma", "must be in [0, 1]");
        }
        if !(self.learning_rate.is_finite() && self.learning_rate > 0.0 && self.learning_rate < 1.0) {
            return bad("learning_rate", "must be in (0, 1)");
        }
        if let Some(a) = &self.lr_anneal {
            a.validate()?;
        }
        if !(0.0..=1.0).contains(&self.polyak_tau) {
            return bad("polyak_tau", "must be in [0, 1] (0: off)");
        }
        if !(0.0..1.0).contains(&self.advantage_alpha) {
            return bad("advantage_alpha", "must be in [0, 1) (0: off)");
        }
        if self.replay.capacity < self.batch_size {
            return bad("replay.capacity", "must hold at least one batch");
        }
        Ok(())
    }
}

#[cfg(test)]
impl DqnConfig {
    /// The full variant with a network small enough for a unit test's
    /// budget (an 8-cell window of 4 frames, a few channels).
    pub(crate) fn small_for_tests(total_steps: usize) -> Self {
        let mut cfg = DqnConfig::new(Variant::Full, total_steps);
        cfg.observation = ObservationConfig {
            window: 8,
            history: 4,
            coarse: 2,
            ..Default::default()
        };
        cfg.architecture = Architecture {
            conv1: 4,
            conv2: 8,
            embed: 16,
            hidden: 16,
            heads: 2,
            ..Default::default()
        };
        cfg
    }
}
