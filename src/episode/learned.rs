//! A trained GundamQ policy, or its greedy baseline
//! ([`crate::agent::greedy`]), as one more navigation method: it acts in the
//! RL environment of either mode ([`Policy::act_epsilon_greedy`]), and its
//! episode is recorded exactly like a planner's (same success, paper SR,
//! length, ratio, smoothness and jerk), with the decision time in place of
//! the planning time.
//!
//! In continuous mode a grid-trained policy's action is the grid's move,
//! driven on the physics robot by the cell-step controller
//! ([`ActionMeaning::CellMove`]); a policy trained in continuous mode keeps
//! the heading held for one control period it was trained with.
//! The policy's evaluation ε (default 0.05, DQN's evaluation protocol)
//! draws from the episode's seed, so an episode is still deterministic.
//! A model trained with the action mask chooses (greedily and in its ε
//! draws) only among the moves its newest frame shows free; at evaluation,
//! in both modes, also only among those that stay out of the moving
//! obstacles' predicted sweep (the planners' look-ahead layer,
//! [`NavConfig::prediction`]) while any does.

use super::method::Method;
use super::navigate::NavConfig;
use super::record::{move_contact, move_ticks, record, Episode, EpisodeRecord, Outcome, Reference};
use crate::agent::greedy::Greedy;
use crate::agent::model::Policy;
use crate::control::shield::Shield;
use crate::control::Follower;
use crate::env::{
    ActionMeaning, ContinuousEnv, Env, GridEnv, Mode, Observation, ObservationConfig, RewardConfig, StepInfo,
};
use crate::grid::Cell;
use crate::replay::Recorder;
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::Result;
use std::time::Instant;

/// What decides an episode's moves: a policy, or the greedy baseline.
pub enum Decider<'a> {
    Policy(&'a Policy),
    /// The loop escape's constant, or none.
    Greedy {
        escape: Option<f32>,
    },
}

impl Decider<'_> {
    fn method(&self) -> Method {
        match self {
            Decider::Policy(_) => Method::GundamQ,
            Decider::Greedy { escape: None } => Method::Greedy,
            Decider::Greedy { escape: Some(_) } => Method::GreedyEscape,
        }
    }

    /// The observation it reads (the baseline reads the default one).
    fn observation(&self) -> ObservationConfig {
        match self {
            Decider::Policy(p) => p.card.observation,
            Decider::Greedy { .. } => ObservationConfig::default(),
        }
    }

    /// The cell size it observes and moves on, m: a policy's training
    /// maps' (its window and moves are counted in cells); the baselines
    /// take the generated maps' size, the shipped GundamQ's, so that they
    /// make the same moves.
    fn resolution(&self) -> f64 {
        match self {
            Decider::Policy(p) => p.card.resolution,
            Decider::Greedy { .. } => crate::scenario::GENERATED_RESOLUTION,
        }
    }

    /// The decision cell it decides on in `world` at its own resolution
    /// `own_resolution`, m. Where the world fixes one (its field, or a map
    /// on the lattice), that one, and a policy trained on another refuses
    /// it. Where it fixes none (drawn geometry), every decider takes the
    /// robot's footprint cell, as the baselines do: a policy's window and
    /// moves count cells, and the lattice of its training maps need not fit
    /// a drawn world's aisles and doorways. A card
    /// without a decision cell decides on its raster.
    fn decision_cell(&self, world: &Scenario, own_resolution: f64, robot: &DiffDrive) -> Result<f64> {
        let footprint = || crate::scenario::world_file::footprint_cell(robot.footprint_radius, own_resolution);
        let Decider::Policy(p) = self else {
            return Ok(world.decision_cell.unwrap_or_else(footprint));
        };
        match (p.card.decision_cell, world.decision_cell) {
            (None, _) => Ok(p.card.resolution),
            (Some(d), Some(w)) if (d - w).abs() > 1e-9 * d.max(w) => Err(crate::Error::invalid(
                "gundamq.decision_cell",
                format!(
                    "{}: the world decides on {w} m cells, but the model was trained on {d} m cells; \
                     use a model trained on {w} m cells, or set [gundamq] decision_cell = {d} in the world",
                    world.path.display()
                ),
            )),
            (Some(_), None) => Ok(footprint()),
            (Some(d), Some(_)) => Ok(d),
        }
    }

    /// Whether continuous mode drives the grid's cell moves (a policy
    /// trained in continuous mode keeps its headings).
    fn cell_moves(&self) -> bool {
        match self {
            Decider::Policy(p) => p.card.trained_mode == Mode::Grid,
            Decider::Greedy { .. } => true,
        }
    }
}

/// One episode's decisions, with their memory.
enum Deciding<'a> {
    Policy(&'a Policy, Box<crate::agent::model::Memory>),
    Greedy(Greedy),
}

