//! Adaptive exploration as the paper combines it: an exponentially
//! decaying `ε_t = ε_min + (ε_max − ε_min) · exp(−λ t)` (0.9 → 0.1) decides
//! *whether* to explore; when it does, the action is drawn from a Boltzmann
//! distribution over the Q-values at temperature `T`, which cools as
//! `T_{k+1} = γ_T · T_k` (floored at `t_min`). Ablation A3 replaces the
//! schedule by a fixed ε ([`Epsilon::Fixed`]) and explores uniformly
//! ([`Exploration::Uniform`]).

use rand::Rng;

/// The exploration rate.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Epsilon {
    /// `ε_t = end + (start − end) · exp(−decay · t)`.
    Exponential { start: f64, end: f64, decay: f64 },
    /// Ablation A3: a constant rate.
    Fixed(f64),
}

impl Default for Epsilon {
    /// 0.9 → 0.1 as in the paper, reaching ~0.1 + 0.8/e at 20 000 steps.
    fn default() -> Self {
        Epsilon::Exponential {
            start: 0.9,
            end: 0.1,
            decay: 5e-5,
        }
    }
}

impl Epsilon {
    pub fn at(&self, step: usize) -> f64 {
        match *self {
            Epsilon::Exponential { start, end, decay } => end + (start - end) * (-decay * step as f64).exp(),
            Epsilon::Fixed(e) => e,
        }
    }
}

/// The Boltzmann temperature, cooled once per episode.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Temperature {
    pub start: f64,
    pub gamma: f64,
    pub min: f64,
}

impl Default for Temperature {
    fn default() -> Self {
        Temperature {
            start: 1.0,
            gamma: 0.995,
            min: 0.05,
        }
    }
}

impl Temperature {
    /// `T` after `k` coolings.
    pub fn at(&self, k: usize) -> f64 {
        (self.start * self.gamma.powi(k as i32)).max(self.min)
    }
}

/// How an exploring step picks its action.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Exploration {
    /// The paper's: a Boltzmann draw at the cooling temperature.
    Boltzmann(Temperature),
    /// Ablation A3: uniformly among the allowed (finite-valued) actions.
    Uniform,
}

impl Default for Exploration {
    fn default() -> Self {
        Exploration::Boltzmann(Temperature::default())
    }
}

impl Exploration {
    /// The temperature after `episode` coolings (`None` when uniform).
    pub fn temperature(&self, episode: usize) -> Option<f64> {
        match self {
            Exploration::Boltzmann(t) => Some(t.at(episode)),
            Exploration::Uniform => None,
        }
    }

    /// An exploring action over `q` at `episode` (one uniform draw).
    pub fn draw(&self, q: &[f32], episode: usize, rng: &mut impl Rng) -> usize {
        match self {
            Exploration::Boltzmann(t) => boltzmann(q, t.at(episode), rng),
            Exploration::Uniform => weighted_draw(q.iter().map(|&v| (v > f32::NEG_INFINITY) as u8 as f64), rng),
        }
    }
}

/// Index of the largest value (first on ties).
pub fn argmax(q: &[f32]) -> usize {
    let mut best = 0;
    for (i, &v) in q.iter().enumerate() {
        if v > q[best] {
            best = i;
        }
    }
    best
}

/// A Boltzmann draw: `P(a) ∝ exp(q_a / T)` (shifted by the max for stability).
pub fn boltzmann(q: &[f32], temperature: f64, rng: &mut impl Rng) -> usize {
    let t = temperature.max(1e-9);
    let m = q.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64;
    weighted_draw(q.iter().map(|&v| ((v as f64 - m) / t).exp()), rng)
}

/// An index drawn with probability proportional to its weight (at most
/// 16 weights; one uniform draw).
fn weighted_draw(weights: impl Iterator<Item = f64>, rng: &mut impl Rng) -> usize {
    let mut w = [0.0f64; 16];
    let mut n = 0;
    for (slot, v) in w.iter_mut().zip(weights) {
        *slot = v;
        n += 1;
    }
    let total: f64 = w[..n].iter().sum();
    let mut x = rng.random::<f64>() * total;
    for (i, &wi) in w[..n].iter().enumerate() {
        if x < wi {
            return i;
        }
        x -= wi;
    }
    n - 1
}

