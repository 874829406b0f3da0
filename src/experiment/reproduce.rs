//! The paper's Tables I–IV and figures from one call, our measured numbers
//! beside the paper's, written into a report folder.
//!
//! - Table I: the four static maps, GundamQ vs A*, Dijkstra, BFS, RRT, RRT*
//!   (RRT-family over 5 seeds as in the paper, and over more beside).
//! - Table II: the ablations A1–A3 against the full network, and the DQN
//!   and D3QN + PER baselines, all trained by `gundamq train` with the same
//!   budget and protocol (`models/ablation/`, trained here when missing).
//! - Table III: the dynamic protocol at 15 % density, GundamQ vs A*
//!   (replanning), RRT, Adaptive A* and D* Lite.
//! - Table IV: success vs density 5 / 15 / 25 / 35 % in the dynamic protocol.
//!
//! Every table is in both modes, with the honest success rate beside the
//! paper's SR formula, and the episodes and seeds under it.

use super::compare::{run_compare, summarize, CompareConfig, Method, SummaryRow};
use super::pictures::scenario_svg;
use super::suite::ScenarioSpec;
use super::training::{train, RunFiles, TrainConfig};
use crate::agent::model::Policy;
use crate::agent::network::Variant;
use crate::env::Mode;
use crate::episode::EpisodeRecord;
use crate::io::write_file_atomic;
use crate::plan::Algorithm;
use crate::render::chart::{bar_chart, line_chart, Series};
use crate::render::world_svg::PALETTE;
use crate::{Error, Result};
use std::fmt::Write;
use std::path::{Path, PathBuf};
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

/// The paper's numbers, as printed.
mod paper {
    /// Table I: SR %, length, ratio, time ms, smoothness, std.
    pub const TABLE1: [(&str, [f64; 6]); 6] = [
        ("gundamq", [94.2, 21.6, 1.1, 0.2, 2.1, 3.2]),
        ("astar", [88.1, 20.8, 1.0, 1.2, 1.8, 4.1]),
        ("dijkstra", [85.7, 20.5, 1.0, 2.2, 1.6, 5.2]),
        ("bfs", [83.4, 22.3, 1.1, 3.5, 2.4, 6.1]),
        ("rrt", [76.8, 28.4, 1.4, 8.7, 5.2, 12.3]),
        ("rrt-star", [79.3, 26.7, 1.4, 15.6, 4.8, 11.1]),
    ];
    /// Table II: steps, time ms, SR %.
    pub const TABLE2: [(&str, [f64; 3]); 4] = [
        ("full", [18.4, 0.23, 94.2]),
        ("a1", [25.7, 0.41, 86.8]),
        ("a2", [28.9, 0.38, 81.5]),
        ("a3", [31.2, 0.35, 78.9]),
    ];
    /// Table III: SR %, length, time s, ratio.
    pub const TABLE3: [(&str, [f64; 4]); 4] = [
        ("gundamq", [87.6, 24.6, 1.6, 1.15]),
        ("astar", [72.3, 31.4, 2.8, 1.08]),
        ("rrt", [68.9, 35.2, 3.4, 1.42]),
        ("adaptive-astar", [75.8, 29.7, 2.1, 1.12]),
    ];
    /// Table IV: density % → SR % of ours (GundamQ), A*, RRT.
    pub const TABLE4: [(f64, [f64; 3]); 4] = [
        (5.0, [94.2, 86.1, 82.3]),
        (15.0, [87.6, 72.3, 68.9]),
        (25.0, [78.4, 58.7, 52.1]),
        (35.0, [71.9, 41.2, 38.6]),
    ];
}

const MODES: [Mode; 2] = [Mode::Grid, Mode::Continuous];
const MAPS: [&str; 4] = ["maze", "simple", "complex", "spiral"];
const DENSITIES: [f64; 4] = [0.05, 0.15, 0.25, 0.35];

/// What the run measured, for the caller and the tests.
#[derive(Clone, Debug, Default)]
pub struct ReproduceReport {
    /// (stage, episodes, wall s).
    pub stages: Vec<(String, usize, f64)>,
    pub files: Vec<PathBuf>,
}

fn fmt(v: Option<f64>, d: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.d$}"))
}

fn pct(v: f64) -> String {
    format!("{:.1}", 100.0 * v)
}

/// The paper's value `i` of a row, or a dash where the paper has no row.
fn paper_cell<const N: usize>(p: Option<[f64; N]>, i: usize) -> String {
    p.map_or("–".into(), |v| format!("{}", v[i]))
}

