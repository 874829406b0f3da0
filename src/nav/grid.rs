//! The grid-mode navigation stack, one decision per tick
//! ([`GridStack::decide`]): observe (SIPP's tracker), replan when the
//! [`ReplanPolicy`] says so (grid search on the look-ahead layer, or SIPP
//! in time with grid search as its fallback), take the next cell of the
//! path unless the moving layer blocks it (the grid stepper), and when
//! held where something is coming, step aside ([`super::recovery`]).
//!
//! ```
//! use gundamq::experiment::suite::ScenarioSpec;
//! use gundamq::nav::{GridStack, NavConfig, PlanTarget, PlannerChoice};
//! use gundamq::plan::Algorithm;
//! use gundamq::sim::GridWorld;
//! let scenario = ScenarioSpec::parse("crossing").unwrap().scenario(0).unwrap();
//! let robot = scenario.robot.load().unwrap();
//! let radius = robot.footprint_radius;
//! let mut world = GridWorld::new(&scenario, radius, 0).unwrap();
//! let tick = world.tick(robot.limits.max_linear_speed).unwrap();
//! let goal = PlanTarget::of(&scenario, radius).unwrap().goal.unwrap();
//! let cfg = NavConfig::default();
//! let sipp = PlannerChoice { algo: Algorithm::Sipp, seed: 0 };
//! let mut stack = GridStack::new(sipp, goal, radius, tick, &cfg);
//! let start = world.static_grid.clamped_cell([scenario.robot.start[0], scenario.robot.start[1]]);
//! let mut here = world.static_grid.nearest_free(start).unwrap();
//! while here != goal && world.time() < scenario.timing.time_limit {
//!     let mv = stack.decide(&world, here);
//!     here = mv.to;
//!     world.advance(mv.dt);
//! }
//! assert_eq!(here, goal);
//! ```

use super::planner::NavPlanner;
use super::recovery::{evasive_cell, EVADE_LOOK_AHEAD};
use super::replan::ReplanPolicy;
use super::timeline::{forecast_timeline, scripted_timeline};
use super::{NavConfig, PlannerChoice, ORACLE_REPLAN};
use crate::control::track::Track;
use crate::control::tracker::Tracker;
use crate::grid::{move_ticks, walk, Cell, OccupancyGrid};
use crate::plan::sipp::{sipp, SippConfig, TimedPlan};
use crate::plan::{Algorithm, PlanError};
use crate::sim::GridWorld;
use std::time::Instant;

/// One tick's decision: stay or move to `to`, taking `dt` s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridMove {
    pub to: Cell,
    pub dt: f64,
}

/// Everything one grid episode's robot decides with.
pub struct GridStack<'a> {
    cfg: &'a NavConfig,
    planner: NavPlanner,
    policy: ReplanPolicy,
    tracker: Tracker,
    goal: Cell,
    /// The robot's disc radius, m (SIPP grows the tracks by it).
    radius: f64,
    /// Seconds per straight cell move.
    tick: f64,
    sipp_cfg: SippConfig,
    /// The cells being followed, and the index of the cell the robot is on.
    path: Vec<Cell>,
    step: usize,
    /// SIPP's schedule for `path`.
    schedule: Option<TimedPlan>,
    /// Why the last plan failed, when it did.
    pub last_failure: Option<PlanError>,
    /// Wall time spent planning, ms.
    pub planning_ms: f64,
}

impl<'a> GridStack<'a> {
    /// The stack of `choice` toward `goal` for a robot of footprint
    /// `radius`, moving a straight cell per `tick` s.
    pub fn new(
        PlannerChoice { algo, seed }: PlannerChoice,
        goal: Cell,
        radius: f64,
        tick: f64,
        cfg: &'a NavConfig,
    ) -> Self {
        let period = if algo == Algorithm::Sipp && cfg.sipp_oracle.is_some() {
            ORACLE_REPLAN
        } else {
            cfg.replan_period_of(algo)
        };
        GridStack {
            cfg,
            planner: NavPlanner::new(algo, seed),
            // Grid search is cheap: a trigger replans at once.
            policy: ReplanPolicy::new(cfg.replanning, period, 0.0),
            tracker: Tracker::new(cfg.forecast),
            goal,
            radius,
            tick,
            sipp_cfg: SippConfig::at_tick(tick),
            path: Vec::new(),
            step: 0,
            schedule: None,
            last_failure: None,
            planning_ms: 0.0,
        }
    }

    /// Plans made so far.
    pub fn plans(&self) -> usize {
        self.policy.plans()
    }

    /// The cells being followed, from the one the robot is on.
    pub fn path(&self) -> &[Cell] {
        self.path.get(self.step..).unwrap_or_default()
    }

