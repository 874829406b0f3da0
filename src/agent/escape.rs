//! The loop escape: a count-based penalty on the Q-values of the moves
//! into cells the robot has already entered this episode, applied at
//! decision time only (no training, no map, no planning).
//!
//! Count-based exploration bonuses are old (Thrun, "Efficient exploration
//! in reinforcement learning", 1992; Bellemare et al., "Unifying
//! count-based exploration and intrinsic motivation", NeurIPS 2016); here
//! the count is not a training bonus but subtracted from the trained
//! values when acting. The counts come from the robot's own trail
//! ([`Trail`]): its odometry, the memory the paper gives its LSTMs over 10
//! frames, kept for the whole episode.
//!
//! Why: the greedy policy's failures on held-out maps are time-outs — two
//! cells stepped between in front of a concave obstacle, or a pocket swept
//! cell by cell. The cell term makes a worn pair of cells lose to a fresh
//! neighbour after a few passes. The neighbourhood term (the Gaussian-
//! weighted mean entries around the target cell, σ = 1.5 m) makes a whole
//! swept region cost more than the open space beyond it, and, unlike the
//! fixed 1 m blocks it replaced, it slopes smoothly away from the swept
//! region, so the robot leaves a pocket by its least-worn side.
//!
//! Invariants: every penalty is ≥ 0; all are 0 when `per_visit` is 0 or
//! the trail is empty; a move's penalty depends only on the trail around
//! the cell it leads to.

use crate::env::{Env, Trail, ACTIONS};
use crate::grid::{Cell, MOVES_8};

/// Q-value subtracted per earlier entry into the target cell, for a model
/// whose card has no tuned constant of its own
/// ([`ModelCard::loop_escape`](super::model::ModelCard::loop_escape),
/// written by `gundamq tune-escape`), and for the greedy baseline (whose
/// values are cells of distance). Chosen on tuning maps that no report
/// uses, before any test seed was scored (`docs/model-log.md` has the
/// tuning sets and their numbers).
pub const REVISIT_PENALTY: f32 = 1.0;

/// Weight of the neighbourhood's mean entries against the cell's own
/// (chosen with [`NEIGHBOURHOOD_SIGMA`] on the same tuning maps).
pub const NEIGHBOURHOOD_WEIGHT: f32 = 8.0;

/// σ of the neighbourhood's Gaussian, m.
pub const NEIGHBOURHOOD_SIGMA: f64 = 1.5;

/// The normalised 1-D Gaussian of the neighbourhood term, in cells of the
/// grid's resolution (the 2-D kernel is its outer product, so the sum
/// over the neighbourhood is two 1-D passes).
#[derive(Clone, Debug, PartialEq)]
pub struct Neighbourhood {
    /// `weights[k]` for the offset `k − radius`, summing to 1.
    pub weights: Vec<f32>,
    pub radius: i64,
    /// The term's weight against the cell's own entries.
    pub weight: f32,
}

impl Neighbourhood {
    /// The kernel of σ = `sigma` m on cells of `resolution` m, cut at 3σ.
    pub fn new(sigma: f64, resolution: f64, weight: f32) -> Self {
        let s = (sigma / resolution).max(1e-6);
        let radius = (3.0 * s).ceil() as i64;
        let raw: Vec<f64> = (-radius..=radius)
            .map(|k| (-((k * k) as f64) / (2.0 * s * s)).exp())
            .collect();
        let total: f64 = raw.iter().sum();
        Neighbourhood {
            weights: raw.iter().map(|w| (w / total) as f32).collect(),
            radius,
            weight,
        }
    }

    /// The defaults ([`NEIGHBOURHOOD_SIGMA`], [`NEIGHBOURHOOD_WEIGHT`]) on
    /// cells of `resolution` m.
    pub fn for_resolution(resolution: f64) -> Self {
        Neighbourhood::new(NEIGHBOURHOOD_SIGMA, resolution, NEIGHBOURHOOD_WEIGHT)
    }
}

