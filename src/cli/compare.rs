//! `gundamq compare`: every planner in both modes on the same scenarios.

use anyhow::Context;
use clap::Args;
use gundamq::env::Mode;
use gundamq::episode::EpisodeRecord;
use gundamq::experiment::compare::{
    results_csv, results_json, run_compare, summarize, table, timings_csv, CompareConfig, Method,
};
use gundamq::experiment::pictures::scenario_svg;
use gundamq::experiment::suite::{default_suite, ScenarioSpec};
use gundamq::io::write_file_atomic;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Shipped world names, scenario files, dynamic:DENSITY or dynamic:WORLD (obstacles appearing during
    /// the run); default: every shipped world.
    pub scenarios: Vec<String>,
    /// Comma-separated algorithms (as `plan --algo`, and gundamq); default: all seven planners and gundamq.
    #[arg(long, value_delimiter = ',')]
    pub algos: Option<Vec<Method>>,
    /// The GundamQ model (FILE.bpk beside FILE.json); default: the shipped models/gundamq-default.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Comma-separated modes: grid, continuous.
    #[arg(long, value_delimiter = ',', default_value = "grid,continuous")]
    pub modes: Vec<Mode>,
    /// Seeds 0..N per scenario, algorithm and mode.
    #[arg(long, default_value_t = 5)]
    pub seeds: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output folder.
    #[arg(long, default_value = "out/compare")]
    pub out: PathBuf,
    /// Plan once and never replan (the non-replanning baseline).
    #[arg(long)]
    pub no_replan: bool,
    /// Smooth grid planners' paths by line of sight in continuous mode.
    #[arg(long)]
    pub smooth: bool,
    /// GundamQ's evaluation ε: the share of random actions (0 = greedy; DQN's protocol: 0.05).
    #[arg(long, default_value_t = gundamq::agent::model::EVAL_EPSILON)]
    pub epsilon: f64,
    /// GundamQ's loop escape: Q-value subtracted per earlier entry into the cell a move leads to
    /// (and per weighted mean entry around it, σ = 1.5 m, weight 8); 0 = the network alone.
    #[arg(long, default_value_t = gundamq::agent::model::REVISIT_PENALTY)]
    pub revisit_penalty: f32,
    /// Print exactly one JSON object with the summary rows.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: CompareArgs) -> anyhow::Result<()> {
    let specs: Vec<ScenarioSpec> = if args.scenarios.is_empty() {
        default_suite()?
    } else {
        args.scenarios
            .iter()
            .map(|s| ScenarioSpec::parse(s))
            .collect::<Result<_, _>>()?
    };
    if args.seeds == 0 {
        anyhow::bail!("--seeds must be at least 1");
    }
    let mut cfg = CompareConfig {
        algos: args.algos.clone().unwrap_or_else(Method::all),
        modes: args.modes.clone(),
        seeds: args.seeds,
        ..Default::default()
    };
    if cfg.algos.contains(&Method::GundamQ) {
        cfg.policy = Some(std::sync::Arc::new(super::load_policy(
            args.model.as_deref(),
            args.epsilon,
            args.revisit_penalty,
        )?));
    }
    cfg.nav.replanning = !args.no_replan;
    cfg.nav.smooth = args.smooth;
    let total = specs.len() * cfg.algos.len() * cfg.modes.len() * cfg.seeds as usize;
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes {elapsed} (eta {eta})").expect("valid template"),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()?;
    let t0 = Instant::now();
    let records = pool.install(|| run_compare(&specs, &cfg, &|| bar.inc(1)))?;
    bar.finish_and_clear();
    let wall = t0.elapsed().as_secs_f64();
    write_outputs(&args.out, &specs, &records, &cfg, wall)?;
    let rows = summarize(&records, &cfg);
    if args.json {
        outln!("{}", serde_json::json!({ "rows": rows }))?;
        return Ok(());
    }
    out!("{}", table(&rows))?;
    eprintln!(
        "{} episodes in {:.1} s; results.csv, results.json, timings.csv, summary.md and one SVG per scenario in {}",
        records.len(),
        t0.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}

/// Writes `results.csv`, `timings.csv`, `results.json`, `summary.md` and
/// one SVG per scenario into `out_dir`; `wall` is the run's seconds.
fn write_outputs(
    out_dir: &std::path::Path,
    specs: &[ScenarioSpec],
    records: &[EpisodeRecord],
    cfg: &CompareConfig,
    wall: f64,
) -> anyhow::Result<()> {
    let rows = summarize(records, cfg);
    std::fs::create_dir_all(out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    let out = |name: &str| out_dir.join(name);
    write_file_atomic(&out("results.csv"), results_csv(records).as_bytes())?;
    write_file_atomic(&out("timings.csv"), timings_csv(records).as_bytes())?;
    write_file_atomic(
        &out("results.json"),
        serde_json::to_string_pretty(&results_json(records))?.as_bytes(),
    )?;
    let mut md = format!(
        "# gundamq compare\n\n{} scenarios × {} algorithms × {} modes × {} seeds = {} episodes in {:.1} s.\n\n{}\n",
        specs.len(),
        cfg.algos.len(),
        cfg.modes.len(),
        cfg.seeds,
        records.len(),
        wall,
        table(&rows)
    );
    md += "\nsuccess: reached the goal without collision before the time limit. paper SR: min(1, L_valid / L_optimal) \
           with L_valid read as valid progress, L_optimal minus the optimal remaining distance from where the episode \
           ended (1 on success). length, ratio (to the 8-connected octile optimum on the C-space grid), smoothness \
           (sum of absolute heading changes), jerk (mean ‖Δ²a‖: measured accelerations in m/s² in continuous mode, \
           cell displacements in grid mode) and std (of the length) are over successful episodes; time is the mean \
           planning time per plan. Continuous paths cut corners, so their ratio can be below 1.\n\n## Per scenario\n\n";
    for spec in specs {
        let name = spec.name();
        let mine: Vec<EpisodeRecord> = records.iter().filter(|r| r.scenario == name).cloned().collect();
        md += &format!("### {name}\n\n{}\n", table(&summarize(&mine, cfg)));
        write_scenario_svg(spec, &mine, cfg, &out(&format!("{}.svg", file_safe(&name))))?;
    }
    write_file_atomic(&out("summary.md"), md.as_bytes())?;
    Ok(())
}

fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Every algorithm's seed-0 trajectory in each mode over the scenario.
fn write_scenario_svg(
    spec: &ScenarioSpec,
    records: &[EpisodeRecord],
    cfg: &CompareConfig,
    path: &std::path::Path,
) -> anyhow::Result<()> {
    let svg = scenario_svg(spec, records, &cfg.algos, &cfg.modes, cfg.first_seed)?;
    write_file_atomic(path, svg.as_bytes())?;
    Ok(())
}
