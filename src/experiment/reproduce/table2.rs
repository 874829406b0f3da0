//! Table II: the ablations A1–A3 against the full network, and the DQN
//! and D3QN baselines, each trained by `gundamq train` with the same
//! budget (`models/ablation/`, trained here when missing), on the four
//! maps and on held-out random maps.

use super::paper;
use super::{fmt, holds, paper_cell, pct, Run, Seeds};
use crate::agent::curriculum::Curriculum;
use crate::agent::model::Policy;
use crate::agent::network::Variant;
use crate::env::Mode;
use crate::episode::{EpisodeRecord, Method};
use crate::experiment::records::{std_dev, Records};
use crate::experiment::suite::ScenarioSpec;
use crate::experiment::training::{train, RunFiles, TrainConfig};
use crate::experiment::validation::{Snapshot, Validation};
use crate::Result;
use std::fmt::Write;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// The reference row's name: the model shipped before the decision grid
/// (`models/fine-grid/`), deciding on the 0.25 m raster.
pub const REFERENCE: &str = "full (fine grid)";

/// The reference model's file under the models folder.
pub const REFERENCE_MODEL: &str = "fine-grid/gundamq-fine-grid.bpk";

/// The held-out random maps: 20×20 m at 15 %.
const RANDOM: ScenarioSpec = ScenarioSpec::RandomMap {
    density: 0.15,
    size: 20,
};

/// Table II's models: each variant's from `models/ablation/`
/// (`gundamq-VARIANT.bpk`, and a sweep's `gundamq-VARIANT-sSEED.bpk` for
/// several training seeds), trained into the report folder when there is
/// none (last snapshots, no validation: the protocol of `models/ablation/`).
pub fn models(run: &mut Run) -> Result<Vec<(Variant, Vec<Arc<Policy>>)>> {
    let dir = run.cfg.models.join("ablation");
    let mut out = Vec::new();
    for v in Variant::ALL {
        let mut paths = seed_models(&dir, v);
        let single = dir.join(format!("gundamq-{}.bpk", v.name()));
        if single.exists() {
            paths.insert(0, single);
        }
        if paths.is_empty() {
            paths.push(train_missing(run, v)?);
        }
        let policies = paths
            .iter()
            .map(|p| Policy::load(p).map(Arc::new))
            .collect::<Result<_>>()?;
        out.push((v, policies));
    }
    Ok(out)
}

/// A sweep's models of `v` in `dir`, by training seed.
fn seed_models(dir: &Path, v: Variant) -> Vec<std::path::PathBuf> {
    let prefix = format!("gundamq-{}-s", v.name());
    let mut found: Vec<(u64, std::path::PathBuf)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let seed = name.strip_prefix(&prefix)?.strip_suffix(".bpk")?.parse().ok()?;
            Some((seed, e.path()))
        })
        .collect();
    found.sort();
    found.into_iter().map(|(_, p)| p).collect()
}

fn train_missing(run: &mut Run, v: Variant) -> Result<std::path::PathBuf> {
    let steps = run
        .cfg
        .train_steps
        .unwrap_or(if run.cfg.quick { 2_000 } else { 25_000 });
    run.log(&format!(
        "training ablation {} ({steps} steps; models/ablation lacks it)",
        v.name()
    ));
    let t0 = Instant::now();
    let files = RunFiles::new(&run.set.dir("models")?, &format!("gundamq-{}", v.name()));
    let _ = std::fs::remove_dir_all(&files.checkpoint);
    let command = format!(
        "gundamq train --variant {} --steps {steps} --seed 0 --validate-every 0",
        v.name()
    );
    let mut cfg = TrainConfig::new(Mode::Grid, v, steps, 0);
    cfg.validation.every = 0;
    train(&cfg, &files, false, &command, &mut |_| {})?;
    let stage = (format!("train {}", v.name()), 0, t0.elapsed().as_secs_f64());
    run.report.stages.push(stage);
    Ok(files.model)
}

