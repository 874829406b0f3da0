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
//! times, so operations cost O(1) amortized. A bit mask of the non-empty
//! buckets finds the lowest one in one instruction instead of a scan of 65
//! vectors (a maze's open list is a handful of corridor heads, so nearly
//! every pop redistributes). Among equal keys the most recently pushed pops
//! first.

/// A monotone min-queue of `(key, value)` pairs.
#[derive(Clone, Debug)]
pub(crate) struct RadixHeap<T> {
    last: u64,
    len: usize,
    /// Bit `i − 1` is set iff bucket `i ≥ 1` is non-empty (bucket 0 is
    /// checked directly).
    occupied: u64,
    buckets: [Vec<(u64, T)>; 65],
}

impl<T> Default for RadixHeap<T> {
    fn default() -> Self {
        RadixHeap {
            last: 0,
            len: 0,
            occupied: 0,
            buckets: std::array::from_fn(|_| Vec::new()),
        }
    }
}

impl<T: Copy> RadixHeap<T> {
    #[inline]
    fn bucket(last: u64, key: u64) -> usize {
        (64 - (key ^ last).leading_zeros()) as usize
    }

    /// The bit of bucket `i ≥ 1` in `occupied`.
    #[inline]
    fn bit(i: usize) -> u64 {
        1 << (i - 1)
    }

    /// Files an item into the bucket its key selects against `last`.
    #[inline]
    fn put(&mut self, key: u64, value: T) {
        let i = Self::bucket(self.last, key);
        self.buckets[i].push((key, value));
        if i > 0 {
            self.occupied |= Self::bit(i);
        }
    }

    /// Empties the queue and resets `last` to 0, keeping the allocations.
    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.last = 0;
        self.len = 0;
        self.occupied = 0;
    }

    /// Adds an item. `key` must be ≥ the last popped key.
    #[inline]
    pub fn push(&mut self, key: u64, value: T) {
        debug_assert!(key >= self.last, "radix heap keys must be monotone");
        self.put(key, value);
        self.len += 1;
    }

    /// Removes an item with the smallest key.
    #[inline]
    pub fn pop(&mut self) -> Option<(u64, T)> {
        if let Some(item) = self.buckets[0].pop() {
            self.len -= 1;
            return Some(item);
        }
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        // Bucket 0 is empty and the heap is not, so some bit is set.
        let i = self.occupied.trailing_zeros() as usize + 1;
        let mut items = std::mem::take(&mut self.buckets[i]);
        self.occupied &= !Self::bit(i);
        // A lone item is the minimum: no need to pass it through bucket 0.
        if items.len() == 1 {
            let item = items[0];
            self.last = item.0;
            items.clear();
            self.buckets[i] = items;
            return Some(item);
        }
        self.last = items.iter().map(|&(k, _)| k).min().expect("non-empty");
        for &(k, v) in &items {
            self.put(k, v);
        }
        // Give the emptied bucket its allocation back for reuse.
        items.clear();
        self.buckets[i] = items;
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

    #[test]
    fn keys_whose_top_bit_differs_use_the_last_bucket() {
        let mut radix = RadixHeap::default();
        for (i, key) in [u64::MAX, 1 << 63, 3, 0, u64::MAX - 1, 1 << 40].into_iter().enumerate() {
            radix.push(key, i);
        }
        let popped: Vec<u64> = std::iter::from_fn(|| radix.pop().map(|(k, _)| k)).collect();
        assert_eq!(popped, [0, 3, 1 << 40, 1 << 63, u64::MAX - 1, u64::MAX]);
        radix.push(u64::MAX, 9);
        assert_eq!(radix.pop(), Some((u64::MAX, 9)));
        assert_eq!(radix.pop(), None);
    }
}