/// One episode's loop escape: the robot's trail, the goal, the settings.
#[derive(Clone, Debug)]
pub struct LoopEscape {
    pub trail: Trail,
    pub goal: Cell,
    /// [`revisit_penalties`]'s `per_visit` (0 = off).
    pub per_visit: f32,
    pub near: Neighbourhood,
}

impl LoopEscape {
    /// A fresh escape over a `width × height` grid of `resolution` m cells
    /// with the default neighbourhood.
    pub fn new(width: usize, height: usize, resolution: f64, goal: Cell, per_visit: f32) -> Self {
        LoopEscape {
            trail: Trail::new(width, height),
            goal,
            per_visit,
            near: Neighbourhood::for_resolution(resolution),
        }
    }

    /// A fresh escape for an episode of `env`: its decision grid, cell
    /// size and the goal's cell.
    pub fn for_env(env: &impl Env, per_visit: f32) -> Self {
        let (w, h) = env.grid_size();
        LoopEscape::new(w, h, env.cell_size(), env.goal_cell(), per_visit)
    }

    /// Records that the robot decides in `here` and returns the eight
    /// moves' penalties.
    pub fn penalties(&mut self, here: Cell) -> [f32; ACTIONS] {
        self.trail.visit(here);
        revisit_penalties(&self.trail, here, self.goal, self.per_visit, &self.near)
    }

    /// Records that the robot decides in `here` and lowers each move's
    /// Q-value in `q` by its penalty (nothing changes when off).
    pub fn lower(&mut self, q: &mut [f32], here: Cell) {
        self.trail.visit(here);
        if self.per_visit == 0.0 {
            return;
        }
        let p = revisit_penalties(&self.trail, here, self.goal, self.per_visit, &self.near);
        for (v, p) in q.iter_mut().zip(p) {
            *v -= p;
        }
    }
}