impl Deciding<'_> {
    /// The move, and the values it was chosen by.
    fn act(&mut self, obs: &Observation, here: Cell) -> Result<(usize, Vec<f32>)> {
        match self {
            Deciding::Policy(p, memory) => p.act_valued(memory, obs, here),
            Deciding::Greedy(g) => Ok(g.act_scored(obs, here)),
        }
    }
}

/// Runs one episode of `policy` (with its ε and loop escape); `nav`'s
/// local planner and emergency stop make the safety layer of its
/// continuous-mode moves ([`Shield`]).
pub fn run_learned(
    scenario: &Scenario,
    robot: &DiffDrive,
    policy: &Policy,
    (mode, seed): (Mode, u64),
    nav: &NavConfig,
) -> Result<EpisodeRecord> {
    run_decided(scenario, robot, Decider::Policy(policy), (mode, seed), nav, None)
}

/// Runs one episode of the greedy baseline, with the loop escape at this
/// constant or without it.
pub fn run_greedy(
    scenario: &Scenario,
    robot: &DiffDrive,
    escape: Option<f32>,
    (mode, seed): (Mode, u64),
    nav: &NavConfig,
) -> Result<EpisodeRecord> {
    run_decided(scenario, robot, Decider::Greedy { escape }, (mode, seed), nav, None)
}

/// The safety layer `nav` asks for: the DWA when it is the follower, and
/// the emergency stop when that is on.
fn shield(scenario: &Scenario, nav: &NavConfig) -> Result<Option<Shield>> {
    let dwa = (nav.local == Follower::Dwa).then_some(nav.dwa);
    if dwa.is_none() && !nav.emergency_stop {
        return Ok(None);
    }
    let mut shield = Shield::new(scenario, dwa)?;
    shield.stop_margin = nav.stop_margin;
    shield.emergency_stop = nav.emergency_stop;
    shield.set_forecast(nav.forecast);
    Ok(Some(shield))
}

/// One episode of `decider`, recording its timeline into `rec` when given.
pub fn run_decided(
    scenario: &Scenario,
    robot: &DiffDrive,
    decider: Decider,
    (mode, seed): (Mode, u64),
    nav: &NavConfig,
    rec: Option<&mut Recorder>,
) -> Result<EpisodeRecord> {
    let wall = Instant::now();
    // The optimum is the world's; the moves are made on the decider's grid.
    let reference = Reference::new(scenario, robot.footprint_radius)?;
    let world = scenario;
    let resolution = decider.resolution();
    let own = &Scenario {
        resolution,
        decision_cell: Some(decider.decision_cell(scenario, resolution, robot)?),
        ..scenario.clone()
    };
    let outcome = match mode {
        Mode::Grid => decided_on_grid((own, world), robot, &decider, (seed, nav), rec)?,
        Mode::Continuous => decided_in_physics((own, world), robot, &decider, (seed, nav), rec)?,
    };
    // Where the decider's grid has no free cell at the start or the goal
    // that the world's own grid has, it cannot start: a failed episode,
    // as a planner's without a free start cell.
    let outcome = outcome.unwrap_or_else(|| Outcome {
        trajectory: vec![[world.robot.start[0], world.robot.start[1]]],
        ..Default::default()
    });
    let episode = Episode {
        scenario: world,
        method: decider.method(),
        mode,
        seed,
        reference: &reference,
        wall,
        robot_speed: robot.limits.max_linear_speed,
    };
    Ok(record(episode, outcome))
}

/// A grid-mode episode of `decider` on its `own` grid of `world`, or
/// `None` when it cannot start there.
fn decided_on_grid(
    (own, world): (&Scenario, &Scenario),
    robot: &DiffDrive,
    decider: &Decider,
    (seed, nav): (u64, &NavConfig),
    mut rec: Option<&mut Recorder>,
) -> Result<Option<Outcome>> {
    let obs_cfg = decider.observation();
    let make = |s: &Scenario| GridEnv::new(s, robot, obs_cfg, RewardConfig::default());
    let Some(mut env) = on_own_grid(make, own, world)? else {
        return Ok(None);
    };
    env.set_sweep_mask(nav.prediction);
    let trace = |e: &GridEnv, out: &mut Vec<Cell>| match e.walked() {
        [] => out.push(e.cell()),
        walked => out.extend_from_slice(walked),
    };
    let frame = |e: &GridEnv, rec: &mut Recorder| {
        let (x, y) = e.world().static_grid.cell_center(e.cell());
        let speed = match e.walked() {
            [] => 0.0,
            _ => robot.limits.max_linear_speed,
        };
        rec.grid(e.world(), [x, y], speed);
    };
    let (cells, info, decisions) = episode(&mut env, decider, seed, trace, (rec.as_deref_mut(), frame))?;
    let outcome = Outcome {
        reached: info.reached,
        collisions: info.collision as usize,
        // The collision ends the episode: it struck a robot that
        // had not moved in its last step.
        struck_while_stopped: (info.collision && cells.len() >= 2 && cells[cells.len() - 1] == cells[cells.len() - 2])
            as usize,
        plans: decisions.0,
        planning: decisions.1,
        contacts: match (info.collision, cells.as_slice()) {
            (true, [.., to]) => {
                // The last move (from the cell before; none: it stood).
                let from = cells.len().checked_sub(2).map_or(*to, |i| cells[i]);
                let dt = env.tick() * move_ticks(from, *to);
                vec![move_contact(env.world(), (from, *to), own.resolution, dt)]
            }
            _ => Vec::new(),
        },
        appear_delays: env.world().appear_delays(),
        ..Outcome::of_cells(&cells, own.resolution, info.time)
    };
    if let (Some(rec), Some(c)) = (rec, outcome.contacts.first()) {
        rec.collision(info.time, c);
    }
    Ok(Some(outcome))
}

