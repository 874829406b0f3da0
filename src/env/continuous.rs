//! The environment in continuous mode, over [`PhysicsWorld`]: each action
//! is a heading the [`HeadingController`] steers toward for one control
//! period (DESIGN.md), or, for a policy trained in grid mode, the grid's
//! move driven by the [`CellStep`] controller ([`ActionMeaning`]);
//! observations are windows of the physics world's rasterization; the
//! smoothness term uses the body's measured acceleration, per control
//! period.

use super::decision::{fill_frame, DecisionGrid};
use super::observation::{frame_vector, goal_vector, moves_clear_of};
use super::trail::{fill_trail, Trail};
use super::{
    Env, GoalDistance, History, Observation, ObservationConfig, ProgressDistance, RewardConfig, RewardTerms, StepInfo,
    Transition,
};
use crate::control::cell_step::{CellStep, Route};
use crate::control::heading::{action_heading, HeadingController};
use crate::control::shield::Shield;
use crate::grid::{Cell, MOVES_8};
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::scenario::Scenario;
use crate::sim::{PhysicsWorld, Rasterizer, RobotState, Window};
use crate::Result;

/// What one action of continuous mode does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ActionMeaning {
    /// DESIGN.md's: steer toward the action's heading for one control period.
    #[default]
    Heading,
    /// The grid's move: drive to the centre of the neighbouring cell in the
    /// action's direction, over several control periods, along the route
    /// of cell centres decided so far ([`CellStep`]). The next decision
    /// falls due where the robot must start braking to stop on that centre;
    /// it starts from that target cell and observes around it (the robot is
    /// arriving there). Before a turn of 90° or more the robot first stops
    /// on the previous target. With a [`Shield`] the moves pass through
    /// the safety layer against tracked moving obstacles. Why: a grid-trained policy means "one cell"
    /// by an action; held for one period, a heading moves the robot a third
    /// of a cell and arcs across the corners the grid move (and its mask)
    /// ruled out, and most held-out episodes ended in a collision
    /// (docs/design-log.md).
    CellMove,
}

/// Control periods one cell move may take at most per fine cell of the
/// decision cell's side (it ends early on arrival, a collision, the goal
/// or the time limit).
pub const MAX_PERIODS_PER_MOVE: usize = 40;

pub struct ContinuousEnv {
    pub scenario: Scenario,
    pub robot: DiffDrive,
    pub reward: RewardConfig,
    pub controller: HeadingController,
    pub actions: ActionMeaning,
    pub cell_step: CellStep,
    /// The safety layer under cell moves against moving obstacles
    /// ([`Shield`]); `None` (the default, and in training): the moves are
    /// driven as decided.
    pub shield: Option<Shield>,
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
    /// See [`Self::set_sweep_mask`].
    sweep_mask: f64,
    /// The last cell move's action.
    previous: Option<usize>,
    /// The decided moves' route not yet driven (its end: the last target).
    route: Route,
    /// The last cell move's target cell, where the robot is about to
    /// arrive: the next move starts from it and the observation is centred
    /// on it. `None` before the first move, or when the robot ended a move
    /// away from its target.
    committed: Option<Cell>,
    /// The state after each control period of the last step.
    periods: Vec<RobotState>,
    /// The reward's `d` ([`RewardConfig::distance`]; Manhattan is taken
    /// from the robot's position, not its cell).
    goal_distance: GoalDistance,
    decisions: DecisionGrid,
}