/// One (variant, mode) row.
pub struct Row {
    pub variant: Variant,
    /// The row's name: the variant's, or the reference model's.
    pub label: String,
    pub mode: Mode,
    pub episodes: usize,
    /// Decisions per successful episode: moves of the model's decision
    /// cell, the unit of the paper's steps.
    pub steps: Option<f64>,
    /// Path length per successful episode, m.
    pub length: Option<f64>,
    /// Per decision, ms.
    pub time_ms: f64,
    pub success: f64,
    /// Standard deviation of the success rate across training seeds (with several).
    pub success_std: Option<f64>,
    pub paper_sr: f64,
}

/// How the full network's last snapshot scores on the validation maps the
/// shipped model was selected on, beside the shipped model's own score.
pub struct Lottery {
    pub maps: String,
    pub last: f64,
    pub shipped: f64,
}

/// The measured Table II.
pub struct Table2 {
    pub rows: Vec<Row>,
    pub episodes: usize,
    /// Each model's card in words.
    pub models: Vec<String>,
    pub lottery: Option<Lottery>,
    /// Training steps of the full variant's model.
    pub budget: usize,
    pub seeds: Seeds,
    /// The greedy baselines on the same maps and seeds.
    pub baselines: Vec<EpisodeRecord>,
}

impl Table2 {
    pub fn run(
        run: &mut Run,
        maps: &[ScenarioSpec],
        variants: &[(Variant, Vec<Arc<Policy>>)],
        (shipped, reference): (&Policy, Option<Arc<Policy>>),
    ) -> Result<Table2> {
        let (mut rows, mut episodes) = (Vec::new(), 0);
        let reference = reference.map(|p| (Variant::Full, vec![p]));
        let labelled = variants
            .iter()
            .map(|(v, p)| (v.name().to_string(), v, p))
            .chain(reference.iter().map(|(v, p)| (REFERENCE.to_string(), v, p)));
        for (label, v, policies) in labelled {
            let mut all: Vec<EpisodeRecord> = Vec::new();
            let mut per_seed: Vec<Vec<EpisodeRecord>> = Vec::new();
            for p in policies {
                let seed = if policies.len() > 1 {
                    format!(" s{}", p.card.seed)
                } else {
                    String::new()
                };
                let records = variant_episodes(run, maps, &format!("{label}{seed}"), p)?;
                all.extend(records.iter().cloned());
                per_seed.push(records);
            }
            episodes += all.len();
            let r = Records::new(&all);
            let g = Method::GundamQ;
            for mode in Mode::ALL {
                let rates: Vec<f64> = per_seed.iter().map(|s| Records::new(s).success(g, mode)).collect();
                rows.push(Row {
                    variant: *v,
                    label: label.clone(),
                    mode,
                    episodes: r.episodes(g, mode),
                    steps: r.mean_of_successes(g, mode, |e| Some(e.plans as f64)),
                    length: r.mean_of_successes(g, mode, |e| Some(e.length)),
                    time_ms: r.mean(g, mode, |e| e.planning_ms),
                    success: r.success(g, mode),
                    success_std: std_dev(&rates),
                    paper_sr: r.paper_sr(g, mode),
                });
            }
        }
        let full = variants
            .iter()
            .find(|(v, _)| *v == Variant::Full)
            .and_then(|(_, p)| p.first());
        // The baselines need no model; the stage takes one to hand on.
        let baselines = match variants.iter().flat_map(|(_, p)| p.first()).next() {
            Some(p) => episodes_of(run, maps, "baselines", &super::BASELINES, p)?,
            None => Vec::new(),
        };
        episodes += baselines.len();
        Ok(Table2 {
            rows,
            episodes,
            models: variants
                .iter()
                .map(|(v, ps)| (v.name(), ps))
                .chain(reference.iter().map(|(_, ps)| (REFERENCE, ps)))
                .flat_map(|(label, ps)| ps.iter().map(move |p| describe(label, p)))
                .collect(),
            lottery: match full {
                Some(full) => lottery(run, full, shipped)?,
                None => None,
            },
            budget: full.map_or(0, |p| p.card.steps),
            seeds: run.seeds,
            baselines,
        })
    }

