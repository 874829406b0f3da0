//! The MovingAI scenario harness (N. Sturtevant, "Benchmarks for Grid-Based
//! Pathfinding", 2012).
//!
//! A `.scen` file starts with `version 1` (optional here) and holds one
//! problem per line, tab or space separated:
//! `bucket map width height start_x start_y goal_x goal_y optimal_length`,
//! coordinates with y down from the map's top row (converted with
//! [`movingai_to_cell`]). Optimal lengths are octile: 8-connected, √2
//! diagonals, no corner cutting, so the harness always plans 8-connected.
//!
//! Each problem's map is looked up in `--map-dir` when given, else next to
//! the `.scen` file; maps are loaded once and cached. Times are the planner's
//! own per-query time; loading is excluded.

use crate::grid::{Cell, Connectivity};
use crate::plan::{Algorithm, PlanError};
use crate::scenario::map_io::{load_map, movingai_to_cell, GridMap};
use crate::{Error, Result};
use serde::Serialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// One line of a `.scen` file.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenProblem {
    /// 1-based line in the file, for error messages.
    pub line: usize,
    pub bucket: usize,
    /// The map file as the scenario names it.
    pub map: String,
    pub width: usize,
    pub height: usize,
    /// In gundamq cells (y up).
    pub start: Cell,
    pub goal: Cell,
    pub optimal: f64,
}

/// Parses a `.scen` file's text; `path` only names the source in errors.
pub fn parse_scen(text: &str, path: &Path) -> Result<Vec<ScenProblem>> {
    let mut problems = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let no = i + 1;
        let line = raw.trim();
        if line.is_empty() || (no == 1 && line.starts_with("version")) {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() != 9 {
            return Err(Error::format(
                path,
                no,
                "problem",
                format!(
                    "expected 9 fields (bucket map width height sx sy gx gy optimal), found {}",
                    fields.len()
                ),
            ));
        }
        let int = |k: usize, name: &str| -> Result<usize> {
            fields[k]
                .parse()
                .map_err(|_| Error::format(path, no, name, format!("`{}` is not a non-negative integer", fields[k])))
        };
        let (width, height) = (int(2, "width")?, int(3, "height")?);
        let (sx, sy, gx, gy) = (
            int(4, "start_x")?,
            int(5, "start_y")?,
            int(6, "goal_x")?,
            int(7, "goal_y")?,
        );
        for (name, v, limit) in [
            ("start_x", sx, width),
            ("start_y", sy, height),
            ("goal_x", gx, width),
            ("goal_y", gy, height),
        ] {
            if v >= limit {
                return Err(Error::format(
                    path,
                    no,
                    name,
                    format!("{v} is outside the {width}×{height} map"),
                ));
            }
        }
        let optimal: f64 = fields[8]
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| Error::format(path, no, "optimal_length", format!("`{}` is not a length", fields[8])))?;
        problems.push(ScenProblem {
            line: no,
            bucket: int(0, "bucket")?,
            map: fields[1].to_string(),
            width,
            height,
            start: movingai_to_cell(sx, sy, height),
            goal: movingai_to_cell(gx, gy, height),
            optimal,
        });
    }
    Ok(problems)
}

/// One problem's outcome.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenResult {
    pub line: usize,
    pub optimal: f64,
    /// `None` when the planner found no path.
    pub cost: Option<f64>,
    pub ms: f64,
    pub expansions: usize,
}

/// The summary `gundamq scen --json` prints, field for field.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenSummary {
    pub problems: usize,
    pub solved: usize,
    /// Largest |cost − optimal| over the solved problems (0 when none).
    pub max_abs_error: f64,
    pub mean_ms: f64,
    pub median_ms: f64,
    pub total_expansions: usize,
}

impl ScenSummary {
    pub fn of(results: &[ScenResult]) -> Self {
        let mut ms: Vec<f64> = results.iter().map(|r| r.ms).collect();
        ms.sort_by(f64::total_cmp);
        let median = match ms.len() {
            0 => 0.0,
            n if n % 2 == 1 => ms[n / 2],
            n => 0.5 * (ms[n / 2 - 1] + ms[n / 2]),
        };
        ScenSummary {
            problems: results.len(),
            solved: results.iter().filter(|r| r.cost.is_some()).count(),
            max_abs_error: results
                .iter()
                .filter_map(|r| r.cost.map(|c| (c - r.optimal).abs()))
                .fold(0.0, f64::max),
            mean_ms: if ms.is_empty() {
                0.0
            } else {
                ms.iter().sum::<f64>() / ms.len() as f64
            },
            median_ms: median,
            total_expansions: results.iter().map(|r| r.expansions).sum(),
        }
    }
}

/// Settings of one harness run.
#[derive(Clone, Debug)]
pub struct ScenConfig {
    pub algorithm: Algorithm,
    /// Run only the first N problems.
    pub limit: Option<usize>,
    /// Where maps live; `None`: next to the `.scen` file.
    pub map_dir: Option<PathBuf>,
    /// Seed of the sampling planners.
    pub seed: u64,
}

