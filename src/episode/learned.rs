//! A trained GundamQ policy as one more navigation method: it acts in the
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
//! draws) only among the moves its newest frame shows free.

use super::method::Method;
use super::record::{cells_to_points, record, Episode, EpisodeRecord, Outcome, Reference};
use crate::agent::model::Policy;
use crate::env::{ActionMeaning, ContinuousEnv, Env, GridEnv, Mode, RewardConfig, StepInfo};
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::Result;
use std::time::Instant;

/// Runs one episode of `policy` (with its ε and loop escape).
pub fn run_learned(
    scenario: &Scenario,
    robot: &DiffDrive,
    policy: &Policy,
    mode: Mode,
    seed: u64,
) -> Result<EpisodeRecord> {
    let wall = Instant::now();
    let reference = Reference::new(scenario, robot.footprint_radius)?;
    let obs_cfg = policy.card.observation;
    let outcome = match mode {
        Mode::Grid => {
            let mut env = GridEnv::new(scenario, robot, obs_cfg, RewardConfig::default())?;
            let (cells, info, decisions) = policy_episode(&mut env, policy, seed, |e, out| out.push(e.cell()))?;
            Outcome {
                reached: info.reached,
                collisions: info.collision as usize,
                // The collision ends the episode: it struck a robot that
                // had not moved in its last step.
                struck_while_stopped: (info.collision
                    && cells.len() >= 2
                    && cells[cells.len() - 1] == cells[cells.len() - 2]) as usize,
                plans: decisions.0,
                planning: decisions.1,
                contacts: if info.collision {
                    cells
                        .last()
                        .map(|&c| cells_to_points(&[c], scenario.resolution))
                        .unwrap_or_default()
                } else {
                    Vec::new()
                },
                ..Outcome::of_cells(&cells, scenario.resolution, info.time)
            }
        }
        Mode::Continuous => {
            let mut env = ContinuousEnv::new(scenario, robot, obs_cfg, RewardConfig::default())?;
            if policy.card.trained_mode == Mode::Grid {
                env.actions = ActionMeaning::CellMove;
            }
            let (states, info, decisions) = policy_episode(&mut env, policy, seed, |e, out| match e.periods() {
                [] => out.push(e.world().state()),
                periods => out.extend_from_slice(periods),
            })?;
            Outcome {
                reached: info.reached,
                collisions: env.world().collision_events(),
                struck_while_stopped: env.world().collision_events_while_stopped(),
                contacts: env.world().contact_positions().to_vec(),
                plans: decisions.0,
                planning: decisions.1,
                sim_time: info.time,
                ..Outcome::of_states(&states)
            }
        }
    };
    let episode = Episode {
        scenario,
        method: Method::GundamQ,
        mode,
        seed,
        reference: &reference,
        wall,
    };
    Ok(record(episode, outcome))
}

/// Runs `policy` from `reset(seed)` to the episode's end; returns what
/// `at(env, trace)` pushed after the reset and after every step, the last
/// step's info, and the number of decisions with their total time, ms.
fn policy_episode<E: Env, T>(
    env: &mut E,
    policy: &Policy,
    seed: u64,
    at: impl Fn(&E, &mut Vec<T>),
) -> Result<(Vec<T>, StepInfo, (usize, f64))> {
    let mut memory = policy.episode_memory(env, seed);
    let (obs, mut info) = env.reset(seed);
    let mut obs = obs.clone();
    let mut trace = Vec::new();
    at(env, &mut trace);
    let (mut decisions, mut ms) = (0, 0.0);
    while !(info.terminated || info.truncated || info.reached) {
        let t0 = Instant::now();
        let a = policy.act_epsilon_greedy(&mut memory, &obs, env.decision_cell())?;
        ms += t0.elapsed().as_secs_f64() * 1e3;
        decisions += 1;
        let (next, i) = env.step(a);
        obs.clone_from(next);
        info = i;
        at(env, &mut trace);
    }
    Ok((trace, info, (decisions, ms)))
}
