//! Grid mode: the scenario rasterized once, the robot moving cell to cell,
//! the moving obstacles following the same scripts discretized to ticks.
//!
//! - The static layer is the physics world's rasterization inflated by the
//!   robot's footprint radius (the C-space grid the planners use in both
//!   modes), so a free cell is a safe robot centre.
//! - One tick is one move: a straight move lasts `resolution / v_max`
//!   seconds, a diagonal one √2 times that; waiting in place lasts a
//!   straight move. The clock and the obstacle scripts advance by the same
//!   time, so grid-mode episodes have comparable durations.
//! - Moving obstacles are rasterized at their script position, inflated by
//!   the robot's radius. Bouncing scripts test the raw (uninflated) static
//!   layer at the obstacle's cell and the world border, a cell-wise version
//!   of the physics world's exact test, so bouncers can take slightly
//!   different paths in the two modes; waypoint scripts are identical.
//! - A collision is the robot's cell entering the inflated moving layer.

use super::contact::{unit_toward, Contact, Touched};
use super::geometry::{past_border, pose, shared_shape};
use super::rasterizer::{predicted_times, Rasterizer};
use crate::grid::{Cell, OccupancyGrid};
use crate::scenario::bounds;
use crate::scenario::{Scenario, ScriptState};
use crate::{Error, Result};
use rapier2d::parry::shape::SharedShape;

#[derive(Clone)]
struct GridObstacle {
    shape: SharedShape,
    angle: f64,
    radius: f64,
    state: ScriptState,
    active: bool,
    /// When it came into existence, for one scheduled to appear ([`super::appear`]).
    appeared_at: Option<f64>,
}

/// A scenario in grid mode.
pub struct GridWorld {
    pub scenario: Scenario,
    /// The robot's footprint radius the C-space is inflated by, m.
    pub robot_radius: f64,
    /// The static C-space layer.
    pub static_grid: OccupancyGrid,
    raw_static: OccupancyGrid,
    raster: Rasterizer,
    obstacles: Vec<GridObstacle>,
    time: f64,
    moving: Vec<bool>,
    /// `moving` plus where obstacles are headed within `prediction` s.
    predicted: Vec<bool>,
    /// Look-ahead of the planning layer, s (see [`Rasterizer::full_grid_predicted`]).
    pub prediction: f64,
    /// The last advance's length, s (for contacts with obstacles that appeared in it).
    last_advance: f64,
    /// Where the robot is and how far it needs to stop, m, as its stack
    /// last said ([`Self::set_robot`]): an appearing obstacle waits until
    /// it leaves the robot clear.
    robot: Option<([f64; 2], f64)>,
    /// The robot's velocity between its last two positions, m/s (for
    /// reactive movers).
    robot_velocity: [f64; 2],
}

impl GridWorld {
    /// Rasterizes `scenario` for a robot of `robot_radius`; `seed` feeds
    /// the random walks as in [`super::PhysicsWorld::new`].
    pub fn new(scenario: &Scenario, robot_radius: f64, seed: u64) -> Result<Self> {
        let raster = Rasterizer::new(scenario, robot_radius)?;
        let raw_static = Rasterizer::new(scenario, 0.0)?.static_grid().clone();
        let obstacles = scenario
            .moving
            .iter()
            .enumerate()
            .map(|(i, m)| GridObstacle {
                shape: shared_shape(&m.shape),
                angle: m.angle,
                radius: m.shape.bounding_radius(),
                state: start_state(scenario, &raw_static, i, seed, robot_radius),
                active: m.active(0.0),
                appeared_at: None,
            })
            .collect();
        let mut world = GridWorld {
            scenario: scenario.clone(),
            robot_radius,
            static_grid: raster.static_grid().clone(),
            raw_static,
            raster,
            obstacles,
            time: 0.0,
            moving: Vec::new(),
            predicted: Vec::new(),
            prediction: 0.0,
            last_advance: 0.0,
            robot: None,
            robot_velocity: [0.0, 0.0],
        };
        world.rasterize_moving();
        Ok(world)
    }

