//! The continuous-mode navigation stack, one decision per control period
//! ([`ContinuousStack::command`]): observe the moving obstacles (the
//! tracker), replan when the [`ReplanPolicy`] says so (the
//! [`GlobalPlanner`]), follow the path (the local controller: the DWA
//! against the tracks, or pure pursuit), and let the safety filter (the
//! emergency stop) have the last word. After the world steps,
//! [`ContinuousStack::observe_step`] checks whether a moving obstacle
//! swept into the path ahead, which triggers the next replan.
//!
//! ```
//! use gundamq::experiment::suite::ScenarioSpec;
//! use gundamq::nav::{ContinuousStack, NavConfig, PlanTarget, PlannerChoice};
//! use gundamq::plan::Algorithm;
//! use gundamq::sim::PhysicsWorld;
//! let scenario = ScenarioSpec::parse("simple").unwrap().scenario(0).unwrap();
//! let robot = scenario.robot.load().unwrap();
//! let mut world = PhysicsWorld::new(&scenario, &robot, 0).unwrap();
//! let (cfg, target) = (NavConfig::default(), PlanTarget::of(&scenario, robot.footprint_radius).unwrap());
//! let astar = PlannerChoice { algo: Algorithm::Astar, seed: 0 };
//! let mut stack = ContinuousStack::new(&scenario, &world, astar, &robot, &cfg, target).unwrap();
//! let to_goal = |x: f64, y: f64| (x - scenario.goal.position[0]).hypot(y - scenario.goal.position[1]);
//! let mut s = world.state();
//! let before = to_goal(s.x, s.y);
//! for _ in 0..50 {
//!     let cmd = stack.command(&world, &s);
//!     world.set_wheel_speeds(cmd);
//!     s = world.control_step();
//!     stack.observe_step(&world, &s);
//! }
//! assert!(stack.plans() >= 1 && stack.last_failure.is_none());
//! assert!(to_goal(s.x, s.y) < before - 1.0, "five seconds on, the robot is on its way");
//! ```

use super::global_path::{schedule_hold, GlobalPlanner, PlanFailure, PlanTarget};
use super::perception::{perceived, Perceived, ScanPerception};
use super::replan::ReplanPolicy;
use super::{NavConfig, PlannerChoice};
use crate::control::dwa::Dwa;
use crate::control::pure_pursuit::PurePursuit;
use crate::control::safety::{imminent_collision_with, path_blocked};
use crate::control::track::Track;
use crate::control::tracker::Tracker;
use crate::control::Follower;
use crate::grid::DistanceField;
use crate::plan::continuous_space::ContinuousSpace;
use crate::plan::sipp::TimedPlan;
use crate::plan::space::Space;
use crate::plan::Algorithm;
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::scenario::Scenario;
use crate::sim::physics::ObstacleView;
use crate::sim::{PhysicsWorld, Rasterizer, RobotState};
use crate::Result;
use std::time::Instant;

/// The DWA and the static clearance it reads: a distance field of the
/// bare static grid (moving obstacles come from the tracker).
struct LocalDwa {
    dwa: Dwa,
    field: DistanceField,
}

/// Everything one continuous episode's robot decides with.
pub struct ContinuousStack<'a> {
    cfg: &'a NavConfig,
    scenario: &'a Scenario,
    robot: &'a DiffDrive,
    global: GlobalPlanner<'a>,
    policy: ReplanPolicy,
    tracker: Tracker,
    /// With `--perception lidar`: the scan's clusters, tracked (else the
    /// tracker reads the world).
    perception: Option<ScanPerception>,
    /// The moving obstacles as last perceived, for the step's checks.
    last_seen: Vec<Perceived>,
    /// The path being followed, by pure pursuit or (its progress) the DWA.
    follower: Option<PurePursuit>,
    /// SIPP's schedule for the path being followed.
    schedule: Option<TimedPlan>,
    local: Option<LocalDwa>,
    /// The robot's own disc against the static shapes (pure pursuit's
    /// corner check).
    body_space: ContinuousSpace,
    /// Where the robot stood when the last plan was made (it holds there
    /// without a path).
    stand_at: [f64; 2],
    /// A moving obstacle swept into the path ahead after the last step.
    blocked_ahead: bool,
    /// Why the last plan failed, when it did.
    pub last_failure: Option<PlanFailure>,
    /// The emergency stop zeroed the last command.
    pub stopped: bool,
    /// Wall time spent planning, ms.
    pub planning_ms: f64,
}