impl ContinuousEnv {
    pub fn new(scenario: &Scenario, robot: &DiffDrive, obs: ObservationConfig, reward: RewardConfig) -> Result<Self> {
        let world = PhysicsWorld::new(scenario, robot, scenario.seed)?;
        let raster = Rasterizer::new(scenario, robot.footprint_radius)?;
        let g = raster.static_grid();
        let goal = g.clamped_cell(scenario.goal.position);
        let decisions = DecisionGrid::new(g, scenario.decision_cell_for(robot.footprint_radius), goal)?;
        let trail = obs.trail.then(|| Trail::new(decisions.width(), decisions.height()));
        let goal_distance = GoalDistance::new(reward.distance, g, goal);
        Ok(ContinuousEnv {
            scenario: scenario.clone(),
            robot: robot.clone(),
            reward,
            controller: HeadingController::default(),
            actions: ActionMeaning::default(),
            cell_step: CellStep::default(),
            shield: None,
            sweep_mask: 0.0,
            max_steps: (scenario.timing.time_limit / scenario.timing.control_period).ceil() as usize,
            world,
            raster,
            window: Window::default(),
            obs: Observation::new(obs),
            steps: 0,
            history: History::default(),
            trail,
            previous: None,
            route: Route::default(),
            committed: None,
            periods: Vec::with_capacity(2 * MAX_PERIODS_PER_MOVE),
            goal_distance,
            decisions,
        })
    }

    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// Keeps the action mask's moves out of the moving obstacles' sweep
    /// over `horizon` s ([`Observation::sweep_free`]; the planners plan on
    /// the same sweep, `NavConfig::prediction`); 0 (the default, and in
    /// training): the mask is the newest frame's alone. Takes effect from
    /// the next observation.
    pub fn set_sweep_mask(&mut self, horizon: f64) {
        self.sweep_mask = horizon;
    }

    /// The observation of the last reset or step.
    pub fn observation(&self) -> &Observation {
        &self.obs
    }

    /// The rasterizer of this world (static C-space grid, moving layers).
    pub fn rasterizer(&self) -> &Rasterizer {
        &self.raster
    }

    /// Holds the body command `(v, ω)` (m/s, rad/s; clamped to the
    /// robot's speed limits, the physics ramps it within the acceleration
    /// limits) for one control period: continuous control without the
    /// heading controller.
    pub fn step_velocity(&mut self, v: f64, omega: f64) -> (&Observation, StepInfo) {
        self.periods.clear();
        let (v, omega) = self.robot.clamp_body(v, omega);
        let info = self.period(self.robot.wheel_speeds(v, omega));
        self.previous = None;
        self.committed = None;
        self.observe();
        (&self.obs, info)
    }

    /// The robot's state after each control period of the last step (one
    /// for [`ActionMeaning::Heading`], several for a cell move).
    pub fn periods(&self) -> &[RobotState] {
        &self.periods
    }

    /// The static C-space grid's cell holding the robot.
    pub fn cell(&self) -> Cell {
        let s = self.world.state();
        self.cell_of([s.x, s.y])
    }

    /// The decision cell the next decision starts from and observes
    /// around: the last cell move's target while the robot is arriving
    /// there, else the robot's own.
    pub fn decision_cell(&self) -> Cell {
        self.committed.unwrap_or_else(|| self.decisions.cell_of(self.cell()))
    }

    /// The goal's decision cell.
    pub fn goal_cell(&self) -> Cell {
        self.decisions.cell_of(self.cell_of(self.scenario.goal.position))
    }

    /// The decision grid's width and height, cells.
    pub fn grid_size(&self) -> (usize, usize) {
        (self.decisions.width(), self.decisions.height())
    }

    /// The lattice the robot decides on.
    pub fn decisions(&self) -> &DecisionGrid {
        &self.decisions
    }

    /// The static C-space grid's cell holding `p` (clamped to the grid).
    fn cell_of(&self, p: [f64; 2]) -> Cell {
        self.raster.static_grid().clamped_cell(p)
    }

