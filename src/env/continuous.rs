//! The environment in continuous mode, over [`PhysicsWorld`]: each action
//! is a heading the [`HeadingController`] steers toward for one control
//! period; observations are windows of the physics world's rasterization;
//! the smoothness term uses the body's measured acceleration.

use super::observation::{cell_index, fill_coarse, frame_vector, goal_vector};
use super::trail::{fill_trail, Trail};
use super::{Env, History, Observation, ObservationConfig, RewardConfig, StepInfo, Transition};
use crate::control::heading::{action_heading, HeadingController};
use crate::grid::Cell;
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::sim::{PhysicsWorld, Rasterizer, RobotState, Window};
use crate::Result;

pub struct ContinuousEnv {
    pub scenario: Scenario,
    pub robot: DiffDrive,
    pub reward: RewardConfig,
    pub controller: HeadingController,
    /// Truncate after this many steps (default: the time limit in control periods).
    pub max_steps: usize,
    world: PhysicsWorld,
    raster: Rasterizer,
    window: Window,
    obs: Observation,
    steps: usize,
    history: History,
    /// The robot's trail, kept only when the observation has its layers.
    trail: Option<Trail>,
}

impl ContinuousEnv {
    pub fn new(scenario: &Scenario, robot: &DiffDrive, obs: ObservationConfig, reward: RewardConfig) -> Result<Self> {
        let world = PhysicsWorld::new(scenario, robot, scenario.seed)?;
        let raster = Rasterizer::new(scenario, robot.footprint_radius)?;
        let g = raster.static_grid();
        let trail = obs.trail.then(|| Trail::new(g.width(), g.height()));
        Ok(ContinuousEnv {
            scenario: scenario.clone(),
            robot: robot.clone(),
            reward,
            controller: HeadingController::default(),
            max_steps: (scenario.timing.time_limit / scenario.timing.control_period).ceil() as usize,
            world,
            raster,
            window: Window::default(),
            obs: Observation::new(obs),
            steps: 0,
            history: History::default(),
            trail,
        })
    }

    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The static C-space grid's cell holding `p` (clamped to the grid).
    fn cell_of(&self, p: [f64; 2]) -> Cell {
        let g = self.raster.static_grid();
        let r = g.resolution();
        Cell::new(
            ((p[0] / r).max(0.0) as usize).min(g.width() - 1),
            ((p[1] / r).max(0.0) as usize).min(g.height() - 1),
        )
    }

    /// Whether the goal can be reached from the start on the static C-space grid.
    pub fn goal_reachable(&self) -> bool {
        let g = self.raster.static_grid();
        let cell = |p: [f64; 2]| self.cell_of(p);
        let start = self.scenario.robot.start;
        match (
            g.nearest_free(cell([start[0], start[1]])),
            g.nearest_free(cell(self.scenario.goal.position)),
        ) {
            (Some(a), Some(b)) => g.connected(a, b, crate::grid::Connectivity::Eight),
            _ => false,
        }
    }

    /// Manhattan distance to the goal, in cells.
    fn distance(&self, s: &RobotState) -> f64 {
        let g = self.scenario.goal.position;
        ((s.x - g[0]).abs() + (s.y - g[1]).abs()) / self.scenario.resolution
    }

    fn observe(&mut self) {
        let s = self.world.state();
        self.raster.window(&self.world, self.obs.window, &mut self.window);
        let w = self.obs.window;
        let win = &self.window;
        let grid = self.raster.static_grid();
        let (here, goal) = (self.cell_of([s.x, s.y]), self.cell_of(self.scenario.goal.position));
        let coarse = self.obs.coarse;
        if let Some(t) = &mut self.trail {
            t.visit(here);
        }
        let trail = self.trail.as_ref();
        let heading = s.theta - s.omega * self.scenario.timing.dt / 2.0;
        let (sn, cs) = heading.sin_cos();
        let v = [
            (s.v * cs - s.v_lateral * sn) as f32,
            (s.v * sn + s.v_lateral * cs) as f32,
            s.omega as f32,
        ];
        let g = self.scenario.goal.position;
        let to_goal = goal_vector(g[0] - s.x, g[1] - s.y, self.obs.reach(self.scenario.resolution));
        self.obs.push(frame_vector(v, to_goal), |frame| {
            for k in 0..w * w {
                let (i, j) = (k % w, k / w);
                for (c, layer) in [&win.static_layer, &win.moving, &win.goal].into_iter().enumerate() {
                    if layer[k] {
                        frame[cell_index(w, c, i, j)] = 1.0;
                    }
                }
            }
            fill_coarse(frame, w, coarse, grid, here, goal);
            if let Some(t) = trail {
                fill_trail(frame, w, coarse, t, here);
            }
        });
    }
}

impl Env for ContinuousEnv {
    fn reset(&mut self, seed: u64) -> (&Observation, StepInfo) {
        self.world = PhysicsWorld::new(&self.scenario, &self.robot, seed).expect("built once already");
        self.steps = 0;
        if let Some(t) = &mut self.trail {
            t.clear();
        }
        let s = self.world.state();
        let d = self.distance(&s);
        self.history.reset(d);
        self.observe();
        self.obs.repeat_latest();
        let g = self.scenario.goal;
        let reached = (s.x - g.position[0]).hypot(s.y - g.position[1]) <= g.tolerance;
        (
            &self.obs,
            StepInfo {
                distance: d,
                reached,
                ..Default::default()
            },
        )
    }

    fn step(&mut self, action: usize) -> (&Observation, StepInfo) {
        let before = self.world.state();
        let cmd = self
            .controller
            .command(before.theta, action_heading(action), &self.robot);
        self.world.set_wheel_speeds(cmd);
        let s = self.world.control_step();
        self.steps += 1;
        let g = self.scenario.goal;
        let collision = s.collision;
        let reached = !collision && (s.x - g.position[0]).hypot(s.y - g.position[1]) <= g.tolerance;
        let d = self.distance(&s);
        let info = self.history.finish(
            &self.reward,
            Transition {
                distance: d,
                a: s.accel,
                collision,
                reached,
                time: s.t,
                steps: self.steps,
                time_limit: self.scenario.timing.time_limit,
                max_steps: self.max_steps,
            },
        );
        self.observe();
        (&self.obs, info)
    }
}
