//! The paper's numbers, as printed: its tables and the figures its text
//! claims ("Results" section). Every claim the report checks reads them
//! from here.

use crate::episode::Method;
use crate::plan::Algorithm;

const GUNDAMQ: Method = Method::GundamQ;
const ASTAR: Method = Method::Planner(Algorithm::Astar);
const DIJKSTRA: Method = Method::Planner(Algorithm::Dijkstra);
const BFS: Method = Method::Planner(Algorithm::Bfs);
const RRT: Method = Method::Planner(Algorithm::Rrt);
const RRT_STAR: Method = Method::Planner(Algorithm::RrtStar);
const ADAPTIVE_ASTAR: Method = Method::Planner(Algorithm::AdaptiveAstar);

/// Table I: SR %, length, ratio, time ms, smoothness, std.
pub const TABLE1: [(Method, [f64; 6]); 6] = [
    (GUNDAMQ, [94.2, 21.6, 1.1, 0.2, 2.1, 3.2]),
    (ASTAR, [88.1, 20.8, 1.0, 1.2, 1.8, 4.1]),
    (DIJKSTRA, [85.7, 20.5, 1.0, 2.2, 1.6, 5.2]),
    (BFS, [83.4, 22.3, 1.1, 3.5, 2.4, 6.1]),
    (RRT, [76.8, 28.4, 1.4, 8.7, 5.2, 12.3]),
    (RRT_STAR, [79.3, 26.7, 1.4, 15.6, 4.8, 11.1]),
];

/// Table II: steps, time ms, SR %, by variant name.
pub const TABLE2: [(&str, [f64; 3]); 4] = [
    ("full", [18.4, 0.23, 94.2]),
    ("a1", [25.7, 0.41, 86.8]),
    ("a2", [28.9, 0.38, 81.5]),
    ("a3", [31.2, 0.35, 78.9]),
];

/// Table III: SR %, length, time s, ratio.
pub const TABLE3: [(Method, [f64; 4]); 4] = [
    (GUNDAMQ, [87.6, 24.6, 1.6, 1.15]),
    (ASTAR, [72.3, 31.4, 2.8, 1.08]),
    (RRT, [68.9, 35.2, 3.4, 1.42]),
    (ADAPTIVE_ASTAR, [75.8, 29.7, 2.1, 1.12]),
];

/// The obstacle density of Table III's dynamic environment.
pub const TABLE3_DENSITY: f64 = 0.15;

/// Table III's methods, in its row order (D* Lite is ours, beside the
/// paper's Adaptive A*), then the greedy baselines.
pub const TABLE3_METHODS: [Method; 7] = [
    Method::GundamQ,
    Method::Planner(Algorithm::Astar),
    Method::Planner(Algorithm::Rrt),
    Method::Planner(Algorithm::AdaptiveAstar),
    Method::Planner(Algorithm::DstarLite),
    Method::Greedy,
    Method::GreedyEscape,
];

/// Table IV's methods, in its column order ("Ours" is GundamQ).
pub const TABLE4_METHODS: [Method; 3] = [GUNDAMQ, ASTAR, RRT];

/// Table IV: density → SR % of [`TABLE4_METHODS`].
pub const TABLE4: [(f64, [f64; 3]); 4] = [
    (0.05, [94.2, 86.1, 82.3]),
    (0.15, [87.6, 72.3, 68.9]),
    (0.25, [78.4, 58.7, 52.1]),
    (0.35, [71.9, 41.2, 38.6]),
];

/// The text's static-map claims: GundamQ's path ratio, the RRT family's
/// range, its inference time and A*'s, and the speed-up it states.
pub const TEXT_RATIO: f64 = 1.08;
pub const TEXT_RRT_RATIOS: [f64; 2] = [1.35, 1.42];
pub const TEXT_DECISION_MS: f64 = 0.23;
pub const TEXT_ASTAR_MS: f64 = 1.24;
pub const TEXT_SPEEDUP: f64 = 5.4;

/// The paper's row of `key` in a table.
pub fn row<K: PartialEq, const N: usize>(table: &[(K, [f64; N])], key: K) -> Option<[f64; N]> {
    table.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
}