impl<'a> ContinuousStack<'a> {
    /// The stack of `algo` in `world` (its static shapes), planning toward
    /// `target`.
    pub fn new(
        scenario: &'a Scenario,
        world: &PhysicsWorld,
        choice: PlannerChoice,
        robot: &'a DiffDrive,
        cfg: &'a NavConfig,
        target: PlanTarget,
    ) -> Result<Self> {
        let algo = choice.algo;
        let global = GlobalPlanner::new(scenario, world, choice, robot, cfg, target)?;
        let body_space = ContinuousSpace::new(
            [0.0, 0.0],
            scenario.size,
            robot.footprint_radius,
            global.statics.clone(),
            1.0,
        );
        let local = match cfg.local {
            Follower::Dwa => Some(LocalDwa {
                dwa: Dwa::new(cfg.dwa),
                field: DistanceField::new(Rasterizer::new(scenario, 0.0)?.static_grid()),
            }),
            Follower::PurePursuit => None,
        };
        Ok(ContinuousStack {
            cfg,
            scenario,
            robot,
            global,
            policy: ReplanPolicy::new(
                cfg.replanning,
                cfg.replan_period_of(algo),
                cfg.min_replan_interval(algo),
            ),
            // Observed every control period, so velocity estimates span one period.
            tracker: Tracker::new(cfg.forecast),
            perception: match cfg.perception {
                super::Perception::GroundTruth => None,
                super::Perception::Lidar => Some(ScanPerception::new(
                    world,
                    robot,
                    Tracker::new(cfg.forecast),
                    choice.seed,
                )?),
            },
            last_seen: Vec::new(),
            follower: None,
            schedule: None,
            local,
            body_space,
            stand_at: [scenario.robot.start[0], scenario.robot.start[1]],
            blocked_ahead: false,
            last_failure: None,
            stopped: false,
            planning_ms: 0.0,
        })
    }

    /// Plans made so far.
    pub fn plans(&self) -> usize {
        self.policy.plans()
    }

    /// The lidar's last scan and its scanner, with `--perception lidar`.
    pub fn latest_scan(&self) -> Option<(&crate::sim::lidar::Scan, &crate::robot::lidar::LidarConfig)> {
        self.perception.as_ref().and_then(|p| p.latest_scan())
    }

    /// The path being followed, m (none after a failed plan that left none).
    pub fn path(&self) -> Option<&[[f64; 2]]> {
        self.follower.as_ref().map(|f| f.path())
    }

    /// The wheel command for the next control period from the measured
    /// state `s`.
    pub fn command(&mut self, world: &PhysicsWorld, s: &RobotState) -> WheelSpeeds {
        let tracks = match &mut self.perception {
            Some(p) => {
                let tracks = p.perceive(world);
                self.last_seen = perceived(&tracks);
                tracks
            }
            // Only the DWA and SIPP read the tracks.
            None if self.local.is_some() || self.global.planner.algo == Algorithm::Sipp => self.tracker.observe(world),
            None => Vec::new(),
        };
        let last = std::mem::take(&mut self.last_seen);
        let seen = seen(self.perception.as_ref().map(|_| &last[..]), world);
        let now = world.time();
        let no_path = self.follower.is_none();
        if self.policy.due(now, no_path || self.blocked_ahead, no_path) {
            self.replan(world, s, &tracks, &seen);
        }
        let hold = self.hold(world.time(), s);
        let cmd = self.follow(s, hold, &tracks);
        // The last resort. Under the DWA only for a command that drives
        // forward: one that backs away from a walker must not be stopped.
        let applies = self.local.is_none() || self.robot.body_velocity(cmd).0 > 0.0;
        let period = self.scenario.timing.control_period;
        let stop = self.cfg.emergency_stop
            && applies
            && imminent_collision_with(&seen, period, s, self.robot, self.cfg.stop_margin);
        drop(seen);
        self.last_seen = last;
        self.stopped = stop;
        if stop {
            WheelSpeeds::default()
        } else {
            cmd
        }
    }

