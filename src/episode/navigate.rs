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
use super::record::{move_contact, record, Episode, EpisodeRecord, Outcome, Reference};
use crate::env::Mode;
use crate::nav::{ContinuousStack, GridStack, PlanTarget, PlannerChoice};
use crate::plan::Algorithm;
use crate::replay::Recorder;
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::sim::appear::stopping_distance;
use crate::sim::{GridWorld, PhysicsWorld};
use crate::Result;
use std::time::Instant;

/// Cell `c`'s centre, m.
fn centre(gw: &GridWorld, c: crate::grid::Cell) -> [f64; 2] {
    let (x, y) = gw.static_grid.cell_center(c);
    [x, y]
}

pub use crate::nav::{NavConfig, ORACLE_HORIZON};

/// Runs one plan-and-execute episode.
pub fn run_navigation(
    scenario: &Scenario,
    robot: &DiffDrive,
    algo: Algorithm,
    mode: Mode,
    seed: u64,
    cfg: &NavConfig,
) -> Result<EpisodeRecord> {
    run_navigation_recorded(scenario, robot, (algo, mode, seed), cfg, None)
}

/// [`run_navigation`] and the episode's recorded timeline.
pub fn run_navigation_timeline(
    scenario: &Scenario,
    robot: &DiffDrive,
    (algo, mode, seed): (Algorithm, Mode, u64),
    cfg: &NavConfig,
) -> Result<(EpisodeRecord, crate::replay::Timeline)> {
    let mut rec = Recorder::new(scenario, robot, (algo.name(), mode, seed));
    let record = run_navigation_recorded(scenario, robot, (algo, mode, seed), cfg, Some(&mut rec))?;
    let timeline = rec.finish(&record);
    Ok((record, timeline))
}

/// [`run_navigation`], recording its timeline into `rec` when given.
pub fn run_navigation_recorded(
    scenario: &Scenario,
    robot: &DiffDrive,
    (algo, mode, seed): (Algorithm, Mode, u64),
    cfg: &NavConfig,
    rec: Option<&mut Recorder>,
) -> Result<EpisodeRecord> {
    match mode {
        Mode::Continuous => continuous(scenario, robot, (algo, seed), cfg, rec),
        Mode::Grid => grid(scenario, robot, (algo, seed), cfg, rec),
    }
}

/// Where the stack plans to, from the episode's C-space reference.
fn target(reference: &Reference, scenario: &Scenario) -> PlanTarget {
    PlanTarget::in_grid(&reference.grid, scenario)
}

fn continuous(
    scenario: &Scenario,
    robot: &DiffDrive,
    (algo, seed): (Algorithm, u64),
    cfg: &NavConfig,
    mut rec: Option<&mut Recorder>,
) -> Result<EpisodeRecord> {
    let wall = Instant::now();
    let reference = Reference::new(scenario, robot.footprint_radius)?;
    let mut world = PhysicsWorld::new(scenario, robot, seed)?;
    let choice = PlannerChoice { algo, seed };
    let mut stack = ContinuousStack::new(scenario, &world, choice, robot, cfg, target(&reference, scenario))?;
    let goal = scenario.goal;
    let dist = |x: f64, y: f64| (x - goal.position[0]).hypot(y - goal.position[1]);
    let mut states = vec![world.state()];
    let mut reached = dist(states[0].x, states[0].y) <= goal.tolerance;
    while !reached && world.time() < scenario.timing.time_limit - 1e-9 {
        let s = *states.last().expect("non-empty");
        let plans = stack.plans();
        let cmd = stack.command(&world, &s);
        if let Some(rec) = rec.as_deref_mut() {
            record_decision(rec, &world, &s, cmd, (&stack, plans));
        }
        world.set_wheel_speeds(cmd);
        let next = world.control_step();
        stack.observe_step(&world, &next);
        reached = dist(next.x, next.y) <= goal.tolerance;
        states.push(next);
    }
    if let Some(rec) = rec {
        rec.physics(&world, states.last().expect("non-empty"), None);
    }
    let outcome = Outcome {
        reached,
        collisions: world.collision_events(),
        struck_while_stopped: world.collision_events_while_stopped(),
        contacts: world.contacts().to_vec(),
        appear_delays: world.appear_delays(),
        plans: stack.plans(),
        planning: stack.planning_ms,
        ..Outcome::of_states(&states)
    };
    let episode = Episode {
        scenario,
        method: Method::Planner(algo),
        mode: Mode::Continuous,
        seed,
        reference: &reference,
        wall,
        robot_speed: robot.limits.max_linear_speed,
    };
    Ok(record(episode, outcome))
}