    fn success(&self, variant: Variant, mode: Mode) -> f64 {
        let row = self
            .rows
            .iter()
            .find(|r| r.variant == variant && r.label == variant.name() && r.mode == mode);
        row.map_or(0.0, |r| r.success)
    }

    pub fn markdown(&self) -> String {
        let mut md = String::from(
            "## Table II — ablations and baselines (the four maps and held-out random 15 % maps)\n\n\
             | variant | mode | episodes | steps | (paper) | length m | time ms | (paper) | success % | paper-SR % | SR % (paper) |\n\
             |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        );
        for r in &self.rows {
            let pv = |i: usize| paper_cell(paper::row(&paper::TABLE2, &r.label), i);
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {:.3} | {} | {} | {} | {} |",
                r.label,
                r.mode,
                r.episodes,
                fmt(r.steps, 1),
                pv(0),
                fmt(r.length, 1),
                r.time_ms,
                pv(1),
                pct(r.success) + &r.success_std.map_or(String::new(), |s| format!(" ± {}", pct(s))),
                pct(r.paper_sr),
                pv(2)
            );
        }
        let b = Records::new(&self.baselines);
        for m in super::BASELINES {
            for mode in Mode::ALL {
                let _ = writeln!(
                    md,
                    "| {} (baseline) | {mode} | {} | {} | | {} | {:.3} | | {} | {} | |",
                    m.name(),
                    b.episodes(m, mode),
                    fmt(b.mean_of_successes(m, mode, |e| Some(e.plans as f64)), 1),
                    fmt(b.mean_of_successes(m, mode, |e| Some(e.length)), 1),
                    b.mean(m, mode, |e| e.planning_ms),
                    pct(b.success(m, mode)),
                    pct(b.paper_sr(m, mode))
                );
            }
        }
        let lottery = self.lottery.as_ref().map_or(String::new(), |l| {
            format!(
                " (on the validation maps the shipped model was selected on, {}, the full network's last snapshot \
                 succeeds {} %, the shipped validated snapshot {} %)",
                l.maps,
                pct(l.last),
                pct(l.shipped)
            )
        });
        let _ = write!(
            md,
            "\n{} episodes: each variant on the 4 maps (seed 0) and on random 20×20 maps at 15 % \
             density, seeds 0–{} (held out: training maps use seeds from 2^40), both modes. Steps: decisions per successful \
             episode, each a move of the model's decision cell (listed with the models; the paper counts map cells), \
             length: metres driven; time: per decision. Every variant \
             decides with the loop escape (at its model's constant, listed with the models); the last snapshot of a {}-step run is a lottery{lottery}, \
             so these rows cannot rank variants that close. Models: {}.\n",
            self.episodes,
            self.seeds.random - 1,
            self.budget,
            self.models.join(", ")
        );
        md
    }

    /// One row per (variant, mode); a `success_std` column (across
    /// training seeds) when any variant has several.
    pub fn csv(&self) -> String {
        let seeds = self.rows.iter().any(|r| r.success_std.is_some());
        let mut csv = String::from("variant,mode,episodes,steps,time_ms,success,paper_sr,paper_sr_published");
        csv += if seeds { ",success_std\n" } else { "\n" };
        for r in &self.rows {
            let _ = write!(
                csv,
                "{},{},{},{},{:.4},{:.4},{:.4},{}",
                r.label,
                r.mode,
                r.episodes,
                fmt(r.steps, 2),
                r.time_ms,
                r.success,
                r.paper_sr,
                paper_cell(paper::row(&paper::TABLE2, &r.label), 2)
            );
            if seeds {
                csv += &format!(",{}", fmt(r.success_std, 4));
            }
            csv.push('\n');
        }
        csv
    }

