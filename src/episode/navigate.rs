//! Plan-and-execute episodes in both modes, with the same planners.
//!
//! **Continuous mode** (Rapier): grid planners plan on the rasterized
//! C-space grid (static + moving obstacles, inflated by the footprint
//! radius) and their cells become world waypoints; RRT / RRT* plan in the
//! [`ContinuousSpace`] of the static shapes plus the moving obstacles where
//! they are now. A regulated pure-pursuit follower drives the body. The
//! robot replans every `replan_period` (grid planners) or
//! `sampling_replan_period` (sampling planners), and at once when a moving
//! obstacle sweeps into the next `horizon` metres of its path. An emergency
//! stop zeroes the wheel command when the robot's disc, swept forward by
//! its stopping distance, would touch a moving obstacle.
//!
//! **Grid mode** ([`GridWorld`]): the same planners on the same C-space
//! grid, the robot moving one cell per tick, obstacles moving along the
//! same scripts; replans when the next cell is blocked and at the same
//! period. It waits in place when no path exists.
//!
//! Both record the metrics of DESIGN.md (see [`EpisodeRecord`]).

use super::planner::{NavPlanner, SamplingConfig};
use crate::control::pure_pursuit::{PurePursuit, PurePursuitConfig};
use crate::grid::{Cell, Connectivity, OccupancyGrid};
use crate::metrics::{mean_second_difference, polyline_length, smoothness, wrap_angle};
use crate::plan::astar::AStar;
use crate::plan::continuous_space::ContinuousSpace;
use crate::plan::{Algorithm, GridPlanner};
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::scenario::Scenario;
use crate::sim::rasterizer::predicted_times;
use crate::sim::{GridWorld, PhysicsWorld, Rasterizer};
use crate::Result;
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::query;
use rapier2d::parry::shape::Capsule;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Which world an episode runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    Grid,
    Continuous,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Grid => "grid",
            Mode::Continuous => "continuous",
        }
    }
}

impl std::str::FromStr for Mode {
    type Err = crate::Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "grid" => Ok(Mode::Grid),
            "continuous" => Ok(Mode::Continuous),
            _ => Err(crate::Error::invalid(
                "--modes",
                format!("unknown mode `{s}`; expected grid or continuous"),
            )),
        }
    }
}

/// Execution settings; every default is visible here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavConfig {
    /// Periodic replanning of grid planners, s.
    pub replan_period: f64,
    /// Periodic replanning of RRT / RRT* in continuous mode, s.
    pub sampling_replan_period: f64,
    /// Replan at all (off: plan once and follow blindly).
    pub replanning: bool,
    /// How far ahead a moving obstacle on the path triggers a replan, m.
    pub horizon: f64,
    /// Extra clearance of the emergency stop, m.
    pub stop_margin: f64,
    /// Planning clearance added to the footprint radius, m: the follower
    /// cuts corners between waypoints, so paths keep this much extra room.
    /// (At 0.25 m cells it must stay below 0.25 − radius to keep 1 m corridors open.)
    pub clearance: f64,
    /// The same for RRT / RRT* in continuous mode, whose edges otherwise
    /// graze obstacles at exactly that clearance, m.
    pub sampling_clearance: f64,
    /// Moving obstacles are also marked where their velocity takes them
    /// within this many seconds when grid planners plan, s (0: off).
    pub prediction: f64,
    /// Stop when a moving obstacle is within stopping distance ahead.
    pub emergency_stop: bool,
    /// Line-of-sight smoothing of grid planners' cell paths in continuous
    /// mode ([`crate::plan::smooth_cells`]); off by default so the planners'
    /// own paths are what the robot follows.
    pub smooth: bool,
    pub follower: PurePursuitConfig,
    pub sampling: SamplingConfig,
}

impl Default for NavConfig {
    fn default() -> Self {
        NavConfig {
            replan_period: 1.0,
            sampling_replan_period: 5.0,
            replanning: true,
            horizon: 2.5,
            stop_margin: 0.05,
            clearance: 0.05,
            sampling_clearance: 0.12,
            prediction: 1.0,
            emergency_stop: true,
            smooth: false,
            follower: PurePursuitConfig::default(),
            sampling: SamplingConfig::default(),
        }
    }
}

