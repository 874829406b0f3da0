//! A trained GundamQ policy as one more navigation method: it acts
//! greedily in the RL environment of either mode, and its episode is
//! recorded exactly like a planner's (same success, paper SR, length,
//! ratio, smoothness and jerk), with the decision time in place of the
//! planning time.
//!
//! In continuous mode a grid-trained policy's action is the grid's move,
//! driven on the physics robot by the cell-step controller
//! ([`ActionMeaning::CellMove`]); a policy trained in continuous mode keeps
//! the heading held for one control period it was trained with.
//! The policy's evaluation ε (default 0.05, DQN's evaluation protocol)
//! draws from the episode's seed, so an episode is still deterministic.
//! A model trained with the action mask chooses (greedily and in its ε
//! draws) only among the moves its newest frame shows free.

use super::navigate::{cells_to_points, record, Episode, EpisodeRecord, Mode, Motion, Outcome, Reference};
use crate::agent::escape::LoopEscape;
use crate::agent::model::{Memory, Policy};
use crate::env::{ActionMeaning, ContinuousEnv, Env, GridEnv, RewardConfig, StepInfo};
use crate::grid::Cell;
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
            let g = &env.world().static_grid;
            let escape = LoopEscape::new(
                g.width(),
                g.height(),
                scenario.resolution,
                env.goal(),
                policy.revisit_penalty,
            );
            let (cells, info, decisions, decision_ms) = greedy_episode(
                &mut env,
                policy,
                seed,
                escape,
                |e, out| out.push(e.cell()),
                |e| e.cell(),
            );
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
            if policy.card.trained_mode == Mode::Grid.name() {
                env.actions = ActionMeaning::CellMove;
            }
            let (w, h) = env.grid_size();
            let escape = LoopEscape::new(w, h, scenario.resolution, env.goal_cell(), policy.revisit_penalty);
            let (states, info, decisions, decision_ms) = greedy_episode(
                &mut env,
                policy,
                seed,
                escape,
                |e, out| match e.periods() {
                    [] => out.push(e.world().state()),
                    periods => out.extend_from_slice(periods),
                },
                |e| e.decision_cell(),
            );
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
/// what `at(env, trace)` pushed after the reset and after every step, the last step's info,
/// the number of decisions and their total time, ms. `escape` records the
/// robot's `cell(env)` at each decision for the policy's loop escape
/// (penalties of 0 when off).
fn greedy_episode<E: Env, T>(
    env: &mut E,
    policy: &Policy,
    seed: u64,
    mut escape: LoopEscape,
    at: impl Fn(&E, &mut Vec<T>),
    cell: impl Fn(&E) -> Cell,
) -> (Vec<T>, StepInfo, usize, f64) {
    let mut memory = Memory::new(seed);
    let (obs, mut info) = env.reset(seed);
    let mut obs = obs.clone();
    let mut trace = Vec::new();
    at(env, &mut trace);
    let (mut decisions, mut ms) = (0, 0.0);
    while !(info.terminated || info.truncated || info.reached) {
        let t0 = Instant::now();
        let here = cell(env);
        let penalty = escape.penalties(here);
        let a = policy.act_incremental_with(&mut memory, &obs, &penalty);
        ms += t0.elapsed().as_secs_f64() * 1e3;
        decisions += 1;
        let (next, i) = env.step(a);
        obs.clone_from(next);
        info = i;
        at(env, &mut trace);
    }
    (trace, info, decisions, ms)
}