/// The paper's selection: explore with probability `ε` (by `exploration`'s
/// draw at `episode`), else act greedily.
pub fn select_action(q: &[f32], epsilon: f64, exploration: &Exploration, episode: usize, rng: &mut impl Rng) -> usize {
    if rng.random::<f64>() < epsilon {
        exploration.draw(q, episode, rng)
    } else {
        argmax(q)
    }
}

/// `q` with the actions `mask` rules out set to −∞ (unchanged when the
/// mask rules out every action: then nothing is known to be free and the
/// network decides alone). Greedy and Boltzmann choices over the result
/// only pick allowed actions.
pub fn masked(q: &[f32], mask: &[bool]) -> Vec<f32> {
    if !mask.iter().any(|&m| m) {
        return q.to_vec();
    }
    q.iter()
        .zip(mask)
        .map(|(&v, &ok)| if ok { v } else { f32::NEG_INFINITY })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// Boltzmann exploration at a fixed temperature `t`.
    fn at(t: f64) -> Exploration {
        Exploration::Boltzmann(Temperature {
            start: t,
            gamma: 1.0,
            min: 0.0,
        })
    }

    #[test]
    fn schedules() {
        let e = Epsilon::default();
        assert!((e.at(0) - 0.9).abs() < 1e-12);
        assert!((e.at(20_000) - (0.1 + 0.8 / std::f64::consts::E)).abs() < 1e-12);
        assert!((e.at(10_000_000) - 0.1).abs() < 1e-9);
        assert_eq!(Epsilon::Fixed(0.2).at(123), 0.2);
        let t = Temperature::default();
        assert!((t.at(10) - 0.995f64.powi(10)).abs() < 1e-12);
        assert_eq!(t.at(100_000), 0.05);
    }

    #[test]
    fn boltzmann_frequencies_are_the_softmax() {
        let q = [1.0f32, 2.0, 0.0, 2.0];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut counts = [0usize; 4];
        let n = 100_000;
        for _ in 0..n {
            counts[boltzmann(&q, 0.5, &mut rng)] += 1;
        }
        let z: f64 = q.iter().map(|&v| (v as f64 / 0.5).exp()).sum();
        for (i, &c) in counts.iter().enumerate() {
            let p = (q[i] as f64 / 0.5).exp() / z;
            assert!((c as f64 / n as f64 - p).abs() < 0.01, "{i}");
        }
        // ε = 0: always greedy (first of the tied maxima).
        assert!((0..100).all(|_| select_action(&q, 0.0, &at(1.0), 0, &mut rng) == 1));
    }

    #[test]
    fn masked_actions_are_never_chosen() {
        let q = masked(&[1.0, 2.0, 0.0, 2.0], &[true, false, true, false]);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut counts = [0usize; 4];
        for _ in 0..10_000 {
            counts[select_action(&q, 1.0, &at(0.5), 0, &mut rng)] += 1;
        }
        assert_eq!((counts[1], counts[3]), (0, 0));
        // Softmax over the allowed pair: e^2 : e^0.
        let p0 = counts[0] as f64 / 10_000.0;
        assert!((p0 - 2f64.exp() / (2f64.exp() + 1.0)).abs() < 0.02, "{p0}");
        assert_eq!(select_action(&q, 0.0, &at(0.5), 0, &mut rng), 0);
        // Nothing allowed: the mask is ignored.
        assert_eq!(masked(&[1.0, 3.0], &[false, false]), vec![1.0, 3.0]);
    }

    #[test]
    fn uniform_exploration_draws_every_allowed_action_equally() {
        let q = masked(&[5.0, 2.0, 0.0, -3.0], &[true, true, false, true]);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let mut counts = [0usize; 4];
        let n = 30_000;
        for _ in 0..n {
            counts[select_action(&q, 1.0, &Exploration::Uniform, 0, &mut rng)] += 1;
        }
        assert_eq!(counts[2], 0);
        for a in [0, 1, 3] {
            assert!((counts[a] as f64 / n as f64 - 1.0 / 3.0).abs() < 0.01, "{counts:?}");
        }
        assert_eq!(Exploration::Uniform.temperature(7), None);
    }
}
