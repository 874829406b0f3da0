//! The environment in grid mode, over [`GridWorld`]: the robot moves one
//! cell per action; a move into a static cell, across a blocked corner,
//! off the grid, or into (or being run over by) a moving obstacle is a
//! collision and ends the episode.

use super::observation::{cell_index, fill_coarse, frame_vector, goal_vector, moves_clear_of};
use super::trail::{fill_trail, Trail};
use super::{Env, GoalDistance, History, Observation, ObservationConfig, RewardConfig, StepInfo, Transition};
use crate::grid::{Cell, Connectivity, MOVES_8};
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::sim::appear::stopping_distance;
use crate::sim::rasterizer::goal_in_window;
use crate::sim::GridWorld;
use crate::{Error, Result};

pub struct GridEnv {
    pub scenario: Scenario,
    pub robot: DiffDrive,
    pub reward: RewardConfig,
    /// Truncate after this many steps (default: the time limit in ticks).
    pub max_steps: usize,
    world: GridWorld,
    obs: Observation,
    start: Cell,
    goal: Cell,
    here: Cell,
    tick: f64,
    steps: usize,
    history: History,
    /// The robot's trail, kept only when the observation has its layers.
    trail: Option<Trail>,
    /// The reward's `d` ([`RewardConfig::distance`]).
    goal_distance: GoalDistance,
}

impl GridEnv {
    pub fn new(scenario: &Scenario, robot: &DiffDrive, obs: ObservationConfig, reward: RewardConfig) -> Result<Self> {
        let world = GridWorld::new(scenario, robot.footprint_radius, scenario.seed)?;
        let cell = |p: [f64; 2]| world.cell_of(p);
        let g = &world.static_grid;
        let none = |what: &str| Error::invalid(what, "no free cell of the C-space grid near it");
        let start = g
            .nearest_free(cell([scenario.robot.start[0], scenario.robot.start[1]]))
            .ok_or_else(|| none("robot.start"))?;
        let goal = g
            .nearest_free(cell(scenario.goal.position))
            .ok_or_else(|| none("goal.position"))?;
        let tick = world.tick(robot.limits.max_linear_speed)?;
        let trail = obs.trail.then(|| Trail::new(g.width(), g.height()));
        let goal_distance = GoalDistance::new(reward.distance, g, goal);
        Ok(GridEnv {
            scenario: scenario.clone(),
            robot: robot.clone(),
            reward,
            max_steps: (scenario.timing.time_limit / tick).ceil() as usize,
            world,
            obs: Observation::new(obs),
            start,
            goal,
            here: start,
            tick,
            steps: 0,
            history: History::default(),
            trail,
            goal_distance,
        })
    }

    /// Keeps the action mask's moves out of the moving obstacles' sweep
    /// over `horizon` s ([`Observation::sweep_free`]; the planners plan on
    /// the same sweep, `NavConfig::prediction`); 0 (the default, and in
    /// training): the mask is the newest frame's alone. Takes effect from
    /// the next observation.
    pub fn set_sweep_mask(&mut self, horizon: f64) {
        self.world.set_prediction(horizon);
    }

    /// The robot's cell.
    pub fn cell(&self) -> Cell {
        self.here
    }

    pub fn goal(&self) -> Cell {
        self.goal
    }

    pub fn world(&self) -> &GridWorld {
        &self.world
    }

    /// Seconds per straight move (a diagonal takes √2 of it).
    pub fn tick(&self) -> f64 {
        self.tick
    }

    /// The observation of the last reset or step.
    pub fn observation(&self) -> &Observation {
        &self.obs
    }