    /// Restarts the clock and the scripts for a new episode of `seed`,
    /// keeping the rasterized static layers.
    pub fn reset(&mut self, seed: u64) {
        for (i, o) in self.obstacles.iter_mut().enumerate() {
            o.state = start_state(&self.scenario, &self.raw_static, i, seed, self.robot_radius);
            o.active = self.scenario.moving[i].active(0.0);
            o.appeared_at = None;
        }
        self.robot = None;
        self.robot_velocity = [0.0, 0.0];
        self.time = 0.0;
        self.last_advance = 0.0;
        self.rasterize_moving();
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Seconds per straight move for a robot of top speed `v_max`; an
    /// error when the time limit holds more than [`bounds::STEPS`] ticks
    /// (the same per-episode cap as physics steps), naming the fields.
    pub fn tick(&self, v_max: f64) -> Result<f64> {
        let tick = self.scenario.resolution / v_max;
        let ticks = self.scenario.timing.time_limit / tick;
        if !(tick.is_finite() && tick > 0.0) || ticks > bounds::STEPS {
            return Err(Error::format(
                &self.scenario.path,
                0,
                "timing.time_limit",
                format!(
                    "grid mode would take {ticks:.0} ticks (time_limit × top speed {v_max} m/s / resolution {} m), \
                     more than {:.0}; shorten the limit or take coarser cells",
                    self.scenario.resolution,
                    bounds::STEPS
                ),
            ));
        }
        Ok(tick)
    }

    /// Advances the clock and the obstacle scripts by `dt` seconds (the
    /// scripts in sub-steps of the physics `dt`, as in continuous mode).
    pub fn advance(&mut self, dt: f64) {
        let robot = crate::sim::crowd::Body {
            position: self.robot.map_or(
                [self.scenario.robot.start[0], self.scenario.robot.start[1]],
                |(at, _)| at,
            ),
            velocity: self.robot_velocity,
            radius: self.robot_radius,
            active: true,
        };
        advance_scripts(&mut self.obstacles, &self.scenario, &self.raw_static, (dt, robot));
        self.time += dt;
        self.last_advance = dt;
        // The moving layer marks every cell an inflated shape touches, up to
        // a cell's diagonal beyond it: the clearance must exceed that too.
        let reach = self.scenario.resolution * std::f64::consts::SQRT_2;
        let robot = self
            .robot
            .map(|(at, stop)| (SharedShape::ball(self.robot_radius as f32), pose(at, 0.0), stop + reach));
        for (o, m) in self.obstacles.iter_mut().zip(&self.scenario.moving) {
            let clear = || {
                robot.as_ref().is_none_or(|(body, at, stop)| {
                    let here = pose(o.state.position, o.angle);
                    super::appear::spot_clear((body.as_ref(), at), o.shape.as_ref(), &here, *stop)
                })
            };
            o.active = super::appear::present(m, &mut o.appeared_at, self.time, clear);
        }
        self.rasterize_moving();
    }

    /// Where the robot stands (m) and how far it needs to stop (m), for
    /// the next [`Self::advance`]'s appearing obstacles.
    pub fn set_robot(&mut self, at: [f64; 2], stopping: f64) {
        if let (Some((before, _)), true) = (self.robot, self.last_advance > 0.0) {
            self.robot_velocity = [
                (at[0] - before[0]) / self.last_advance,
                (at[1] - before[1]) / self.last_advance,
            ];
        }
        self.robot = Some((at, stopping));
    }

    /// The obstacles whose appearance came later than scheduled so far.
    pub fn appear_delays(&self) -> Vec<super::appear::AppearDelay> {
        let moving = self
            .scenario
            .moving
            .iter()
            .zip(self.obstacles.iter().map(|o| o.appeared_at));
        super::appear::delays(moving, self.last_advance, self.time)
    }

    /// Calls `mark(cell, t)` for every cell an active moving obstacle
    /// (inflated by the robot's radius) covers at the times `t` = now,
    /// now + `step`, … up to `horizon` s ahead, with the obstacles moved by
    /// their **scripts** on copies of their states (random walks included:
    /// the copy draws what the episode will draw). This is the future no
    /// tracker can know; it exists for the oracle bound (`compare
    /// --oracle`), never for a navigation method. Reactive movers are
    /// simulated as if the robot stood where it is.
    pub fn scripted_future(&self, horizon: f64, step: f64, mut mark: impl FnMut(Cell, f64)) {
        let mut obstacles = self.obstacles.clone();
        let robot = crate::sim::crowd::Body {
            position: self.robot.map_or(
                [self.scenario.robot.start[0], self.scenario.robot.start[1]],
                |(at, _)| at,
            ),
            velocity: [0.0, 0.0],
            radius: self.robot_radius,
            active: true,
        };
        let steps = (horizon.max(0.0) / step).ceil() as usize;
        for k in 0..=steps {
            if k > 0 {
                advance_scripts(&mut obstacles, &self.scenario, &self.raw_static, (step, robot));
            }
            let t = self.time + k as f64 * step;
            for (o, m) in obstacles.iter().zip(&self.scenario.moving) {
                // Now as it is; later as scheduled (the oracle does not
                // know when a held-back appearance will come).
                if if k == 0 { o.active } else { m.active(t) } {
                    let at = pose(o.state.position, o.angle);
                    self.raster
                        .shape_cells(o.shape.as_ref(), &at, self.robot_radius, |c| mark(c, t));
                }
            }
        }
    }

    fn rasterize_moving(&mut self) {
        let (mut moving, mut predicted) = (std::mem::take(&mut self.moving), std::mem::take(&mut self.predicted));
        for layer in [&mut moving, &mut predicted] {
            layer.clear();
            layer.resize(self.static_grid.len(), false);
        }
        self.sweep(self.prediction, |i, now| {
            predicted[i] = true;
            if now {
                moving[i] = true;
            }
        });
        (self.moving, self.predicted) = (moving, predicted);
    }

    /// Calls `mark(cell index, now)` for every cell an active moving
    /// obstacle (inflated by the robot's radius) covers now or at the
    /// look-ahead times of `horizon` s (`now` is false for those).
    fn sweep(&self, horizon: f64, mut mark: impl FnMut(usize, bool)) {
        let w = self.static_grid.width();
        for o in self.obstacles.iter().filter(|o| o.active) {
            for tau in predicted_times(horizon) {
                let s = &o.state;
                let p = [s.position[0] + s.velocity[0] * tau, s.position[1] + s.velocity[1] * tau];
                self.raster
                    .shape_cells(o.shape.as_ref(), &pose(p, o.angle), self.robot_radius, |c| {
                        mark(c.y * w + c.x, tau == 0.0)
                    });
            }
        }
    }

    /// True when a moving obstacle (inflated) covers the cell now.
    pub fn moving_at(&self, c: Cell) -> bool {
        self.static_grid.contains(c) && self.moving[self.static_grid.index(c)]
    }

    /// True when a moving obstacle (inflated) covers the cell now or where
    /// its velocity takes it within [`Self::prediction`] s: the planning layer.
    pub fn predicted_at(&self, c: Cell) -> bool {
        self.static_grid.contains(c) && self.predicted[self.static_grid.index(c)]
    }

    /// Sets the planning layer's look-ahead, s.
    pub fn set_prediction(&mut self, horizon: f64) {
        self.prediction = horizon;
        self.rasterize_moving();
    }

    /// Static and (predicted) moving layers together: what a planner sees now.
    pub fn occupancy(&self) -> OccupancyGrid {
        self.static_with(&self.predicted)
    }

    /// The static layer with the moving obstacles marked where they are
    /// and where their velocity takes them within `horizon` s (the
    /// planning layer's look-ahead left as it is).
    pub fn occupancy_within(&self, horizon: f64) -> OccupancyGrid {
        let mut layer = vec![false; self.static_grid.len()];
        self.sweep(horizon, |i, _| layer[i] = true);
        self.static_with(&layer)
    }

    /// Static and moving layers as they are now, without the look-ahead:
    /// what a timed plan, which predicts for itself, checks its next move on.
    pub fn occupancy_now(&self) -> OccupancyGrid {
        self.static_with(&self.moving)
    }

    /// The static layer with `layer`'s cells blocked too.
    fn static_with(&self, layer: &[bool]) -> OccupancyGrid {
        let blocked: Vec<bool> = self
            .static_grid
            .blocked_flags()
            .iter()
            .zip(layer)
            .map(|(&s, &m)| s || m)
            .collect();
        OccupancyGrid::from_blocked(
            self.static_grid.width(),
            self.static_grid.height(),
            self.scenario.resolution,
            blocked,
        )
        .expect("same size as the static grid")
    }

    /// The cell of a world point, clamped into the grid.
    pub fn cell_of(&self, p: [f64; 2]) -> Cell {
        self.static_grid.clamped_cell(p)
    }

    /// The contact a robot at `at` (m), moving at `robot_velocity`, makes
    /// with the moving layer now ([`Contact`]): with the active obstacle
    /// whose bounding circle is nearest, the normal toward its centre.
    pub fn contact_at(&self, at: [f64; 2], robot_velocity: [f64; 2]) -> Contact {
        let gap = |o: &GridObstacle| {
            let p = o.state.position;
            (p[0] - at[0]).hypot(p[1] - at[1]) - o.radius
        };
        let nearest = self
            .obstacles
            .iter()
            .zip(&self.scenario.moving)
            .filter(|(o, _)| o.active)
            .min_by(|a, b| gap(a.0).total_cmp(&gap(b.0)));
        match nearest {
            Some((o, m)) => {
                let n = unit_toward(at, o.state.position, [1.0, 0.0]);
                Contact {
                    // Appeared in this advance (a contact a tick later is
                    // one the robot walked into).
                    appeared: o.appeared_at.is_some_and(|t| t >= self.time - 1e-9),
                    ..Contact::new(at, Touched::Moving(m.name.clone()), robot_velocity, o.state.velocity, n)
                }
            }
            None => Contact::new(at, Touched::Static, robot_velocity, [0.0, 0.0], [1.0, 0.0]),
        }
    }

    /// Each moving obstacle's position now, `None` while it is inactive.
    pub fn obstacle_positions(&self) -> Vec<Option<[f64; 2]>> {
        self.obstacles
            .iter()
            .zip(&self.scenario.moving)
            .map(|(o, _)| o.active.then_some(o.state.position))
            .collect()
    }

    /// What a tracker observes now: each moving obstacle's position and
    /// bounding radius, `None` while it is inactive.
    pub fn observed(&self) -> impl Iterator<Item = Option<([f64; 2], f64)>> + '_ {
        self.obstacles
            .iter()
            .zip(&self.scenario.moving)
            .map(|(o, _)| o.active.then_some((o.state.position, o.radius)))
    }

