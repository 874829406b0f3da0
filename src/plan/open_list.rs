//! The best-first searches' open list: a small sorted array that spills
//! into a [`RadixHeap`] once it holds more than [`SMALL`] entries.
//!
//! A corridor maze keeps only a handful of corridor heads open, and A* there
//! alternates between them at nearly every pop, so the radix heap would
//! redistribute a bucket of two or three items per pop; a sorted array of a
//! few entries pops its last entry and inserts with a short scan. Open maps keep thousands of entries open,
//! where the radix heap's O(1) amortized operations win. One query starts
//! small and spills at most once.
//!
//! Invariant: both forms pop in the same total order, the smallest key
//! first and, among equal keys, the most recently pushed first. The radix
//! heap keeps equal keys in push order within a bucket (an item enters the
//! bucket its key and the current minimum select, and redistribution keeps
//! the order), so pushing the small heap's entries into it oldest first
//! preserves the order across the spill.

use super::radix_heap::RadixHeap;

/// Entries the binary heap holds before the open list spills.
pub(crate) const SMALL: usize = 32;

/// A monotone min-queue of `(key, value)` pairs (keys pushed are ≥ the last
/// popped key, as for Dijkstra and A* with a consistent heuristic).
#[derive(Clone, Debug, Default)]
pub(crate) struct OpenList<T> {
    /// Sorted by key, largest first; equal keys oldest first. The last
    /// entry pops next.
    small: Vec<(u64, T)>,
    spilled: bool,
    radix: RadixHeap<T>,
}

impl<T: Copy> OpenList<T> {
    /// Empties the list, keeping the allocations.
    pub fn clear(&mut self) {
        self.small.clear();
        self.spilled = false;
        self.radix.clear();
    }

    /// Adds an item. `key` must be ≥ the last popped key.
    #[inline]
    pub fn push(&mut self, key: u64, value: T) {
        if self.spilled {
            self.radix.push(key, value);
            return;
        }
        if self.small.len() == SMALL {
            self.spill();
            self.radix.push(key, value);
            return;
        }
        // After every entry with a key ≥ `key`: before the smaller ones,
        // and after (so popped before) the older entries of equal key.
        let at = self.small.partition_point(|&(k, _)| k >= key);
        self.small.insert(at, (key, value));
    }

    /// Removes an item with the smallest key (the newest among equal keys).
    #[inline]
    pub fn pop(&mut self) -> Option<(u64, T)> {
        if self.spilled {
            self.radix.pop()
        } else {
            self.small.pop()
        }
    }

    /// Moves every entry into the radix heap, in array order: equal keys
    /// go in oldest first, so the radix heap still pops them newest first.
    fn spill(&mut self) {
        for &(key, value) in &self.small {
            self.radix.push(key, value);
        }
        self.small.clear();
        self.spilled = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The open list pops exactly what the radix heap alone pops, values
    /// included, across the spill and with many equal keys.
    #[test]
    fn pops_in_the_radix_heaps_order() {
        for seed in 0..20 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let (mut open, mut radix) = (OpenList::default(), RadixHeap::default());
            let mut last = 0u64;
            for round in 0..5_000u32 {
                // Mostly pushes early (so the list spills), balanced later.
                let push_share = if round < 2_000 { 0.7 } else { 0.5 };
                if rng.random_bool(push_share) {
                    let key = last + rng.random_range(0..4u64) * 7;
                    open.push(key, round);
                    radix.push(key, round);
                } else {
                    let (a, b) = (open.pop(), radix.pop());
                    assert_eq!(a, b, "seed {seed}, round {round}");
                    if let Some((k, _)) = a {
                        last = k;
                    }
                }
            }
            open.clear();
            assert_eq!(open.pop(), None);
        }
    }

    #[test]
    fn a_small_list_never_spills() {
        let mut open = OpenList::default();
        for i in 0..SMALL as u32 {
            open.push(5, i);
        }
        assert!(!open.spilled);
        let popped: Vec<u32> = std::iter::from_fn(|| open.pop().map(|(_, v)| v)).collect();
        assert_eq!(popped, (0..SMALL as u32).rev().collect::<Vec<_>>());
    }
}
