//! A trained GundamQ policy as one more navigation method: it acts
//! greedily in the RL environment of either mode, and its episode is
//! recorded exactly like a planner's (same success, paper SR, length,
//! ratio, smoothness and jerk), with the decision time in place of the
//! planning time.
//!
//! In continuous mode the grid-trained policy drives through the heading
//! controller: each action is a heading held for one control period.
//! The policy's evaluation ε (default 0.05, DQN's evaluation protocol)
//! draws from the episode's seed, so an episode is still deterministic.
//! A model trained with the action mask chooses (greedily and in its ε
//! draws) only among the moves its newest frame shows free.

use super::navigate::{cells_to_points, record, Episode, EpisodeRecord, Mode, Motion, Outcome, Reference};
use crate::agent::model::{Memory, Policy};
use crate::env::{ContinuousEnv, Env, GridEnv, RewardConfig, StepInfo};
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::Result;
use std::time::Instant;

/// The method's name in results.
pub const GUNDAMQ: &str = "gundamq";

/// Runs one greedy episode of `policy`.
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
            let (cells, info, decisions, decision_ms) = greedy_episode(&mut env, policy, seed, |e| e.cell());
            let motion = Motion::of_cells(&cells);
            Outcome {
                reached: info.reached,
                collisions: info.collision as usize,
                plans: decisions,
                planning: decision_ms,
                smoothness: motion.smoothness,
                direction_changes: motion.direction_changes,
                mean_jerk: motion.mean_jerk,
                sim_time: info.time,
                trajectory: cells_to_points(&cells, scenario.resolution),
            }
        }
        Mode::Continuous => {
            let mut env = ContinuousEnv::new(scenario, robot, obs_cfg, RewardConfig::default())?;
            let (states, info, decisions, decision_ms) = greedy_episode(&mut env, policy, seed, |e| e.world().state());
            let trajectory: Vec<[f64; 2]> = states.iter().map(|s| [s.x, s.y]).collect();
            let motion = Motion::of_states(&states, &trajectory);
            Outcome {
                reached: info.reached,
                collisions: env.world().collision_events(),
                plans: decisions,
                planning: decision_ms,
                smoothness: motion.smoothness,
                direction_changes: motion.direction_changes,
                mean_jerk: motion.mean_jerk,
                sim_time: info.time,
                trajectory,
            }
        }
    };
    Ok(record(
        Episode {
            scenario,
            algo: GUNDAMQ,
            mode,
            seed,
            reference: &reference,
            wall,
        },
        outcome,
    ))
}

/// Runs `policy` greedily from `reset(seed)` to the episode's end; returns
/// `at(env)` before the first and after every step, the last step's info,
/// the number of decisions and their total time, ms.
fn greedy_episode<E: Env, T>(
    env: &mut E,
    policy: &Policy,
    seed: u64,
    at: impl Fn(&E) -> T,
) -> (Vec<T>, StepInfo, usize, f64) {
    let mut memory = Memory::new(seed);
    let (obs, mut info) = env.reset(seed);
    let mut obs = obs.clone();
    let mut trace = vec![at(env)];
    let (mut decisions, mut ms) = (0, 0.0);
    while !(info.terminated || info.truncated || info.reached) {
        let t0 = Instant::now();
        let a = policy.act_incremental(&mut memory, &obs);
        ms += t0.elapsed().as_secs_f64() * 1e3;
        decisions += 1;
        let (next, i) = env.step(a);
        obs.clone_from(next);
        info = i;
        trace.push(at(env));
    }
    (trace, info, decisions, ms)
}
