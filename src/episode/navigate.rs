//! Plan-and-execute episodes in both modes, with the same planners.
//!
//! **Continuous mode** (Rapier): grid planners plan on the rasterized
//! C-space grid (static + moving obstacles, inflated by the footprint
//! radius) and their cells become world waypoints; RRT / RRT* plan in the
//! [`ContinuousSpace`] of the static shapes plus the moving obstacles where
//! they are now. A regulated pure-pursuit follower drives the body. The
//! robot replans every `replan_period` (grid planners) or
//! `sampling_replan_period` (sampling planners, in both modes), and at once
//! when a moving obstacle sweeps into the next `horizon` metres of its
//! path or no path was found (a sampling planner at most once per
//! `replan_period`, a grid planner at once). An emergency
//! stop zeroes the wheel command when the robot's disc, swept forward by
//! its stopping distance, would touch a moving obstacle.
//!
//! **Grid mode** ([`GridWorld`]): the same planners on the same C-space
//! grid, the robot moving one cell per tick (a diagonal takes √2 ticks),
//! obstacles moving along the same scripts; replans when the next cell is
//! blocked and at the same period. RRT / RRT* waypoints become the
//! 8-connected cells between them ([`walk`]), so a sampling planner's
//! robot also steps through, and is checked in, every cell at top speed.
//! It waits in place when no path exists.
//!
//! **SIPP** ([`crate::plan::sipp`]) plans in time in both modes around the
//! tracked obstacles' predicted occupancy ([`Timeline::predict`] of the
//! [`Tracker`]'s estimates, observed every tick or control period). Grid
//! mode keeps its schedule, waiting until each departure; continuous mode
//! follows its cells with the local planner, held at the next wait point
//! until its departure. Without a safe schedule it falls back to A* on the
//! look-ahead grid.
//!
//! Both record the metrics of DESIGN.md (see [`EpisodeRecord`]).

use super::method::Method;
use super::planner::{NavPlanner, SamplingConfig};
use super::record::{cells_to_points, move_contact, move_ticks, record, Episode, EpisodeRecord, Outcome, Reference};
use crate::control::dwa::{Dwa, DwaConfig};
use crate::control::pure_pursuit::{PurePursuit, PurePursuitConfig};
use crate::control::safety::{imminent_collision, path_blocked, pose};
use crate::control::track::Track;
use crate::control::tracker::{Forecast, Tracker};
use crate::control::Follower;
use crate::env::Mode;
use crate::grid::{walk, Cell, Connectivity, DistanceField, OccupancyGrid};
use crate::plan::continuous_space::ContinuousSpace;
use crate::plan::sipp::{sipp, MovingDisc, SippConfig, TimedPlan, Timeline};
use crate::plan::space::Space;
use crate::plan::Algorithm;
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::scenario::Scenario;
use crate::sim::rasterizer::predicted_times;
use crate::sim::{GridWorld, PhysicsWorld, Rasterizer};
use crate::Result;
use rapier2d::math::Pose;
use rapier2d::parry::shape::SharedShape;
use std::time::Instant;