/// The loop escape's penalty per action: `per_visit` × (the earlier
/// entries into the cell each of the eight moves from `here` leads to +
/// `near.weight` × the Gaussian-weighted mean entries around that cell),
/// except the move into `goal`, which costs nothing: the escape is there to
/// leave loops, not to turn the robot away from the goal it has found, in a
/// neighbourhood it has worn looking for it. Cells off the grid count as
/// never entered.
///
/// ```
/// use gundamq::agent::escape::{revisit_penalties, Neighbourhood};
/// use gundamq::env::Trail;
/// use gundamq::grid::Cell;
///
/// let mut trail = Trail::new(40, 40);
/// for x in 10..20 {
///     trail.visit(Cell::new(x, 20)); // a corridor swept eastwards
/// }
/// let near = Neighbourhood::for_resolution(0.25);
/// let goal = Cell::new(39, 39);
/// let p = revisit_penalties(&trail, Cell::new(19, 20), goal, 1.0, &near);
/// // Back west (action 4) into the swept cells costs more than on east (0).
/// assert!(p[4] > p[0] + 1.0);
/// ```
pub fn revisit_penalties(
    trail: &Trail,
    here: Cell,
    goal: Cell,
    per_visit: f32,
    near: &Neighbourhood,
) -> [f32; ACTIONS] {
    let mut out = [0.0; ACTIONS];
    if per_visit == 0.0 {
        return out;
    }
    // Horizontal pass: for each row the targets' kernels touch (offsets
    // −1..=1 around `here`, ± radius) and each target column offset, the
    // row's weighted sum. Then each target sums its column of those.
    let r = near.radius;
    let (hx, hy) = (here.x as i64, here.y as i64);
    let rows = (2 * r + 3) as usize;
    let mut across = vec![[0.0f32; 3]; rows];
    for (row, sums) in across.iter_mut().enumerate() {
        let y = hy - r - 1 + row as i64;
        for (col, s) in sums.iter_mut().enumerate() {
            let x0 = hx + col as i64 - 1 - r;
            *s = near
                .weights
                .iter()
                .enumerate()
                .map(|(k, w)| w * trail.visits(x0 + k as i64, y) as f32)
                .sum();
        }
    }
    for (o, m) in out.iter_mut().zip(MOVES_8.iter()) {
        let (dx, dy) = (m.dx as i64, m.dy as i64);
        let col = (dx + 1) as usize;
        let mean: f32 = near
            .weights
            .iter()
            .enumerate()
            .map(|(k, w)| w * across[(dy + 1) as usize + k][col])
            .sum();
        let (x, y) = (hx + dx, hy + dy);
        let into_goal = (x, y) == (goal.x as i64, goal.y as i64);
        *o = if into_goal {
            0.0
        } else {
            per_visit * (trail.visits(x, y) as f32 + near.weight * mean)
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against a brute-force 2-D sum over a list of entries: the cell's
    /// own entries plus the weighted mean of exp(−d²/2σ²) over every entry
    /// within the 3σ square.
    #[test]
    fn revisit_penalties_match_a_brute_force_gaussian_count() {
        let mut trail = Trail::new(30, 30);
        let path: [(i64, i64); 10] = [
            (5, 5),
            (6, 5),
            (5, 5),
            (6, 5),
            (6, 6),
            (7, 7),
            (6, 6),
            (2, 3),
            (12, 6),
            (0, 0),
        ];
        for &(x, y) in &path {
            trail.visit(Cell::new(x as usize, y as usize));
        }
        let (sigma, res, weight) = (0.5, 0.25, 3.0);
        let near = Neighbourhood::new(sigma, res, weight);
        let far = Cell::new(29, 29);
        assert_eq!(near.radius, 6);
        let s = sigma / res;
        let g = |d: i64| (-((d * d) as f64) / (2.0 * s * s)).exp();
        let norm: f64 = (-6..=6i64).flat_map(|i| (-6..=6i64).map(move |j| g(i) * g(j))).sum();
        for here in [Cell::new(6, 6), Cell::new(1, 1), Cell::new(10, 6)] {
            let p = revisit_penalties(&trail, here, far, 0.5, &near);
            for (a, m) in MOVES_8.iter().enumerate() {
                let (x, y) = (here.x as i64 + m.dx as i64, here.y as i64 + m.dy as i64);
                let own = path.iter().filter(|&&c| c == (x, y)).count() as f64;
                let near_sum: f64 = path
                    .iter()
                    .filter(|&&(i, j)| (i - x).abs() <= 6 && (j - y).abs() <= 6)
                    .map(|&(i, j)| g(i - x) * g(j - y))
                    .sum();
                let want = 0.5 * (own + weight as f64 * near_sum / norm);
                assert!(
                    (p[a] as f64 - want).abs() < 1e-5,
                    "{here:?} action {a}: {} vs {want}",
                    p[a]
                );
            }
        }
        // (12, 6) lies 7 cells east of (5, 6): outside the 3σ cut of (5, 6).
        assert_eq!(
            revisit_penalties(&trail, Cell::new(6, 6), far, 0.0, &near),
            [0.0; ACTIONS]
        );
    }

    #[test]
    fn an_empty_trail_costs_nothing_and_worn_cells_cost_more() {
        let near = Neighbourhood::for_resolution(0.25);
        let far = Cell::new(19, 19);
        let mut trail = Trail::new(20, 20);
        assert_eq!(
            revisit_penalties(&trail, Cell::new(10, 10), far, 1.0, &near),
            [0.0; ACTIONS]
        );
        // A swept region west of (10, 10): the moves west cost more than east.
        for y in 5..15 {
            for x in 0..10 {
                trail.visit(Cell::new(x, y));
            }
        }
        trail.visit(Cell::new(10, 10));
        let p = revisit_penalties(&trail, Cell::new(10, 10), far, 1.0, &near);
        let (east, west) = (p[0], p[4]);
        assert!(MOVES_8[0].dx == 1 && MOVES_8[4].dx == -1, "MOVES_8 order changed");
        assert!(west > east && east > 0.0, "west {west}, east {east}");
        assert!(p.iter().all(|&v| v >= 0.0));
        // With the goal in the swept region's edge cell (9, 10), the move
        // west into it costs nothing; the others are unchanged.
        let q = revisit_penalties(&trail, Cell::new(10, 10), Cell::new(9, 10), 1.0, &near);
        assert_eq!(q[4], 0.0);
        assert_eq!((q[0], q[3], q[5]), (p[0], p[3], p[5]));
    }
}