/// One episode's numbers (one row of `results.csv`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EpisodeRecord {
    pub scenario: String,
    pub algo: String,
    pub mode: Mode,
    pub seed: u64,
    /// Reached the goal without collision before the time limit.
    pub success: bool,
    pub reached: bool,
    pub collisions: usize,
    /// The paper's SR read as valid progress: min(1, (L_opt − L_opt,remaining) / L_opt).
    pub paper_sr: f64,
    /// Distance travelled, m.
    pub length: f64,
    /// Optimal length from the start (8-connected octile on the C-space grid), m.
    pub optimal: Option<f64>,
    /// `length / optimal` on success.
    pub ratio: Option<f64>,
    /// Mean planning time per plan, ms.
    pub planning_ms: f64,
    pub planning_ms_total: f64,
    pub plans: usize,
    /// Sum of absolute heading changes, rad.
    pub smoothness: f64,
    pub direction_changes: usize,
    /// Mean ‖Δ²a‖: measured accelerations (m/s²) in continuous mode, cell
    /// displacements (cells) in grid mode.
    pub mean_jerk: f64,
    pub sim_time: f64,
    pub wall_ms: f64,
    pub final_distance: f64,
    /// Robot positions, m (for pictures; not in the CSV).
    #[serde(skip)]
    pub trajectory: Vec<[f64; 2]>,
}

/// The C-space references both modes share.
pub(crate) struct Reference {
    grid: OccupancyGrid,
    start: Option<Cell>,
    goal: Option<Cell>,
    optimal: Option<f64>,
}

impl Reference {
    pub(crate) fn new(scenario: &Scenario, radius: f64) -> Result<Self> {
        let grid = Rasterizer::new(scenario, radius)?.static_grid().clone();
        let cell = |p: [f64; 2]| {
            let r = scenario.resolution;
            Cell::new(
                ((p[0] / r) as usize).min(grid.width() - 1),
                ((p[1] / r) as usize).min(grid.height() - 1),
            )
        };
        let start = grid.nearest_free(cell([scenario.robot.start[0], scenario.robot.start[1]]));
        let goal = grid.nearest_free(cell(scenario.goal.position));
        let mut r = Reference {
            grid,
            start,
            goal,
            optimal: None,
        };
        r.optimal = start.and_then(|s| r.remaining(s));
        Ok(r)
    }

    /// Optimal remaining distance from a cell to the goal, m.
    fn remaining(&self, from: Cell) -> Option<f64> {
        let from = self.grid.nearest_free(from)?;
        let plan = AStar::new(Connectivity::Eight)
            .plan(&self.grid, from, self.goal?)
            .ok()?;
        Some(plan.cost * self.grid.resolution())
    }

    fn cell(&self, p: [f64; 2]) -> Cell {
        let r = self.grid.resolution();
        Cell::new(
            ((p[0] / r) as usize).min(self.grid.width() - 1),
            ((p[1] / r) as usize).min(self.grid.height() - 1),
        )
    }

    fn paper_sr(&self, success: bool, end: [f64; 2]) -> f64 {
        if success {
            return 1.0;
        }
        match (self.optimal, self.remaining(self.cell(end))) {
            (Some(opt), Some(rem)) if opt > 0.0 => ((opt - rem) / opt).clamp(0.0, 1.0),
            _ => 0.0,
        }
    }
}

/// Runs one plan-and-execute episode.
pub fn run_navigation(
    scenario: &Scenario,
    robot: &DiffDrive,
    algo: Algorithm,
    mode: Mode,
    seed: u64,
    cfg: &NavConfig,
) -> Result<EpisodeRecord> {
    match mode {
        Mode::Continuous => continuous(scenario, robot, algo, seed, cfg),
        Mode::Grid => grid(scenario, robot, algo, seed, cfg),
    }
}

