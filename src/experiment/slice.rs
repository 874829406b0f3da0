//! One slice of a run's episode list: `--shard K/N` takes the episodes
//! whose index is `K` modulo `N` ([`super::shard`] writes and merges them).

use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// The most shards one run may be cut into (Slurm's largest job array is
/// of this order); it bounds what a merge allocates.
pub const MAX_SHARDS: usize = 1_000_000;

/// Slice `index` of `count`: the episodes whose index is `index` mod `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Whether episode `i` of the canonical list is this shard's.
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = Error;
    /// `K/N` with `K` in `0..N`.
    fn from_str(s: &str) -> Result<Shard> {
        let bad = |why: &str| Error::invalid("shard", format!("`{s}`: {why}"));
        let (k, n) = s.split_once('/').ok_or_else(|| bad("expected K/N, e.g. 0/4"))?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad("K must be a whole number"))?,
            n.trim().parse().map_err(|_| bad("N must be a whole number"))?,
        );
        Shard { index, count }.check().map_err(|why| bad(&why))
    }
}

impl Shard {
    /// `index` in `0..count` and `count` in `1..=MAX_SHARDS`.
    pub(crate) fn check(self) -> std::result::Result<Shard, String> {
        if self.count == 0 || self.count > MAX_SHARDS {
            return Err(format!("N must be in 1..={MAX_SHARDS}, got {}", self.count));
        }
        if self.index >= self.count {
            return Err(format!("K must be in 0..N, got {} of {}", self.index, self.count));
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::Shard;

    #[test]
    fn shards_parse_and_partition() {
        let s: Shard = "2/3".parse().unwrap();
        assert_eq!(s, Shard { index: 2, count: 3 });
        assert_eq!((0..9).filter(|&i| s.owns(i)).collect::<Vec<_>>(), [2, 5, 8]);
        for bad in ["3/3", "1/0", "a/2", "2", "-1/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