    /// Whether the static C-space grid has a free cell for the start and
    /// one for the goal (as grid mode needs to place them).
    pub fn placeable(&self) -> bool {
        let g = self.raster.static_grid();
        let start = self.scenario.robot.start;
        g.nearest_free(self.cell_of([start[0], start[1]])).is_some()
            && g.nearest_free(self.cell_of(self.scenario.goal.position)).is_some()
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

    /// The reward's distance `d` to the goal, in decision cells:
    /// Manhattan from the robot's position, or the geodesic hops of its cell.
    fn distance(&self, s: &RobotState) -> f64 {
        match self.goal_distance.kind {
            ProgressDistance::Geodesic => {
                self.goal_distance.cells(self.cell_of([s.x, s.y])) / self.decisions.factor as f64
            }
            ProgressDistance::Manhattan => {
                let g = self.scenario.goal.position;
                ((s.x - g[0]).abs() + (s.y - g[1]).abs()) / self.decisions.cell
            }
        }
    }

    fn observe(&mut self) {
        let s = self.world.state();
        let here = self.decision_cell();
        let (w, k) = (self.obs.window, self.decisions.factor);
        // The fine window under the decision window.
        let origin = (
            (here.x as i64 - (w / 2) as i64) * k as i64,
            (here.y as i64 - (w / 2) as i64) * k as i64,
        );
        let size = w * k;
        let centre = (origin.0 + (size / 2) as i64, origin.1 + (size / 2) as i64);
        self.raster.window_around(&self.world, centre, size, &mut self.window);
        let win = &self.window;
        let dg = &self.decisions;
        let goal = self.goal_cell();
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
        let to_goal = goal_vector(g[0] - s.x, g[1] - s.y, self.obs.reach(dg.cell));
        let moving = |d: Cell| {
            let (x0, y0) = ((d.x * k) as i64 - origin.0, (d.y * k) as i64 - origin.1);
            (y0..y0 + k as i64).any(|y| (x0..x0 + k as i64).any(|x| win.moving[y as usize * size + x as usize]))
        };
        self.obs.push(frame_vector(v, to_goal), |frame| {
            fill_frame(frame, (w, coarse), dg, (here, goal), moving);
            if let Some(t) = trail {
                fill_trail(frame, w, coarse, t, here);
            }
        });
        self.obs.sweep_free = (self.sweep_mask > 0.0).then(|| {
            let predicted = self.raster.full_grid_predicted(&self.world, self.sweep_mask);
            let bare = self.raster.static_grid();
            // The sweep is the moving layer's: a decision cell that holds some
            // static C-space is not in it (its waypoint and walk keep clear of that).
            let swept = |f: Cell| predicted.is_blocked(f) && bare.is_free(f);
            let d = &dg.occupancy;
            moves_clear_of(here, |x, y| {
                d.checked_cell(x, y)
                    .is_none_or(|c| d.is_blocked(c) || dg.any_fine(c, &predicted, swept))
            })
        });
    }
}

impl Env for ContinuousEnv {
    fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    fn grid_size(&self) -> (usize, usize) {
        ContinuousEnv::grid_size(self)
    }

    fn goal_cell(&self) -> Cell {
        ContinuousEnv::goal_cell(self)
    }

    fn decision_cell(&self) -> Cell {
        ContinuousEnv::decision_cell(self)
    }

    fn cell_size(&self) -> f64 {
        self.decisions.cell
    }

    fn reset(&mut self, seed: u64) -> (&Observation, StepInfo) {
        self.world = PhysicsWorld::new(&self.scenario, &self.robot, seed).expect("built once already");
        self.steps = 0;
        self.previous = None;
        self.route = Route::default();
        self.committed = None;
        self.periods.clear();
        if let Some(t) = &mut self.trail {
            t.clear();
        }
        if let Some(shield) = &mut self.shield {
            shield.reset();
        }
        self.goal_distance
            .follow(self.reward.distance, self.raster.static_grid());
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
        self.periods.clear();
        let info = match self.actions {
            ActionMeaning::Heading => {
                let theta = self.world.state().theta;
                let cmd = self.controller.command(theta, action_heading(action), &self.robot);
                self.period(cmd)
            }
            ActionMeaning::CellMove => self.cell_move(action % MOVES_8.len()),
        };
        self.observe();
        (&self.obs, info)
    }
}

impl ContinuousEnv {
    /// Holds `cmd` for one control period and rewards it.
    fn period(&mut self, cmd: WheelSpeeds) -> StepInfo {
        self.world.set_wheel_speeds(cmd);
        let s = self.world.control_step();
        self.periods.push(s);
        self.steps += 1;
        let g = self.scenario.goal;
        let collision = s.collision;
        let reached = !collision && (s.x - g.position[0]).hypot(s.y - g.position[1]) <= g.tolerance;
        let d = self.distance(&s);
        self.history.finish(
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
        )
    }