/// Execution settings; every default is visible here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavConfig {
    /// Periodic replanning of grid planners, s.
    pub replan_period: f64,
    /// Periodic replanning of RRT / RRT*, s.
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
    /// What drives the robot along the path in continuous mode.
    pub local: Follower,
    pub dwa: DwaConfig,
    pub sampling: SamplingConfig,
    /// How far SIPP predicts the tracked obstacles at their estimated
    /// velocity, s; afterwards each is taken to stay where it got to.
    pub sipp_horizon: f64,
    /// The speed SIPP schedules continuous-mode moves at, as a share of
    /// the top speed (turns and acceleration keep the body below it).
    pub sipp_speed: f64,
    /// Continuous mode: when no path gets past the moving obstacles'
    /// look-ahead sweep (`prediction`), plan round them where they are
    /// now and let the local planner keep the robot out of their way: it
    /// advances toward the gap the sweep closes and takes it when it
    /// opens, instead of standing where the plan failed until a whole way
    /// is clear (a barrier that lifts for a few seconds was never passed).
    /// Off: it holds. Grid mode always holds: it has no local planner, and
    /// its one-cell move check let the robot walk into a cart's lane on
    /// such a path and stand there to be struck (measured on the held-out
    /// `crosswalk`).
    pub present_fallback: bool,
    /// Grid mode: SIPP plans on the moving obstacles' **scripted** future
    /// over this many seconds instead of their tracked velocities, and
    /// replans only when its next move is blocked or every 10 s. Not a
    /// navigation method (no robot knows the scripts): an upper bound on
    /// what perfect prediction can buy, to tell a world nothing can cross
    /// from one the trackers' extrapolation fails (`compare --oracle`).
    pub sipp_oracle: Option<f64>,
    /// How the tracker forecasts moving obstacles for the DWA, SIPP and
    /// the safety layer ([`Forecast`]); the look-ahead sweep of the other
    /// planners stays at the measured velocities.
    pub forecast: Forecast,
    /// How far SIPP follows a replayed (periodic) obstacle's forecast, s;
    /// afterwards it is taken to be gone (its replay is as good later on,
    /// and the next replan looks again).
    pub replay_horizon: f64,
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
            local: Follower::default(),
            dwa: DwaConfig::default(),
            sampling: SamplingConfig::default(),
            sipp_horizon: 8.0,
            sipp_speed: 0.8,
            present_fallback: true,
            sipp_oracle: None,
            forecast: Forecast::default(),
            replay_horizon: 30.0,
        }
    }
}

impl NavConfig {
    /// How often `algo` replans periodically, s (both modes: a sampling
    /// planner's fresh seed draws a new path each time, and a robot
    /// switching between them every second wanders).
    pub fn replan_period_of(&self, algo: Algorithm) -> f64 {
        if algo.is_sampling() {
            self.sampling_replan_period
        } else {
            self.replan_period
        }
    }