    fn observe(&mut self, velocity: [f32; 3]) {
        let w = self.obs.window;
        let half = (w / 2) as i64;
        let (here, goal) = (self.here, self.goal);
        let world = &self.world;
        let coarse = self.obs.coarse;
        let res = self.scenario.resolution;
        if let Some(t) = &mut self.trail {
            t.visit(here);
        }
        let trail = self.trail.as_ref();
        let to_goal = goal_vector(
            (goal.x as f64 - here.x as f64) * res,
            (goal.y as f64 - here.y as f64) * res,
            self.obs.reach(res),
        );
        self.obs.push(frame_vector(velocity, to_goal), |frame| {
            for j in 0..w {
                for i in 0..w {
                    let (x, y) = (here.x as i64 + i as i64 - half, here.y as i64 + j as i64 - half);
                    match world.static_grid.checked_cell(x, y) {
                        None => frame[cell_index(w, 0, i, j)] = 1.0,
                        Some(c) => {
                            if world.static_grid.is_blocked(c) {
                                frame[cell_index(w, 0, i, j)] = 1.0;
                            }
                            if world.moving_at(c) {
                                frame[cell_index(w, 1, i, j)] = 1.0;
                            }
                        }
                    }
                }
            }
            let (gx, gy) = goal_in_window(goal.x as i64 - here.x as i64, goal.y as i64 - here.y as i64, w);
            frame[cell_index(w, 2, gx, gy)] = 1.0;
            fill_coarse(frame, w, coarse, &world.static_grid, here, goal);
            if let Some(t) = trail {
                fill_trail(frame, w, coarse, t, here);
            }
        });
        // The world keeps the sweep as its planning layer, updated as it advances.
        let w = &self.world;
        self.obs.sweep_free = (w.prediction > 0.0).then(|| {
            let g = &w.static_grid;
            moves_clear_of(here, |x, y| {
                g.checked_cell(x, y)
                    .is_none_or(|c| g.is_blocked(c) || w.predicted_at(c))
            })
        });
    }
}

impl Env for GridEnv {
    fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    fn grid_size(&self) -> (usize, usize) {
        (self.world.static_grid.width(), self.world.static_grid.height())
    }

    fn goal_cell(&self) -> Cell {
        self.goal
    }

    fn decision_cell(&self) -> Cell {
        self.here
    }

    fn reset(&mut self, seed: u64) -> (&Observation, StepInfo) {
        self.world.reset(seed);
        self.here = self.start;
        self.steps = 0;
        if let Some(t) = &mut self.trail {
            t.clear();
        }
        self.goal_distance.follow(self.reward.distance, &self.world.static_grid);
        let d = self.goal_distance.cells(self.here);
        self.history.reset(d);
        self.observe([0.0; 3]);
        self.obs.repeat_latest();
        let info = StepInfo {
            distance: d,
            reached: self.here == self.goal,
            ..Default::default()
        };
        (&self.obs, info)
    }

    fn step(&mut self, action: usize) -> (&Observation, StepInfo) {
        let m = MOVES_8[action % MOVES_8.len()];
        let g = &self.world.static_grid;
        let target = g.checked_cell(self.here.x as i64 + m.dx as i64, self.here.y as i64 + m.dy as i64);
        let legal =
            target.filter(|&t| g.move_cost(self.here, t, Connectivity::Eight).is_some() && !self.world.moving_at(t));
        let mut collision = legal.is_none();
        let (a, dt) = match legal {
            Some(t) => {
                self.here = t;
                ([m.dx as f64, m.dy as f64], self.tick * m.cost)
            }
            None => ([0.0, 0.0], self.tick),
        };
        let lim = self.robot.limits;
        let speed = if legal.is_some() { lim.max_linear_speed } else { 0.0 };
        let at = self.world.static_grid.cell_center(self.here);
        self.world
            .set_robot([at.0, at.1], stopping_distance(speed, lim.max_linear_acceleration));
        self.world.advance(dt);
        collision |= self.world.moving_at(self.here);
        self.steps += 1;
        let reached = !collision && self.here == self.goal;
        let d = self.goal_distance.cells(self.here);
        let info = self.history.finish(
            &self.reward,
            Transition {
                distance: d,
                a,
                collision,
                reached,
                time: self.world.time(),
                steps: self.steps,
                time_limit: self.scenario.timing.time_limit,
                max_steps: self.max_steps,
            },
        );
        let res = self.scenario.resolution;
        self.observe([(a[0] * res / dt) as f32, (a[1] * res / dt) as f32, 0.0]);
        (&self.obs, info)
    }
}