pub(crate) fn cells_to_points(cells: &[Cell], res: f64) -> Vec<[f64; 2]> {
    cells
        .iter()
        .map(|c| [(c.x as f64 + 0.5) * res, (c.y as f64 + 0.5) * res])
        .collect()
}

fn continuous(
    scenario: &Scenario,
    robot: &DiffDrive,
    algo: Algorithm,
    seed: u64,
    cfg: &NavConfig,
) -> Result<EpisodeRecord> {
    let wall = Instant::now();
    let radius = robot.footprint_radius
        + if algo.is_sampling() {
            cfg.sampling_clearance
        } else {
            cfg.clearance
        };
    let reference = Reference::new(scenario, robot.footprint_radius)?;
    let raster = Rasterizer::new(scenario, radius)?;
    let mut world = PhysicsWorld::new(scenario, robot, seed)?;
    let statics = world.static_shapes();
    // The follower's corner check: the robot's own disc against static shapes.
    let body_space = ContinuousSpace::new([0.0, 0.0], scenario.size, robot.footprint_radius, statics.clone(), 1.0);
    let drive_free = |a: [f64; 2], b: [f64; 2]| crate::plan::space::Space::edge_free(&body_space, &a, &b);
    let free_area = (reference.grid.len() - reference.grid.blocked_count()) as f64 * scenario.resolution.powi(2);
    let goal = scenario.goal;
    let res = scenario.resolution;
    let mut planner = NavPlanner::new(algo, seed);
    let period = if algo.is_sampling() {
        cfg.sampling_replan_period
    } else {
        cfg.replan_period
    };
    let mut follower: Option<PurePursuit> = None;
    let (mut plans, mut planning) = (0usize, 0.0f64);
    let mut next_plan = 0.0;
    let mut blocked_ahead = false;
    let mut states = vec![world.state()];
    let dist = |x: f64, y: f64| (x - goal.position[0]).hypot(y - goal.position[1]);
    let mut reached = dist(states[0].x, states[0].y) <= goal.tolerance;
    while !reached && world.time() < scenario.timing.time_limit - 1e-9 {
        let s = *states.last().expect("non-empty");
        let due = follower.is_none() || blocked_ahead || (cfg.replanning && world.time() >= next_plan - 1e-9);
        if due && (cfg.replanning || plans == 0 || follower.is_none()) {
            let t0 = Instant::now();
            let here = [s.x, s.y];
            let path = if algo.is_sampling() {
                let mut obstacles = statics.clone();
                for o in world.obstacles().filter(|o| o.active) {
                    for tau in predicted_times(cfg.prediction) {
                        let p = [o.position[0] + o.velocity[0] * tau, o.position[1] + o.velocity[1] * tau];
                        obstacles.push((o.collider_shape.clone(), pose(p, o.angle)));
                    }
                }
                let space = ContinuousSpace::new([0.0, 0.0], scenario.size, radius, obstacles, free_area);
                let start = if crate::plan::space::Space::is_free(&space, &here) {
                    Some(here)
                } else {
                    raster
                        .full_grid(&world)
                        .nearest_free(reference.cell(here))
                        .map(|c| cells_to_points(&[c], res)[0])
                };
                start
                    .and_then(|st| planner.plan_continuous(&space, st, goal.position, &cfg.sampling))
                    .map(|(mut p, _)| {
                        if p[0] != here {
                            p.insert(0, here);
                        }
                        p
                    })
            } else {
                let occupancy = raster.full_grid_predicted(&world, cfg.prediction);
                let start = occupancy.nearest_free(reference.cell(here));
                let goal_cell = reference.goal;
                match (start, goal_cell) {
                    (Some(st), Some(g)) => planner.plan_grid(&occupancy, st, g).ok().map(|p| {
                        let cells = if cfg.smooth {
                            crate::plan::smooth_cells(&occupancy, &p.cells)
                        } else {
                            p.cells
                        };
                        let mut pts = cells_to_points(&cells, res);
                        pts.insert(0, here);
                        pts.push(goal.position);
                        pts
                    }),
                    _ => None,
                }
            };
            planning += t0.elapsed().as_secs_f64() * 1e3;
            plans += 1;
            next_plan = world.time() + period;
            follower = path.map(|p| PurePursuit::new(cfg.follower, p));
        }
        let mut cmd = match &mut follower {
            Some(f) => f.command_checked(&s, robot, &drive_free),
            None => WheelSpeeds::default(),
        };
        if cfg.emergency_stop && imminent_collision(&world, &s, robot, cfg.stop_margin) {
            cmd = WheelSpeeds::default();
        }
        world.set_wheel_speeds(cmd);
        let next = world.control_step();
        reached = dist(next.x, next.y) <= goal.tolerance;
        states.push(next);
        blocked_ahead = cfg.replanning
            && follower
                .as_ref()
                .is_some_and(|f| path_blocked(&world, f, [next.x, next.y], radius, cfg.horizon));
    }
    let trajectory: Vec<[f64; 2]> = states.iter().map(|s| [s.x, s.y]).collect();
    let collisions = world.collision_events();
    let last = *states.last().expect("non-empty");
    let motion = Motion::of_states(&states, &trajectory);
    Ok(record(
        Episode {
            scenario,
            algo: algo.name(),
            mode: Mode::Continuous,
            seed,
            reference: &reference,
            wall,
        },
        Outcome {
            reached,
            collisions,
            plans,
            planning,
            smoothness: motion.smoothness,
            direction_changes: motion.direction_changes,
            mean_jerk: motion.mean_jerk,
            sim_time: last.t,
            trajectory,
        },
    ))
}

