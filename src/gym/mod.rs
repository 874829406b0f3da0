//! The environment as the Python package (`python/`, Gymnasium) sees it.
//!
//! [`GymEnv`] is [`AnyEnv`] plus what a Gymnasium user expects and the RL
//! environment itself leaves to its callers: a scenario argument as the
//! CLI takes it (`maze`, `path/to/world.toml`, `random:0.15`,
//! `dynamic:0.25`), a fresh scenario per seed for the generated ones, the
//! observation split into named fields ([`fields`]), velocity actions
//! for continuous-control agents, and pictures of the current state
//! ([`frame`]). [`vector::VectorEnv`] steps many of them on worker
//! threads. The binding only converts these types to Python's.

pub mod fields;
pub mod frame;
pub mod scan;
pub mod vector;

use crate::env::{AnyEnv, Env, Mode, Observation, ObservationConfig, RewardConfig, StepInfo};
use crate::experiment::suite::ScenarioSpec;
use crate::grid::MOVES_8;
use crate::robot::{shipped, urdf::UrdfOptions, DiffDrive};
use crate::scenario::{PlacedShape, Scenario};
use crate::{Error, Result};
use fields::{split, velocity_bound, FieldSizes, FieldsMut};
pub use scan::ObservationKind;
use scan::ScanObserver;
use std::path::Path;

/// What one action is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ActionKind {
    /// One of the eight compass headings (`Discrete(8)`), as in Rust.
    #[default]
    Compass,
    /// `(v, ω)` normalized to `[-1, 1]` by the robot's speed limits, held
    /// for one control period (continuous mode only).
    Velocity,
}

/// One action of either kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Compass(usize),
    /// Normalized `(v / v_max, ω / ω_max)`.
    Velocity([f64; 2]),
}

/// How to build a [`GymEnv`].
#[derive(Clone, Debug, PartialEq)]
pub struct GymConfig {
    /// As the CLI's scenario argument ([`ScenarioSpec::parse`]).
    pub scenario: String,
    pub mode: Mode,
    /// A URDF file, or a shipped robot's name (`kobuki`,
    /// `turtlebot3_burger`, `platform_600`); default: the scenario's robot.
    pub robot: Option<String>,
    pub actions: ActionKind,
    /// Truncate episodes after this many steps (default: at the
    /// scenario's time limit only).
    pub max_episode_steps: Option<usize>,
    /// Where the scripts start for each reset seed, in place of the
    /// scenario's own rule ([`crate::scenario::Phases`]): `Seeded` gives a
    /// scripted world a different encounter per seed.
    pub phases: Option<crate::scenario::Phases>,
    /// What the observation holds ([`ObservationKind`]).
    pub observation: ObservationKind,
}

impl Default for GymConfig {
    fn default() -> Self {
        GymConfig {
            scenario: "maze".into(),
            mode: Mode::Grid,
            robot: None,
            actions: ActionKind::Compass,
            max_episode_steps: None,
            phases: None,
            observation: ObservationKind::Grid,
        }
    }
}

/// What a step or reset reports besides the observation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GymInfo {
    pub step: StepInfo,
    /// The robot's pose after the step: x, y (m), heading (rad).
    pub pose: [f64; 3],
    /// The seed of the running episode.
    pub seed: u64,
}

/// One Gymnasium-style environment.
pub struct GymEnv {
    pub config: GymConfig,
    spec: ScenarioSpec,
    /// The robot every episode uses (the override, or the scenario's).
    robot: DiffDrive,
    env: AnyEnv,
    /// Whether the scenario is redrawn per seed (generated maps).
    per_seed: bool,
    seed: u64,
    started: bool,
    done: bool,
    /// Grid mode: the heading of the last move (the grid robot has none).
    grid_heading: f64,
    /// The robot's positions this episode, for pictures.
    path: Vec<[f64; 2]>,
    /// The scan, when the observation has one.
    scan: Option<ScanObserver>,
}

