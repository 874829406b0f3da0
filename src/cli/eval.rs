//! `gundamq eval`: a trained model on scenarios or held-out random maps,
//! with the same metrics as `compare`.

use clap::Args;
use gundamq::agent::curriculum::TRAIN_SEED_BASE;
use gundamq::env::Mode;
use gundamq::episode::EpisodeRecord;
use gundamq::experiment::compare::{run_compare, summarize, table, CompareConfig, Method, SeedRange, SummaryRow};
use gundamq::experiment::reproduce::MAPS;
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
    #[arg(long, value_enum)]
    pub map: Option<MapSource>,
    /// Obstacle density of --map random.
    #[arg(long, default_value_t = 0.15)]
    pub density: f64,
    /// Seeds A..B (B exclusive), or a count N meaning 0..N.
    #[arg(long, default_value = "0..5")]
    pub seeds: SeedRange,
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

/// Generated maps `eval` can draw per seed.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapSource {
    Random,
}

/// The scenarios to evaluate on: those named, then `--map`'s, else the
/// paper's four maps.
fn scenarios(args: &EvalArgs) -> anyhow::Result<Vec<ScenarioSpec>> {
    let mut specs: Vec<ScenarioSpec> = args
        .scenarios
        .iter()
        .map(|s| ScenarioSpec::parse(s))
        .collect::<Result<_, _>>()?;
    match args.map {
        Some(MapSource::Random) => {
            if !(0.0..0.5).contains(&args.density) {
                anyhow::bail!("--density must be in [0, 0.5), got {}", args.density);
            }
            specs.push(ScenarioSpec::RandomMap {
                density: args.density,
                size: 20,
            })
        }
        None if specs.is_empty() => {
            for name in MAPS {
                specs.push(ScenarioSpec::parse(name)?);
            }
        }
        None => {}
    }
    Ok(specs)
}

pub fn run(args: EvalArgs) -> anyhow::Result<()> {
    let policy = super::load_policy(args.model.as_deref(), args.epsilon, args.revisit_penalty)?;
    if args.seeds.end() > TRAIN_SEED_BASE {
        anyhow::bail!("--seeds: seeds from {TRAIN_SEED_BASE} up are training maps; evaluate below it");
    }
    let specs = scenarios(&args)?;
    let cfg = CompareConfig {
        algos: vec![Method::GundamQ],
        modes: args.mode.clone(),
        seeds: args.seeds.count,
        first_seed: args.seeds.first,
        policy: Some(Arc::new(policy)),
        ..Default::default()
    };
    let total = specs.len() * cfg.modes.len() * cfg.seeds as usize;
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(total as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} episodes {elapsed}").expect("valid template"));
    let records = run_compare(&specs, &cfg, &|| bar.inc(1))?;
    bar.finish_and_clear();
    print_results(args.json, &specs, &records, &cfg)
}

/// The summary rows (overall and per scenario) as tables, or as one JSON
/// object with the overall figures.
fn print_results(
    json: bool,
    specs: &[ScenarioSpec],
    records: &[EpisodeRecord],
    cfg: &CompareConfig,
) -> anyhow::Result<()> {
    let rows = summarize(records, cfg);
    let per_scenario: Vec<(String, Vec<SummaryRow>)> = specs
        .iter()
        .map(|spec| {
            let name = spec.name();
            let mine: Vec<_> = records.iter().filter(|r| r.scenario == name).cloned().collect();
            (name, summarize(&mine, cfg))
        })
        .collect();
    let n = records.len().max(1) as f64;
    let success = records.iter().filter(|r| r.success).count() as f64 / n;
    let decision_ms = records.iter().map(|r| r.planning_ms).sum::<f64>() / n;
    if json {
        let ratios: Vec<f64> = records.iter().filter(|r| r.success).filter_map(|r| r.ratio).collect();
        let scenarios: Vec<serde_json::Value> = per_scenario
            .iter()
            .flat_map(|(name, rows)| {
                rows.iter()
                    .map(move |row| serde_json::json!({ "scenario": name, "summary": row }))
            })
            .collect();
        outln!(
            "{}",
            serde_json::json!({
                "episodes": records.len(),
                "success_rate": success,
                "paper_sr": records.iter().map(|r| r.paper_sr).sum::<f64>() / n,
                "mean_ratio": (!ratios.is_empty()).then(|| ratios.iter().sum::<f64>() / ratios.len() as f64),
                "mean_decision_ms": decision_ms,
                "collisions": records.iter().filter(|r| r.collisions > 0).count(),
                "rows": rows,
                "scenarios": scenarios,
            })
        )?;
        return Ok(());
    }
    out!("{}", table(&rows))?;
    for (name, rows) in &per_scenario {
        outln!("\n{name}\n{}", table(rows))?;
    }
    eprintln!(
        "{} episodes: success {:.1} %, mean decision {:.3} ms",
        records.len(),
        100.0 * success,
        decision_ms
    );
    Ok(())
}