fn pose(p: [f64; 2], angle: f64) -> Pose {
    Pose::new(Vector::new(p[0] as f32, p[1] as f32), angle as f32)
}

/// Direction changes of a driven path: resampled every `spacing` metres,
/// vertices turning by more than 0.1 rad.
pub(crate) fn direction_changes(points: &[[f64; 2]], spacing: f64) -> usize {
    let mut kept = vec![points[0]];
    for &p in points {
        let q = *kept.last().expect("non-empty");
        if (p[0] - q[0]).hypot(p[1] - q[1]) >= spacing {
            kept.push(p);
        }
    }
    let mut count = 0;
    for w in kept.windows(3) {
        let a = (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]);
        let b = (w[2][1] - w[1][1]).atan2(w[2][0] - w[1][0]);
        count += (wrap_angle(b - a).abs() > 0.1) as usize;
    }
    count
}

/// A capsule from `a` to `b` of radius `r` touches an active moving obstacle.
fn sweep_hits_moving(world: &PhysicsWorld, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
    let capsule = Capsule::new(
        Vector::new(a[0] as f32, a[1] as f32),
        Vector::new(b[0] as f32, b[1] as f32),
        r as f32,
    );
    world.obstacles().filter(|o| o.active).any(|o| {
        let reach = r + o.shape.bounding_radius() + (a[0] - b[0]).hypot(a[1] - b[1]);
        let near = (o.position[0] - a[0]).hypot(o.position[1] - a[1]) <= reach;
        near && query::intersection_test(
            &Pose::IDENTITY,
            &capsule,
            &pose(o.position, o.angle),
            o.collider_shape.as_ref(),
        )
        .is_ok_and(|i| i.intersecting)
    })
}

fn path_blocked(world: &PhysicsWorld, f: &PurePursuit, here: [f64; 2], r: f64, horizon: f64) -> bool {
    let path = f.path();
    let mut from = here;
    let mut left = horizon;
    for &to in path.iter().skip(f.progress() + 1) {
        let len = (to[0] - from[0]).hypot(to[1] - from[1]);
        let end = if len > left {
            [
                from[0] + (to[0] - from[0]) * left / len,
                from[1] + (to[1] - from[1]) * left / len,
            ]
        } else {
            to
        };
        if sweep_hits_moving(world, from, end, r) {
            return true;
        }
        left -= len;
        if left <= 0.0 {
            break;
        }
        from = to;
    }
    false
}

