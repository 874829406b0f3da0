//! Independent references shared by the integration tests: an explicit-graph
//! brute-force shortest path, a move-validity check written from the rules,
//! and a segment-vs-square touch test. None of them calls gundamq's search
//! code, so they can disagree with it.
#![allow(dead_code)]

use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

pub mod timelines;
pub mod worlds;

/// Every allowed move of the grid as an explicit edge list, written from the
/// rule (inside, target free, diagonal needs both side cells free).
pub fn explicit_edges(grid: &OccupancyGrid, conn: Connectivity) -> Vec<(usize, usize, f64)> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let free = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && !grid.blocked_flags()[(y * w + x) as usize];
    let mut edges = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if !free(x, y) {
                continue;
            }
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let diagonal = dx != 0 && dy != 0;
                    if (dx == 0 && dy == 0) || (diagonal && conn == Connectivity::Four) {
                        continue;
                    }
                    if !free(x + dx, y + dy) || (diagonal && !(free(x + dx, y) && free(x, y + dy))) {
                        continue;
                    }
                    let cost = if diagonal { 2f64.sqrt() } else { 1.0 };
                    edges.push(((y * w + x) as usize, ((y + dy) * w + x + dx) as usize, cost));
                }
            }
        }
    }
    edges
}

/// Bellman–Ford over the explicit edge list: the shortest distance from
/// `start` to every cell (infinite where unreachable). Slow, obviously right.
pub fn brute_force_distances(grid: &OccupancyGrid, start: Cell, conn: Connectivity) -> Vec<f64> {
    let edges = explicit_edges(grid, conn);
    let mut dist = vec![f64::INFINITY; grid.len()];
    dist[start.y * grid.width() + start.x] = 0.0;
    loop {
        let mut changed = false;
        for &(a, b, c) in &edges {
            if dist[a] + c < dist[b] - 1e-12 {
                dist[b] = dist[a] + c;
                changed = true;
            }
        }
        if !changed {
            return dist;
        }
    }
}

/// Panics unless `cells` is a chain of allowed moves from start to goal
/// whose move costs sum to `cost`.
pub fn assert_valid_path(grid: &OccupancyGrid, cells: &[Cell], start: Cell, goal: Cell, conn: Connectivity, cost: f64) {
    assert_eq!(cells.first(), Some(&start));
    assert_eq!(cells.last(), Some(&goal));
    let edges = explicit_edges(grid, conn);
    let w = grid.width();
    let mut sum = 0.0;
    for pair in cells.windows(2) {
        let (a, b) = (pair[0].y * w + pair[0].x, pair[1].y * w + pair[1].x);
        let edge = edges.iter().find(|e| e.0 == a && e.1 == b);
        let Some(&(_, _, c)) = edge else {
            panic!("illegal move {} -> {}", pair[0], pair[1]);
        };
        sum += c;
    }
    assert!((sum - cost).abs() < 1e-9, "reported cost {cost}, moves sum to {sum}");
}

/// A seeded random grid with random free start and goal.
pub fn random_problem(seed: u64) -> (OccupancyGrid, Cell, Cell) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let w = rng.random_range(2..=24);
    let h = rng.random_range(2..=24);
    let density = rng.random_range(0.0..0.45);
    let blocked: Vec<bool> = (0..w * h).map(|_| rng.random_bool(density)).collect();
    let mut grid = OccupancyGrid::from_blocked(w, h, 1.0, blocked).unwrap();
    let start = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
    let goal = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
    grid.set_blocked(start, false);
    grid.set_blocked(goal, false);
    (grid, start, goal)
}

/// True when the segment between the centres of `a` and `b` (cell units,
/// centre of cell (x, y) at (x, y)) meets the closed unit square of `cell`:
/// a Liang–Barsky clip, independent of the supercover walk.
pub fn segment_touches(a: Cell, b: Cell, cell: Cell) -> bool {
    let (x0, y0) = (a.x as f64, a.y as f64);
    let (dx, dy) = (b.x as f64 - x0, b.y as f64 - y0);
    let (lo_x, hi_x) = (cell.x as f64 - 0.5, cell.x as f64 + 0.5);
    let (lo_y, hi_y) = (cell.y as f64 - 0.5, cell.y as f64 + 0.5);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, x0 - lo_x), (dx, hi_x - x0), (-dy, y0 - lo_y), (dy, hi_y - y0)] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    t0 <= t1
}

/// The shared MovingAI data folder, or `None` (with a visible message) when
/// it is absent, as in a user's clone.
pub fn movingai_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data/movingai");
    if dir.is_dir() {
        Some(dir)
    } else {
        // Written to the stderr handle, not through eprintln!, so the test
        // harness does not capture it: the skip stays visible.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED: {} not found (the shared MovingAI data sits beside the clone in CI only)",
            dir.display()
        );
        None
    }
}

/// Least-squares circle through points (Kåsa fit): centre and radius.
#[allow(clippy::needless_range_loop)] // Gauss–Jordan reads best with indices.
pub fn fit_circle(p: &[[f64; 2]]) -> ([f64; 2], f64) {
    // Solve [Σxx Σxy Σx; Σxy Σyy Σy; Σx Σy n] [a b c]ᵀ = [−Σx(x²+y²); −Σy(x²+y²); −Σ(x²+y²)].
    let mut m = [[0.0f64; 4]; 3];
    for q in p {
        let (x, y, z) = (q[0], q[1], q[0] * q[0] + q[1] * q[1]);
        let row = [x, y, 1.0];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += row[i] * row[j];
            }
            m[i][3] -= row[i] * z;
        }
    }
    for i in 0..3 {
        let pivot = m[i][i];
        for j in i..4 {
            m[i][j] /= pivot;
        }
        for k in 0..3 {
            if k != i {
                let f = m[k][i];
                for j in i..4 {
                    m[k][j] -= f * m[i][j];
                }
            }
        }
    }
    let (a, b, c) = (m[0][3], m[1][3], m[2][3]);
    let centre = [-a / 2.0, -b / 2.0];
    (centre, (centre[0].powi(2) + centre[1].powi(2) - c).sqrt())
}
