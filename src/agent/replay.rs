//! Prioritized experience replay (T. Schaul et al., "Prioritized Experience
//! Replay", ICLR 2016) with the paper's priority:
//!
//! `p_i = |δ_i| + α · S(h_t, h_{t+1})`
//!
//! where `δ_i` is the TD error and `S` the cosine similarity of the LSTM
//! hidden states before and after the step ([`cosine_similarity`]). Items
//! are whole sequences of T transitions (whatever `T` the trainer stores).
//! Sampling is proportional to `p_i^ω` (`ω` = `priority_exponent`, 0.6 as in
//! Schaul et al.) through a sum tree, stratified over the batch; the
//! importance-sampling weights `w_i = (N · P(i))^{−β} / max_j w_j` use a `β`
//! annealed linearly from `beta_start` to 1.

use super::replay_file::{Reader, Writer};
use crate::Result;
use rand::Rng;

/// A binary sum tree over `capacity` leaves: O(log n) update and prefix search.
#[derive(Clone, Debug)]
pub struct SumTree {
    /// Leaves in use (the tree has `leaves`, a power of two, ≥ capacity).
    capacity: usize,
    leaves: usize,
    /// Heap layout: node `i` has children `2i+1`, `2i+2`; leaf `k` is node
    /// `leaves − 1 + k`, so leaves are in order left to right.
    nodes: Vec<f64>,
}

impl SumTree {
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        let leaves = capacity.next_power_of_two();
        SumTree {
            capacity,
            leaves,
            nodes: vec![0.0; 2 * leaves - 1],
        }
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    pub fn total(&self) -> f64 {
        self.nodes[0]
    }

    pub fn get(&self, leaf: usize) -> f64 {
        self.nodes[leaf + self.leaves - 1]
    }

    /// Sets leaf `leaf` to `value` (≥ 0) and fixes the sums above it.
    pub fn set(&mut self, leaf: usize, value: f64) {
        debug_assert!(leaf < self.capacity);
        let mut i = leaf + self.leaves - 1;
        let delta = value - self.nodes[i];
        self.nodes[i] = value;
        while i > 0 {
            i = (i - 1) / 2;
            self.nodes[i] += delta;
        }
    }

    /// The leaf whose cumulative range holds `prefix` (in `[0, total)`).
    pub fn find(&self, mut prefix: f64) -> usize {
        let mut i = 0;
        while i < self.leaves - 1 {
            let left = 2 * i + 1;
            if prefix < self.nodes[left] || self.nodes[left + 1] <= 0.0 {
                i = left;
            } else {
                prefix -= self.nodes[left];
                i = left + 1;
            }
        }
        (i + 1 - self.leaves).min(self.capacity - 1)
    }
}

/// Cosine similarity of two vectors (0 when either is zero).
pub fn cosine_similarity(a: &[f32], b: &[f32]) -> f64 {
    let (mut dot, mut na, mut nb) = (0.0f64, 0.0f64, 0.0f64);
    for (&x, &y) in a.iter().zip(b) {
        dot += x as f64 * y as f64;
        na += x as f64 * x as f64;
        nb += y as f64 * y as f64;
    }
    if na == 0.0 || nb == 0.0 {
        0.0
    } else {
        dot / (na.sqrt() * nb.sqrt())
    }
}

/// Replay settings; Schaul et al.'s values as defaults.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReplayConfig {
    pub capacity: usize,
    /// `α` of the paper's priority: the weight of the hidden-state similarity.
    pub similarity_weight: f64,
    /// `ω`: how strongly priorities shape sampling (0 = uniform).
    pub priority_exponent: f64,
    /// `β` at step 0, annealed linearly to 1 over `beta_steps`.
    pub beta_start: f64,
    pub beta_steps: usize,
    /// Added to every priority so that no item starves.
    pub epsilon: f64,
}

impl Default for ReplayConfig {
    fn default() -> Self {
        ReplayConfig {
            capacity: 50_000,
            similarity_weight: 0.1,
            priority_exponent: 0.6,
            beta_start: 0.4,
            beta_steps: 100_000,
            epsilon: 1e-6,
        }
    }
}

/// A sampled batch: item indices and their importance-sampling weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    pub indices: Vec<usize>,
    pub weights: Vec<f64>,
}

/// A ring buffer of items with priorities.
#[derive(Clone, Debug)]
pub struct PrioritizedReplay<T> {
    pub config: ReplayConfig,
    items: Vec<T>,
    next: usize,
    tree: SumTree,
    max_priority: f64,
}