/// A continuous-mode episode of `decider` with its `own` grid's cells in
/// `world`'s physics, or `None` when it cannot start there.
fn decided_in_physics(
    (own, world): (&Scenario, &Scenario),
    robot: &DiffDrive,
    decider: &Decider,
    (seed, nav): (u64, &NavConfig),
    rec: Option<&mut Recorder>,
) -> Result<Option<Outcome>> {
    let obs_cfg = decider.observation();
    let make = |s: &Scenario| {
        let env = ContinuousEnv::new(s, robot, obs_cfg, RewardConfig::default())?;
        match env.placeable() {
            true => Ok(env),
            false => Err(crate::Error::invalid(
                "robot.start",
                "no free cell of the C-space grid near the start or the goal",
            )),
        }
    };
    let Some(mut env) = on_own_grid(make, own, world)? else {
        return Ok(None);
    };
    if decider.cell_moves() {
        env.actions = ActionMeaning::CellMove;
        env.shield = shield(world, nav)?;
        env.set_sweep_mask(nav.prediction);
    }
    let trace = |e: &ContinuousEnv, out: &mut Vec<_>| match e.periods() {
        [] => out.push(e.world().state()),
        periods => out.extend_from_slice(periods),
    };
    let frame = |e: &ContinuousEnv, rec: &mut Recorder| rec.physics(e.world(), &e.world().state(), None);
    let (states, info, decisions) = episode(&mut env, decider, seed, trace, (rec, frame))?;
    Ok(Some(Outcome {
        reached: info.reached,
        collisions: env.world().collision_events(),
        struck_while_stopped: env.world().collision_events_while_stopped(),
        contacts: env.world().contacts().to_vec(),
        appear_delays: env.world().appear_delays(),
        plans: decisions.0,
        planning: decisions.1,
        sim_time: info.time,
        ..Outcome::of_states(&states)
    }))
}

/// `make(own)`, or `None` when that fails where `make(world)` (the same
/// world at its own resolution) does not; an error of the world itself is
/// returned.
fn on_own_grid<E>(make: impl Fn(&Scenario) -> Result<E>, own: &Scenario, world: &Scenario) -> Result<Option<E>> {
    match make(own) {
        Ok(env) => Ok(Some(env)),
        Err(e) if own.resolution == world.resolution => Err(e),
        Err(_) => make(world).map(|_| None),
    }
}

/// Runs `decider` from `reset(seed)` to the episode's end; returns what
/// `at(env, trace)` pushed after the reset and after every step, the last
/// step's info, and the number of decisions with their total time, ms.
/// With a recorder, `frame` records the env at the same instants, and each
/// decision goes with the frame it was made on.
fn episode<E: Env, T>(
    env: &mut E,
    decider: &Decider,
    seed: u64,
    at: impl Fn(&E, &mut Vec<T>),
    (mut rec, frame): (Option<&mut Recorder>, impl Fn(&E, &mut Recorder)),
) -> Result<(Vec<T>, StepInfo, (usize, f64))> {
    let mut deciding = match decider {
        Decider::Policy(p) => Deciding::Policy(p, Box::new(p.episode_memory(env, seed))),
        Decider::Greedy { escape } => Deciding::Greedy(Greedy::for_env(env, *escape)),
    };
    let (obs, mut info) = env.reset(seed);
    let mut obs = obs.clone();
    let mut trace = Vec::new();
    at(env, &mut trace);
    if let Some(rec) = rec.as_deref_mut() {
        frame(env, rec);
    }
    let (mut decisions, mut ms) = (0, 0.0);
    while !(info.terminated || info.truncated || info.reached) {
        let t0 = Instant::now();
        let (a, values) = deciding.act(&obs, env.decision_cell())?;
        ms += t0.elapsed().as_secs_f64() * 1e3;
        decisions += 1;
        let (next, i) = env.step(a);
        obs.clone_from(next);
        info = i;
        at(env, &mut trace);
        if let Some(rec) = rec.as_deref_mut() {
            rec.decision(a, values);
            frame(env, rec);
        }
    }
    Ok((trace, info, (decisions, ms)))
}