    /// The least time between two plans of `algo` that a trigger (no
    /// path, an obstacle sweeping into the path) may ask for, s: none for
    /// grid search (it is cheap), `replan_period` for a sampling planner,
    /// whose failure spends its whole sample budget and which would
    /// otherwise replan every control period while traffic crosses its path.
    pub fn min_replan_interval(&self, algo: Algorithm) -> f64 {
        if algo.is_sampling() {
            self.replan_period
        } else {
            0.0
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

/// How the continuous stack makes a path: the planner, the spaces it
/// plans in, and the C-space reference for its start and goal cells.
struct PathMaker<'a> {
    planner: NavPlanner,
    cfg: &'a NavConfig,
    scenario: &'a Scenario,
    reference: &'a Reference,
    raster: Rasterizer,
    statics: Vec<(SharedShape, Pose)>,
    /// Planning radius: the footprint plus the planner's clearance.
    radius: f64,
    free_area: f64,
    /// SIPP's schedule for the current path (its step `k` is waypoint `k + 1`).
    schedule: Option<TimedPlan>,
    /// Seconds per straight cell move SIPP schedules.
    sipp_tick: f64,
}

impl<'a> PathMaker<'a> {
    /// The path maker of `algo` in `world`: it plans with the footprint
    /// plus the planner's clearance.
    fn new(
        (scenario, world): (&'a Scenario, &PhysicsWorld),
        (algo, seed): (Algorithm, u64),
        robot: &DiffDrive,
        cfg: &'a NavConfig,
        reference: &'a Reference,
    ) -> Result<Self> {
        let clearance = if algo.is_sampling() {
            cfg.sampling_clearance
        } else {
            cfg.clearance
        };
        let radius = robot.footprint_radius + clearance;
        let free_cells = reference.grid.len() - reference.grid.blocked_count();
        Ok(PathMaker {
            planner: NavPlanner::new(algo, seed),
            cfg,
            scenario,
            reference,
            raster: Rasterizer::new(scenario, radius)?,
            statics: world.static_shapes(),
            radius,
            free_area: free_cells as f64 * scenario.resolution.powi(2),
            schedule: None,
            sipp_tick: scenario.resolution / (cfg.sipp_speed * robot.limits.max_linear_speed),
        })
    }

    /// A path from `here` to the goal through the world as it is now
    /// (waypoints, m), or `None` when the planner finds none. SIPP also
    /// leaves its schedule in `self.schedule`.
    fn plan(&mut self, world: &PhysicsWorld, here: [f64; 2], tracks: &[Track]) -> Option<Vec<[f64; 2]>> {
        self.schedule = None;
        let path = if self.planner.algo == Algorithm::Sipp {
            self.timed_path(world, here, tracks)
        } else {
            self.untimed_path(world, here, self.cfg.prediction)
        };
        if path.is_some() || !self.cfg.present_fallback || self.cfg.prediction <= 0.0 {
            return path;
        }
        // Only a sweep can differ from the present: without anything
        // moving, a second try would only be a second sample budget.
        let moving = world
            .obstacles()
            .any(|o| o.active && o.velocity[0].hypot(o.velocity[1]) > 1e-9);
        if moving {
            self.untimed_path(world, here, 0.0)
        } else {
            None
        }
    }

    /// The sampling or grid planner's path round the moving obstacles
    /// predicted over `prediction` s (SIPP's fallback is grid search).
    fn untimed_path(&mut self, world: &PhysicsWorld, here: [f64; 2], prediction: f64) -> Option<Vec<[f64; 2]>> {
        if self.planner.algo.is_sampling() {
            self.sampling_path(world, here, prediction)
        } else {
            self.grid_path(world, here, prediction)
        }
    }

    /// SIPP on the static C-space grid around the tracked obstacles,
    /// predicted at their estimated velocities.
    fn timed_path(&mut self, world: &PhysicsWorld, here: [f64; 2], tracks: &[Track]) -> Option<Vec<[f64; 2]>> {
        let now = world.time();
        let grid = self.raster.static_grid();
        let start = grid.nearest_free(self.reference.cell(here))?;
        let mut timeline = forecast_timeline(grid, tracks, self.radius, now, self.sipp_tick, self.cfg);
        let cfg = SippConfig::at_tick(self.sipp_tick);
        timeline.release(start, now, cfg.diagonal);
        let Ok(plan) = sipp(grid, &timeline, start, self.reference.goal?, now, &cfg) else {
            // No safe schedule: A* on the look-ahead layer, as the others.
            return self.grid_path(world, here, self.cfg.prediction);
        };
        let pts = self.waypoints(here, &plan.cells());
        self.schedule = Some(plan);
        Some(pts)
    }

    /// World waypoints of a cell path: `here`, the cell centres, the goal.
    fn waypoints(&self, here: [f64; 2], cells: &[Cell]) -> Vec<[f64; 2]> {
        let mut pts = cells_to_points(cells, self.scenario.resolution);
        pts.insert(0, here);
        pts.push(self.scenario.goal.position);
        pts
    }

    /// The waypoint the robot must wait at now, if the schedule has one:
    /// the first step still ahead (`progress` is the follower's segment)
    /// whose departure lies after both its arrival and `now`.
    fn hold(&self, now: f64, progress: usize) -> Option<usize> {
        let plan = self.schedule.as_ref()?;
        (0..plan.steps.len())
            .find(|&k| {
                let depart = plan.departure(k);
                k + 1 >= progress && depart > now + 1e-6 && depart > plan.steps[k].time + 1e-6
            })
            .map(|k| k + 1)
    }

    /// RRT / RRT* in the continuous space of the static shapes and the
    /// moving obstacles at their positions predicted over `prediction` s.
    fn sampling_path(&mut self, world: &PhysicsWorld, here: [f64; 2], prediction: f64) -> Option<Vec<[f64; 2]>> {
        let mut obstacles = self.statics.clone();
        for o in world.obstacles().filter(|o| o.active) {
            for tau in predicted_times(prediction) {
                let p = [o.position[0] + o.velocity[0] * tau, o.position[1] + o.velocity[1] * tau];
                obstacles.push((o.collider_shape.clone(), pose(p, o.angle)));
            }
        }
        let s = self.scenario;
        let space = ContinuousSpace::new([0.0, 0.0], s.size, self.radius, obstacles, self.free_area);
        let start = if Space::is_free(&space, &here) {
            Some(here)
        } else {
            self.raster
                .full_grid(world)
                .nearest_free(self.reference.cell(here))
                .map(|c| cells_to_points(&[c], s.resolution)[0])
        };
        let (mut path, _) = self
            .planner
            .plan_continuous(&space, start?, s.goal.position, &self.cfg.sampling)?;
        if path[0] != here {
            path.insert(0, here);
        }
        Some(path)
    }

    /// A grid planner on the C-space grid with the moving obstacles marked
    /// where they are and where their velocity takes them within
    /// `prediction` s.
    fn grid_path(&mut self, world: &PhysicsWorld, here: [f64; 2], prediction: f64) -> Option<Vec<[f64; 2]>> {
        let occupancy = self.raster.full_grid_predicted(world, prediction);
        let start = occupancy.nearest_free(self.reference.cell(here))?;
        let p = self.planner.plan_grid(&occupancy, start, self.reference.goal?).ok()?;
        let cells = if self.cfg.smooth {
            crate::plan::smooth_cells(&occupancy, &p.cells)
        } else {
            p.cells
        };
        Some(self.waypoints(here, &cells))
    }
}

fn continuous(
    scenario: &Scenario,
    robot: &DiffDrive,
    algo: Algorithm,
    seed: u64,
    cfg: &NavConfig,
) -> Result<EpisodeRecord> {
    let wall = Instant::now();
    let reference = Reference::new(scenario, robot.footprint_radius)?;
    let mut world = PhysicsWorld::new(scenario, robot, seed)?;
    let mut maker = PathMaker::new((scenario, &world), (algo, seed), robot, cfg, &reference)?;
    let radius = maker.radius;
    // The follower's corner check: the robot's own disc against static shapes.
    let body_space = ContinuousSpace::new(
        [0.0, 0.0],
        scenario.size,
        robot.footprint_radius,
        maker.statics.clone(),
        1.0,
    );
    let drive_free = |a: [f64; 2], b: [f64; 2]| Space::edge_free(&body_space, &a, &b);
    let goal = scenario.goal;
    let period = cfg.replan_period_of(algo);
    let mut follower: Option<PurePursuit> = None;
    // The DWA's view: static clearance from the bare static grid, moving
    // obstacles as the tracker estimates them.
    let local = match cfg.local {
        Follower::Dwa => Some((
            Dwa::new(cfg.dwa),
            DistanceField::new(Rasterizer::new(scenario, 0.0)?.static_grid()),
        )),
        Follower::PurePursuit => None,
    };
    let control_period = scenario.timing.control_period;
    let (mut plans, mut planning) = (0usize, 0.0f64);
    let (mut next_plan, mut earliest) = (0.0, 0.0);
    let mut stand_at = [scenario.robot.start[0], scenario.robot.start[1]];
    let mut blocked_ahead = false;
    let mut states = vec![world.state()];
    // Observed every control period, so velocity estimates span one period.
    let mut tracker = Tracker::new(cfg.forecast);
    let dist = |x: f64, y: f64| (x - goal.position[0]).hypot(y - goal.position[1]);
    let mut reached = dist(states[0].x, states[0].y) <= goal.tolerance;
    while !reached && world.time() < scenario.timing.time_limit - 1e-9 {
        let s = *states.last().expect("non-empty");
        // Only the DWA and SIPP read the tracks.
        let tracks = if local.is_some() || algo == Algorithm::Sipp {
            tracker.observe(&world)
        } else {
            Vec::new()
        };
        let now = world.time();
        let triggered = (follower.is_none() || blocked_ahead) && now >= earliest - 1e-9;
        let due = triggered || (cfg.replanning && now >= next_plan - 1e-9);
        if due && (cfg.replanning || plans == 0 || follower.is_none()) {
            let previous = maker.schedule.take();
            let t0 = Instant::now();
            let path = maker.plan(&world, [s.x, s.y], &tracks);
            planning += t0.elapsed().as_secs_f64() * 1e3;
            plans += 1;
            next_plan = now + period;
            earliest = now + cfg.min_replan_interval(algo);
            stand_at = [s.x, s.y];
            // A periodic replan that fails keeps a path nothing blocks: a
            // sampling planner's failure is often its sample budget, not
            // the map, and someone passing over the goal fails every plan
            // while the way there is still clear.
            if path.is_some() || blocked_ahead {
                follower = path.map(|p| PurePursuit::new(cfg.follower, p));
            } else if follower.is_some() {
                maker.schedule = previous;
            }
        }
        // A timed plan's wait: drive to the waypoint, then hold there.
        // (Pure pursuit updates its own progress when there is no schedule.)
        let hold = follower.as_mut().and_then(|f| {
            if local.is_some() || maker.schedule.is_some() {
                f.update_progress([s.x, s.y]);
            }
            maker.hold(world.time(), f.progress())
        });
        let mut cmd = match (&mut follower, &local) {
            (f, Some((dwa, field))) => {
                let limit = dwa.clearance_limit(robot.footprint_radius, scenario.resolution);
                let clearance = |p: [f64; 2]| field.clearance_within(p, limit);
                let (v, w) = match f {
                    Some(f) => {
                        let end = hold.map_or(f.path().len(), |j| j + 1);
                        let ahead = &f.path()[f.progress().min(end - 1)..end];
                        dwa.choose(&s, robot, control_period, ahead, &clearance, &tracks)
                    }
                    // Without a path the robot holds where the last plan
                    // failed, turned to the goal, and still steps out of
                    // what comes at it.
                    None => dwa.hold(
                        &s,
                        robot,
                        control_period,
                        (stand_at, goal.position),
                        &clearance,
                        &tracks,
                    ),
                };
                robot.wheel_speeds(v, w)
            }
            (Some(f), None) => match hold {
                Some(j) if (f.path()[j][0] - s.x).hypot(f.path()[j][1] - s.y) < 0.5 * scenario.resolution => {
                    WheelSpeeds::default()
                }
                _ => f.command_checked(&s, robot, &drive_free),
            },
            (None, _) => WheelSpeeds::default(),
        };
        // The last resort. Under the DWA only for a command that drives
        // forward: one that backs away from a walker must not be stopped.
        let applies = local.is_none() || robot.body_velocity(cmd).0 > 0.0;
        if cfg.emergency_stop && applies && imminent_collision(&world, &s, robot, cfg.stop_margin) {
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
    let outcome = Outcome {
        reached,
        collisions: world.collision_events(),
        struck_while_stopped: world.collision_events_while_stopped(),
        contacts: world.contacts().to_vec(),
        plans,
        planning,
        ..Outcome::of_states(&states)
    };
    Ok(record(
        Episode {
            scenario,
            method: Method::Planner(algo),
            mode: Mode::Continuous,
            seed,
            reference: &reference,
            wall,
        },
        outcome,
    ))
}

fn grid(scenario: &Scenario, robot: &DiffDrive, algo: Algorithm, seed: u64, cfg: &NavConfig) -> Result<EpisodeRecord> {
    let wall = Instant::now();
    let radius = robot.footprint_radius;
    let reference = Reference::new(scenario, radius)?;
    let episode = |reference| Episode {
        scenario,
        method: Method::Planner(algo),
        mode: Mode::Grid,
        seed,
        reference,
        wall,
    };
    let mut gw = GridWorld::new(scenario, radius, seed)?;
    gw.set_prediction(cfg.prediction);
    let tick = gw.tick(robot.limits.max_linear_speed)?;
    let res = scenario.resolution;
    let mut planner = NavPlanner::new(algo, seed);
    let (Some(start), Some(goal)) = (reference.start, reference.goal) else {
        // No free start or goal cell: the robot cannot move.
        let outcome = Outcome {
            trajectory: vec![[scenario.robot.start[0], scenario.robot.start[1]]],
            ..Default::default()
        };
        return Ok(record(episode(&reference), outcome));
    };
    let timed = algo == Algorithm::Sipp;
    let sipp_cfg = SippConfig::at_tick(tick);
    let mut tracker = Tracker::new(cfg.forecast);
    let mut schedule: Option<TimedPlan> = None;
    let mut here = start;
    let mut cells = vec![here];
    let mut path: Vec<Cell> = Vec::new();
    let mut step = 0usize;
    let (mut plans, mut planning) = (0usize, 0.0f64);
    let mut next_plan = 0.0;
    let (mut collisions, mut touching) = (0usize, false);
    let mut struck_while_stopped = 0usize;
    let mut contacts = Vec::new();
    while here != goal && gw.time() < scenario.timing.time_limit - 1e-9 {
        // A timed plan predicts for itself: it checks its next move
        // against the obstacles where they are, the others against the
        // look-ahead layer.
        let mut occupancy = if timed { gw.occupancy_now() } else { gw.occupancy() };
        // Something moving will be on the robot's cell within the
        // look-ahead (SIPP's schedule does its own waiting).
        let threatened = !timed && occupancy.is_blocked(here);
        // Observed every tick, so the velocity estimates span one tick
        // (only SIPP reads them).
        let tracks = if timed {
            tracker.observe_positions(gw.time(), gw.observed())
        } else {
            Vec::new()
        };
        let next = path.get(step + 1).copied();
        let depart = schedule.as_ref().map_or(gw.time(), |p| p.departure(step));
        let waiting = next.is_some() && depart > gw.time() + 1e-9;
        let blocked = next.is_none_or(|n| !waiting && occupancy.is_blocked(n));
        let due = blocked || (cfg.replanning && gw.time() >= next_plan - 1e-9);
        // Without replanning only a missing plan is (re)made.
        if due && (cfg.replanning || plans == 0 || next.is_none()) {
            // Standing in a moving obstacle's inflated cells must not
            // stop the planner from finding the way out.
            occupancy.set_blocked(here, false);
            let previous = schedule.take();
            let t0 = Instant::now();
            let found = if timed {
                let mut timeline = match cfg.sipp_oracle {
                    Some(horizon) => scripted_timeline(&gw, horizon, tick),
                    None => forecast_timeline(&gw.static_grid, &tracks, radius, gw.time(), tick, cfg),
                };
                timeline.release(here, gw.time(), sipp_cfg.diagonal);
                let plan = sipp(&gw.static_grid, &timeline, here, goal, gw.time(), &sipp_cfg).ok();
                let cells = plan.as_ref().map(TimedPlan::cells);
                schedule = plan;
                // No safe schedule: A* on the look-ahead layer, as the others.
                cells.or_else(|| {
                    let mut layer = gw.occupancy();
                    layer.set_blocked(here, false);
                    planner.plan_grid(&layer, here, goal).ok().map(|p| p.cells)
                })
            } else {
                planner.plan_grid(&occupancy, here, goal).ok().map(|p| p.cells)
            };
            planning += t0.elapsed().as_secs_f64() * 1e3;
            plans += 1;
            next_plan = gw.time()
                + if timed && cfg.sipp_oracle.is_some() {
                    ORACLE_REPLAN
                } else {
                    cfg.replan_period_of(algo)
                };
            match found {
                Some(found) => {
                    // Waypoints become the cells between them, one tick each,
                    // each checked against the moving layer like grid search's.
                    path = if algo.is_sampling() {
                        walk_waypoints(&found, |c| occupancy.is_free(c))
                    } else {
                        found
                    };
                    step = 0;
                }
                // A periodic replan that fails keeps a path whose next
                // move is free, as continuous mode does.
                None if !blocked => schedule = previous,
                None => {
                    path.clear();
                    step = 0;
                }
            }
        }
        let mut dt = tick;
        let was = here;
        if let Some(n) = path.get(step + 1).copied() {
            let depart = schedule.as_ref().map_or(gw.time(), |p| p.departure(step));
            if depart > gw.time() + 1e-9 {
                // The schedule says wait: until the departure, a tick at most.
                dt = (depart - gw.time()).min(tick);
            } else if !occupancy.is_blocked(n) || !cfg.replanning {
                dt = tick * move_ticks(here, n);
                here = n;
                step += 1;
            }
        }
        // Held where something is coming: step aside to the free
        // neighbour nearest the goal, as the continuous robot's local
        // planner does, rather than wait to be struck.
        if here == was && threatened && cfg.replanning {
            // Cells the sweep keeps clear for longer are the better refuge.
            let longer = gw.occupancy_within(EVADE_LOOK_AHEAD * cfg.prediction);
            if let Some(n) = evasive_cell(&gw.static_grid, [&longer, &occupancy], here, goal) {
                dt = tick * move_ticks(here, n);
                here = n;
                path.clear();
            }
        }
        gw.advance(dt);
        cells.push(here);
        let now = gw.moving_at(here);
        if now && !touching {
            collisions += 1;
            contacts.push(move_contact(&gw, (was, here), res, dt));
            if here == was {
                struck_while_stopped += 1;
            }
        }
        touching = now;
    }
    let outcome = Outcome {
        reached: here == goal,
        collisions,
        struck_while_stopped,
        contacts,
        plans,
        planning,
        ..Outcome::of_cells(&cells, res, gw.time())
    };
    Ok(record(episode(&reference), outcome))
}

/// How much longer than the planners' look-ahead a grid robot's evasive
/// step looks for a refuge.
const EVADE_LOOK_AHEAD: f64 = 3.0;

/// The neighbour of `here` a move may reach on the static grid (the corner
/// rule) that the first look-ahead layer of `layers` shows free, else the
/// second, nearest `goal` among them.
fn evasive_cell(statics: &OccupancyGrid, layers: [&OccupancyGrid; 2], here: Cell, goal: Cell) -> Option<Cell> {
    let d = |c: Cell| (c.x as f64 - goal.x as f64).hypot(c.y as f64 - goal.y as f64);
    let moves = statics.neighbours(here, Connectivity::Eight);
    layers.iter().find_map(|layer| {
        moves
            .iter()
            .map(|&(n, _)| n)
            .filter(|&n| layer.is_free(n))
            .min_by(|&a, &b| d(a).total_cmp(&d(b)))
    })
}

/// How far ahead `compare --oracle` lets SIPP see the scripts, s.
pub const ORACLE_HORIZON: f64 = 30.0;

/// How often the oracle replans when nothing blocks it, s: its plan is
/// exact up to the sampling, and each plan simulates every script ahead.
const ORACLE_REPLAN: f64 = 10.0;

/// The cells the moving obstacles' scripts really cover over `horizon` s
/// (see [`NavConfig::sipp_oracle`]), sampled finely enough that no
/// obstacle moves more than half a cell between samples or half a
/// `tick`, each sample blocking its cells for a step either side.
fn scripted_timeline(gw: &GridWorld, horizon: f64, tick: f64) -> Timeline {
    let res = gw.scenario.resolution;
    let fastest = gw
        .scenario
        .moving
        .iter()
        .map(|m| m.script.max_speed())
        .fold(0.0, f64::max);
    let step = (0.5 * tick).min(0.5 * res / fastest.max(1e-9));
    let mut timeline = Timeline::new(&gw.static_grid);
    gw.scripted_future(horizon, step, |c, t| timeline.block(c, t - step, t + step));
    timeline
}

/// SIPP's timeline of the tracks from `now`: a replayed (periodic) track
/// is sampled along its replay over `cfg.replay_horizon` s, each sample's
/// discs taken for a sample's time either side (samples lie at most half a
/// cell and half a `tick` apart); the rest are predicted at constant
/// velocity over `cfg.sipp_horizon` s ([`Timeline::predict`]).
fn forecast_timeline(
    grid: &OccupancyGrid,
    tracks: &[Track],
    radius: f64,
    now: f64,
    tick: f64,
    cfg: &NavConfig,
) -> Timeline {
    let (replayed, extrapolated): (Vec<&Track>, Vec<&Track>) = tracks.iter().partition(|t| t.replay.is_some());
    let mut timeline = Timeline::predict(grid, &moving_discs(extrapolated, radius), now, cfg.sipp_horizon);
    for track in replayed {
        let step = (0.5 * tick).min(0.5 * grid.resolution() / track.speed_bound().max(1e-9));
        let samples = (cfg.replay_horizon / step).ceil() as usize;
        for k in 0..=samples {
            let t = k as f64 * step;
            for (centre, r) in track.at(t).covering_discs() {
                timeline.block_disc(grid, centre, r + radius, now + t - step, now + t + step);
            }
        }
    }
    timeline
}

/// Tracks as SIPP's discs: the discs covering each outline, grown by the
/// robot's radius, moving at the track's velocity.
fn moving_discs<'a>(tracks: impl IntoIterator<Item = &'a Track>, radius: f64) -> Vec<MovingDisc> {
    tracks
        .into_iter()
        .flat_map(|t| {
            t.covering_discs().into_iter().map(|(position, r)| MovingDisc {
                position,
                velocity: t.velocity,
                radius: r + radius,
            })
        })
        .collect()
}

/// The 8-connected walk through `waypoints` ([`walk`] of each segment).
fn walk_waypoints(waypoints: &[Cell], is_free: impl Fn(Cell) -> bool) -> Vec<Cell> {
    let mut cells = waypoints.first().copied().into_iter().collect::<Vec<_>>();
    for pair in waypoints.windows(2) {
        cells.extend(walk(pair[0], pair[1], &is_free).into_iter().skip(1));
    }
    cells
}
