//! The paper's Tables I–IV and figures from one call, our measured numbers
//! beside the paper's, written into a report folder.
//!
//! - [`table1`]: the four static maps, GundamQ vs A*, Dijkstra, BFS, RRT,
//!   RRT* (RRT-family over 5 seeds as in the paper, and over more beside).
//! - [`table2`]: the ablations A1–A3 against the full network, and the DQN
//!   and D3QN + PER baselines, all trained by `gundamq train` with the same
//!   budget and protocol (`models/ablation/`, trained here when missing).
//! - [`table3`]: the dynamic protocol at 15 % density, GundamQ vs A*
//!   (replanning), RRT, Adaptive A* and D* Lite.
//! - [`table4`]: success vs density 5 / 15 / 25 / 35 % in the dynamic
//!   protocol.
//!
//! Every table is in both modes, with the honest success rate beside the
//! paper's SR formula, and the episodes and seeds under it. Every number
//! in the report is computed from the episode records or read from
//! [`paper`]; [`readme`] states which of the paper's claims hold.

pub mod figures;
pub mod paper;
pub mod readme;
pub mod table1;
pub mod table2;
pub mod table3;
pub mod table4;

use super::compare::{run_compare, CompareConfig, Method};
use super::suite::ScenarioSpec;
use crate::agent::model::Policy;
use crate::env::Mode;
use crate::episode::EpisodeRecord;
use crate::io::OutputSet;
use crate::Result;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// What to run.
#[derive(Clone, Debug)]
pub struct ReproduceConfig {
    /// Fewer seeds (and, for missing ablation models, fewer training steps).
    pub quick: bool,
    pub out: PathBuf,
    /// Where `gundamq-default.bpk` and `ablation/` are.
    pub models: PathBuf,
    /// The commit the numbers come from (recorded in the report).
    pub commit: String,
    /// Training steps for ablation models that are missing (default 25 000, quick 2 000).
    pub train_steps: Option<usize>,
}

/// What the run measured, for the caller and the tests.
#[derive(Clone, Debug, Default)]
pub struct ReproduceReport {
    /// (stage, episodes, wall s).
    pub stages: Vec<(String, usize, f64)>,
    pub files: Vec<PathBuf>,
}

/// How many seeds each table runs.
#[derive(Clone, Copy, Debug)]
pub struct Seeds {
    /// Table I (and Table II's fixed maps run seed 0 only).
    pub table1: u64,
    /// Table I's RRT-family rows over more seeds.
    pub rrt: u64,
    /// Table II's held-out random maps.
    pub random: u64,
    /// Tables III and IV.
    pub dynamic: u64,
}

impl Seeds {
    pub fn new(quick: bool) -> Seeds {
        if quick {
            Seeds {
                table1: 2,
                rrt: 4,
                random: 3,
                dynamic: 3,
            }
        } else {
            Seeds {
                table1: 5,
                rrt: 20,
                random: 50,
                dynamic: 20,
            }
        }
    }
}

/// The paper's four static maps, in its order.
pub const MAPS: [&str; 4] = ["maze", "simple", "complex", "spiral"];

/// The report being written: its folder, the stages run so far and the
/// files written, and the log of progress lines.
pub struct Run<'a> {
    pub cfg: &'a ReproduceConfig,
    /// The report folder's files, swapped in whole at the end.
    pub set: OutputSet,
    pub seeds: Seeds,
    pub report: ReproduceReport,
    log: &'a mut dyn FnMut(&str),
}

impl Run<'_> {
    /// Runs `methods` in both modes on `specs` over `seeds` seeds, as stage `name`.
    pub fn stage(
        &mut self,
        name: &str,
        specs: &[ScenarioSpec],
        methods: &[Method],
        seeds: u64,
        policy: &Arc<Policy>,
    ) -> Result<Vec<EpisodeRecord>> {
        let t0 = Instant::now();
        let c = CompareConfig {
            algos: methods.to_vec(),
            modes: Mode::ALL.to_vec(),
            seeds,
            policy: Some(policy.clone()),
            ..Default::default()
        };
        let records = run_compare(specs, &c, &|| {})?;
        let wall = t0.elapsed().as_secs_f64();
        self.log(&format!("{name}: {} episodes in {wall:.1} s", records.len()));
        self.report.stages.push((name.to_string(), records.len(), wall));
        Ok(records)
    }

    pub fn log(&mut self, line: &str) {
        (self.log)(line)
    }

    /// Writes `name` into the report's output set.
    pub fn write(&mut self, name: &str, text: &str) -> Result<()> {
        self.write_bytes(name, text.as_bytes())
    }

    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        self.set.write(name, bytes)?;
        self.report.files.push(self.set.final_path(name));
        Ok(())
    }

    /// A figure as SVG and, beside it, PNG at 2 px per SVG unit.
    pub fn figure(&mut self, name: &str, svg: &str) -> Result<()> {
        self.write(name, svg)?;
        let png = std::path::Path::new(name).with_extension("png");
        self.write_bytes(&png.to_string_lossy(), &crate::render::png::svg_to_png(svg, 2.0)?)
    }
}