    /// Where the robot on `here` goes this tick.
    pub fn decide(&mut self, gw: &GridWorld, here: Cell) -> GridMove {
        let timed = self.planner.algo == Algorithm::Sipp;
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
            self.tracker.observe_positions(gw.time(), gw.observed())
        } else {
            Vec::new()
        };
        let next = self.path.get(self.step + 1).copied();
        let waiting = next.is_some() && self.departure(gw) > gw.time() + 1e-9;
        let blocked = next.is_none_or(|n| !waiting && occupancy.is_blocked(n));
        if self.policy.due(gw.time(), blocked, next.is_none()) {
            // Standing in a moving obstacle's inflated cells must not
            // stop the planner from finding the way out.
            occupancy.set_blocked(here, false);
            self.replan(gw, here, &occupancy, &tracks, blocked);
        }
        let mv = self.step_along(gw, here, &occupancy);
        if mv.to == here && threatened && self.cfg.replanning {
            // Cells the sweep keeps clear for longer are the better refuge.
            let longer = gw.occupancy_within(EVADE_LOOK_AHEAD * self.cfg.prediction);
            if let Some(n) = evasive_cell(&gw.static_grid, [&longer, &occupancy], here, self.goal) {
                self.path.clear();
                return GridMove {
                    to: n,
                    dt: self.tick * move_ticks(here, n),
                };
            }
        }
        mv
    }

    /// When the schedule lets the robot leave its cell (now, without one).
    fn departure(&self, gw: &GridWorld) -> f64 {
        self.schedule.as_ref().map_or(gw.time(), |p| p.departure(self.step))
    }

    /// A new plan from `here`; `blocked`: the path's next move was.
    fn replan(&mut self, gw: &GridWorld, here: Cell, occupancy: &OccupancyGrid, tracks: &[Track], blocked: bool) {
        let previous = self.schedule.take();
        let t0 = Instant::now();
        let found = if self.planner.algo == Algorithm::Sipp {
            self.timed_plan(gw, here, tracks)
        } else {
            self.planner.plan_grid(occupancy, here, self.goal).map(|p| p.cells)
        };
        self.planning_ms += t0.elapsed().as_secs_f64() * 1e3;
        self.policy.planned(gw.time());
        match found {
            Ok(found) => {
                self.last_failure = None;
                // Waypoints become the cells between them, one tick each,
                // each checked against the moving layer like grid search's.
                self.path = if self.planner.algo.is_sampling() {
                    walk_waypoints(&found, |c| occupancy.is_free(c))
                } else {
                    found
                };
                self.step = 0;
            }
            Err(why) => {
                self.last_failure = Some(why);
                if blocked {
                    self.path.clear();
                    self.step = 0;
                } else {
                    // A periodic replan that fails keeps a path whose next
                    // move is free, as continuous mode does.
                    self.schedule = previous;
                }
            }
        }
    }

    /// SIPP's schedule from `here` (the scripts' future for the oracle,
    /// else the tracks' forecast); without one, grid search on the
    /// look-ahead layer, as the others.
    fn timed_plan(&mut self, gw: &GridWorld, here: Cell, tracks: &[Track]) -> Result<Vec<Cell>, PlanError> {
        let mut timeline = match self.cfg.sipp_oracle {
            Some(horizon) => scripted_timeline(gw, horizon, self.tick),
            None => forecast_timeline(&gw.static_grid, tracks, self.radius, gw.time(), self.tick, self.cfg),
        };
        timeline.release(here, gw.time(), self.sipp_cfg.diagonal);
        match sipp(&gw.static_grid, &timeline, here, self.goal, gw.time(), &self.sipp_cfg) {
            Ok(plan) => {
                let cells = plan.cells();
                self.schedule = Some(plan);
                Ok(cells)
            }
            Err(_) => {
                let mut layer = gw.occupancy();
                layer.set_blocked(here, false);
                self.planner.plan_grid(&layer, here, self.goal).map(|p| p.cells)
            }
        }
    }

    /// The grid stepper: the path's next cell when its departure has come
    /// and the moving layer leaves it free (or replanning is off), else a
    /// wait (until the departure, a tick at most).
    fn step_along(&mut self, gw: &GridWorld, here: Cell, occupancy: &OccupancyGrid) -> GridMove {
        let stay = GridMove {
            to: here,
            dt: self.tick,
        };
        let Some(n) = self.path.get(self.step + 1).copied() else {
            return stay;
        };
        let depart = self.departure(gw);
        if depart > gw.time() + 1e-9 {
            GridMove {
                to: here,
                dt: (depart - gw.time()).min(self.tick),
            }
        } else if !occupancy.is_blocked(n) || !self.cfg.replanning {
            self.step += 1;
            GridMove {
                to: n,
                dt: self.tick * move_ticks(here, n),
            }
        } else {
            stay
        }
    }
}

/// The 8-connected walk through `waypoints` ([`walk`] of each segment).
fn walk_waypoints(waypoints: &[Cell], is_free: impl Fn(Cell) -> bool) -> Vec<Cell> {
    let mut cells = waypoints.first().copied().into_iter().collect::<Vec<_>>();
    for pair in waypoints.windows(2) {
        cells.extend(walk(pair[0], pair[1], &is_free).into_iter().skip(1));
    }
    cells
}
