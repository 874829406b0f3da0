//! The report's figures: success rates on the static maps (the paper's
//! Fig. 4), success against density, the trajectories of every method on
//! each map (Fig. 3) and in the dynamic protocol (Fig. 5), and the
//! shipped model's training curves. Each is an SVG with a PNG beside it.

use super::paper::{self, TABLE3_DENSITY, TABLE4_METHODS};
use super::table1::{self, row_of, Table1};
use super::table3::{self, Table3};
use super::table4::Table4;
use super::{Run, MAPS};
use crate::env::Mode;
use crate::experiment::pictures::scenario_svg;
use crate::experiment::records::Records;
use crate::experiment::suite::ScenarioSpec;
use crate::render::chart::{bar_chart, line_chart, Series};
use crate::render::world_svg::PALETTE;
use crate::Result;
use std::path::Path;

/// The crossing world's A* episodes of seed 0, watched: an animated GIF
/// of continuous mode (`figures/crossing.gif`, the README's) and the
/// replay page of both modes side by side (`replay-crossing.html`).
fn crossing_replay(run: &mut Run) -> Result<()> {
    use crate::episode::navigate::{run_navigation_timeline, NavConfig};
    use crate::replay::{gif, html};
    let scenario = ScenarioSpec::parse("crossing")?.scenario(0)?;
    let robot = scenario.robot.load()?;
    let algo = crate::plan::Algorithm::Astar;
    let timelines = Mode::ALL
        .iter()
        .map(|&mode| run_navigation_timeline(&scenario, &robot, (algo, mode, 0), &NavConfig::default()).map(|r| r.1))
        .collect::<Result<Vec<_>>>()?;
    let continuous = timelines
        .iter()
        .find(|t| t.header.mode == Mode::Continuous)
        .expect("both modes ran");
    let mut bytes = Vec::new();
    gif::write_gif(continuous, gif::GifOptions::default(), &mut bytes)?;
    run.write_bytes("figures/crossing.gif", &bytes)?;
    let refs: Vec<_> = timelines.iter().collect();
    run.write(
        "replay-crossing.html",
        &html::page("gundamq replay · crossing · A* in both modes", &refs),
    )
}

/// Writes every figure; returns whether the training curves were drawn
/// (they need the shipped model's episode log).
pub fn write_all(run: &mut Run, maps: &[ScenarioSpec], t1: &Table1, t3: &Table3, t4: &Table4) -> Result<bool> {
    run.figure("figures/success-rate.svg", &success_rate(t1))?;
    run.figure("figures/success-vs-density.svg", &success_vs_density(t4))?;
    for (spec, name) in maps.iter().zip(MAPS) {
        let mine: Vec<_> = t1
            .records
            .iter()
            .filter(|r| r.scenario == spec.name())
            .cloned()
            .collect();
        let svg = scenario_svg((spec, None), &mine, &table1::METHODS, &Mode::ALL, 0)?;
        run.figure(&format!("figures/trajectories-{name}.svg"), &svg)?;
    }
    let spec = ScenarioSpec::Dynamic {
        density: TABLE3_DENSITY,
    };
    let svg = scenario_svg((&spec, None), &t3.records, &table3::METHODS, &Mode::ALL, 0)?;
    let name = format!("figures/trajectories-dynamic-{:.0}.svg", TABLE3_DENSITY * 100.0);
    run.figure(&name, &svg)?;
    crossing_replay(run)?;
    let Some(curve) = training_curve(&run.cfg.models.join("gundamq-default.episodes.csv")) else {
        return Ok(false);
    };
    for (file, title, (name, axis), top, points, colour) in [
        (
            "figures/training-return.svg",
            "GundamQ training: mean return of the last 100 episodes",
            ("return", "return"),
            curve.ret.iter().map(|p| p[1]).fold(1.0f64, f64::max).ceil(),
            &curve.ret,
            PALETTE[0],
        ),
        (
            "figures/training-success.svg",
            "GundamQ training: success of the last 100 episodes (exploring)",
            ("success", "success %"),
            100.0,
            &curve.success,
            PALETTE[2],
        ),
    ] {
        let series = Series {
            name,
            colour,
            dashed: false,
            values: vec![],
            points: points.clone(),
        };
        let svg = line_chart(title, "environment steps", axis, [0.0, curve.max_step], top, &[series]);
        run.figure(file, &svg)?;
    }
    Ok(true)
}

/// Table I's success rates per method, ours in both modes and the paper's.
fn success_rate(t1: &Table1) -> String {
    let names: Vec<&str> = table1::METHODS.iter().map(|m| m.name()).collect();
    let ours = |mode: Mode, name: &'static str, colour: &'static str| Series {
        name,
        colour,
        dashed: false,
        values: table1::METHODS
            .iter()
            .map(|&m| row_of(&t1.rows, m, mode).map(|r| 100.0 * r.success_rate))
            .collect(),
        points: vec![],
    };
    let published = Series {
        name: "paper",
        colour: "#999999",
        dashed: false,
        values: table1::METHODS
            .iter()
            .map(|&m| paper::row(&paper::TABLE1, m).map(|v| v[0]))
            .collect(),
        points: vec![],
    };
    bar_chart(
        "Success rate on the four static maps (Table I; paper's Fig. 4)",
        "success %",
        100.0,
        &names,
        &[
            ours(Mode::Grid, "ours, grid", PALETTE[0]),
            ours(Mode::Continuous, "ours, continuous", PALETTE[1]),
            published,
        ],
    )
}

/// Table IV's success per density, each method in both modes (dashed:
/// continuous).
fn success_vs_density(t4: &Table4) -> String {
    let mut lines = Vec::new();
    for &method in &TABLE4_METHODS {
        for mode in Mode::ALL {
            let points: Vec<[f64; 2]> = t4
                .runs
                .iter()
                .filter_map(|(d, recs)| {
                    let r = Records::new(recs);
                    let n = r.episodes(method, mode);
                    (n > 0).then(|| [d * 100.0, 100.0 * r.successes(method, mode) as f64 / n as f64])
                })
                .collect();
            lines.push((format!("{method} {mode}"), mode, points));
        }
    }
    let series: Vec<Series> = lines
        .iter()
        .enumerate()
        .map(|(i, (name, mode, points))| Series {
            name,
            colour: PALETTE[i / 2 % PALETTE.len()],
            dashed: *mode == Mode::Continuous,
            values: vec![],
            points: points.clone(),
        })
        .collect();
    line_chart(
        "Success vs obstacle density, dynamic protocol (Table IV); dashed: continuous",
        "density %",
        "success %",
        [0.0, 40.0],
        100.0,
        &series,
    )
}

/// Moving averages over 100 episodes of a training log, against steps.
struct Curve {
    ret: Vec<[f64; 2]>,
    success: Vec<[f64; 2]>,
    max_step: f64,
}

/// The curves of a training log (`None` when it is missing or too short).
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
    Some(Curve {
        ret,
        success,
        max_step: rows.last()?.0,
    })
}