fn paper_of<const N: usize>(table: &[(&str, [f64; N])], name: &str) -> Option<[f64; N]> {
    table.iter().find(|(n, _)| *n == name).map(|(_, v)| *v)
}

fn row_of<'a>(rows: &'a [SummaryRow], algo: &str, mode: Mode) -> Option<&'a SummaryRow> {
    rows.iter().find(|r| r.method.name() == algo && r.mode == mode)
}

/// Runs every stage and writes the report.
pub fn reproduce(cfg: &ReproduceConfig, log: &mut dyn FnMut(&str)) -> Result<ReproduceReport> {
    let t_all = Instant::now();
    let out = &cfg.out;
    let figures = out.join("figures");
    std::fs::create_dir_all(&figures).map_err(|e| Error::io(&figures, e))?;
    let mut report = ReproduceReport::default();
    let (seeds, rrt_seeds, random_seeds, dynamic_seeds) = if cfg.quick { (2, 4, 3, 3) } else { (5, 20, 50, 20) };
    let write = |report: &mut ReproduceReport, name: &str, text: &str| -> Result<()> {
        let path = out.join(name);
        write_file_atomic(&path, text.as_bytes())?;
        report.files.push(path);
        Ok(())
    };
    // A figure as SVG and, beside it, PNG at 2 px per SVG unit.
    let figure = |report: &mut ReproduceReport, name: &str, svg: &str| -> Result<()> {
        write(report, name, svg)?;
        let path = out.join(name).with_extension("png");
        write_file_atomic(&path, &crate::render::png::svg_to_png(svg, 2.0)?)?;
        report.files.push(path);
        Ok(())
    };
    if !crate::render::png::fonts_found() {
        log("no system fonts found: the PNG figures are drawn without their labels (the SVGs have them)");
    }

    // ---- models
    let default_model = cfg.models.join("gundamq-default.bpk");
    let policy = Arc::new(if default_model.exists() {
        Policy::load(&default_model)?
    } else {
        Policy::shipped()?
    });
    let mut variants = Vec::new();
    // Table II's rows: the full network, its three ablations, the two baselines.
    for v in Variant::ALL {
        let path = cfg.models.join("ablation").join(format!("gundamq-{}.bpk", v.name()));
        let path = if path.exists() {
            path
        } else {
            let steps = cfg.train_steps.unwrap_or(if cfg.quick { 2_000 } else { 25_000 });
            log(&format!(
                "training ablation {} ({steps} steps; models/ablation lacks it)",
                v.name()
            ));
            let t0 = Instant::now();
            let files = RunFiles::new(&out.join("models"), &format!("gundamq-{}", v.name()));
            let _ = std::fs::remove_dir_all(&files.checkpoint);
            // Last snapshots, no validation: the protocol of models/ablation/.
            let command = format!(
                "gundamq train --variant {} --steps {steps} --seed 0 --validate-every 0",
                v.name()
            );
            let mut train_cfg = TrainConfig::new(Mode::Grid, v, steps, 0);
            train_cfg.validation.every = 0;
            train(&train_cfg, &files, false, &command, &mut |_| {})?;
            report
                .stages
                .push((format!("train {}", v.name()), 0, t0.elapsed().as_secs_f64()));
            files.model
        };
        variants.push((v, Arc::new(Policy::load(&path)?)));
    }

    let mut stage = |report: &mut ReproduceReport,
                     name: &str,
                     specs: &[ScenarioSpec],
                     methods: Vec<Method>,
                     seeds: u64,
                     policy: &Arc<Policy>|
     -> Result<Vec<EpisodeRecord>> {
        let t0 = Instant::now();
        let c = CompareConfig {
            algos: methods,
            modes: MODES.to_vec(),
            seeds,
            policy: Some(policy.clone()),
            ..Default::default()
        };
        let records = run_compare(specs, &c, &|| {})?;
        let wall = t0.elapsed().as_secs_f64();
        log(&format!("{name}: {} episodes in {wall:.1} s", records.len()));
        report.stages.push((name.to_string(), records.len(), wall));
        Ok(records)
    };
    let planner = |a: Algorithm| Method::Planner(a);
    let maps: Vec<ScenarioSpec> = MAPS.iter().map(|m| ScenarioSpec::parse(m)).collect::<Result<_>>()?;

    // ---- Table I
    let t1_methods = vec![
        Method::GundamQ,
        planner(Algorithm::Astar),
        planner(Algorithm::Dijkstra),
        planner(Algorithm::Bfs),
        planner(Algorithm::Rrt),
        planner(Algorithm::RrtStar),
    ];
    let t1 = stage(&mut report, "Table I", &maps, t1_methods.clone(), seeds, &policy)?;
    let rrt_methods = vec![planner(Algorithm::Rrt), planner(Algorithm::RrtStar)];
    let t1_more = stage(
        &mut report,
        "Table I (RRT, more seeds)",
        &maps,
        rrt_methods.clone(),
        rrt_seeds,
        &policy,
    )?;
    let summary = |records: &[EpisodeRecord], methods: &[Method], seeds: u64| {
        summarize(
            records,
            &CompareConfig {
                algos: methods.to_vec(),
                modes: MODES.to_vec(),
                seeds,
                ..Default::default()
            },
        )
    };
    let rows1 = summary(&t1, &t1_methods, seeds);
    let rows1_more = summary(&t1_more, &rrt_methods, rrt_seeds);
    let mut md1 = String::from(
        "## Table I — static maps (maze, simple, complex, spiral)\n\n\
         | algorithm | mode | episodes | success % | paper-SR % | SR % (paper) | length m | (paper) | ratio | (paper) | time ms | (paper) | smoothness rad | (paper) | std m | (paper) |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut csv1 =
        String::from("algo,mode,episodes,success,paper_sr,length,ratio,time_ms,smoothness,std,paper_sr_published\n");
    let push1 = |md: &mut String, csv: &mut String, r: &SummaryRow, label: &str| {
        let p = paper_of(&paper::TABLE1, r.method.name());
        let pv = |i: usize| paper_cell(p, i);
        let _ = writeln!(
            md,
            "| {label} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3} | {} | {} | {} | {} | ±{} |",
            r.mode.name(),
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
        let _ = writeln!(
            csv,
            "{label},{},{},{:.4},{:.4},{},{},{:.4},{},{},{}",
            r.mode.name(),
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
    };
    for r in &rows1 {
        push1(&mut md1, &mut csv1, r, r.method.name());
    }
    for r in &rows1_more {
        push1(&mut md1, &mut csv1, r, &format!("{} ({rrt_seeds} seeds)", r.method));
    }
    let _ = write!(
        md1,
        "\n{} episodes: 4 maps × {} methods × 2 modes × seeds 0–{} (A*, Dijkstra and BFS are deterministic on a static \
         map, so their seeds repeat one episode; GundamQ's differ by the draws of its evaluation ε), plus RRT and RRT* over seeds 0–{}. Time: planning time per \
         plan (planners) or per decision (GundamQ). Smoothness: sum of absolute heading changes. std: of the length. \
         The paper's Std Dev is of its success rate.\n",
        t1.len() + t1_more.len(),
        t1_methods.len(),
        seeds - 1,
        rrt_seeds - 1
    );
    write(&mut report, "table1.md", &md1)?;
    write(&mut report, "table1.csv", &csv1)?;

    // ---- Table II
    let random = ScenarioSpec::RandomMap {
        density: 0.15,
        size: 20,
    };
    let mut md2 = String::from(
        "## Table II — ablations and baselines (the four maps and held-out random 15 % maps)\n\n\
         | variant | mode | episodes | steps | (paper) | time ms | (paper) | success % | paper-SR % | SR % (paper) |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut csv2 = String::from("variant,mode,episodes,steps,time_ms,success,paper_sr,paper_sr_published\n");
    let mut t2_records = 0;
    let mut rows2 = Vec::new();
    for (v, p) in &variants {
        let fixed = stage(
            &mut report,
            &format!("Table II {} maps", v.name()),
            &maps,
            vec![Method::GundamQ],
            1,
            p,
        )?;
        let rand = stage(
            &mut report,
            &format!("Table II {} random", v.name()),
            std::slice::from_ref(&random),
            vec![Method::GundamQ],
            random_seeds,
            p,
        )?;
        let all: Vec<EpisodeRecord> = fixed.into_iter().chain(rand).collect();
        t2_records += all.len();
        for mode in MODES {
            let eps: Vec<&EpisodeRecord> = all.iter().filter(|r| r.mode == mode).collect();
            let ok: Vec<&&EpisodeRecord> = eps.iter().filter(|r| r.success).collect();
            let n = eps.len().max(1) as f64;
            let steps = (!ok.is_empty()).then(|| ok.iter().map(|r| r.plans as f64).sum::<f64>() / ok.len() as f64);
            let time = eps.iter().map(|r| r.planning_ms).sum::<f64>() / n;
            let success = ok.len() as f64 / n;
            let psr = eps.iter().map(|r| r.paper_sr).sum::<f64>() / n;
            let p = paper_of(&paper::TABLE2, v.name());
            let pv = |i: usize| paper_cell(p, i);
            let _ = writeln!(
                md2,
                "| {} | {} | {} | {} | {} | {time:.3} | {} | {} | {} | {} |",
                v.name(),
                mode.name(),
                eps.len(),
                fmt(steps, 1),
                pv(0),
                pv(1),
                pct(success),
                pct(psr),
                pv(2)
            );
            let _ = writeln!(
                csv2,
                "{},{},{},{},{time:.4},{success:.4},{psr:.4},{}",
                v.name(),
                mode.name(),
                eps.len(),
                fmt(steps, 2),
                pv(2)
            );
            rows2.push((v.name(), mode, success));
        }
    }
    let cards: Vec<String> = variants
        .iter()
        .map(|(v, p)| {
            let chosen = p.card.selected.as_ref().map_or(String::from("last snapshot"), |s| {
                format!("snapshot of step {} (validation {} %)", s.step, pct(s.success_rate))
            });
            format!(
                "{} ({} steps, {:.0} s, {chosen})",
                v.name(),
                p.card.steps,
                p.card.wall_s
            )
        })
        .collect();
    let _ = write!(
        md2,
        "\n{t2_records} episodes: each variant on the 4 maps (seed 0) and on random 20×20 maps at 15 % \
         density, seeds 0–{} (held out: training maps use seeds from 2^40), both modes. Steps: decisions per successful \
         episode (0.25 m moves in grid mode, cell moves in continuous mode); time: per decision. Every variant \
         decides with the loop escape (revisit penalty {}); the last snapshot of a 25 000-step run is a lottery \
         (the full network's is 7 % on validation, the shipped validated one 55 %), so these rows cannot rank \
         variants that close. Models: {}.\n",
        random_seeds - 1,
        crate::agent::model::REVISIT_PENALTY,
        cards.join(", ")
    );
    write(&mut report, "table2.md", &md2)?;
    write(&mut report, "table2.csv", &csv2)?;

    // ---- Tables III and IV: the dynamic protocol
    let t3_methods = vec![
        Method::GundamQ,
        planner(Algorithm::Astar),
        planner(Algorithm::Rrt),
        planner(Algorithm::AdaptiveAstar),
        planner(Algorithm::DstarLite),
    ];
    let mut dynamic: Vec<(f64, Vec<EpisodeRecord>)> = Vec::new();
    for d in DENSITIES {
        let methods = if d == 0.15 {
            t3_methods.clone()
        } else {
            vec![Method::GundamQ, planner(Algorithm::Astar), planner(Algorithm::Rrt)]
        };
        let spec = ScenarioSpec::Dynamic { density: d };
        let recs = stage(
            &mut report,
            &format!("dynamic {:.0} %", d * 100.0),
            &[spec],
            methods,
            dynamic_seeds,
            &policy,
        )?;
        dynamic.push((d, recs));
    }
    let t3 = &dynamic[1].1;
    let rows3 = summary(t3, &t3_methods, dynamic_seeds);
    let mut md3 = String::from(
        "## Table III — dynamic environment (20×20 random map at 15 %, six obstacles appearing during the run)\n\n\
         | algorithm | mode | episodes | success % | paper-SR % | SR % (paper) | length m | (paper) | time s | (paper) | ratio | (paper) |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut csv3 = String::from("algo,mode,episodes,success,paper_sr,length,time_s,ratio,paper_sr_published\n");
    for r in &rows3 {
        let ok: Vec<&EpisodeRecord> = t3
            .iter()
            .filter(|e| e.method == r.method && e.mode == r.mode && e.success)
            .collect();
        let time = (!ok.is_empty()).then(|| ok.iter().map(|e| e.sim_time).sum::<f64>() / ok.len() as f64);
        let p = paper_of(&paper::TABLE3, r.method.name());
        let pv = |i: usize| paper_cell(p, i);
        let _ = writeln!(
            md3,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.method,
            r.mode.name(),
            r.episodes,
            pct(r.success_rate),
            pct(r.paper_sr),
            pv(0),
            fmt(r.mean_length, 2),
            pv(1),
            fmt(time, 1),
            pv(2),
            fmt(r.mean_ratio, 3),
            pv(3)
        );
        let _ = writeln!(
            csv3,
            "{},{},{},{:.4},{:.4},{},{},{},{}",
            r.method,
            r.mode.name(),
            r.episodes,
            r.success_rate,
            r.paper_sr,
            fmt(r.mean_length, 4),
            fmt(time, 4),
            fmt(r.mean_ratio, 4),
            pv(0)
        );
    }
    let _ = write!(
        md3,
        "\n{} episodes: seeds 0–{}, each seed a different map and appearing obstacles, both modes. Time: simulated \
         time to the goal over successful episodes (the paper's unit is s). Planners replan every 1 s (5 s for RRT) \
         and when the path ahead is blocked.\n",
        t3.len(),
        dynamic_seeds - 1
    );
    write(&mut report, "table3.md", &md3)?;
    write(&mut report, "table3.csv", &csv3)?;

    let t4_methods = [Method::GundamQ, planner(Algorithm::Astar), planner(Algorithm::Rrt)];
    let mut md4 = String::from(
        "## Table IV — success vs obstacle density (dynamic protocol)\n\n\
         | density % | mode | GundamQ % | (paper) | A* % | (paper) | RRT % | (paper) |\n|---:|---|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut csv4 = String::from("density,mode,gundamq,astar,rrt\n");
    let mut density_points: Vec<(Method, Mode, Vec<[f64; 2]>)> = Vec::new();
    for (m, method) in t4_methods.iter().enumerate() {
        for mode in MODES {
            let pts = dynamic
                .iter()
                .filter_map(|(d, recs)| {
                    let eps: Vec<_> = recs.iter().filter(|r| r.method == *method && r.mode == mode).collect();
                    (!eps.is_empty()).then(|| {
                        [
                            d * 100.0,
                            100.0 * eps.iter().filter(|r| r.success).count() as f64 / eps.len() as f64,
                        ]
                    })
                })
                .collect();
            density_points.push((*method, mode, pts));
            let _ = m;
        }
    }
    let mut t4_episodes = 0;
    for (k, (d, recs)) in dynamic.iter().enumerate() {
        t4_episodes += recs.iter().filter(|r| t4_methods.contains(&r.method)).count();
        for mode in MODES {
            let sr = |m: &Method| {
                let eps: Vec<_> = recs.iter().filter(|r| r.method == *m && r.mode == mode).collect();
                eps.iter().filter(|r| r.success).count() as f64 / eps.len().max(1) as f64
            };
            let p = paper::TABLE4[k].1;
            let _ = writeln!(
                md4,
                "| {:.0} | {} | {} | {} | {} | {} | {} | {} |",
                d * 100.0,
                mode.name(),
                pct(sr(&t4_methods[0])),
                p[0],
                pct(sr(&t4_methods[1])),
                p[1],
                pct(sr(&t4_methods[2])),
                p[2]
            );
            let _ = writeln!(
                csv4,
                "{},{},{:.4},{:.4},{:.4}",
                d,
                mode.name(),
                sr(&t4_methods[0]),
                sr(&t4_methods[1]),
                sr(&t4_methods[2])
            );
        }
    }
    let _ = write!(
        md4,
        "\n{t4_episodes} episodes: each density × 3 methods × 2 modes × seeds 0–{} (honest success: goal reached without \
         collision within 200 s). The paper's \"Ours\" column is GundamQ.\n",
        dynamic_seeds - 1
    );
    write(&mut report, "table4.md", &md4)?;
    write(&mut report, "table4.csv", &csv4)?;

    // ---- figures
    let names: Vec<&str> = t1_methods.iter().map(|m| m.name()).collect();
    let sr_series = |mode: Mode, colour: &'static str, dashed: bool| Series {
        name: if mode == Mode::Grid {
            "ours, grid"
        } else {
            "ours, continuous"
        },
        colour,
        dashed,
        values: names
            .iter()
            .map(|n| row_of(&rows1, n, mode).map(|r| 100.0 * r.success_rate))
            .collect(),
        points: vec![],
    };
    let published = Series {
        name: "paper",
        colour: "#999999",
        dashed: false,
        values: names
            .iter()
            .map(|n| paper_of(&paper::TABLE1, n).map(|v| v[0]))
            .collect(),
        points: vec![],
    };
    let fig4 = bar_chart(
        "Success rate on the four static maps (Table I; paper's Fig. 4)",
        "success %",
        100.0,
        &names,
        &[
            sr_series(Mode::Grid, PALETTE[0], false),
            sr_series(Mode::Continuous, PALETTE[1], false),
            published,
        ],
    );
    figure(&mut report, "figures/success-rate.svg", &fig4)?;
    let density_series: Vec<Series> = density_points
        .iter()
        .enumerate()
        .map(|(i, (m, mode, pts))| Series {
            name: Box::leak(format!("{} {}", m.name(), mode.name()).into_boxed_str()),
            colour: PALETTE[i / 2 % PALETTE.len()],
            dashed: *mode == Mode::Continuous,
            values: vec![],
            points: pts.clone(),
        })
        .collect();
    let density_svg = line_chart(
        "Success vs obstacle density, dynamic protocol (Table IV); dashed: continuous",
        "density %",
        "success %",
        [0.0, 40.0],
        100.0,
        &density_series,
    );
    figure(&mut report, "figures/success-vs-density.svg", &density_svg)?;
    for (spec, name) in maps.iter().zip(MAPS) {
        let mine: Vec<EpisodeRecord> = t1.iter().filter(|r| r.scenario == spec.name()).cloned().collect();
        let svg = scenario_svg(spec, &mine, &t1_methods, &MODES, 0)?;
        figure(&mut report, &format!("figures/trajectories-{name}.svg"), &svg)?;
    }
    let dyn_spec = ScenarioSpec::Dynamic { density: 0.15 };
    let svg = scenario_svg(&dyn_spec, t3, &t3_methods, &MODES, 0)?;
    figure(&mut report, "figures/trajectories-dynamic-15.svg", &svg)?;
    let curve = training_curve(&cfg.models.join("gundamq-default.episodes.csv"));
    if let Some((ret, success, max_step)) = &curve {
        let top = ret.iter().map(|p| p[1]).fold(1.0f64, f64::max);
        let svg = line_chart(
            "GundamQ training: mean return of the last 100 episodes",
            "environment steps",
            "return",
            [0.0, *max_step],
            top.ceil(),
            &[Series {
                name: "return",
                colour: PALETTE[0],
                dashed: false,
                values: vec![],
                points: ret.clone(),
            }],
        );
        figure(&mut report, "figures/training-return.svg", &svg)?;
        let svg = line_chart(
            "GundamQ training: success of the last 100 episodes (exploring)",
            "environment steps",
            "success %",
            [0.0, *max_step],
            100.0,
            &[Series {
                name: "success",
                colour: PALETTE[2],
                dashed: false,
                values: vec![],
                points: success.clone(),
            }],
        );
        figure(&mut report, "figures/training-success.svg", &svg)?;
    }

    // ---- README
    let wall = t_all.elapsed().as_secs_f64();
    let readme = readme_text(
        cfg,
        &policy,
        &report,
        wall,
        ReadmeInputs {
            rows1: &rows1,
            rows2: &rows2,
            rows3: &rows3,
            dynamic: &dynamic,
            seeds,
            rrt_seeds,
            random_seeds,
            dynamic_seeds,
            curve: curve.is_some(),
        },
    );
    write(
        &mut report,
        "README.md",
        &(readme + "\n" + &md1 + "\n" + &md2 + "\n" + &md3 + "\n" + &md4),
    )?;
    Ok(report)
}

type Curve = (Vec<[f64; 2]>, Vec<[f64; 2]>, f64);

/// Moving averages (100 episodes) of return and success vs steps from a training log.
fn training_curve(path: &Path) -> Option<Curve> {
    let text = std::fs::read_to_string(path).ok()?;
    let rows: Vec<(f64, f64, f64)> = text
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((
                f.get(1)?.parse().ok()?,
                f.get(5)?.parse().ok()?,
                f.get(8)?.parse().ok()?,
            ))
        })
        .collect();
    if rows.len() < 2 {
        return None;
    }
    let every = (rows.len() / 200).max(1);
    let (mut ret, mut success) = (Vec::new(), Vec::new());
    for i in (0..rows.len()).step_by(every) {
        let lo = i.saturating_sub(99);
        let w = &rows[lo..=i];
        let n = w.len() as f64;
        ret.push([rows[i].0, w.iter().map(|r| r.1).sum::<f64>() / n]);
        success.push([rows[i].0, 100.0 * w.iter().map(|r| r.2).sum::<f64>() / n]);
    }
    let max_step = rows.last()?.0;
    Some((ret, success, max_step))
}

struct ReadmeInputs<'a> {
    rows1: &'a [SummaryRow],
    rows2: &'a [(&'static str, Mode, f64)],
    rows3: &'a [SummaryRow],
    dynamic: &'a [(f64, Vec<EpisodeRecord>)],
    seeds: u64,
    rrt_seeds: u64,
    random_seeds: u64,
    dynamic_seeds: u64,
    curve: bool,
}

