//! Adaptive exploration as the paper combines it: an exponentially
//! decaying `ε_t = ε_min + (ε_max − ε_min) · exp(−λ t)` (0.9 → 0.1) decides
//! *whether* to explore; when it does, the action is drawn from a Boltzmann
//! distribution over the Q-values at temperature `T`, which cools as
//! `T_{k+1} = γ_T · T_k` (floored at `t_min`). Ablation A3 replaces the
//! schedule by a fixed ε ([`Epsilon::Fixed`]).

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
    let mut weights = [0.0f64; 16];
    let n = q.len().min(16);
    let mut total = 0.0;
    for i in 0..n {
        weights[i] = ((q[i] as f64 - m) / t).exp();
        total += weights[i];
    }
    let mut x = rng.random::<f64>() * total;
    for (i, &w) in weights[..n].iter().enumerate() {
        if x < w {
            return i;
        }
        x -= w;
    }
    n - 1
}

/// The paper's selection: explore with probability `ε` by a Boltzmann draw,
/// else act greedily.
pub fn select_action(q: &[f32], epsilon: f64, temperature: f64, rng: &mut impl Rng) -> usize {
    if rng.random::<f64>() < epsilon {
        boltzmann(q, temperature, rng)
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
        assert!((0..100).all(|_| select_action(&q, 0.0, 1.0, &mut rng) == 1));
    }

    #[test]
    fn masked_actions_are_never_chosen() {
        let q = masked(&[1.0, 2.0, 0.0, 2.0], &[true, false, true, false]);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut counts = [0usize; 4];
        for _ in 0..10_000 {
            counts[select_action(&q, 1.0, 0.5, &mut rng)] += 1;
        }
        assert_eq!((counts[1], counts[3]), (0, 0));
        // Softmax over the allowed pair: e^2 : e^0.
        let p0 = counts[0] as f64 / 10_000.0;
        assert!((p0 - 2f64.exp() / (2f64.exp() + 1.0)).abs() < 0.02, "{p0}");
        assert_eq!(select_action(&q, 0.0, 0.5, &mut rng), 0);
        // Nothing allowed: the mask is ignored.
        assert_eq!(masked(&[1.0, 3.0], &[false, false]), vec![1.0, 3.0]);
    }
}