    /// Each moving obstacle's `[x, y, θ]` now, `None` while it is inactive.
    pub fn obstacle_poses(&self) -> Vec<Option<[f64; 3]>> {
        self.obstacles
            .iter()
            .map(|o| o.active.then_some([o.state.position[0], o.state.position[1], o.angle]))
            .collect()
    }

    pub fn obstacle_shapes(&self) -> Vec<crate::scenario::PlacedShape> {
        self.obstacles
            .iter()
            .zip(&self.scenario.moving)
            .filter(|(o, _)| o.active)
            .map(|(o, m)| crate::scenario::PlacedShape {
                shape: m.shape.clone(),
                position: o.state.position,
                angle: o.angle,
            })
            .collect()
    }
}

/// True when a moving obstacle of bounding radius `r` may not be centred
/// at `p`: past the world's border or on a raw static cell. The test
/// bouncing scripts turn at.
fn script_blocked(scenario: &Scenario, raw: &OccupancyGrid, r: f64, p: [f64; 2]) -> bool {
    let res = scenario.resolution;
    past_border(scenario.size, r, p) || raw.is_blocked(Cell::new((p[0] / res) as usize, (p[1] / res) as usize))
}

/// Obstacle `index`'s script state at the start of an episode of `seed`
/// ([`crate::scenario::start`]; bouncing scripts test the raw static layer).
fn start_state(scenario: &Scenario, raw: &OccupancyGrid, index: usize, seed: u64, robot_radius: f64) -> ScriptState {
    let r = scenario.moving[index].shape.bounding_radius();
    let mut state = crate::scenario::start_state(scenario, index, seed, robot_radius, &mut |p| {
        script_blocked(scenario, raw, r, p)
    });
    crate::sim::crowd::aim(&scenario.moving[index], &mut state);
    state
}