/// Runs every stage and writes the report.
pub fn reproduce(cfg: &ReproduceConfig, log: &mut dyn FnMut(&str)) -> Result<ReproduceReport> {
    let t_all = Instant::now();
    let mut run = Run {
        set: OutputSet::create(&cfg.out, std::slice::from_ref(&cfg.models))?,
        cfg,
        seeds: Seeds::new(cfg.quick),
        report: ReproduceReport::default(),
        log,
    };
    if !crate::render::png::fonts_found() {
        run.log("no system fonts found: the PNG figures are drawn without their labels (the SVGs have them)");
    }
    let default_model = cfg.models.join("gundamq-default.bpk");
    let policy = Arc::new(if default_model.exists() {
        Policy::load(&default_model)?
    } else {
        Policy::shipped()?
    });
    let variants = table2::models(&mut run)?;
    let maps: Vec<ScenarioSpec> = MAPS.iter().map(|m| ScenarioSpec::parse(m)).collect::<Result<_>>()?;

    let t1 = table1::Table1::run(&mut run, &maps, &policy)?;
    let fine = cfg.models.join(table2::REFERENCE_MODEL);
    let reference = match fine.exists() {
        true => Some(Arc::new(Policy::load(&fine)?)),
        false => None,
    };
    let t2 = table2::Table2::run(&mut run, &maps, &variants, (&policy, reference))?;
    let dynamic = table4::Table4::run(&mut run, &policy)?;
    let t3 = table3::Table3::of(&dynamic, run.seeds.dynamic)?;
    let tables = [t1.markdown(), t2.markdown(), t3.markdown(), dynamic.markdown()];
    run.write("table1.md", &tables[0])?;
    run.write("table1.csv", &t1.csv())?;
    run.write("table2.md", &tables[1])?;
    run.write("table2.csv", &t2.csv())?;
    run.write("table3.md", &tables[2])?;
    run.write("table3.csv", &t3.csv())?;
    run.write("table4.md", &tables[3])?;
    run.write("table4.csv", &dynamic.csv())?;

    let curve = figures::write_all(&mut run, &maps, &t1, &t3, &dynamic)?;
    let claims = [t1.claims(), t2.claims(), t3.claims(), dynamic.claims()].concat();
    let resolution = maps[0].scenario(0)?.resolution;
    let text = readme::text(&run, &policy, &claims, curve, t_all.elapsed().as_secs_f64(), resolution);
    run.write("README.md", &(text + "\n" + &tables.join("\n")))?;
    run.set.commit()?;
    Ok(run.report)
}

/// `v` to `d` decimals, or a dash.
pub(crate) fn fmt(v: Option<f64>, d: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.d$}"))
}

/// A share as a percentage to one decimal.
pub(crate) fn pct(v: f64) -> String {
    format!("{:.1}", 100.0 * v)
}

/// The paper's value `i` of a row, or a dash where the paper has no row.
pub(crate) fn paper_cell<const N: usize>(p: Option<[f64; N]>, i: usize) -> String {
    p.map_or("–".into(), |v| format!("{}", v[i]))
}

/// `**holds**` or `**does not hold**`.
/// The greedy baselines every table runs beside GundamQ
/// ([`crate::agent::greedy`]).
pub(crate) const BASELINES: [Method; 2] = [Method::Greedy, Method::GreedyEscape];

/// What the network adds over the greedy rule, in words: GundamQ's
/// success (with its loop escape) against greedy-escape's (the same
/// escape on the rule) and greedy's (the rule alone), in `mode`.
pub(crate) fn over_greedy(table: &str, mode: Mode, gundamq: f64, greedy: f64, escape: f64) -> String {
    let d = 100.0 * (gundamq - escape);
    format!(
        "{table}, {mode} mode: what the network adds over the greedy rule — GundamQ {} %, greedy + escape {} %, \
         greedy {} %: {d:+.1} points against the greedy rule with the same loop escape.",
        pct(gundamq),
        pct(escape),
        pct(greedy),
    )
}

pub(crate) fn holds(b: bool) -> &'static str {
    if b {
        "**holds**"
    } else {
        "**does not hold**"
    }
}