impl GymEnv {
    pub fn new(config: GymConfig) -> Result<Self> {
        let spec = ScenarioSpec::parse(&config.scenario)?;
        if config.actions == ActionKind::Velocity && config.mode != Mode::Continuous {
            return Err(Error::invalid(
                "mode",
                "velocity actions drive the physics robot: use mode continuous",
            ));
        }
        if config.max_episode_steps == Some(0) {
            return Err(Error::invalid("max_episode_steps", "must be at least 1"));
        }
        let per_seed = !matches!(spec, ScenarioSpec::Fixed(_));
        let scenario = spec.scenario_with(0, config.phases)?;
        let robot = match &config.robot {
            Some(name) => load_robot_with(name, &scenario.robot.options.lidar)?,
            None => scenario.robot.load()?,
        };
        let env = build(config.mode, &scenario, &robot, config.max_episode_steps)?;
        let grid_heading = scenario.robot.start[2];
        let scan = match config.observation.has_scan() {
            true => Some(ScanObserver::new(scan::observed_lidar(&robot, &scenario)?, &scenario)?),
            false => None,
        };
        Ok(GymEnv {
            config,
            spec,
            robot,
            env,
            per_seed,
            seed: 0,
            started: false,
            done: false,
            grid_heading,
            path: Vec::new(),
            scan,
        })
    }

    /// Observation sizes (the same for every episode).
    pub fn observation_config(&self) -> ObservationConfig {
        ObservationConfig::default()
    }

    /// The fields this environment's observation has, and their sizes.
    pub fn field_sizes(&self) -> FieldSizes {
        FieldSizes {
            windows: self.config.observation.has_windows(),
            beams: self.scan.as_ref().map_or(0, |s| s.ranges.len()),
            ..FieldSizes::of(self.observation())
        }
    }

    /// The scanner the observation's scan comes from, if it has one.
    pub fn lidar(&self) -> Option<&crate::robot::lidar::RobotLidar> {
        self.scan.as_ref().map(|s| &s.lidar)
    }

    /// The current observation as named fields, sized by [`Self::field_sizes`].
    ///
    /// # Panics
    /// When a slice is not of its field's size (a caller's bug).
    pub fn write_fields(&self, out: FieldsMut) {
        let scan = self.scan.as_ref().map_or(&[][..], |s| &s.ranges);
        split(self.observation(), scan, velocity_bound(&self.robot), out);
    }

    pub fn robot(&self) -> &DiffDrive {
        &self.robot
    }

    pub fn mode(&self) -> Mode {
        self.config.mode
    }

    /// The scenario of the running episode (of seed 0 before the first reset).
    pub fn scenario(&self) -> &Scenario {
        self.env.scenario()
    }

    pub fn inner(&self) -> &AnyEnv {
        &self.env
    }

    /// The current observation (after a reset or step).
    pub fn observation(&self) -> &Observation {
        match &self.env {
            AnyEnv::Grid(e) => e.observation(),
            AnyEnv::Continuous(e) => e.observation(),
        }
    }

    /// Starts episode `seed`: the same seed gives the same episode (and,
    /// for generated scenarios, the same map).
    pub fn reset(&mut self, seed: u64) -> Result<GymInfo> {
        if self.per_seed {
            let scenario = self.spec.scenario_with(seed, self.config.phases)?;
            self.env = build(self.config.mode, &scenario, &self.robot, self.config.max_episode_steps)?;
            if let Some(scan) = &mut self.scan {
                scan.set_scenario(&scenario);
            }
        }
        self.seed = seed;
        self.started = true;
        self.done = false;
        self.grid_heading = self.env.scenario().robot.start[2];
        let (_, step) = self.env.reset(seed);
        self.path.clear();
        let pose = self.pose();
        self.path.push([pose[0], pose[1]]);
        if let Some(scan) = &mut self.scan {
            scan.reset(seed)?;
        }
        self.rescan();
        Ok(self.info(step))
    }

