//! Comparison runs: scenarios × algorithms × modes × seeds, in parallel,
//! aggregated into the paper's Table I shape.
//!
//! Every episode is deterministic given its (scenario, algorithm, mode,
//! seed), and results are ordered by that key, not by finishing order, so
//! the same arguments give the same `results.csv` byte for byte. Wall-clock
//! figures (planning and episode times) vary run to run; they are kept in
//! `timings.csv` and in the summary's time column.

use super::suite::{load_robot, ScenarioSpec};
use crate::agent::model::Policy;
use crate::episode::learned::{run_learned, GUNDAMQ};
use crate::episode::navigate::{run_navigation, EpisodeRecord, Mode, NavConfig};
use crate::plan::Algorithm;
use crate::{Error, Result};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write;
use std::sync::Arc;

/// One (algorithm, mode) row of the summary table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SummaryRow {
    pub algo: String,
    pub mode: Mode,
    pub episodes: usize,
    /// Reached without collision before the time limit.
    pub success_rate: f64,
    /// Mean paper SR (valid-progress reading; 1 on success).
    pub paper_sr: f64,
    /// Mean distance travelled over successful episodes, m.
    pub mean_length: Option<f64>,
    /// Mean length / optimal over successful episodes.
    pub mean_ratio: Option<f64>,
    /// Mean planning time per plan, ms.
    pub mean_time_ms: f64,
    /// Mean total heading change over successful episodes, rad.
    pub smoothness: Option<f64>,
    /// Mean ‖Δ²a‖ over successful episodes.
    pub mean_jerk: Option<f64>,
    /// Standard deviation of the length over successful episodes, m.
    pub std: Option<f64>,
}

/// A navigation method: a planner (planning and executing, replanning as
/// configured) or the learned GundamQ policy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    Planner(Algorithm),
    GundamQ,
}

impl Method {
    /// Every planner, then GundamQ.
    pub fn all() -> Vec<Method> {
        let mut v: Vec<Method> = Algorithm::ALL.iter().map(|&a| Method::Planner(a)).collect();
        v.push(Method::GundamQ);
        v
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::Planner(a) => a.name(),
            Method::GundamQ => GUNDAMQ,
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        if s == GUNDAMQ {
            return Ok(Method::GundamQ);
        }
        s.parse::<Algorithm>().map(Method::Planner).map_err(|_| {
            let names: Vec<_> = Method::all().iter().map(|m| m.name()).collect();
            Error::invalid(
                "--algos",
                format!("unknown algorithm `{s}`; expected one of {}", names.join(", ")),
            )
        })
    }
}

/// What to run.
#[derive(Clone, Debug)]
pub struct CompareConfig {
    pub algos: Vec<Method>,
    pub modes: Vec<Mode>,
    /// Seeds `first_seed..first_seed + seeds`.
    pub seeds: u64,
    pub first_seed: u64,
    pub nav: NavConfig,
    /// The policy [`Method::GundamQ`] runs.
    pub policy: Option<Arc<Policy>>,
}

impl Default for CompareConfig {
    fn default() -> Self {
        CompareConfig {
            algos: Algorithm::ALL.iter().map(|&a| Method::Planner(a)).collect(),
            modes: vec![Mode::Grid, Mode::Continuous],
            seeds: 5,
            first_seed: 0,
            nav: NavConfig::default(),
            policy: None,
        }
    }
}

