//! `gundamq eval`: a trained model on scenarios or held-out random maps,
//! with the same metrics as `compare`.

use clap::Args;
use gundamq::agent::curriculum::TRAIN_SEED_BASE;
use gundamq::env::Mode;
use gundamq::experiment::compare::{run_compare, summarize, table, CompareConfig, Method};
use gundamq::experiment::suite::ScenarioSpec;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The model (FILE.bpk beside FILE.json); default: the shipped models/gundamq-default.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Shipped world names, scenario files, dynamic:DENSITY or dynamic:WORLD; default: the paper's four
    /// maps, unless --map is given.
    pub scenarios: Vec<String>,
    /// `random`: static random maps of the training size (20×20 m of 1 m cells, corner to corner), one per seed.
    #[arg(long)]
    pub map: Option<String>,
    /// Obstacle density of --map random.
    #[arg(long, default_value_t = 0.15)]
    pub density: f64,
    /// Seeds A..B (B exclusive), or a count N meaning 0..N.
    #[arg(long, default_value = "0..5")]
    pub seeds: String,
    /// Comma-separated modes: grid, continuous.
    #[arg(long, value_delimiter = ',', default_value = "grid")]
    pub mode: Vec<Mode>,
    /// GundamQ's evaluation ε: the share of random actions (0 = greedy; DQN's protocol: 0.05).
    #[arg(long, default_value_t = gundamq::agent::model::EVAL_EPSILON)]
    pub epsilon: f64,
    /// GundamQ's loop escape: Q-value subtracted per earlier entry into the cell a move leads to
    /// (and per weighted mean entry around it, σ = 1.5 m, weight 8); 0 = the network alone.
    #[arg(long, default_value_t = gundamq::agent::model::REVISIT_PENALTY)]
    pub revisit_penalty: f32,
    /// Print exactly one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `A..B` or `N`.
fn parse_seeds(s: &str) -> anyhow::Result<(u64, u64)> {
    let bad = || anyhow::anyhow!("--seeds: expected A..B (e.g. 0..100) or a count, got `{s}`");
    let (a, b): (u64, u64) = match s.split_once("..") {
        Some((a, b)) => (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        ),
        None => (0, s.trim().parse().map_err(|_| bad())?),
    };
    if b <= a {
        anyhow::bail!("--seeds: `{s}` is empty; B must exceed A");
    }
    if b > TRAIN_SEED_BASE {
        anyhow::bail!("--seeds: seeds from {TRAIN_SEED_BASE} up are training maps; evaluate below it");
    }
    Ok((a, b - a))
}

pub fn run(args: EvalArgs) -> anyhow::Result<()> {
    let policy = super::load_policy(args.model.as_deref(), args.epsilon, args.revisit_penalty)?;
    let (first, count) = parse_seeds(&args.seeds)?;
    let mut specs: Vec<ScenarioSpec> = args
        .scenarios
        .iter()
        .map(|s| ScenarioSpec::parse(s))
        .collect::<Result<_, _>>()?;
    match args.map.as_deref() {
        Some("random") => {
            if !(0.0..0.5).contains(&args.density) {
                anyhow::bail!("--density must be in [0, 0.5), got {}", args.density);
            }
            specs.push(ScenarioSpec::RandomMap {
                density: args.density,
                size: 20,
            })
        }
        Some(other) => anyhow::bail!("--map: only `random` is supported, got `{other}`"),
        None if specs.is_empty() => {
            for name in ["maze", "simple", "complex", "spiral"] {
                specs.push(ScenarioSpec::parse(name)?);
            }
        }
        None => {}
    }
    let cfg = CompareConfig {
        algos: vec![Method::GundamQ],
        modes: args.mode.clone(),
        seeds: count,
        first_seed: first,
        policy: Some(Arc::new(policy)),
        ..Default::default()
    };
    let total = specs.len() * cfg.modes.len() * count as usize;
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(total as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} episodes {elapsed}").expect("valid template"));
    let records = run_compare(&specs, &cfg, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let rows = summarize(&records, &cfg);
    let n = records.len() as f64;
    let ok: Vec<_> = records.iter().filter(|r| r.success).collect();
    let ratios: Vec<f64> = ok.iter().filter_map(|r| r.ratio).collect();
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let decision_ms = records.iter().map(|r| r.planning_ms).sum::<f64>() / n;
    let per_scenario: Vec<serde_json::Value> = specs
        .iter()
        .flat_map(|spec| {
            let name = spec.name();
            let mine: Vec<_> = records.iter().filter(|r| r.scenario == name).cloned().collect();
            summarize(&mine, &cfg)
                .into_iter()
                .map(move |row| serde_json::json!({ "scenario": name.clone(), "summary": row }))
        })
        .collect();
    if args.json {
        println!(
            "{}",
            serde_json::json!({
                "episodes": records.len(),
                "success_rate": ok.len() as f64 / n,
                "paper_sr": records.iter().map(|r| r.paper_sr).sum::<f64>() / n,
                "mean_ratio": mean(&ratios),
                "mean_decision_ms": decision_ms,
                "collisions": records.iter().filter(|r| r.collisions > 0).count(),
                "rows": rows,
                "scenarios": per_scenario,
            })
        );
        return Ok(());
    }
    print!("{}", table(&rows));
    for spec in &specs {
        let name = spec.name();
        let mine: Vec<_> = records.iter().filter(|r| r.scenario == name).cloned().collect();
        println!("\n{name}\n{}", table(&summarize(&mine, &cfg)));
    }
    eprintln!(
        "{} episodes: success {:.1} %, mean decision {:.3} ms",
        records.len(),
        100.0 * ok.len() as f64 / n,
        decision_ms
    );
    Ok(())
}