    /// [`ActionMeaning::CellMove`]: the periods of one move, their rewards
    /// summed; the last period's info otherwise.
    fn cell_move(&mut self, action: usize) -> StepInfo {
        let mut total = StepInfo::default();
        let r = self.scenario.resolution;
        if let Some(before) = self.previous {
            let turn = (action + 8 - before) % 8;
            if turn.min(8 - turn) >= 2 {
                for _ in 0..MAX_PERIODS_PER_MOVE {
                    let s = self.world.state();
                    if distance_to(&s, self.route.end()) < 0.03 && s.v.abs() < 0.05 {
                        break;
                    }
                    if accumulate(&mut total, self.drive(true)) {
                        return total;
                    }
                }
                self.route = Route::from(self.route.end());
            }
        }
        let (here, m) = (self.decision_cell(), MOVES_8[action]);
        let (tx, ty) = (here.x as i64 + m.dx as i64, here.y as i64 + m.dy as i64);
        let dg = &self.decisions;
        let into = dg.occupancy.checked_cell(tx, ty);
        // The decision cell's waypoint; where it has none (a wall, off the
        // grid), its centre: the move drives into what the mask showed.
        let target = match into.and_then(|d| dg.waypoint(d)) {
            Some(c) => [(c.x as f64 + 0.5) * r, (c.y as f64 + 0.5) * r],
            None => [(tx as f64 + 0.5) * dg.cell, (ty as f64 + 0.5) * dg.cell],
        };
        let periods = MAX_PERIODS_PER_MOVE * dg.factor;
        // On along the route while arriving at its end, else from where
        // the robot is.
        if self.committed.is_none() {
            let s = self.world.state();
            self.route = Route::from([s.x, s.y]);
        }
        self.route.push(target);
        let near = self.cell_step.decision_distance(&self.robot);
        for k in 0..periods {
            let s = self.world.state();
            self.route.advance([s.x, s.y]);
            if k > 0 && self.route.remaining([s.x, s.y]) <= near {
                break;
            }
            if accumulate(&mut total, self.drive(false)) {
                break;
            }
        }
        self.previous = Some(action);
        let s = self.world.state();
        self.route.advance([s.x, s.y]);
        let arriving = self.route.remaining([s.x, s.y]) <= near + 1e-6 && self.route.offset([s.x, s.y]) <= 0.25 * r;
        self.committed = into.filter(|_| arriving);
        total
    }

    /// One control period of the cell-step controller along the route,
    /// through the shield when there is one.
    fn drive(&mut self, stop: bool) -> StepInfo {
        let s = self.world.state();
        let nominal = self
            .cell_step
            .command(&s, &self.route, self.scenario.resolution, stop, &self.robot);
        let cmd = match &mut self.shield {
            Some(shield) => shield.filter(&self.world, &s, nominal, &self.route.points()[1..], &self.robot),
            None => self.robot.wheel_speeds(nominal.0, nominal.1),
        };
        self.period(cmd)
    }
}

/// The robot's distance from point `p`, m.
fn distance_to(s: &RobotState, p: [f64; 2]) -> f64 {
    (s.x - p[0]).hypot(s.y - p[1])
}

/// Adds period `i`'s reward to `total`, which otherwise takes `i`'s info;
/// whether the episode ended.
fn accumulate(total: &mut StepInfo, i: StepInfo) -> bool {
    let t = total.terms;
    *total = StepInfo {
        reward: total.reward + i.reward,
        terms: RewardTerms {
            progress: t.progress + i.terms.progress,
            collision: t.collision + i.terms.collision,
            smoothness: t.smoothness + i.terms.smoothness,
            terminal: t.terminal + i.terms.terminal,
        },
        ..i
    };
    i.terminated || i.truncated
}