/// Moves every obstacle's script on by `dt` s in sub-steps of the
/// physics `dt`, the reactive movers among each other and the robot.
/// Bouncing scripts test the raw static layer and the world border.
fn advance_scripts(
    obstacles: &mut [GridObstacle],
    scenario: &Scenario,
    raw: &OccupancyGrid,
    (dt, robot): (f64, crate::sim::crowd::Body),
) {
    let sub = (dt / scenario.timing.dt).ceil().max(1.0) as usize;
    let step = dt / sub as f64;
    for _ in 0..sub {
        let crowd = crowd_velocities(obstacles, &scenario.moving, robot, step);
        for ((o, m), crowd) in obstacles.iter_mut().zip(&scenario.moving).zip(crowd) {
            let mut blocked = |p: [f64; 2]| script_blocked(scenario, raw, o.radius, p);
            match crowd {
                Some(v) => {
                    crate::sim::crowd::step_clear(&mut o.state, v, step, &mut blocked);
                }
                None => {
                    o.state.advance(&m.script, step, &mut blocked);
                }
            }
        }
    }
}

/// The reactive movers' velocities this step ([`crate::sim::crowd::velocities`]).
fn crowd_velocities(
    obstacles: &mut [GridObstacle],
    moving: &[crate::scenario::MovingObstacle],
    robot: crate::sim::crowd::Body,
    dt: f64,
) -> Vec<Option<[f64; 2]>> {
    crate::sim::crowd::velocities_of(
        obstacles,
        moving,
        (robot, dt),
        |o| (&o.state, o.radius, o.active),
        |o| &mut o.state,
    )
}
