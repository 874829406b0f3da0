//! A radix heap (R. K. Ahuja, K. Mehlhorn, J. Orlin & R. E. Tarjan, "Faster
//! Algorithms for the Shortest Path Problem", JACM 1990): a monotone
//! priority queue over `u64` keys.
//!
//! Invariant: every pushed key is ≥ the last popped key (`last`), which
//! holds for Dijkstra and for A* with a consistent heuristic. Bucket 0 holds
//! keys equal to `last`; bucket `i ≥ 1` holds keys whose highest bit
//! differing from `last` is bit `i − 1`. A pop that finds bucket 0 empty
//! takes the lowest non-empty bucket, makes its minimum the new `last` and
//! redistributes it into lower buckets; each item moves down at most 64
//! times, so operations cost O(1) amortized plus the 64-bucket scan. Among
//! equal keys the most recently pushed pops first.

/// A monotone min-queue of `(key, value)` pairs.
#[derive(Clone, Debug)]
pub(crate) struct RadixHeap<T> {
    last: u64,
    len: usize,
    buckets: Vec<Vec<(u64, T)>>,
}

impl<T> Default for RadixHeap<T> {
    fn default() -> Self {
        RadixHeap {
            last: 0,
            len: 0,
            buckets: (0..65).map(|_| Vec::new()).collect(),
        }
    }
}

impl<T: Copy> RadixHeap<T> {
    #[inline]
    fn bucket(last: u64, key: u64) -> usize {
        (64 - (key ^ last).leading_zeros()) as usize
    }

    /// Empties the queue and resets `last` to 0, keeping the allocations.
    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.last = 0;
        self.len = 0;
    }

    /// Adds an item. `key` must be ≥ the last popped key.
    #[inline]
    pub fn push(&mut self, key: u64, value: T) {
        debug_assert!(key >= self.last, "radix heap keys must be monotone");
        self.buckets[Self::bucket(self.last, key)].push((key, value));
        self.len += 1;
    }

    /// Removes an item with the smallest key.
    #[inline]
    pub fn pop(&mut self) -> Option<(u64, T)> {
        if self.buckets[0].is_empty() {
            if self.len == 0 {
                return None;
            }
            let i = self.buckets.iter().position(|b| !b.is_empty()).expect("len > 0");
            let items = std::mem::take(&mut self.buckets[i]);
            self.last = items.iter().map(|&(k, _)| k).min().expect("non-empty");
            for &(k, v) in &items {
                self.buckets[Self::bucket(self.last, k)].push((k, v));
            }
            // Give the emptied bucket its allocation back for reuse.
            let mut items = items;
            items.clear();
            self.buckets[i] = items;
        }
        self.len -= 1;
        self.buckets[0].pop()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn pops_in_the_same_key_order_as_a_binary_heap() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut radix = RadixHeap::default();
        let mut reference = std::collections::BinaryHeap::new();
        let mut last = 0u64;
        for round in 0..20_000u32 {
            if rng.random_bool(0.55) {
                let bits = rng.random_range(0..40);
                let key = last + rng.random_range(0..1u64 << bits);
                radix.push(key, round);
                reference.push(std::cmp::Reverse(key));
            } else {
                let a = radix.pop().map(|(k, _)| k);
                let b = reference.pop().map(|r| r.0);
                assert_eq!(a, b);
                if let Some(k) = a {
                    last = k;
                }
            }
        }
        radix.clear();
        assert_eq!(radix.pop(), None);
    }
}
