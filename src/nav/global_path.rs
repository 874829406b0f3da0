//! The continuous stack's global planner: a path from where the robot is
//! to the goal through the world as it is now, by the episode's planner.
//! Grid planners search the rasterized C-space grid (static obstacles and
//! the moving ones swept over the look-ahead), RRT / RRT* sample the
//! continuous space of the static shapes and the swept obstacles, SIPP
//! plans in time round the tracked obstacles' forecast and falls back to
//! grid search. When nothing gets past the sweep, the planner tries again
//! round the obstacles where they are (`present_fallback`).

use super::planner::NavPlanner;
use super::timeline::forecast_timeline;
use super::{NavConfig, PlannerChoice};
use crate::control::safety::pose;
use crate::control::track::Track;
use crate::grid::{cells_to_points, Cell};
use crate::plan::continuous_space::ContinuousSpace;
use crate::plan::sipp::{sipp, SippConfig, TimedPlan};
use crate::plan::space::Space;
use crate::plan::{Algorithm, PlanError};
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::sim::physics::ObstacleView;
use crate::sim::rasterizer::predicted_times;
use crate::sim::{PhysicsWorld, Rasterizer};
use crate::Result;
use rapier2d::math::Pose;
use rapier2d::parry::shape::SharedShape;

/// A global plan: world waypoints from the robot to the goal, and SIPP's
/// schedule for them (its step `k` is waypoint `k + 1`).
#[derive(Clone, Debug)]
pub struct GlobalPath {
    pub waypoints: Vec<[f64; 2]>,
    pub schedule: Option<TimedPlan>,
}

/// Why no global path was made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanFailure {
    #[error("the robot's cell and every free cell near it are blocked")]
    NoFreeStart,
    #[error("the goal has no free cell in the C-space grid")]
    NoFreeGoal,
    #[error("grid search: {0}")]
    Grid(#[from] PlanError),
    #[error("the sampling planner found no path within its sample budget")]
    SamplingBudget,
}

/// Where the planner plans to: the goal's C-space cell and the free area
/// (which sizes the sampling planners' budget), from the episode's
/// C-space reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanTarget {
    pub goal: Option<Cell>,
    pub free_area: f64,
}

impl PlanTarget {
    /// The target of `scenario` for a robot of footprint `radius`: the
    /// free cell nearest the goal and the free area of the static C-space.
    pub fn of(scenario: &Scenario, radius: f64) -> Result<Self> {
        let raster = Rasterizer::new(scenario, radius)?;
        Ok(PlanTarget::in_grid(raster.static_grid(), scenario))
    }

    /// The same from the static C-space `grid` of `scenario`.
    pub fn in_grid(grid: &crate::grid::OccupancyGrid, scenario: &Scenario) -> Self {
        let free_cells = grid.len() - grid.blocked_count();
        PlanTarget {
            goal: grid.nearest_free(grid.clamped_cell(scenario.goal.position)),
            free_area: free_cells as f64 * scenario.resolution.powi(2),
        }
    }
}

/// How the continuous stack makes a path: the planner and the spaces it
/// plans in.
pub struct GlobalPlanner<'a> {
    pub planner: NavPlanner,
    cfg: &'a NavConfig,
    scenario: &'a Scenario,
    target: PlanTarget,
    raster: Rasterizer,
    pub(super) statics: Vec<(SharedShape, Pose)>,
    /// Planning radius: the footprint plus the planner's clearance.
    pub radius: f64,
    /// Seconds per straight cell move SIPP schedules.
    sipp_tick: f64,
}

impl<'a> GlobalPlanner<'a> {
    /// The planner of `algo` in `world`: it plans with the footprint plus
    /// the planner's clearance.
    pub fn new(
        scenario: &'a Scenario,
        world: &PhysicsWorld,
        PlannerChoice { algo, seed }: PlannerChoice,
        robot: &DiffDrive,
        cfg: &'a NavConfig,
        target: PlanTarget,
    ) -> Result<Self> {
        let clearance = if algo.is_sampling() {
            cfg.sampling_clearance
        } else {
            cfg.clearance
        };
        let radius = robot.footprint_radius + clearance;
        Ok(GlobalPlanner {
            planner: NavPlanner::new(algo, seed),
            cfg,
            scenario,
            target,
            raster: Rasterizer::new(scenario, radius)?,
            statics: world.static_shapes(),
            radius,
            sipp_tick: scenario.resolution / (cfg.sipp_speed * robot.limits.max_linear_speed),
        })
    }

    /// A path from `here` to the goal through the world as the stack sees
    /// it now: `seen` the moving obstacles, `tracks` the same as tracked
    /// (SIPP's forecast).
    pub fn plan(
        &mut self,
        world: &PhysicsWorld,
        here: [f64; 2],
        tracks: &[Track],
        seen: &[ObstacleView],
    ) -> std::result::Result<GlobalPath, PlanFailure> {
        let path = if self.planner.algo == Algorithm::Sipp {
            self.timed_path(world.time(), here, tracks, seen)
        } else {
            self.untimed_path(seen, here, self.cfg.prediction)
        };
        if path.is_ok() || !self.cfg.present_fallback || self.cfg.prediction <= 0.0 {
            return path;
        }
        // Only a sweep can differ from the present: without anything
        // moving, a second try would only be a second sample budget.
        let moving = seen.iter().any(|o| o.velocity[0].hypot(o.velocity[1]) > 1e-9);
        if moving {
            self.untimed_path(seen, here, 0.0)
        } else {
            path
        }
    }