impl Default for ScenConfig {
    fn default() -> Self {
        ScenConfig {
            algorithm: Algorithm::Astar,
            limit: None,
            map_dir: None,
            seed: 0,
        }
    }
}

/// Runs a `.scen` file. `progress(done, total)` is called after each problem.
pub fn run_scen(path: &Path, config: &ScenConfig, mut progress: impl FnMut(usize, usize)) -> Result<Vec<ScenResult>> {
    let text = crate::io::read_text(path)?;
    let mut problems = parse_scen(&text, path)?;
    if let Some(n) = config.limit {
        problems.truncate(n);
    }
    let map_dir = match &config.map_dir {
        Some(d) => d.clone(),
        None => path.parent().map(Path::to_path_buf).unwrap_or_default(),
    };
    let mut maps: HashMap<String, GridMap> = HashMap::new();
    let mut planner = config.algorithm.planner(Connectivity::Eight, config.seed);
    let mut results = Vec::with_capacity(problems.len());
    for (k, p) in problems.iter().enumerate() {
        if !maps.contains_key(&p.map) {
            maps.insert(p.map.clone(), load_scen_map(&map_dir, &p.map, path, p.line)?);
        }
        let grid = &maps[&p.map].grid;
        if (grid.width(), grid.height()) != (p.width, p.height) {
            return Err(Error::format(
                path,
                p.line,
                "width/height",
                format!(
                    "the problem says {}×{}, map `{}` is {}×{}",
                    p.width,
                    p.height,
                    p.map,
                    grid.width(),
                    grid.height()
                ),
            ));
        }
        let t0 = std::time::Instant::now();
        let result = match planner.plan(grid, p.start, p.goal) {
            Ok(plan) => ScenResult {
                line: p.line,
                optimal: p.optimal,
                cost: Some(plan.cost),
                ms: plan.time.as_secs_f64() * 1e3,
                expansions: plan.expansions,
            },
            Err(PlanError::NoPath { .. }) => ScenResult {
                line: p.line,
                optimal: p.optimal,
                cost: None,
                ms: t0.elapsed().as_secs_f64() * 1e3,
                // The planners report expansions only with a plan.
                expansions: 0,
            },
            Err(e) => return Err(Error::format(path, p.line, "problem", e.to_string())),
        };
        results.push(result);
        progress(k + 1, problems.len());
    }
    Ok(results)
}

/// Finds a map inside `dir` as named, or by its file name alone (scenario
/// files often carry the benchmark's folder, e.g. `maps/arena.map`). A
/// name that is absolute or climbs out with `..` is only looked up by its
/// file name: a scenario file cannot make gundamq read any path.
fn load_scen_map(dir: &Path, name: &str, scen: &Path, line: usize) -> Result<GridMap> {
    let named = Path::new(name);
    let inside = named.components().all(|c| matches!(c, std::path::Component::Normal(_)));
    let direct = dir.join(if inside {
        named
    } else {
        Path::new(named.file_name().unwrap_or_default())
    });
    let by_file_name = named.file_name().map(|f| dir.join(f));
    for candidate in std::iter::once(direct.clone()).chain(by_file_name) {
        if candidate.is_file() {
            return load_map(&candidate);
        }
    }
    Err(Error::format(
        scen,
        line,
        "map",
        format!(
            "map `{name}` not found at {}; pass --map-dir with the folder that holds it",
            direct.display()
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_lines_and_flips_y() {
        let text = "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.41421356\n";
        let p = parse_scen(text, Path::new("t.scen")).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!((p[0].start, p[0].goal), (Cell::new(0, 2), Cell::new(3, 0)));
        assert_eq!(p[0].line, 2);
    }

    #[test]
    fn bad_lines_name_the_field() {
        let err = parse_scen("0 m.map 4 3 0 0 9 2 1.0\n", Path::new("t.scen"))
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("t.scen:1: goal_x:"), "{err}");
        let err = parse_scen("0 m.map 4 3 0 0\n", Path::new("t.scen"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("expected 9 fields"), "{err}");
        let err = parse_scen("0 m.map 4 3 0 0 1 1 x\n", Path::new("t.scen"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("optimal_length"), "{err}");
    }

    #[test]
    fn summary_statistics() {
        let r = |cost, ms| ScenResult {
            line: 1,
            optimal: 2.0,
            cost,
            ms,
            expansions: 3,
        };
        let s = ScenSummary::of(&[r(Some(2.5), 1.0), r(None, 4.0), r(Some(2.0), 2.0), r(Some(1.0), 3.0)]);
        assert_eq!((s.problems, s.solved, s.total_expansions), (4, 3, 12));
        assert_eq!((s.max_abs_error, s.mean_ms, s.median_ms), (1.0, 2.5, 2.5));
    }
}
