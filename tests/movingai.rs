//! The MovingAI benchmark's published optimal lengths, matched to 1e-4 by
//! every optimal planner. Needs `../shared/data/movingai/` (CI has it beside
//! the clone); skips with a visible message without it.

mod common;

use gundamq::experiment::{run_scen, ScenConfig, ScenSummary};
use gundamq::plan::Algorithm;

const SCENARIOS: [(&str, usize); 3] = [
    ("arena.map.scen", 130),
    ("random-32-32-10-random-1.scen", 461),
    ("random512-10-0.map.scen", 1780),
];

fn check(algo: Algorithm) {
    let Some(dir) = common::movingai_dir() else { return };
    for (file, count) in SCENARIOS {
        let config = ScenConfig {
            algorithm: algo,
            ..Default::default()
        };
        let results = run_scen(&dir.join(file), &config, |_, _| {}).unwrap();
        let summary = ScenSummary::of(&results);
        assert_eq!((summary.problems, summary.solved), (count, count), "{algo} on {file}");
        for r in &results {
            let cost = r.cost.unwrap();
            assert!(
                (cost - r.optimal).abs() < 1e-4,
                "{algo} {file} line {}: {cost} vs {}",
                r.line,
                r.optimal
            );
        }
    }
}

#[test]
fn astar_matches_published_optima() {
    check(Algorithm::Astar);
}

#[test]
fn dijkstra_matches_published_optima() {
    check(Algorithm::Dijkstra);
}

#[test]
fn adaptive_astar_matches_published_optima() {
    check(Algorithm::AdaptiveAstar);
}

#[test]
fn dstar_lite_matches_published_optima() {
    check(Algorithm::DstarLite);
}

#[test]
fn jps_matches_published_optima() {
    check(Algorithm::Jps);
}