/// Runs every episode; `progress()` is called once per finished episode
/// (from worker threads). Results come back in key order.
pub fn run_compare(
    specs: &[ScenarioSpec],
    cfg: &CompareConfig,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<EpisodeRecord>> {
    let mut jobs = Vec::new();
    for (si, spec) in specs.iter().enumerate() {
        for &algo in &cfg.algos {
            for &mode in &cfg.modes {
                for seed in cfg.first_seed..cfg.first_seed + cfg.seeds {
                    jobs.push((si, spec, algo, mode, seed));
                }
            }
        }
    }
    // The robot does not depend on the seed: read each scenario's once.
    let robots = specs
        .iter()
        .map(|spec| load_robot(&spec.scenario(cfg.first_seed)?))
        .collect::<Result<Vec<_>>>()?;
    if cfg.algos.contains(&Method::GundamQ) && cfg.policy.is_none() {
        return Err(Error::invalid("--algos", "gundamq needs a model (--model FILE)"));
    }
    jobs.par_iter()
        .map(|&(si, spec, method, mode, seed)| {
            let scenario = spec.scenario(seed)?;
            let mut record = match method {
                Method::Planner(algo) => run_navigation(&scenario, &robots[si], algo, mode, seed, &cfg.nav)?,
                Method::GundamQ => {
                    let policy = cfg.policy.as_ref().expect("checked above");
                    run_learned(&scenario, &robots[si], policy, mode, seed)?
                }
            };
            record.scenario = spec.name();
            progress();
            Ok(record)
        })
        .collect()
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn std_dev(v: &[f64]) -> Option<f64> {
    let m = mean(v)?;
    (v.len() > 1).then(|| (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt())
}

/// One row per (algorithm, mode), in the order of `cfg`.
pub fn summarize(records: &[EpisodeRecord], cfg: &CompareConfig) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    for &algo in &cfg.algos {
        for &mode in &cfg.modes {
            let eps: Vec<&EpisodeRecord> = records
                .iter()
                .filter(|r| r.algo == algo.name() && r.mode == mode)
                .collect();
            if eps.is_empty() {
                continue;
            }
            let ok: Vec<&&EpisodeRecord> = eps.iter().filter(|r| r.success).collect();
            let of = |f: &dyn Fn(&EpisodeRecord) -> Option<f64>| ok.iter().filter_map(|r| f(r)).collect::<Vec<f64>>();
            let lengths = of(&|r| Some(r.length));
            rows.push(SummaryRow {
                algo: algo.name().into(),
                mode,
                episodes: eps.len(),
                success_rate: ok.len() as f64 / eps.len() as f64,
                paper_sr: eps.iter().map(|r| r.paper_sr).sum::<f64>() / eps.len() as f64,
                mean_length: mean(&lengths),
                mean_ratio: mean(&of(&|r| r.ratio)),
                mean_time_ms: eps.iter().map(|r| r.planning_ms).sum::<f64>() / eps.len() as f64,
                smoothness: mean(&of(&|r| Some(r.smoothness))),
                mean_jerk: mean(&of(&|r| Some(r.mean_jerk))),
                std: std_dev(&lengths),
            });
        }
    }
    rows
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

/// The summary as a Markdown table (the paper's Table I columns).
pub fn table(rows: &[SummaryRow]) -> String {
    let mut out = String::from(
        "| algorithm | mode | episodes | success | paper SR | length (m) | ratio | time (ms) | smoothness (rad) | jerk | std (m) |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:.1} % | {:.3} | {} | {} | {:.3} | {} | {} | {} |",
            r.algo,
            r.mode.name(),
            r.episodes,
            100.0 * r.success_rate,
            r.paper_sr,
            opt(r.mean_length, 2),
            opt(r.mean_ratio, 3),
            r.mean_time_ms,
            opt(r.smoothness, 2),
            opt(r.mean_jerk, 4),
            opt(r.std, 2)
        );
    }
    out
}

/// Per-episode results (deterministic columns only).
pub fn results_csv(records: &[EpisodeRecord]) -> String {
    let mut out = String::from(
        "scenario,algo,mode,seed,success,reached,collisions,paper_sr,length,optimal,ratio,plans,smoothness,direction_changes,mean_jerk,sim_time,final_distance\n",
    );
    let o = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.6}"));
    for r in records {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{:.6},{:.6},{},{},{},{:.6},{},{:.6},{:.4},{:.6}",
            r.scenario,
            r.algo,
            r.mode.name(),
            r.seed,
            r.success,
            r.reached,
            r.collisions,
            r.paper_sr,
            r.length,
            o(r.optimal),
            o(r.ratio),
            r.plans,
            r.smoothness,
            r.direction_changes,
            r.mean_jerk,
            r.sim_time,
            r.final_distance
        );
    }
    out
}

/// Per-episode wall-clock measurements.
pub fn timings_csv(records: &[EpisodeRecord]) -> String {
    let mut out = String::from("scenario,algo,mode,seed,plans,planning_ms_mean,planning_ms_total,wall_ms\n");
    for r in records {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{:.4},{:.4},{:.3}",
            r.scenario,
            r.algo,
            r.mode.name(),
            r.seed,
            r.plans,
            r.planning_ms,
            r.planning_ms_total,
            r.wall_ms
        );
    }
    out
}

/// Per-episode results as JSON records (deterministic fields only).
pub fn results_json(records: &[EpisodeRecord]) -> serde_json::Value {
    serde_json::Value::Array(
        records
            .iter()
            .map(|r| {
                let mut v = serde_json::to_value(r).expect("records serialize");
                let m = v.as_object_mut().expect("a record is an object");
                for k in ["planning_ms", "planning_ms_total", "wall_ms"] {
                    m.remove(k);
                }
                v
            })
            .collect(),
    )
}
