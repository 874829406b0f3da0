//! Nearest-neighbour index for tree planners: a uniform bucket grid over
//! the plane. Exact for `nearest` (rings are searched until no closer point
//! can exist) and for `within` (all buckets overlapping the query disc).

/// Points in the plane, indexed by insertion order.
#[derive(Clone, Debug)]
pub(crate) struct NearestIndex {
    origin: [f64; 2],
    bucket: f64,
    cols: usize,
    rows: usize,
    buckets: Vec<Vec<u32>>,
    points: Vec<[f64; 2]>,
}

impl NearestIndex {
    /// An index over the box `[min, max]` with buckets of side `bucket`;
    /// points outside the box are clamped into the border buckets.
    pub fn new(min: [f64; 2], max: [f64; 2], bucket: f64) -> Self {
        let bucket = bucket.max(1e-9);
        let cols = (((max[0] - min[0]) / bucket).ceil() as usize).clamp(1, 4096);
        let rows = (((max[1] - min[1]) / bucket).ceil() as usize).clamp(1, 4096);
        NearestIndex {
            origin: min,
            bucket,
            cols,
            rows,
            buckets: vec![Vec::new(); cols * rows],
            points: Vec::new(),
        }
    }

    fn coords(&self, p: [f64; 2]) -> (usize, usize) {
        let cx = ((p[0] - self.origin[0]) / self.bucket).floor();
        let cy = ((p[1] - self.origin[1]) / self.bucket).floor();
        (
            (cx.max(0.0) as usize).min(self.cols - 1),
            (cy.max(0.0) as usize).min(self.rows - 1),
        )
    }

    pub fn insert(&mut self, p: [f64; 2]) -> usize {
        let (cx, cy) = self.coords(p);
        let id = self.points.len();
        self.points.push(p);
        self.buckets[cy * self.cols + cx].push(id as u32);
        id
    }

    /// The index of the point closest to `p` (Euclidean), smallest index on ties.
    pub fn nearest(&self, p: [f64; 2]) -> Option<usize> {
        if self.points.is_empty() {
            return None;
        }
        let (cx, cy) = self.coords(p);
        let mut best: Option<(f64, usize)> = None;
        let max_ring = self.cols.max(self.rows);
        for ring in 0..=max_ring {
            let (x0, x1) = (cx.saturating_sub(ring), (cx + ring).min(self.cols - 1));
            let (y0, y1) = (cy.saturating_sub(ring), (cy + ring).min(self.rows - 1));
            for by in y0..=y1 {
                for bx in x0..=x1 {
                    let on_ring = bx.abs_diff(cx) == ring || by.abs_diff(cy) == ring;
                    if !on_ring {
                        continue;
                    }
                    for &id in &self.buckets[by * self.cols + bx] {
                        let q = self.points[id as usize];
                        let d = (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2);
                        let better = match best {
                            None => true,
                            Some((bd, bi)) => d < bd || (d == bd && (id as usize) < bi),
                        };
                        if better {
                            best = Some((d, id as usize));
                        }
                    }
                }
            }
            // Every unvisited point lies at least `ring · bucket` away.
            if let Some((bd, _)) = best {
                let reach = ring as f64 * self.bucket;
                if bd.sqrt() <= reach {
                    break;
                }
            }
        }
        best.map(|(_, i)| i)
    }

    /// Indices of all points within `radius` of `p`, ascending.
    pub fn within(&self, p: [f64; 2], radius: f64, out: &mut Vec<usize>) {
        out.clear();
        let (x0, y0) = self.coords([p[0] - radius, p[1] - radius]);
        let (x1, y1) = self.coords([p[0] + radius, p[1] + radius]);
        let r2 = radius * radius;
        for by in y0..=y1 {
            for bx in x0..=x1 {
                for &id in &self.buckets[by * self.cols + bx] {
                    let q = self.points[id as usize];
                    if (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) <= r2 {
                        out.push(id as usize);
                    }
                }
            }
        }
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
