//! Comparison runs: scenarios × algorithms × modes × seeds, in parallel,
//! aggregated into the paper's Table I shape.
//!
//! Every episode is deterministic given its (scenario, algorithm, mode,
//! seed), and results are ordered by that key, not by finishing order, so
//! the same arguments give the same `results.csv` byte for byte. Wall-clock
//! figures (planning and episode times) vary run to run; they are kept in
//! `timings.csv` and in the summary's time column.

use super::records::{std_dev, Records};
use super::slice::Shard;
use super::suite::ScenarioSpec;
use crate::agent::model::Policy;
use crate::env::Mode;
use crate::episode::learned::{run_decided, Decider};
use crate::episode::navigate::{run_navigation_recorded, NavConfig};
use crate::episode::EpisodeRecord;
pub use crate::episode::Method;
use crate::plan::Algorithm;
use crate::replay::Recorder;
use crate::scenario::Phases;
use crate::{Error, Result};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Arc;

/// One (algorithm, mode) row of the summary table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SummaryRow {
    #[serde(rename = "algo")]
    pub method: Method,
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
    /// Contact starts over all episodes, and those that began while the
    /// robot stood still.
    pub collisions: usize,
    pub struck_while_stopped: usize,
    /// Of the contacts, those that began while the robot moved.
    pub at_fault: usize,
    /// Of the contacts, those the robot drove into and those it met head-on
    /// ([`crate::sim::Contact::kind`]).
    pub drove_into: usize,
    pub met: usize,
    /// Of the contacts, those with obstacles that appeared on the robot.
    pub appeared: usize,
}

/// Seeds `first..first + count`, written `A..B` (B exclusive) or `N`
/// (meaning `0..N`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SeedRange {
    pub first: u64,
    pub count: u64,
}

impl SeedRange {
    /// One past the last seed.
    pub fn end(&self) -> u64 {
        self.first + self.count
    }
}

impl std::str::FromStr for SeedRange {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let bad = || Error::invalid("seeds", format!("expected A..B (e.g. 0..100) or a count, got `{s}`"));
        let number = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
        let (first, end) = match s.split_once("..") {
            Some((a, b)) => (number(a)?, number(b)?),
            None => (0, number(s)?),
        };
        if end <= first {
            return Err(Error::invalid("seeds", format!("`{s}` is empty; B must exceed A")));
        }
        Ok(SeedRange {
            first,
            count: end - first,
        })
    }
}

/// Which episodes a run records, and how it writes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Recording {
    /// Every scenario, method and mode of these seeds.
    pub seeds: SeedRange,
    /// Each timeline also as MCAP beside it ([`crate::replay::mcap`]).
    pub mcap: bool,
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
    /// Only this slice of the episode list ([`super::shard`]).
    pub shard: Option<Shard>,
    /// The most memory the run may need, GiB ([`super::memory`]).
    pub memory_budget_gib: f64,
    /// Keep every episode's trajectory; by default only `first_seed`'s,
    /// the ones the pictures draw, so memory does not grow with seeds.
    pub all_trajectories: bool,
    /// The loop escape's constant of [`Method::GreedyEscape`].
    pub greedy_revisit_penalty: f32,
    /// Every scenario's phase rule replaced by this one (`--phases`);
    /// `None`: each scenario's own ([`crate::scenario::Phases`]).
    pub phases: Option<Phases>,
    /// Record timelines into the records ([`EpisodeRecord::timeline`]).
    pub record: Option<Recording>,
    /// Set (by a signal handler, say) to stop the run between episodes:
    /// the episodes not yet started are not run, and the run fails.
    pub cancel: Option<Arc<std::sync::atomic::AtomicBool>>,
}

impl Default for CompareConfig {
    fn default() -> Self {
        CompareConfig {
            algos: Algorithm::PAPER.iter().map(|&a| Method::Planner(a)).collect(),
            modes: vec![Mode::Grid, Mode::Continuous],
            seeds: 5,
            first_seed: 0,
            nav: NavConfig::default(),
            policy: None,
            shard: None,
            memory_budget_gib: super::memory::DEFAULT_BUDGET_GIB,
            all_trajectories: false,
            greedy_revisit_penalty: crate::agent::greedy::GREEDY_REVISIT_PENALTY,
            phases: None,
            record: None,
            cancel: None,
        }
    }
}