fn imminent_collision(world: &PhysicsWorld, s: &crate::sim::RobotState, robot: &DiffDrive, margin: f64) -> bool {
    let v = s.v.max(0.0);
    let stop = margin + v * v / (2.0 * robot.limits.max_linear_acceleration) + v * world.scenario.timing.control_period;
    let ahead = [s.x + stop * s.theta.cos(), s.y + stop * s.theta.sin()];
    sweep_hits_moving(world, [s.x, s.y], ahead, robot.footprint_radius)
}

fn grid(scenario: &Scenario, robot: &DiffDrive, algo: Algorithm, seed: u64, cfg: &NavConfig) -> Result<EpisodeRecord> {
    let wall = Instant::now();
    let radius = robot.footprint_radius;
    let reference = Reference::new(scenario, radius)?;
    let _ = cfg.clearance; // grid mode moves cell to cell: no corners are cut
    let mut gw = GridWorld::new(scenario, radius, seed)?;
    gw.set_prediction(cfg.prediction);
    let tick = gw.tick(robot.limits.max_linear_speed);
    let res = scenario.resolution;
    let mut planner = NavPlanner::new(algo, seed);
    let (Some(start), Some(goal)) = (reference.start, reference.goal) else {
        return Ok(empty_record(scenario, algo, seed, &reference, wall));
    };
    let mut here = start;
    let mut cells = vec![here];
    let mut path: Vec<Cell> = Vec::new();
    let mut step = 0usize;
    let (mut plans, mut planning) = (0usize, 0.0f64);
    let mut next_plan = 0.0;
    let (mut collisions, mut touching) = (0usize, false);
    while here != goal && gw.time() < scenario.timing.time_limit - 1e-9 {
        let mut occupancy = gw.occupancy();
        let next = path.get(step + 1).copied();
        let blocked = next.is_none_or(|n| occupancy.is_blocked(n));
        let due = blocked || (cfg.replanning && gw.time() >= next_plan - 1e-9);
        // Without replanning only a missing plan is (re)made.
        if due && (cfg.replanning || plans == 0 || next.is_none()) {
            // Standing in a moving obstacle's inflated cells must not
            // stop the planner from finding the way out.
            occupancy.set_blocked(here, false);
            let t0 = Instant::now();
            let found = planner.plan_grid(&occupancy, here, goal);
            planning += t0.elapsed().as_secs_f64() * 1e3;
            plans += 1;
            next_plan = gw.time() + cfg.replan_period;
            path = found.map(|p| p.cells).unwrap_or_default();
            step = 0;
        }
        let mut dt = tick;
        if let Some(n) = path.get(step + 1).copied() {
            if !occupancy.is_blocked(n) || !cfg.replanning {
                dt = tick
                    * if n.x != here.x && n.y != here.y {
                        std::f64::consts::SQRT_2
                    } else {
                        1.0
                    };
                here = n;
                step += 1;
            }
        }
        gw.advance(dt);
        cells.push(here);
        let now = gw.moving_at(here);
        if now && !touching {
            collisions += 1;
        }
        touching = now;
    }
    let reached = here == goal;
    let trajectory = cells_to_points(&cells, res);
    let motion = Motion::of_cells(&cells);
    Ok(record(
        Episode {
            scenario,
            algo: algo.name(),
            mode: Mode::Grid,
            seed,
            reference: &reference,
            wall,
        },
        Outcome {
            reached,
            collisions,
            plans,
            planning,
            smoothness: motion.smoothness,
            direction_changes: motion.direction_changes,
            mean_jerk: motion.mean_jerk,
            sim_time: gw.time(),
            trajectory,
        },
    ))
}

fn empty_record(scenario: &Scenario, algo: Algorithm, seed: u64, r: &Reference, wall: Instant) -> EpisodeRecord {
    let episode = Episode {
        scenario,
        algo: algo.name(),
        mode: Mode::Grid,
        seed,
        reference: r,
        wall,
    };
    let start = [scenario.robot.start[0], scenario.robot.start[1]];
    record(
        episode,
        Outcome {
            reached: false,
            collisions: 0,
            plans: 0,
            planning: 0.0,
            smoothness: 0.0,
            direction_changes: 0,
            mean_jerk: 0.0,
            sim_time: 0.0,
            trajectory: vec![start],
        },
    )
}

