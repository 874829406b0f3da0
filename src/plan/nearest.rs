//! Nearest-neighbour index for tree planners: an R-tree (the `rstar`
//! crate, maintained incrementally as the tree grows) over the plane, with
//! points numbered in insertion order. `nearest` and `within` are exact.

use rstar::primitives::GeomWithData;
use rstar::RTree;

/// Points in the plane, indexed by insertion order.
#[derive(Clone, Debug, Default)]
pub(crate) struct NearestIndex {
    tree: RTree<GeomWithData<[f64; 2], u32>>,
    len: usize,
}

impl NearestIndex {
    /// An empty index. (The bounds and bucket size are hints kept for the
    /// callers' convenience; an R-tree needs neither.)
    pub fn new(_min: [f64; 2], _max: [f64; 2], _bucket: f64) -> Self {
        NearestIndex::default()
    }

    /// Adds a point; returns its index.
    pub fn insert(&mut self, p: [f64; 2]) -> usize {
        let id = self.len;
        self.tree.insert(GeomWithData::new(p, id as u32));
        self.len += 1;
        id
    }

    /// The index of a point nearest to `p` (ties: whichever the tree finds
    /// first, deterministic for a given insertion order).
    pub fn nearest(&self, p: [f64; 2]) -> Option<usize> {
        self.tree.nearest_neighbor(&p).map(|g| g.data as usize)
    }

    /// Indices of all points within `radius` of `p`, ascending.
    pub fn within(&self, p: [f64; 2], radius: f64, out: &mut Vec<usize>) {
        out.clear();
        out.extend(
            self.tree
                .locate_within_distance(p, radius * radius)
                .map(|g| g.data as usize),
        );
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn nearest_and_within_match_brute_force() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut index = NearestIndex::new([0.0, 0.0], [30.0, 20.0], 3.0);
        let mut points = Vec::new();
        for _ in 0..500 {
            let p = [rng.random_range(0.0..30.0), rng.random_range(0.0..20.0)];
            index.insert(p);
            points.push(p);
            let q = [rng.random_range(-5.0..35.0), rng.random_range(-5.0..25.0)];
            let d = |a: [f64; 2]| (a[0] - q[0]).hypot(a[1] - q[1]);
            let best = points.iter().map(|&p| d(p)).fold(f64::INFINITY, f64::min);
            assert_eq!(d(points[index.nearest(q).unwrap()]), best);
            let r = rng.random_range(0.0..6.0);
            let mut got = Vec::new();
            index.within(q, r, &mut got);
            got.sort();
            let expected: Vec<usize> = (0..points.len()).filter(|&i| d(points[i]) <= r).collect();
            assert_eq!(got, expected);
        }
    }
}