    /// The sampling or grid planner's path round the moving obstacles
    /// predicted over `prediction` s (SIPP's fallback is grid search).
    fn untimed_path(
        &mut self,
        seen: &[ObstacleView],
        here: [f64; 2],
        prediction: f64,
    ) -> std::result::Result<GlobalPath, PlanFailure> {
        let waypoints = if self.planner.algo.is_sampling() {
            self.sampling_path(seen, here, prediction)?
        } else {
            self.grid_path(seen, here, prediction)?
        };
        Ok(GlobalPath {
            waypoints,
            schedule: None,
        })
    }

    /// SIPP on the static C-space grid around the tracked obstacles,
    /// predicted at their estimated velocities.
    fn timed_path(
        &mut self,
        now: f64,
        here: [f64; 2],
        tracks: &[Track],
        seen: &[ObstacleView],
    ) -> std::result::Result<GlobalPath, PlanFailure> {
        let grid = self.raster.static_grid();
        let start = grid
            .nearest_free(grid.clamped_cell(here))
            .ok_or(PlanFailure::NoFreeStart)?;
        let goal = self.target.goal.ok_or(PlanFailure::NoFreeGoal)?;
        let mut timeline = forecast_timeline(grid, tracks, self.radius, now, self.sipp_tick, self.cfg);
        let cfg = SippConfig::at_tick(self.sipp_tick);
        timeline.release(start, now, cfg.diagonal);
        match sipp(grid, &timeline, start, goal, now, &cfg) {
            Ok(plan) => Ok(GlobalPath {
                waypoints: self.waypoints(here, &plan.cells()),
                schedule: Some(plan),
            }),
            // No safe schedule: A* on the look-ahead layer, as the others.
            Err(_) => self.untimed_path(seen, here, self.cfg.prediction),
        }
    }

    /// World waypoints of a cell path: `here`, the cell centres, the goal.
    fn waypoints(&self, here: [f64; 2], cells: &[Cell]) -> Vec<[f64; 2]> {
        let mut pts = cells_to_points(cells, self.scenario.resolution);
        pts.insert(0, here);
        pts.push(self.scenario.goal.position);
        pts
    }

    /// RRT / RRT* in the continuous space of the static shapes and the
    /// moving obstacles at their positions predicted over `prediction` s.
    fn sampling_path(
        &mut self,
        seen: &[ObstacleView],
        here: [f64; 2],
        prediction: f64,
    ) -> std::result::Result<Vec<[f64; 2]>, PlanFailure> {
        let mut obstacles = self.statics.clone();
        for o in seen {
            for tau in predicted_times(prediction) {
                let p = [o.position[0] + o.velocity[0] * tau, o.position[1] + o.velocity[1] * tau];
                obstacles.push((o.collider_shape.clone(), pose(p, o.angle)));
            }
        }
        let s = self.scenario;
        let space = ContinuousSpace::new([0.0, 0.0], s.size, self.radius, obstacles, self.target.free_area);
        let start = if Space::is_free(&space, &here) {
            Some(here)
        } else {
            let full = self.raster.full_grid_predicted_of(seen.iter().cloned(), 0.0);
            full.nearest_free(full.clamped_cell(here))
                .map(|c| cells_to_points(&[c], s.resolution)[0])
        };
        let (mut path, _) = self
            .planner
            .plan_continuous(
                &space,
                start.ok_or(PlanFailure::NoFreeStart)?,
                s.goal.position,
                &self.cfg.sampling,
            )
            .ok_or(PlanFailure::SamplingBudget)?;
        if path[0] != here {
            path.insert(0, here);
        }
        Ok(path)
    }

    /// A grid planner on the C-space grid with the moving obstacles marked
    /// where they are and where their velocity takes them within
    /// `prediction` s.
    fn grid_path(
        &mut self,
        seen: &[ObstacleView],
        here: [f64; 2],
        prediction: f64,
    ) -> std::result::Result<Vec<[f64; 2]>, PlanFailure> {
        let occupancy = self.raster.full_grid_predicted_of(seen.iter().cloned(), prediction);
        let start = occupancy
            .nearest_free(occupancy.clamped_cell(here))
            .ok_or(PlanFailure::NoFreeStart)?;
        let goal = self.target.goal.ok_or(PlanFailure::NoFreeGoal)?;
        let p = self.planner.plan_grid(&occupancy, start, goal)?;
        let cells = if self.cfg.smooth {
            crate::plan::smooth_cells(&occupancy, &p.cells)
        } else {
            p.cells
        };
        Ok(self.waypoints(here, &cells))
    }
}

/// The waypoint the robot must wait at now, if `plan` has one: the first
/// step still ahead (`progress` is the follower's segment) whose departure
/// lies after both its arrival and `now`.
pub fn schedule_hold(plan: &TimedPlan, now: f64, progress: usize) -> Option<usize> {
    (0..plan.steps.len())
        .find(|&k| {
            let depart = plan.departure(k);
            k + 1 >= progress && depart > now + 1e-6 && depart > plan.steps[k].time + 1e-6
        })
        .map(|k| k + 1)
}