/// Runs every episode (only the shard's when `cfg.shard` is set);
/// `progress()` is called once per finished episode (from worker
/// threads). Results come back in key order.
pub fn run_compare(
    specs: &[ScenarioSpec],
    cfg: &CompareConfig,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<EpisodeRecord>> {
    check_run(specs, cfg)?;
    let jobs: Vec<(usize, Method, Mode, u64)> = episode_list(specs, cfg)
        .into_iter()
        .enumerate()
        .filter(|(i, _)| cfg.shard.is_none_or(|s| s.owns(*i)))
        .map(|(_, job)| job)
        .collect();
    // The robot and the grid size do not depend on the seed: read each
    // scenario's once, for the robots and the memory estimate.
    let mut robots = Vec::with_capacity(specs.len());
    let (mut largest, mut timeline) = (0, 0);
    for spec in specs {
        let scenario = spec.scenario(cfg.first_seed)?;
        let robot = scenario.robot.load()?;
        largest = largest.max(super::memory::episode_bytes(&scenario, &robot));
        timeline = timeline.max(super::memory::timeline_bytes(&scenario));
        robots.push(robot);
    }
    if cfg.algos.contains(&Method::GundamQ) && cfg.policy.is_none() {
        return Err(Error::invalid("policy", "the gundamq method needs a policy to run"));
    }
    let workers = rayon::current_num_threads().min(jobs.len().max(1));
    let recorded = cfg.record.map_or(0, |r| {
        let seeds = r.seeds.first..r.seeds.end();
        jobs.iter().filter(|j| seeds.contains(&j.3)).count() as u64
    });
    let episodes = (jobs.len() as u64, recorded.saturating_mul(timeline));
    super::memory::check_budget_recording(largest, workers, episodes, cfg.memory_budget_gib)?;
    jobs.par_iter()
        .map(|&(si, method, mode, seed)| {
            if cfg
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
            {
                return Err(Error::invalid("run", "interrupted before all its episodes ran"));
            }
            let spec = &specs[si];
            let scenario = spec.scenario_with(seed, cfg.phases)?;
            let robot = &robots[si];
            let mut recorder = cfg
                .record
                .filter(|r| (r.seeds.first..r.seeds.end()).contains(&seed))
                .map(|_| Recorder::new(&scenario, robot, (method.name(), mode, seed)));
            let rec = recorder.as_mut();
            let mut record = match method {
                Method::Planner(algo) => run_navigation_recorded(&scenario, robot, (algo, mode, seed), &cfg.nav, rec)?,
                _ => run_decided(&scenario, robot, decider(method, cfg), (mode, seed), &cfg.nav, rec)?,
            };
            record.scenario = spec.name();
            record.timeline = recorder.map(|r| Box::new(r.finish(&record)));
            if seed != cfg.first_seed && !cfg.all_trajectories {
                record.trajectory = Vec::new();
            }
            progress();
            Ok(record)
        })
        .collect()
}

/// What decides a learned kind of method's moves.
fn decider(method: Method, cfg: &CompareConfig) -> Decider<'_> {
    match method {
        Method::GundamQ => Decider::Policy(cfg.policy.as_ref().expect("checked before the run")),
        Method::GreedyEscape => Decider::Greedy {
            escape: Some(cfg.greedy_revisit_penalty),
        },
        Method::Greedy | Method::Planner(_) => Decider::Greedy { escape: None },
    }
}

/// The most worker threads a run may start per core: more only wait for a
/// core and hold their episodes' memory (the CLI caps `--jobs` there, the
/// Python package refuses past it).
pub const MAX_JOBS_PER_CORE: usize = 4;

/// The most episodes one run (or one shard) lists: their records are held
/// in memory until the run ends.
pub const MAX_EPISODES: u64 = 2_000_000;

/// Every episode of a run as (scenario index, method, mode, seed), in
/// the canonical order: scenarios, then methods, modes and seeds as given.
/// Shards ([`super::shard`]) slice this list by index.
pub fn episode_list(specs: &[ScenarioSpec], cfg: &CompareConfig) -> Vec<(usize, Method, Mode, u64)> {
    let mut list = Vec::new();
    for si in 0..specs.len() {
        for &method in &cfg.algos {
            for &mode in &cfg.modes {
                for seed in cfg.first_seed..cfg.first_seed + cfg.seeds {
                    list.push((si, method, mode, seed));
                }
            }
        }
    }
    list
}