    /// Takes one action; an error for an action of the wrong kind or out
    /// of range, or when the episode has ended.
    pub fn step(&mut self, action: Action) -> Result<GymInfo> {
        if !self.started || self.done {
            return Err(Error::invalid(
                "step",
                "the episode has ended (or not begun): call reset() first",
            ));
        }
        let step = match (action, &mut self.env) {
            (Action::Compass(a), env) if a < MOVES_8.len() && self.config.actions == ActionKind::Compass => {
                let (_, info) = env.step(a);
                if let AnyEnv::Grid(_) = env {
                    let m = MOVES_8[a];
                    self.grid_heading = (m.dy as f64).atan2(m.dx as f64);
                }
                info
            }
            (Action::Velocity([v, w]), AnyEnv::Continuous(env)) if self.config.actions == ActionKind::Velocity => {
                if !(v.abs() <= 1.0 && w.abs() <= 1.0) {
                    return Err(Error::invalid(
                        "action",
                        format!("({v}, {w}) is outside [-1, 1]²: it is (v / v_max, ω / ω_max)"),
                    ));
                }
                let lim = self.robot.limits;
                let (_, info) = env.step_velocity(v * lim.max_linear_speed, w * lim.max_angular_speed);
                info
            }
            (Action::Compass(a), _) => {
                return Err(Error::invalid(
                    "action",
                    match self.config.actions {
                        ActionKind::Compass => format!("{a} is not one of the 8 compass actions 0..8"),
                        ActionKind::Velocity => "this environment takes (v, ω) pairs, not compass actions".into(),
                    },
                ))
            }
            (Action::Velocity(_), _) => {
                return Err(Error::invalid(
                    "action",
                    "this environment takes compass actions 0..8, not (v, ω) pairs",
                ))
            }
        };
        self.done = step.terminated || step.truncated;
        match &self.env {
            AnyEnv::Continuous(e) => self.path.extend(e.periods().iter().map(|s| [s.x, s.y])),
            AnyEnv::Grid(_) => {
                let p = self.pose();
                self.path.push([p[0], p[1]]);
            }
        }
        self.rescan();
        Ok(self.info(step))
    }

    /// The robot's pose: the body's in continuous mode, its cell's centre
    /// and last move's heading in grid mode.
    pub fn pose(&self) -> [f64; 3] {
        match &self.env {
            AnyEnv::Continuous(e) => {
                let s = e.world().state();
                [s.x, s.y, s.theta]
            }
            AnyEnv::Grid(e) => {
                let (x, y) = e.world().static_grid.cell_center(e.cell());
                [x, y, self.grid_heading]
            }
        }
    }

    /// The robot's positions this episode.
    pub fn path(&self) -> &[[f64; 2]] {
        &self.path
    }

    /// The moving obstacles that exist now, where they are.
    pub fn moving_obstacles(&self) -> Vec<PlacedShape> {
        match &self.env {
            AnyEnv::Grid(e) => e.world().obstacle_shapes(),
            AnyEnv::Continuous(e) => e
                .world()
                .obstacles()
                .filter(|o| o.active)
                .map(|o| PlacedShape {
                    shape: o.shape.clone(),
                    position: o.position,
                    angle: o.angle,
                })
                .collect(),
        }
    }

    /// A fresh scan of the state now, when the observation has one.
    fn rescan(&mut self) {
        if self.scan.is_none() {
            return;
        }
        // Continuous mode casts against the physics world itself.
        let moving = match &self.env {
            AnyEnv::Grid(e) => e.world().obstacle_shapes(),
            AnyEnv::Continuous(_) => Vec::new(),
        };
        let pose = self.pose();
        if let Some(scan) = &mut self.scan {
            scan.scan(&self.env, pose, &moving);
        }
    }

    fn info(&self, step: StepInfo) -> GymInfo {
        GymInfo {
            step,
            pose: self.pose(),
            seed: self.seed,
        }
    }
}

/// The environment of `mode` with the default observation and reward.
fn build(mode: Mode, scenario: &Scenario, robot: &DiffDrive, max_steps: Option<usize>) -> Result<AnyEnv> {
    let mut env = AnyEnv::new(
        mode,
        scenario,
        robot,
        ObservationConfig::default(),
        RewardConfig::default(),
    )?;
    if let Some(n) = max_steps {
        *env.max_steps_mut() = n;
    }
    Ok(env)
}

/// A URDF file, or a shipped robot by name (with or without `.urdf`).
pub fn load_robot(name: &str) -> Result<DiffDrive> {
    load_robot_with(name, &Default::default())
}

/// The same with a scenario's `[robot.lidar]` table applied.
fn load_robot_with(name: &str, lidar: &crate::robot::lidar::LidarOverrides) -> Result<DiffDrive> {
    let options = UrdfOptions {
        lidar: lidar.clone(),
        ..UrdfOptions::default()
    };
    let path = Path::new(name);
    if path.exists() {
        return DiffDrive::from_urdf_with(path, &options);
    }
    let file = if name.ends_with(".urdf") {
        name.to_string()
    } else {
        format!("{name}.urdf")
    };
    if shipped::ROBOTS.iter().any(|(n, _)| *n == file) {
        return shipped::load(Path::new(&file), &options);
    }
    Err(Error::invalid(
        "robot",
        format!(
            "`{name}` is neither a URDF file nor a shipped robot ({})",
            shipped::ROBOTS
                .iter()
                .map(|(n, _)| n.trim_end_matches(".urdf"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    ))
}