/// Records the frame a continuous command was decided on, and the plan
/// and stop it brought (`plans`: the stack's count before it).
fn record_decision(
    rec: &mut Recorder,
    world: &PhysicsWorld,
    s: &crate::sim::RobotState,
    cmd: crate::robot::WheelSpeeds,
    (stack, plans): (&ContinuousStack, usize),
) {
    rec.physics(world, s, Some(cmd));
    if stack.plans() > plans {
        rec.plan(s.t, stack.last_failure.is_none().then(|| stack.path()).flatten());
    }
    rec.stop(s.t, stack.stopped);
    if let Some((scan, lidar)) = stack.latest_scan() {
        rec.scan(scan, lidar);
    }
}

/// The grid robot's move from `was` to `to` over `dt` s, the world
/// advanced with it; returns its speed.
fn move_robot(
    gw: &mut GridWorld,
    robot: &DiffDrive,
    (was, to): (crate::grid::Cell, crate::grid::Cell),
    dt: f64,
) -> f64 {
    let speed = if to == was { 0.0 } else { robot.limits.max_linear_speed };
    gw.set_robot(
        centre(gw, to),
        stopping_distance(speed, robot.limits.max_linear_acceleration),
    );
    gw.advance(dt);
    speed
}

/// The plan the grid stack just made (none when it failed).
fn record_grid_plan(rec: &mut Recorder, gw: &GridWorld, stack: &GridStack) {
    let path: Vec<[f64; 2]> = stack.path().iter().map(|&c| centre(gw, c)).collect();
    rec.plan(gw.time(), stack.last_failure.is_none().then_some(&path[..]));
}

fn grid(
    scenario: &Scenario,
    robot: &DiffDrive,
    (algo, seed): (Algorithm, u64),
    cfg: &NavConfig,
    mut rec: Option<&mut Recorder>,
) -> Result<EpisodeRecord> {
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
        robot_speed: robot.limits.max_linear_speed,
    };
    let mut gw = GridWorld::new(scenario, radius, seed)?;
    gw.set_prediction(cfg.prediction);
    let tick = gw.tick(robot.limits.max_linear_speed)?;
    let res = scenario.resolution;
    let (Some(start), Some(goal)) = (reference.start, reference.goal) else {
        // No free start or goal cell: the robot cannot move.
        let outcome = Outcome {
            trajectory: vec![[scenario.robot.start[0], scenario.robot.start[1]]],
            ..Default::default()
        };
        return Ok(record(episode(&reference), outcome));
    };
    let mut stack = GridStack::new(PlannerChoice { algo, seed }, goal, radius, tick, cfg);
    let mut here = start;
    let mut cells = vec![here];
    let (mut collisions, mut touching) = (0usize, false);
    let mut struck_while_stopped = 0usize;
    let mut contacts = Vec::new();
    if let Some(rec) = rec.as_deref_mut() {
        rec.grid(&gw, centre(&gw, here), 0.0);
    }
    while here != goal && gw.time() < scenario.timing.time_limit - 1e-9 {
        let was = here;
        let plans = stack.plans();
        let mv = stack.decide(&gw, here);
        if let Some(rec) = rec.as_deref_mut().filter(|_| stack.plans() > plans) {
            record_grid_plan(rec, &gw, &stack);
        }
        here = mv.to;
        let speed = move_robot(&mut gw, robot, (was, here), mv.dt);
        cells.push(here);
        if let Some(rec) = rec.as_deref_mut() {
            rec.grid(&gw, centre(&gw, here), speed);
        }
        let now = gw.moving_at(here);
        if now && !touching {
            collisions += 1;
            contacts.push(move_contact(&gw, (was, here), res, mv.dt));
            if let (Some(rec), Some(c)) = (rec.as_deref_mut(), contacts.last()) {
                rec.collision(gw.time(), c);
            }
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
        appear_delays: gw.appear_delays(),
        plans: stack.plans(),
        planning: stack.planning_ms,
        ..Outcome::of_cells(&cells, res, gw.time())
    };
    Ok(record(episode(&reference), outcome))
}