/// The first element that stands earlier in `v` too.
pub fn first_repeat<T: PartialEq>(v: &[T]) -> Option<&T> {
    v.iter().enumerate().find(|(i, x)| v[..*i].contains(x)).map(|(_, x)| x)
}

/// Refuses a run that lists more than [`MAX_EPISODES`] episodes or whose
/// rows could not be told apart: a method or mode given twice, or two
/// scenarios of the same name. Cheap: call it before listing episodes.
pub fn check_run(specs: &[ScenarioSpec], cfg: &CompareConfig) -> Result<()> {
    let total = specs.len() as u128 * cfg.algos.len() as u128 * cfg.modes.len() as u128 * cfg.seeds as u128;
    if total > MAX_EPISODES as u128 {
        return Err(Error::invalid(
            "seeds",
            format!("{total} episodes in one run is more than {MAX_EPISODES}; split it into smaller runs (fewer seeds or scenarios)"),
        ));
    }
    if cfg.first_seed.checked_add(cfg.seeds).is_none() {
        return Err(Error::invalid(
            "seeds",
            format!(
                "{} seeds from seed {} run past the largest seed, {}",
                cfg.seeds,
                cfg.first_seed,
                u64::MAX
            ),
        ));
    }
    if let Some(m) = first_repeat(&cfg.algos) {
        return Err(Error::invalid("algorithm", format!("`{m}` is given twice")));
    }
    if let Some(m) = first_repeat(&cfg.modes) {
        return Err(Error::invalid("mode", format!("`{m}` is given twice")));
    }
    let names: Vec<String> = specs.iter().map(|s| s.name()).collect();
    if let Some(n) = first_repeat(&names) {
        return Err(Error::invalid(
            "scenario",
            format!(
                "a scenario named `{n}` is given twice (rows and pictures are keyed by name; give each its own `name`)"
            ),
        ));
    }
    Ok(())
}

/// One row per (method, mode) that has episodes, in the order of `cfg`.
pub fn summarize(records: &[EpisodeRecord], cfg: &CompareConfig) -> Vec<SummaryRow> {
    let r = Records::new(records);
    let mut rows = Vec::new();
    for &method in &cfg.algos {
        for &mode in &cfg.modes {
            let episodes = r.episodes(method, mode);
            if episodes == 0 {
                continue;
            }
            let lengths = r.of_successes(method, mode, |e| Some(e.length));
            let of_successes = |f: fn(&EpisodeRecord) -> Option<f64>| r.mean_of_successes(method, mode, f);
            rows.push(SummaryRow {
                method,
                mode,
                episodes,
                success_rate: r.success(method, mode),
                paper_sr: r.paper_sr(method, mode),
                mean_length: of_successes(|e| Some(e.length)),
                mean_ratio: of_successes(|e| e.ratio),
                mean_time_ms: r.mean(method, mode, |e| e.planning_ms),
                smoothness: of_successes(|e| Some(e.smoothness)),
                mean_jerk: of_successes(|e| Some(e.mean_jerk)),
                std: std_dev(&lengths),
                collisions: r.total(method, mode, |e| e.collisions),
                struck_while_stopped: r.total(method, mode, |e| e.struck_while_stopped),
                at_fault: r.total(method, mode, |e| e.at_fault),
                drove_into: r.total(method, mode, |e| e.drove_into),
                met: r.total(method, mode, |e| e.met),
                appeared: r.total(method, mode, |e| e.appeared),
            });
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::SeedRange;

    #[test]
    fn seed_ranges_parse_both_forms_and_refuse_empty_ones() {
        assert_eq!("3..7".parse::<SeedRange>().unwrap(), SeedRange { first: 3, count: 4 });
        assert_eq!(" 5 ".parse::<SeedRange>().unwrap(), SeedRange { first: 0, count: 5 });
        for bad in ["7..3", "4..4", "0", "a..b", "-1", "1..", ""] {
            assert!(bad.parse::<SeedRange>().is_err(), "{bad}");
        }
    }
}