    /// The paper's claim that each ablation lowers the success rate.
    pub fn claims(&self) -> Vec<String> {
        let ablations = [Variant::A1, Variant::A2, Variant::A3];
        Mode::ALL
            .into_iter()
            .flat_map(|mode| {
                let full = self.success(Variant::Full, mode);
                let b = Records::new(&self.baselines);
                let greedy = super::over_greedy(
                    "Table II",
                    mode,
                    full,
                    b.success(Method::Greedy, mode),
                    b.success(Method::GreedyEscape, mode),
                );
                let claim = format!(
                    "Table II, {mode} mode: \"each ablation lowers the success rate\" — {}: full {} %, A1 {} %, A2 {} %, \
                     A3 {} % (same training budget for all four).",
                    holds(ablations.iter().all(|&v| self.success(v, mode) < full)),
                    pct(full),
                    pct(self.success(Variant::A1, mode)),
                    pct(self.success(Variant::A2, mode)),
                    pct(self.success(Variant::A3, mode))
                );
                [claim, greedy]
            })
            .collect()
    }
}

/// One model's episodes: the four maps at seed 0 and the held-out random maps.
fn variant_episodes(run: &mut Run, maps: &[ScenarioSpec], name: &str, p: &Arc<Policy>) -> Result<Vec<EpisodeRecord>> {
    episodes_of(run, maps, name, &[Method::GundamQ], p)
}

/// `methods`' episodes on the four maps at seed 0 and the held-out random maps.
fn episodes_of(
    run: &mut Run,
    maps: &[ScenarioSpec],
    name: &str,
    methods: &[Method],
    p: &Arc<Policy>,
) -> Result<Vec<EpisodeRecord>> {
    let fixed = run.stage(&format!("Table II {name} maps"), maps, methods, 1, p)?;
    let random_seeds = run.seeds.random;
    let random = std::slice::from_ref(&RANDOM);
    let rand = run.stage(&format!("Table II {name} random"), random, methods, random_seeds, p)?;
    Ok(fixed.into_iter().chain(rand).collect())
}

/// A model's card in words: variant, budget, which snapshot.
fn describe(label: &str, p: &Policy) -> String {
    let chosen = p.card.selected.as_ref().map_or(String::from("last snapshot"), |s| {
        format!("snapshot of step {} (validation {} %)", s.step, pct(s.success_rate))
    });
    let cell = p.card.decision_cell.unwrap_or(p.card.resolution);
    format!(
        "{label} ({} steps, {:.0} s, {chosen}, loop escape {}, decides on {cell} m cells)",
        p.card.steps, p.card.wall_s, p.revisit_penalty
    )
}

/// Scores `full` on the validation maps `shipped` was selected on, when
/// its card names maps this code can rebuild (the default validation).
fn lottery(run: &mut Run, full: &Policy, shipped: &Policy) -> Result<Option<Lottery>> {
    let Some(selected) = &shipped.card.selected else {
        return Ok(None);
    };
    let validation = Validation::default();
    let curriculum = Curriculum::default();
    if validation.maps_label(curriculum.size) != selected.maps {
        return Ok(None);
    }
    let t0 = Instant::now();
    let robot = crate::robot::shipped::load(Path::new(&curriculum.urdf), &Default::default())?;
    let snapshot = Snapshot {
        net: full.net.clone(),
        card: full.card.clone(),
        step: full.card.steps,
    };
    let score = validation.score(snapshot, full.card.trained_mode, &curriculum, &robot)?;
    let stage = (
        "Table II full, last snapshot, validation maps".to_string(),
        score.episodes,
        t0.elapsed().as_secs_f64(),
    );
    run.report.stages.push(stage);
    Ok(Some(Lottery {
        maps: selected.maps.clone(),
        last: score.success_rate,
        shipped: selected.success_rate,
    }))
}