impl<T> PrioritizedReplay<T> {
    pub fn new(config: ReplayConfig) -> Self {
        PrioritizedReplay {
            config,
            items: Vec::with_capacity(config.capacity.min(1 << 16)),
            next: 0,
            tree: SumTree::new(config.capacity),
            max_priority: 1.0,
        }
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub fn get(&self, i: usize) -> &T {
        &self.items[i]
    }

    /// Stores an item with the largest priority seen so far (so new
    /// experience is replayed at least once), overwriting the oldest when full.
    pub fn push(&mut self, item: T) -> usize {
        let i = self.next;
        if self.items.len() < self.config.capacity {
            self.items.push(item);
        } else {
            self.items[i] = item;
        }
        self.tree.set(i, self.max_priority.powf(self.config.priority_exponent));
        self.next = (i + 1) % self.config.capacity;
        i
    }

    /// Appends the replay to a checkpoint's replay memory, each item by `item`.
    pub(crate) fn write(&self, w: &mut Writer, item: impl Fn(&mut Writer, &T)) {
        w.u64(self.config.capacity as u64);
        w.u64(self.items.len() as u64);
        w.u64(self.next as u64);
        w.f64(self.max_priority);
        for x in &self.items {
            item(w, x);
        }
        w.f64s(&self.tree.nodes);
    }

    /// Reads back what [`Self::write`] wrote into this (empty) replay of
    /// the same capacity, each item by `item`.
    pub(crate) fn read(&mut self, r: &mut Reader, item: impl Fn(&mut Reader) -> Result<T>) -> Result<()> {
        r.size("the replay capacity", self.config.capacity)?;
        let len = r.count("the replay's length", self.config.capacity)?;
        let next = r.count("the replay's next slot", self.config.capacity.saturating_sub(1))?;
        self.max_priority = r.f64()?;
        self.items.clear();
        self.items.reserve(len);
        for _ in 0..len {
            self.items.push(item(r)?);
        }
        self.next = next;
        r.f64s_into(&mut self.tree.nodes)
    }

    /// `β` after `step` learning steps.
    pub fn beta(&self, step: usize) -> f64 {
        let c = &self.config;
        let f = (step as f64 / c.beta_steps.max(1) as f64).min(1.0);
        c.beta_start + f * (1.0 - c.beta_start)
    }

    /// Samples `n` items, one from each of `n` equal slices of the
    /// priority mass, with their normalized importance weights.
    pub fn sample(&self, n: usize, step: usize, rng: &mut impl Rng) -> Batch {
        let total = self.tree.total();
        let len = self.items.len();
        let beta = self.beta(step);
        let mut indices = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        if len == 0 || total <= 0.0 {
            return Batch { indices, weights };
        }
        let slice = total / n as f64;
        for k in 0..n {
            let prefix = (k as f64 + rng.random::<f64>()) * slice;
            let i = self.tree.find(prefix.min(total * (1.0 - 1e-12))).min(len - 1);
            let p = self.tree.get(i) / total;
            indices.push(i);
            weights.push((len as f64 * p).powf(-beta));
        }
        let max = weights.iter().copied().fold(0.0, f64::max);
        weights.iter_mut().for_each(|w| *w /= max);
        Batch { indices, weights }
    }

    /// The paper's priority from a TD error and the hidden-state similarity.
    pub fn priority(&self, td_error: f64, similarity: f64) -> f64 {
        td_error.abs() + self.config.similarity_weight * similarity.max(0.0) + self.config.epsilon
    }

    /// Sets item `i`'s priority after a learning step.
    pub fn update(&mut self, i: usize, td_error: f64, similarity: f64) {
        let p = self.priority(td_error, similarity);
        self.max_priority = self.max_priority.max(p);
        self.tree.set(i, p.powf(self.config.priority_exponent));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn sum_tree_prefix_search_matches_a_linear_scan() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for cap in [1, 2, 7, 64, 100] {
            let mut t = SumTree::new(cap);
            let vals: Vec<f64> = (0..cap).map(|_| rng.random_range(0.0..3.0)).collect();
            for (i, &v) in vals.iter().enumerate() {
                t.set(i, v);
            }
            assert!((t.total() - vals.iter().sum::<f64>()).abs() < 1e-9);
            for _ in 0..200 {
                let x = rng.random_range(0.0..t.total());
                let mut acc = 0.0;
                let expected = vals.iter().position(|&v| {
                    acc += v;
                    x < acc
                });
                assert_eq!(Some(t.find(x)), expected, "cap {cap}");
            }
        }
    }

    #[test]
    fn sampling_frequencies_follow_priorities() {
        let cfg = ReplayConfig {
            capacity: 4,
            priority_exponent: 1.0,
            similarity_weight: 0.0,
            ..Default::default()
        };
        let mut r = PrioritizedReplay::new(cfg);
        for k in 0..4 {
            r.push(k);
        }
        for (i, td) in [1.0, 2.0, 3.0, 4.0].into_iter().enumerate() {
            r.update(i, td, 0.0);
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut counts = [0usize; 4];
        let n = 200_000;
        for _ in 0..n / 8 {
            for i in r.sample(8, 0, &mut rng).indices {
                counts[i] += 1;
            }
        }
        for (i, &c) in counts.iter().enumerate() {
            let expected = (i + 1) as f64 / 10.0;
            assert!((c as f64 / n as f64 - expected).abs() < 0.01, "{i}: {c}");
        }
        // Importance weights: (N·P)^-β, normalized by the largest in the batch.
        let b = r.sample(4, 0, &mut rng);
        let raw: Vec<f64> = b
            .indices
            .iter()
            .map(|&i| (4.0 * (i + 1) as f64 / 10.0).powf(-0.4))
            .collect();
        let max = raw.iter().copied().fold(0.0, f64::max);
        for (w, r) in b.weights.iter().zip(&raw) {
            assert!((w - r / max).abs() < 1e-6); // priorities carry ε = 1e-6
        }
        assert!((r.beta(50_000) - 0.7).abs() < 1e-12 && r.beta(10_000_000) == 1.0);
    }

    #[test]
    fn priority_formula_and_ring_overwrite() {
        let mut r = PrioritizedReplay::new(ReplayConfig {
            capacity: 3,
            similarity_weight: 0.5,
            ..Default::default()
        });
        assert!((r.priority(-2.0, 0.8) - (2.0 + 0.4 + 1e-6)).abs() < 1e-12);
        for k in 0..5 {
            r.push(k);
        }
        assert_eq!((r.len(), *r.get(0), *r.get(1), *r.get(2)), (3, 3, 4, 2));
        assert!((cosine_similarity(&[1.0, 0.0], &[1.0, 1.0]) - 0.5f64.sqrt()).abs() < 1e-6);
        assert_eq!(cosine_similarity(&[0.0, 0.0], &[1.0, 1.0]), 0.0);
    }
}