    /// After the world stepped to `next`: whether a moving obstacle now
    /// sweeps into the path ahead (a trigger for the next decision).
    pub fn observe_step(&mut self, world: &PhysicsWorld, next: &RobotState) {
        let (radius, horizon) = (self.global.radius, self.cfg.horizon);
        let seen = seen(self.perception.as_ref().map(|_| &self.last_seen[..]), world);
        let blocked = self.cfg.replanning
            && self
                .follower
                .as_ref()
                .is_some_and(|f| path_blocked(&seen, f, [next.x, next.y], radius, horizon));
        self.blocked_ahead = blocked;
    }

    /// A new global plan from `s`. A periodic replan that fails keeps a
    /// path nothing blocks: a sampling planner's failure is often its
    /// sample budget, not the map, and someone passing over the goal fails
    /// every plan while the way there is still clear.
    fn replan(&mut self, world: &PhysicsWorld, s: &RobotState, tracks: &[Track], seen: &[ObstacleView]) {
        let previous = self.schedule.take();
        let t0 = Instant::now();
        let path = self.global.plan(world, [s.x, s.y], tracks, seen);
        self.planning_ms += t0.elapsed().as_secs_f64() * 1e3;
        self.policy.planned(world.time());
        self.stand_at = [s.x, s.y];
        match path {
            Ok(path) => {
                self.last_failure = None;
                self.schedule = path.schedule;
                self.follower = Some(PurePursuit::new(self.cfg.follower, path.waypoints));
            }
            Err(why) => {
                self.last_failure = Some(why);
                if self.blocked_ahead {
                    self.follower = None;
                } else if self.follower.is_some() {
                    self.schedule = previous;
                }
            }
        }
    }

    /// A timed plan's wait: drive to the waypoint, then hold there. (Pure
    /// pursuit updates its own progress when there is no schedule.)
    fn hold(&mut self, now: f64, s: &RobotState) -> Option<usize> {
        let tracked = self.local.is_some() || self.schedule.is_some();
        let schedule = self.schedule.as_ref();
        self.follower.as_mut().and_then(|f| {
            if tracked {
                f.update_progress([s.x, s.y]);
            }
            schedule.and_then(|plan| schedule_hold(plan, now, f.progress()))
        })
    }

    /// The local controller's command along the path (or holding without one).
    fn follow(&mut self, s: &RobotState, hold: Option<usize>, tracks: &[Track]) -> WheelSpeeds {
        let (robot, period) = (self.robot, self.scenario.timing.control_period);
        match (&mut self.follower, &self.local) {
            (f, Some(LocalDwa { dwa, field })) => {
                let limit = dwa.clearance_limit(robot.footprint_radius, self.scenario.resolution);
                let clearance = |p: [f64; 2]| field.clearance_within(p, limit);
                let (v, w) = match f {
                    Some(f) => {
                        let end = hold.map_or(f.path().len(), |j| j + 1);
                        let ahead = &f.path()[f.progress().min(end - 1)..end];
                        dwa.choose(s, robot, period, ahead, &clearance, tracks)
                    }
                    // Without a path the robot holds where the last plan
                    // failed, turned to the goal, and still steps out of
                    // what comes at it.
                    None => {
                        let at = (self.stand_at, self.scenario.goal.position);
                        dwa.hold(s, robot, period, at, &clearance, tracks)
                    }
                };
                robot.wheel_speeds(v, w)
            }
            (Some(f), None) => match hold {
                Some(j) if (f.path()[j][0] - s.x).hypot(f.path()[j][1] - s.y) < 0.5 * self.scenario.resolution => {
                    WheelSpeeds::default()
                }
                _ => {
                    let body = &self.body_space;
                    f.command_checked(s, robot, &|a: [f64; 2], b: [f64; 2]| Space::edge_free(body, &a, &b))
                }
            },
            (None, _) => WheelSpeeds::default(),
        }
    }
}

/// The moving obstacles as the stack sees them now: the `perceived` ones
/// (lidar perception), else the world's active ones.
fn seen<'w>(perceived: Option<&'w [Perceived]>, world: &'w PhysicsWorld) -> Vec<ObstacleView<'w>> {
    match perceived {
        Some(p) => p.iter().map(Perceived::view).collect(),
        None => world.obstacles().filter(|o| o.active).collect(),
    }
}