fn holds(b: bool) -> &'static str {
    if b {
        "**holds**"
    } else {
        "**does not hold**"
    }
}

fn readme_text(cfg: &ReproduceConfig, policy: &Policy, report: &ReproduceReport, wall: f64, i: ReadmeInputs) -> String {
    let mut s = String::from("# Reproducing the GundamQ paper: our numbers beside the paper's\n\n");
    let machine = super::training::machine();
    let _ = writeln!(
        s,
        "Generated by `scripts/reproduce-paper.sh{}` at commit `{}` on {machine}, in {wall:.0} s{}.\n",
        if cfg.quick { " --quick" } else { "" },
        cfg.commit,
        if cfg.quick {
            " — **quick mode: fewer seeds (and, where ablation models were missing, far fewer training steps); the \
             numbers are a smoke test, not the result**"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "Seeds: Table I 0–{} (RRT-family also 0–{}), Table II random maps 0–{}, Tables III–IV 0–{}. GundamQ model: \
         `{}` trained in {} mode, {} steps, {} episodes, {:.0} s (`{}`). Every episode is deterministic given its \
         scenario, method, mode and seed.\n",
        i.seeds - 1,
        i.rrt_seeds - 1,
        i.random_seeds - 1,
        i.dynamic_seeds - 1,
        cfg.models.join("gundamq-default.bpk").display(),
        policy.card.trained_mode,
        policy.card.steps,
        policy.card.episodes,
        policy.card.wall_s,
        policy.card.command
    );
    s.push_str("Success is honest: goal reached within tolerance, no collision, within the time limit. Paper-SR is the \
                paper's `min(1, L_valid / L_optimal)` with L_valid read as valid progress (L_optimal minus the optimal \
                remaining distance from where the episode ended), so it is 1 on success and partial credit otherwise.\n\n");
    s.push_str("| stage | episodes | wall s |\n|---|---:|---:|\n");
    for (name, n, w) in &report.stages {
        let _ = writeln!(s, "| {name} | {n} | {w:.1} |");
    }
    s.push_str("\nFigures: `figures/success-rate.svg` (Fig. 4), `figures/success-vs-density.svg`, \
                `figures/trajectories-{maze,simple,complex,spiral}.svg` (Fig. 3), `figures/trajectories-dynamic-15.svg` \
                (Fig. 5, obstacles that appeared during the run in red)");
    s.push_str(if i.curve {
        ", `figures/training-return.svg`, `figures/training-success.svg`; each with a PNG beside it.\n\n"
    } else {
        "; each with a PNG beside it.\n\n"
    });

    s.push_str("## The paper's claims against our measurements\n\n");
    let sr = |rows: &[SummaryRow], a: &str, m: Mode| row_of(rows, a, m).map_or(0.0, |r| r.success_rate);
    for mode in MODES {
        let g = sr(i.rows1, "gundamq", mode);
        let best_planner = ["astar", "dijkstra", "bfs", "rrt", "rrt-star"]
            .iter()
            .map(|a| (a, sr(i.rows1, a, mode)))
            .fold(("", 0.0), |acc, (a, v)| if v > acc.1 { (a, v) } else { acc });
        let _ = writeln!(
            s,
            "- Table I, {} mode: \"GundamQ has the highest success rate (94.2 % vs A* 88.1 %)\" — {}: GundamQ {} %, best \
             planner {} {} %.",
            mode.name(),
            holds(g >= best_planner.1),
            pct(g),
            best_planner.0,
            pct(best_planner.1)
        );
    }
    let astar_ms = row_of(i.rows1, "astar", Mode::Grid).map_or(0.0, |r| r.mean_time_ms);
    let gq_ms = row_of(i.rows1, "gundamq", Mode::Grid).map_or(0.0, |r| r.mean_time_ms);
    let _ = writeln!(
        s,
        "- Table I: \"GundamQ decides in 0.23 ms, 5.4× faster than A* (1.24 ms)\" — {}: GundamQ {gq_ms:.3} ms per \
         decision vs A* {astar_ms:.3} ms per plan on these maps (a GundamQ episode takes one decision per move, A* one \
         plan per second).",
        holds(gq_ms > 0.0 && astar_ms / gq_ms >= 5.4)
    );
    let ratio = |a: &str| row_of(i.rows1, a, Mode::Grid).and_then(|r| r.mean_ratio);
    let _ = writeln!(
        s,
        "- Table I: \"GundamQ's path ratio is 1.08, RRT-family 1.35–1.42\" — ours, grid mode: GundamQ {}, RRT {}, RRT* {} \
         (A* {}: it is the optimum by construction).",
        fmt(ratio("gundamq"), 3),
        fmt(ratio("rrt"), 3),
        fmt(ratio("rrt-star"), 3),
        fmt(ratio("astar"), 3)
    );
    let planners_perfect = ["astar", "dijkstra", "bfs"]
        .iter()
        .all(|a| sr(i.rows1, a, Mode::Grid) >= 0.999);
    let _ = writeln!(
        s,
        "- Table I: \"A*, Dijkstra and BFS fail 12–17 % of static episodes\" — {}: on a static, connected map a complete \
         planner cannot fail in grid mode; ours succeed {} in grid mode.",
        holds(!planners_perfect),
        if planners_perfect { "always" } else { "not always" }
    );
    for mode in MODES {
        let get = |v: &str| i.rows2.iter().find(|r| r.0 == v && r.1 == mode).map_or(0.0, |r| r.2);
        let full = get("full");
        let _ = writeln!(
            s,
            "- Table II, {} mode: \"each ablation lowers the success rate\" — {}: full {} %, A1 {} %, A2 {} %, A3 {} % \
             (same training budget for all four).",
            mode.name(),
            holds(["a1", "a2", "a3"].iter().all(|v| get(v) < full)),
            pct(full),
            pct(get("a1")),
            pct(get("a2")),
            pct(get("a3"))
        );
    }
    for mode in MODES {
        let g = sr(i.rows3, "gundamq", mode);
        let others: Vec<(String, f64)> = ["astar", "rrt", "adaptive-astar", "dstar-lite"]
            .iter()
            .map(|a| (a.to_string(), sr(i.rows3, a, mode)))
            .collect();
        let best = others
            .iter()
            .fold(("", 0.0), |acc, (a, v)| if *v > acc.1 { (a.as_str(), *v) } else { acc });
        let _ = writeln!(
            s,
            "- Table III, {} mode: \"GundamQ succeeds most often with obstacles appearing (87.6 % vs Adaptive A* \
             75.8 %)\" — {}: GundamQ {} %, best planner {} {} %.",
            mode.name(),
            holds(g >= best.1),
            pct(g),
            best.0,
            pct(best.1)
        );
    }
    for mode in MODES {
        let series = |a: &str| -> Vec<f64> {
            i.dynamic
                .iter()
                .map(|(_, recs)| {
                    let eps: Vec<_> = recs.iter().filter(|r| r.method.name() == a && r.mode == mode).collect();
                    eps.iter().filter(|r| r.success).count() as f64 / eps.len().max(1) as f64
                })
                .collect()
        };
        let (g, a, r) = (series("gundamq"), series("astar"), series("rrt"));
        let falls = |v: &[f64]| v.first() > v.last();
        let _ = writeln!(
            s,
            "- Table IV, {} mode: \"success falls with density for every method\" — {}; \"GundamQ beats A* and RRT at \
             every density\" — {} (GundamQ {:?} %, A* {:?} %, RRT {:?} % at 5/15/25/35 %).",
            mode.name(),
            holds(falls(&g) && falls(&a) && falls(&r)),
            holds(g.iter().zip(&a).zip(&r).all(|((g, a), r)| g >= a && g >= r)),
            g.iter().map(|x| (100.0 * x).round()).collect::<Vec<_>>(),
            a.iter().map(|x| (100.0 * x).round()).collect::<Vec<_>>(),
            r.iter().map(|x| (100.0 * x).round()).collect::<Vec<_>>()
        );
    }
    s.push_str(
        "\n## Why ours differ\n\n\
         - The paper gives no seeds, map files, robot, or definition of a failed planner episode; its planner failure \
         rates on static maps cannot come from complete planners on connected maps. Our planners plan on the robot's \
         C-space grid and replan while executing, so in grid mode they only fail where a map has no path or (dynamic \
         protocol) an appearing obstacle seals it.\n\
         - Its SR formula read literally (distance travelled over optimal) rewards wandering; we report the honest \
         success rate and the formula read as valid progress side by side.\n\
         - GundamQ here is trained by `gundamq train` on a 2-core CPU within an hour; the paper's training budget and \
         hardware are not stated. Its decisions see a 16×16 window (4 m at 0.25 m cells, plus a 16 m coarse view and the \
         goal's straight-line direction), not the map, so it can loop or corner itself where a planner sees the whole \
         map. It acts only over the moves its own window shows free (invalid-action masking, in training and \
         evaluation; the paper does not say), so in grid mode it does not drive into static obstacles.\n\
         - Every GundamQ row decides with a loop escape the paper does not have: each move's Q-value is lowered by \
         the robot's earlier entries into the cell it leads to and the Gaussian-weighted mean entries around it \
         (σ = 1.5 m; its own trail this episode; no map knowledge). The network alone loops in front of concave obstacles; \
         `gundamq eval --revisit-penalty 0` measures it, and `models/README.md` has both figures.\n\
         - Continuous mode is a Rapier physics world with a Kobuki from URDF; the grid-trained policy's move is \
         driven there by a cell-step controller (to the neighbouring cell's centre, braking to stop before sharp \
         turns), which the paper does not have. Stopping and turning on the spot costs time the grid clock does \
         not charge.\n",
    );
    s
}
