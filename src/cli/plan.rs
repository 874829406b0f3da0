//! `gundamq plan`: one query on one map.

use anyhow::{bail, Context};
use clap::Args;
use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
use gundamq::io::write_file_atomic;
use gundamq::metrics::PathMetrics;
use gundamq::plan::{Algorithm, GridPlanner};
use gundamq::render::{draw_ascii, draw_svg};
use gundamq::scenario::{load_map, random_map, static_map, RandomMapConfig, StaticMap};
use serde::Serialize;
use std::path::PathBuf;

/// Maps wider than this are not drawn in the terminal.
const MAX_ASCII_WIDTH: usize = 160;

#[derive(Args, Debug)]
pub struct PlanArgs {
    /// A map file (MovingAI `.map` or ASCII), or a generated map: maze,
    /// simple, complex, spiral, random. To read a file with one of these
    /// names, write it as a path (`./maze`).
    #[arg(long)]
    pub map: String,
    /// Obstacle density of `--map random`, in [0, 1).
    #[arg(long, default_value_t = 0.15)]
    pub density: f64,
    /// Seed of the generated maps and of RRT / RRT*.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// bfs, dijkstra, astar, adaptive-astar, dstar-lite, rrt, rrt-star.
    #[arg(long, default_value = "astar")]
    pub algo: Algorithm,
    /// Start cell `X,Y` (y up from the bottom row); default: the map's own.
    #[arg(long, value_parser = parse_cell)]
    pub start: Option<Cell>,
    /// Goal cell `X,Y`; default: the map's own.
    #[arg(long, value_parser = parse_cell)]
    pub goal: Option<Cell>,
    /// 4 or 8 neighbours (8: diagonals without corner cutting).
    #[arg(long, value_enum, default_value = "8")]
    pub connectivity: Neighbours,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write an SVG picture of the map and path.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum Neighbours {
    #[value(name = "4")]
    Four,
    #[value(name = "8")]
    Eight,
}

impl Neighbours {
    fn connectivity(self) -> Connectivity {
        match self {
            Neighbours::Four => Connectivity::Four,
            Neighbours::Eight => Connectivity::Eight,
        }
    }

    fn count(self) -> u8 {
        match self {
            Neighbours::Four => 4,
            Neighbours::Eight => 8,
        }
    }
}

fn parse_cell(s: &str) -> Result<Cell, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [x, y] => match (x.parse(), y.parse()) {
            (Ok(x), Ok(y)) => Ok(Cell::new(x, y)),
            _ => Err(format!("`{s}`: X and Y must be non-negative integers")),
        },
        _ => Err(format!("`{s}`: expected X,Y, e.g. 3,4")),
    }
}

struct LoadedMap {
    name: String,
    grid: OccupancyGrid,
    start: Option<Cell>,
    goal: Option<Cell>,
}

fn load(args: &PlanArgs) -> anyhow::Result<LoadedMap> {
    if args.map == "random" {
        let m = random_map(&RandomMapConfig {
            density: args.density,
            seed: args.seed,
            start: args.start,
            goal: args.goal,
            ..Default::default()
        })?;
        return Ok(LoadedMap {
            name: m.name,
            grid: m.grid,
            start: Some(m.start),
            goal: Some(m.goal),
        });
    }
    if let Ok(kind) = args.map.parse::<StaticMap>() {
        let m = static_map(kind, args.seed);
        return Ok(LoadedMap {
            name: m.name,
            grid: m.grid,
            start: Some(m.start),
            goal: Some(m.goal),
        });
    }
    let path = PathBuf::from(&args.map);
    let m = load_map(&path)?;
    Ok(LoadedMap {
        name: path.display().to_string(),
        grid: m.grid,
        start: m.start,
        goal: m.goal,
    })
}

#[derive(Serialize)]
struct PlanReport<'a> {
    map: &'a str,
    width: usize,
    height: usize,
    algorithm: &'static str,
    connectivity: u8,
    seed: u64,
    start: Cell,
    goal: Cell,
    metrics: PathMetrics,
    path: &'a [Cell],
}

pub fn run(args: PlanArgs) -> anyhow::Result<()> {
    let map = load(&args)?;
    let Some(start) = args.start.or(map.start) else {
        bail!("{}: the map marks no start; pass --start X,Y", map.name);
    };
    let Some(goal) = args.goal.or(map.goal) else {
        bail!("{}: the map marks no goal; pass --goal X,Y", map.name);
    };
    let conn = args.connectivity.connectivity();
    let mut planner = args.algo.planner(conn, args.seed);
    let plan = planner
        .plan(&map.grid, start, goal)
        .with_context(|| format!("{} on {}", args.algo, map.name))?;
    // The optimum the ratio is against: 8-connected octile A* (DESIGN.md).
    let optimal = gundamq::plan::astar::AStar::new(Connectivity::Eight)
        .plan(&map.grid, start, goal)
        .ok()
        .map(|p| p.cost);
    let metrics = PathMetrics::from_cells(&plan.cells, plan.time, plan.expansions, optimal);
    if let Some(svg_path) = &args.svg {
        let title = format!("{} on {}: length {:.2}", args.algo, map.name, metrics.length);
        write_file_atomic(
            svg_path,
            draw_svg(&map.grid, &plan.cells, start, goal, &title).as_bytes(),
        )?;
    }
    if args.json {
        let report = PlanReport {
            map: &map.name,
            width: map.grid.width(),
            height: map.grid.height(),
            algorithm: args.algo.name(),
            connectivity: args.connectivity.count(),
            seed: args.seed,
            start,
            goal,
            metrics,
            path: &plan.cells,
        };
        outln!("{}", serde_json::to_string(&report)?)?;
        return Ok(());
    }
    print_text(&args, &map, &plan.cells, (start, goal), &metrics)
}

/// The query's metrics in words and the ASCII drawing.
fn print_text(
    args: &PlanArgs,
    map: &LoadedMap,
    path: &[Cell],
    (start, goal): (Cell, Cell),
    metrics: &PathMetrics,
) -> anyhow::Result<()> {
    let g = &map.grid;
    outln!(
        "map        {} ({}×{}, {} blocked = {:.1} %)",
        map.name,
        g.width(),
        g.height(),
        g.blocked_count(),
        100.0 * g.density()
    )?;
    outln!(
        "algorithm  {} ({}-connected, seed {})",
        args.algo,
        args.connectivity.count(),
        args.seed
    )?;
    outln!("start      {start}   goal {goal}")?;
    match (metrics.optimal, metrics.ratio_to_optimal) {
        (Some(o), Some(r)) => outln!("length     {:.3} cells (optimal {o:.3}, ratio {r:.3})", metrics.length)?,
        _ => outln!("length     {:.3} cells", metrics.length)?,
    }
    outln!(
        "smoothness {:.3} rad of turning, {} direction changes",
        metrics.total_turn_rad,
        metrics.direction_changes
    )?;
    outln!(
        "planning   {:.3} ms, {} expansions, {} waypoints",
        metrics.planning_ms,
        metrics.expansions,
        metrics.waypoints
    )?;
    if let Some(p) = &args.svg {
        outln!("picture    {}", p.display())?;
    }
    if g.width() <= MAX_ASCII_WIDTH {
        out!("\n{}", draw_ascii(g, path, start, goal))?;
    } else {
        outln!("(map wider than {MAX_ASCII_WIDTH} cells: not drawn; use --svg FILE)")?;
    }
    Ok(())
}
