//! One planning query on one map, as `gundamq plan` and the Python
//! package's `gundamq.plan` run it: the map argument resolved (a map file
//! or a generated map), the planner run, its metrics against the
//! 8-connected octile optimum.

use crate::grid::{Cell, Connectivity, OccupancyGrid};
use crate::metrics::PathMetrics;
use crate::plan::astar::AStar;
use crate::plan::{Algorithm, GridPlanner};
use crate::scenario::{load_map, random_map, static_map, RandomMapConfig, StaticMap};
use crate::{Error, Result};
use serde::Serialize;
use std::path::Path;

/// A map with its own start and goal, where it marks them.
#[derive(Clone, Debug)]
pub struct QueryMap {
    pub name: String,
    pub grid: OccupancyGrid,
    pub start: Option<Cell>,
    pub goal: Option<Cell>,
}

impl QueryMap {
    /// `map`: a map file (MovingAI `.map` or ASCII), or a generated map
    /// (`maze`, `simple`, `complex`, `spiral`, `random` at `density`), drawn
    /// with `seed`; `random` places its start and goal at the given cells.
    pub fn resolve(map: &str, density: f64, seed: u64, start: Option<Cell>, goal: Option<Cell>) -> Result<QueryMap> {
        if map == "random" {
            let m = random_map(&RandomMapConfig {
                density,
                seed,
                start,
                goal,
                ..Default::default()
            })?;
            return Ok(QueryMap {
                name: m.name,
                grid: m.grid,
                start: Some(m.start),
                goal: Some(m.goal),
            });
        }
        if let Ok(kind) = map.parse::<StaticMap>() {
            let m = static_map(kind, seed);
            return Ok(QueryMap {
                name: m.name,
                grid: m.grid,
                start: Some(m.start),
                goal: Some(m.goal),
            });
        }
        let path = Path::new(map);
        let m = load_map(path)?;
        Ok(QueryMap {
            name: path.display().to_string(),
            grid: m.grid,
            start: m.start,
            goal: m.goal,
        })
    }
}

/// What a query found (`plan --json`'s object).
#[derive(Clone, Debug, Serialize)]
pub struct PlanReport {
    pub map: String,
    pub width: usize,
    pub height: usize,
    pub algorithm: &'static str,
    pub connectivity: u8,
    pub seed: u64,
    pub start: Cell,
    pub goal: Cell,
    /// The planner's own path cost, cells (move costs 1 and √2 for grid
    /// search, the polyline's length for sampling planners).
    pub cost: f64,
    pub metrics: PathMetrics,
    pub path: Vec<Cell>,
}

/// Runs `algo` on `map` from `start` to `goal` (default: the map's own);
/// `seed` drives the sampling planners.
pub fn run_query(
    map: &QueryMap,
    algo: Algorithm,
    connectivity: Connectivity,
    seed: u64,
    start: Option<Cell>,
    goal: Option<Cell>,
) -> Result<PlanReport> {
    let start = start
        .or(map.start)
        .ok_or_else(|| Error::invalid("start", format!("{}: the map marks no start; pass one", map.name)))?;
    let goal = goal
        .or(map.goal)
        .ok_or_else(|| Error::invalid("goal", format!("{}: the map marks no goal; pass one", map.name)))?;
    let plan = algo
        .planner(connectivity, seed)
        .plan(&map.grid, start, goal)
        .map_err(|e| Error::invalid("plan", format!("{algo} on {}: {e}", map.name)))?;
    // The optimum the ratio is against: 8-connected octile A* (DESIGN.md).
    let optimal = AStar::new(Connectivity::Eight)
        .plan(&map.grid, start, goal)
        .ok()
        .map(|p| p.cost);
    Ok(PlanReport {
        map: map.name.clone(),
        width: map.grid.width(),
        height: map.grid.height(),
        algorithm: algo.name(),
        connectivity: connectivity.moves().len() as u8,
        seed,
        start,
        goal,
        cost: plan.cost,
        metrics: PathMetrics::from_cells(&plan.cells, plan.time, plan.expansions, optimal),
        path: plan.cells,
    })
}
