//! Table I: the four static maps, GundamQ against A*, Dijkstra, BFS, RRT
//! and RRT*, and the RRT family over more seeds beside.

use super::paper::{self, TEXT_ASTAR_MS, TEXT_DECISION_MS, TEXT_RATIO, TEXT_RRT_RATIOS, TEXT_SPEEDUP};
use super::{fmt, holds, paper_cell, pct, Run, Seeds};
use crate::agent::model::Policy;
use crate::env::Mode;
use crate::episode::{EpisodeRecord, Method};
use crate::experiment::compare::{summarize, CompareConfig, SummaryRow};
use crate::experiment::suite::ScenarioSpec;
use crate::plan::Algorithm;
use crate::Result;
use std::fmt::Write;
use std::sync::Arc;

const ASTAR: Method = Method::Planner(Algorithm::Astar);
const COMPLETE: [Algorithm; 3] = [Algorithm::Astar, Algorithm::Dijkstra, Algorithm::Bfs];

/// Table I's methods, in its row order, then the greedy baselines.
pub const METHODS: [Method; 8] = [
    Method::GundamQ,
    ASTAR,
    Method::Planner(Algorithm::Dijkstra),
    Method::Planner(Algorithm::Bfs),
    Method::Planner(Algorithm::Rrt),
    Method::Planner(Algorithm::RrtStar),
    Method::Greedy,
    Method::GreedyEscape,
];

/// The sampling planners, also run over more seeds.
const SAMPLING: [Method; 2] = [Method::Planner(Algorithm::Rrt), Method::Planner(Algorithm::RrtStar)];

/// The summary rows of `records` for `methods` in both modes.
pub fn rows(records: &[EpisodeRecord], methods: &[Method], seeds: u64) -> Vec<SummaryRow> {
    let cfg = CompareConfig {
        algos: methods.to_vec(),
        modes: Mode::ALL.to_vec(),
        seeds,
        ..Default::default()
    };
    summarize(records, &cfg)
}

/// The row of (`method`, `mode`).
pub fn row_of(rows: &[SummaryRow], method: Method, mode: Mode) -> Option<&SummaryRow> {
    rows.iter().find(|r| r.method == method && r.mode == mode)
}

/// The measured Table I.
pub struct Table1 {
    /// Every episode of the main rows (for the trajectory figures).
    pub records: Vec<EpisodeRecord>,
    pub rows: Vec<SummaryRow>,
    /// The sampling planners over more seeds.
    pub more: Vec<SummaryRow>,
    /// Episodes of both row sets.
    pub episodes: usize,
    pub seeds: Seeds,
}

impl Table1 {
    pub fn run(run: &mut Run, maps: &[ScenarioSpec], policy: &Arc<Policy>) -> Result<Table1> {
        let seeds = run.seeds;
        let records = run.stage("Table I", maps, &METHODS, seeds.table1, policy)?;
        let more = run.stage("Table I (RRT, more seeds)", maps, &SAMPLING, seeds.rrt, policy)?;
        Ok(Table1 {
            rows: rows(&records, &METHODS, seeds.table1),
            more: rows(&more, &SAMPLING, seeds.rrt),
            episodes: records.len() + more.len(),
            records,
            seeds,
        })
    }

    fn success(&self, method: Method, mode: Mode) -> f64 {
        row_of(&self.rows, method, mode).map_or(0.0, |r| r.success_rate)
    }

    /// Each row as (label, row).
    fn labelled(&self) -> Vec<(String, &SummaryRow)> {
        let seeds = self.seeds.rrt;
        let main = self.rows.iter().map(|r| (r.method.to_string(), r));
        let more = self.more.iter().map(|r| (format!("{} ({seeds} seeds)", r.method), r));
        main.chain(more).collect()
    }