/// How an episode moved: the smoothness columns of its record.
pub(crate) struct Motion {
    pub smoothness: f64,
    pub direction_changes: usize,
    pub mean_jerk: f64,
}

impl Motion {
    /// Grid mode: the turning of the distinct cells visited, and ‖Δ²‖ of
    /// the cell displacements (waits included).
    pub(crate) fn of_cells(cells: &[Cell]) -> Motion {
        let mut moves = cells.to_vec();
        moves.dedup();
        let s = smoothness(&crate::metrics::cell_points(&moves));
        let displacements: Vec<[f64; 2]> = cells
            .windows(2)
            .map(|w| [w[1].x as f64 - w[0].x as f64, w[1].y as f64 - w[0].y as f64])
            .collect();
        Motion {
            smoothness: s.total_turn,
            direction_changes: s.direction_changes,
            mean_jerk: mean_second_difference(&displacements),
        }
    }

    /// Continuous mode: the body's heading changes, the direction changes
    /// of its path (`trajectory`, resampled every 0.25 m), and ‖Δ²‖ of the
    /// measured accelerations.
    pub(crate) fn of_states(states: &[crate::sim::RobotState], trajectory: &[[f64; 2]]) -> Motion {
        let accels: Vec<[f64; 2]> = states.iter().skip(1).map(|s| s.accel).collect();
        Motion {
            smoothness: states
                .windows(2)
                .map(|w| wrap_angle(w[1].theta - w[0].theta).abs())
                .sum(),
            direction_changes: direction_changes(trajectory, 0.25),
            mean_jerk: mean_second_difference(&accels),
        }
    }
}

/// Which episode a record is of.
pub(crate) struct Episode<'a> {
    pub scenario: &'a Scenario,
    pub algo: &'a str,
    pub mode: Mode,
    pub seed: u64,
    pub reference: &'a Reference,
    pub wall: Instant,
}

/// What an episode measured, in either mode.
pub(crate) struct Outcome {
    pub reached: bool,
    pub collisions: usize,
    /// Plans made (decisions, for a learned policy) and their total time, ms.
    pub plans: usize,
    pub planning: f64,
    pub smoothness: f64,
    pub direction_changes: usize,
    pub mean_jerk: f64,
    pub sim_time: f64,
    pub trajectory: Vec<[f64; 2]>,
}

/// The record of an episode: success, paper SR, length and ratio are
/// computed the same way in both modes.
pub(crate) fn record(e: Episode, o: Outcome) -> EpisodeRecord {
    let success = o.reached && o.collisions == 0;
    let length = polyline_length(&o.trajectory);
    let end = o.trajectory.last().copied().unwrap_or(e.scenario.goal.position);
    let goal = e.scenario.goal.position;
    EpisodeRecord {
        scenario: e.scenario.name.clone(),
        algo: e.algo.into(),
        mode: e.mode,
        seed: e.seed,
        success,
        reached: o.reached,
        collisions: o.collisions,
        paper_sr: e.reference.paper_sr(success, end),
        length,
        optimal: e.reference.optimal,
        ratio: e
            .reference
            .optimal
            .filter(|&opt| success && opt > 0.0)
            .map(|opt| length / opt),
        planning_ms: if o.plans > 0 { o.planning / o.plans as f64 } else { 0.0 },
        planning_ms_total: o.planning,
        plans: o.plans,
        smoothness: o.smoothness,
        direction_changes: o.direction_changes,
        mean_jerk: o.mean_jerk,
        sim_time: o.sim_time,
        wall_ms: e.wall.elapsed().as_secs_f64() * 1e3,
        final_distance: (end[0] - goal[0]).hypot(end[1] - goal[1]),
        trajectory: o.trajectory,
    }
}