    pub fn markdown(&self) -> String {
        let seeds = &self.seeds;
        let mut md = String::from(
            "## Table I — static maps (maze, simple, complex, spiral)\n\n\
             | algorithm | mode | episodes | success % | paper-SR % | SR % (paper) | length m | (paper) | ratio | (paper) | time ms | (paper) | smoothness rad | (paper) | std m | (paper) |\n\
             |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        );
        for (label, r) in self.labelled() {
            let pv = |i: usize| paper_cell(paper::row(&paper::TABLE1, r.method), i);
            let _ = writeln!(
                md,
                "| {label} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3} | {} | {} | {} | {} | ±{} |",
                r.mode,
                r.episodes,
                pct(r.success_rate),
                pct(r.paper_sr),
                pv(0),
                fmt(r.mean_length, 2),
                pv(1),
                fmt(r.mean_ratio, 3),
                pv(2),
                r.mean_time_ms,
                pv(3),
                fmt(r.smoothness, 2),
                pv(4),
                fmt(r.std, 2),
                pv(5)
            );
        }
        let _ = write!(
            md,
            "\n{} episodes: 4 maps × {} methods × 2 modes × seeds 0–{} (A*, Dijkstra and BFS are deterministic on a static \
             map, so their seeds repeat one episode; GundamQ's differ by the draws of its evaluation ε), plus RRT and RRT* over seeds 0–{}. Time: planning time per \
             plan (planners) or per decision (GundamQ). Smoothness: sum of absolute heading changes. std: of the length. \
             The paper's Std Dev is of its success rate.\n",
            self.episodes,
            METHODS.len(),
            seeds.table1 - 1,
            seeds.rrt - 1
        );
        md
    }

    pub fn csv(&self) -> String {
        let mut csv = String::from(
            "algo,mode,episodes,success,paper_sr,length,ratio,time_ms,smoothness,std,paper_sr_published\n",
        );
        for (label, r) in self.labelled() {
            let p = paper::row(&paper::TABLE1, r.method);
            let _ = writeln!(
                csv,
                "{label},{},{},{:.4},{:.4},{},{},{:.4},{},{},{}",
                r.mode,
                r.episodes,
                r.success_rate,
                r.paper_sr,
                fmt(r.mean_length, 4),
                fmt(r.mean_ratio, 4),
                r.mean_time_ms,
                fmt(r.smoothness, 4),
                fmt(r.std, 4),
                p.map_or(String::new(), |v| format!("{}", v[0]))
            );
        }
        csv
    }

    /// The paper's Table I claims against these rows.
    pub fn claims(&self) -> Vec<String> {
        let mut out = Vec::new();
        let paper_sr = |m: Method| paper::row(&paper::TABLE1, m).map_or(f64::NAN, |v| v[0]);
        for mode in Mode::ALL {
            let g = self.success(Method::GundamQ, mode);
            let best = METHODS[1..]
                .iter()
                .filter(|m| matches!(m, Method::Planner(_)))
                .map(|&m| (m, self.success(m, mode)))
                .fold((None, 0.0), |acc, (m, v)| if v > acc.1 { (Some(m), v) } else { acc });
            out.push(format!(
                "Table I, {mode} mode: \"GundamQ has the highest success rate ({} % vs A* {} %)\" — {}: GundamQ {} %, best \
                 planner {} {} %.",
                paper_sr(Method::GundamQ),
                paper_sr(ASTAR),
                holds(g >= best.1),
                pct(g),
                best.0.map_or(String::new(), |m| m.to_string()),
                pct(best.1)
            ));
            out.push(super::over_greedy(
                "Table I",
                mode,
                g,
                self.success(Method::Greedy, mode),
                self.success(Method::GreedyEscape, mode),
            ));
        }
        let time = |m: Method| row_of(&self.rows, m, Mode::Grid).map_or(0.0, |r| r.mean_time_ms);
        let (gq_ms, astar_ms) = (time(Method::GundamQ), time(ASTAR));
        out.push(format!(
            "Table I: \"GundamQ decides in {TEXT_DECISION_MS} ms, {TEXT_SPEEDUP}× faster than A* ({TEXT_ASTAR_MS} ms)\" — {}: \
             GundamQ {gq_ms:.3} ms per decision vs A* {astar_ms:.3} ms per plan on these maps (a GundamQ episode takes one \
             decision per move, A* one plan per second).",
            holds(gq_ms > 0.0 && astar_ms / gq_ms >= TEXT_SPEEDUP)
        ));
        let ratio = |m: Method| fmt(row_of(&self.rows, m, Mode::Grid).and_then(|r| r.mean_ratio), 3);
        out.push(format!(
            "Table I: \"GundamQ's path ratio is {TEXT_RATIO}, RRT-family {}–{}\" — ours, grid mode: GundamQ {}, RRT {}, \
             RRT* {} (A* {}: it is the optimum by construction).",
            TEXT_RRT_RATIOS[0],
            TEXT_RRT_RATIOS[1],
            ratio(Method::GundamQ),
            ratio(SAMPLING[0]),
            ratio(SAMPLING[1]),
            ratio(ASTAR)
        ));
        let failures: Vec<f64> = COMPLETE.iter().map(|&a| 100.0 - paper_sr(Method::Planner(a))).collect();
        let (lo, hi) = failures
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), &f| (lo.min(f), hi.max(f)));
        let perfect = COMPLETE
            .iter()
            .all(|&a| self.success(Method::Planner(a), Mode::Grid) >= 0.999);
        out.push(format!(
            "Table I: \"A*, Dijkstra and BFS fail {:.0}–{:.0} % of static episodes\" — {}: on a static, connected map a \
             complete planner cannot fail in grid mode; ours succeed {} in grid mode.",
            lo,
            hi,
            holds(!perfect),
            if perfect { "always" } else { "not always" }
        ));
        out
    }
}
