//! Training GundamQ, top to bottom (the paper's "Method", in the spirit of
//! CleanRL's single-file DQN): Double-DQN targets from a target network,
//! Huber loss weighted by prioritized-replay importance weights, Adam, the
//! paper's adaptive exploration, over a curriculum of generated maps.
//!
//! ```text
//! for each episode: draw a map (curriculum) → reset
//!   for each step: ε_t decides whether to explore, Boltzmann(T) how → env.step
//!     store the frame once (FrameRing) and the transition (PER, max priority)
//!     every `train_every` steps: sample B sequences of T+1 frames (s_t, s_{t+1})
//!       and the T frames of s_{t+n}
//!       y = R^(n) + γ^n (1 − terminated) Q_target(s_{t+n}, argmax_a Q(s_{t+n}, a))
//!       loss = mean_i w_i · Huber(Q(s_i, a_i) − y_i) → Adam
//!       p_i ← |δ_i| + α · cos(h_t, h_{t+1})
//!     every `target_every` learning steps: target ← online
//!   cool T; log the episode; checkpoint at the first episode end after every K steps
//! ```
//!
//! Every hyperparameter is a field of [`TrainConfig`], with the paper's
//! value as default where the paper gives one.

use super::curriculum::{base_scenario, Curriculum};
use super::escape::LoopEscape;
use super::explore::{argmax, masked, select_action, Epsilon, Temperature};
use super::frames::FrameRing;
use super::model::{save_card, save_model, ModelCard, Policy, Selection, MODEL_FORMAT};
use super::network::{sequence_tensors, GundamQNet, NetworkConfig, Variant};
use super::replay::{cosine_similarity, PrioritizedReplay, ReplayConfig};
use crate::env::observation::{free_moves, free_moves_in};
use crate::env::{AnyEnv, Env, Observation, ObservationConfig, RewardConfig, ACTIONS, VECTOR};
use crate::episode::navigate::Mode;
use crate::experiment::suite::load_robot;
use crate::render::write_file_atomic;
use crate::scenario::Scenario;
use crate::{Error, Result};
use burn::grad_clipping::GradientClippingConfig;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use burn::store::ModuleRecord;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Every training hyperparameter.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TrainConfig {
    pub mode: Mode,
    pub network: NetworkConfig,
    pub observation: ObservationConfig,
    /// Environment steps to train for.
    pub total_steps: usize,
    pub seed: u64,
    /// Adam learning rate (paper: 1e-3).
    pub learning_rate: f64,
    /// Discount γ (paper: 0.99).
    pub gamma: f64,
    /// Steps of the return before bootstrapping: 1, the paper's one-step
    /// targets. Longer returns are an option (a transition near an
    /// episode's end uses the steps left); 3 steps did worse here, see
    /// `models/README.md`.
    #[serde(default = "one")]
    pub n_step: usize,
    /// Sequences per learning step (paper: 64).
    pub batch_size: usize,
    /// Rewards are multiplied by this before learning (not in the paper):
    /// the goal's +200 would put targets far into Huber's linear range.
    pub reward_scale: f64,
    /// Huber loss threshold.
    pub huber_delta: f64,
    /// Global gradient-norm clip.
    pub max_grad_norm: f64,
    /// Steps of experience before the first learning step.
    pub learning_starts: usize,
    /// One learning step every this many environment steps.
    pub train_every: usize,
    /// Hard target-network update period, in learning steps.
    pub target_every: usize,
    /// Training episodes are truncated after this many steps (the
    /// scenario's own limit still applies when shorter).
    pub max_episode_steps: usize,
    /// Whether a collision ends a *training* episode, as it ends every
    /// evaluation episode. When false the penalty is paid and the episode
    /// goes on (the refused grid move leaves the robot where it was), the
    /// transition bootstrapping like any other: exploring episodes then
    /// survive long enough to reach far goals. Evaluation is unchanged.
    #[serde(default = "yes")]
    pub collision_ends_episode: bool,
    /// Act only over the moves the newest frame shows free (invalid-action
    /// masking, `env::observation::free_moves`), in exploration, in the
    /// greedy choice and in the Double-DQN target's argmax. Not in the
    /// paper: without it ε's random moves end most long training episodes
    /// against a wall (see `models/README.md`). Recorded in the model card;
    /// the policy then acts masked in `eval` and `compare` too.
    #[serde(default)]
    pub action_mask: bool,
    /// The loop escape in the behaviour policy ([`super::escape`]): its
    /// per-visit penalty is subtracted from the Q-values that exploration
    /// and the greedy choice act on (0 = off, the paper's agent). The
    /// learning targets are unchanged: Q-learning stays off-policy.
    /// Validation has its own ([`Validation::escape`]).
    #[serde(default)]
    pub escape: f32,
    /// Checkpoint at the first episode end after every this many steps.
    pub checkpoint_every: usize,
    /// Model selection on held-out validation maps (see [`Validation`]).
    #[serde(default)]
    pub validation: Validation,
    pub replay: ReplayConfig,
    pub epsilon: Epsilon,
    pub temperature: Temperature,
    pub reward: RewardConfig,
    pub curriculum: Curriculum,
}

impl TrainConfig {
    /// The paper's settings for `variant`, scaled to `total_steps`: ε decays
    /// to ~0.1 by 60 % of training; A3 keeps ε fixed at 0.1 and explores
    /// uniformly.
    pub fn new(mode: Mode, variant: Variant, total_steps: usize, seed: u64) -> Self {
        let observation = ObservationConfig::default();
        let epsilon = if variant == Variant::A3 {
            Epsilon::Fixed(0.1)
        } else {
            Epsilon::Exponential {
                start: 0.9,
                end: 0.1,
                decay: 5.0 / (0.6 * total_steps.max(1) as f64),
            }
        };
        TrainConfig {
            mode,
            network: NetworkConfig {
                variant,
                channels: observation.channels(),
                window: observation.window,
                history: observation.history,
                ..Default::default()
            },
            observation,
            total_steps,
            seed,
            learning_rate: 1e-3,
            gamma: 0.99,
            n_step: 1,
            batch_size: 64,
            reward_scale: 0.1,
            huber_delta: 1.0,
            max_grad_norm: 10.0,
            learning_starts: 1_000.min(total_steps / 10).max(64),
            train_every: 4,
            target_every: 250,
            max_episode_steps: 300,
            collision_ends_episode: true,
            action_mask: true,
            escape: 0.0,
            checkpoint_every: 5_000,
            validation: Validation {
                every: 5_000,
                ..Default::default()
            },
            replay: ReplayConfig {
                capacity: 50_000,
                beta_steps: total_steps / 4,
                ..Default::default()
            },
            epsilon,
            temperature: Temperature::default(),
            reward: RewardConfig::default(),
            curriculum: Curriculum::default(),
        }
    }

    pub fn validate(&self) -> Result<()> {
        let bad = |f: &str, r: &str| Err(Error::invalid(f, r));
        self.network.validate()?;
        super::model::check_shapes(&self.observation, &self.network).map_err(|r| Error::invalid("network", r))?;
        if self.total_steps == 0 {
            return bad("--steps", "must be at least 1");
        }
        if self.n_step == 0 || self.n_step > 32 {
            return bad("n_step", "must be in 1..=32");
        }
        if self.batch_size == 0 || self.train_every == 0 || self.target_every == 0 {
            return bad("batch_size / train_every / target_every", "must be positive");
        }
        if !(0.0..=1.0).contains(&self.gamma) {
            return bad("gamma", "must be in [0, 1]");
        }
        for (field, c) in [("escape", self.escape), ("validation.escape", self.validation.escape)] {
            if !(c >= 0.0 && c.is_finite()) {
                return bad(field, "must be a finite number ≥ 0");
            }
        }
        if self.replay.capacity < self.batch_size {
            return bad("replay.capacity", "must hold at least one batch");
        }
        Ok(())
    }
}

fn one() -> usize {
    1
}

/// Model selection: DQN's greedy policy changes a lot between nearby
/// snapshots (here from 0 % to 60 % success on the same maps), so the
/// last snapshot is a lottery. At the first episode end after every
/// `every` steps (0: never) the current network drives `maps` random maps
/// of the curriculum's size at `density`, seeds `first_seed..` (held out
/// from training, whose seeds are ≥ 2^40, and disjoint from the test seeds
/// 0..100 the reports use), with evaluation ε `epsilon`; the best snapshot
/// (success rate, then paper-SR) is the model written, and its card says
/// where it was taken. With `structured` > 0 it also drives that many
/// maze and that many complex layouts (seeds `first_seed..`, their own
/// corner-to-corner start and goal, as the paper's maps), and with
/// `escape` > 0 it drives with the loop escape, as `eval` does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Validation {
    pub every: usize,
    pub maps: usize,
    pub density: f64,
    pub first_seed: u64,
    pub epsilon: f64,
    /// Maze layouts and complex layouts, each (0: random maps only).
    #[serde(default)]
    pub structured: usize,
    /// The loop escape's per-visit penalty while validating (0: the
    /// network alone).
    #[serde(default)]
    pub escape: f32,
}

impl Default for Validation {
    /// Off (the paper selects nothing; `TrainConfig::new` turns it on).
    fn default() -> Self {
        Validation {
            every: 0,
            maps: 20,
            density: 0.15,
            first_seed: 1000,
            epsilon: super::model::EVAL_EPSILON,
            structured: 0,
            escape: 0.0,
        }
    }
}

impl Validation {
    fn maps_label(&self, size: usize) -> String {
        let mut label = format!(
            "random {size} m {:.0} %, seeds {}..{}",
            self.density * 100.0,
            self.first_seed,
            self.first_seed + self.maps as u64
        );
        if self.structured > 0 {
            let end = self.first_seed + self.structured as u64;
            label += &format!(" + maze and complex, seeds {}..{end}", self.first_seed);
        }
        if self.escape > 0.0 {
            label += &format!(", loop escape {}", self.escape);
        }
        label
    }

    /// The validation scenarios: the random maps, then the mazes, then the
    /// complex layouts, each with the seed its episode runs with.
    fn scenarios(&self, size: usize, urdf: &str) -> Result<Vec<(Scenario, u64)>> {
        let seeds = |n: usize| self.first_seed..self.first_seed + n as u64;
        let mut out = Vec::new();
        for seed in seeds(self.maps) {
            out.push((base_scenario("random", size as f64, self.density, seed, urdf)?, seed));
        }
        for (family, side) in [("maze", 15.0), ("complex", 20.0)] {
            for seed in seeds(self.structured) {
                out.push((base_scenario(family, side, 0.0, seed, urdf)?, seed));
            }
        }
        Ok(out)
    }
}

fn yes() -> bool {
    true
}

/// One replayed transition: its state's newest frame is `frame` in the
/// [`FrameRing`], the state it bootstraps from is `horizon` frames later.
#[derive(Clone, Copy, Debug)]
pub struct StoredStep {
    pub frame: u64,
    pub action: u8,
    /// The discounted (scaled) return of the `horizon` steps.
    pub reward: f32,
    pub horizon: u8,
    /// The episode ended by goal or collision within the horizon.
    pub terminated: bool,
}

/// Turns one-step transitions into `n`-step ones as they arrive.
struct NStep {
    n: usize,
    gamma: f64,
    pending: VecDeque<(u64, u8, f32)>,
}

impl NStep {
    /// Adds a step; returns the transitions that are complete (all of the
    /// pending ones when the episode has ended).
    fn push(&mut self, frame: u64, action: u8, reward: f32, ended: bool, terminated: bool, out: &mut Vec<StoredStep>) {
        self.pending.push_back((frame, action, reward));
        let emit = |p: &VecDeque<(u64, u8, f32)>, terminated: bool| {
            let (frame, action, _) = p[0];
            let ret = p
                .iter()
                .rev()
                .fold(0.0f64, |acc, &(_, _, r)| r as f64 + self.gamma * acc);
            StoredStep {
                frame,
                action,
                reward: ret as f32,
                horizon: p.len() as u8,
                terminated,
            }
        };
        if ended {
            while !self.pending.is_empty() {
                out.push(emit(&self.pending, terminated));
                self.pending.pop_front();
            }
        } else if self.pending.len() == self.n {
            out.push(emit(&self.pending, false));
            self.pending.pop_front();
        }
    }
}

/// Counters that a checkpoint restores.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct TrainState {
    pub step: usize,
    pub episode: usize,
    pub learn_steps: usize,
    pub wall_s: f64,
    /// Outcomes of the last 100 episodes (1 = success).
    pub recent: VecDeque<u8>,
    /// The best validated snapshot so far (its weights are the model file).
    #[serde(default)]
    pub best: Option<Selection>,
    /// Step of the next validation.
    #[serde(default)]
    pub next_validation: usize,
}

/// What the progress callback sees.
#[derive(Clone, Debug, Default)]
pub struct Progress {
    pub step: usize,
    pub total: usize,
    pub episode: usize,
    pub success_rate: f64,
    pub epsilon: f64,
    pub loss: f64,
    pub steps_per_s: f64,
    /// Success rate of the best validated snapshot so far.
    pub best_validation: Option<f64>,
}

/// Where a run writes: `OUT/NAME.bpk` + `.json` (the model),
/// `OUT/NAME.episodes.csv`, `OUT/NAME.checkpoint/`.
#[derive(Clone, Debug)]
pub struct RunFiles {
    pub model: PathBuf,
    pub episodes: PathBuf,
    pub checkpoint: PathBuf,
}

impl RunFiles {
    pub fn new(out: &Path, name: &str) -> Self {
        RunFiles {
            model: out.join(format!("{name}.bpk")),
            episodes: out.join(format!("{name}.episodes.csv")),
            checkpoint: out.join(format!("{name}.checkpoint")),
        }
    }
}

const EPISODE_HEADER: &str =
    "episode,step,family,density,steps,return,reached,collision,success,epsilon,temperature,loss,wall_s\n";

/// The result of a run.
#[derive(Clone, Debug)]
pub struct TrainSummary {
    pub state: TrainState,
    pub card: ModelCard,
}

/// Trains to `cfg.total_steps`, resuming from the checkpoint when `resume`.
/// `command` is recorded in the model card.
pub fn train(
    cfg: &TrainConfig,
    files: &RunFiles,
    resume: bool,
    command: &str,
    progress: &mut dyn FnMut(&Progress),
) -> Result<TrainSummary> {
    cfg.validate()?;
    let device = super::compute_device();
    device.seed(cfg.seed);
    let train_device = device.clone().autodiff();
    let variant = cfg.network.variant;
    let mut net = cfg.network.init(&train_device)?;
    let mut target = net.valid();
    let adam = AdamConfig::new()
        .with_epsilon(1e-8)
        .with_grad_clipping(Some(GradientClippingConfig::Norm(cfg.max_grad_norm as f32)));
    let mut opt = adam.init();
    let mut state = TrainState::default();
    if resume {
        let (n, t, o, s) = load_checkpoint(cfg, files, &train_device, &device, net, target, opt)?;
        (net, target, opt, state) = (n, t, o, s);
        truncate_episode_log(&files.episodes, state.episode)?;
    } else {
        if let Some(dir) = files.episodes.parent() {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        write_file_atomic(&files.episodes, EPISODE_HEADER.as_bytes())?;
    }
    let mut log = std::fs::OpenOptions::new()
        .append(true)
        .open(&files.episodes)
        .map_err(|e| Error::io(&files.episodes, e))?;
    // Reseeding at every checkpoint boundary makes a resumed run draw the
    // same episodes an uninterrupted one would.
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed ^ (state.step as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let robot_scenario = cfg.curriculum.draw(0.0, &mut ChaCha8Rng::seed_from_u64(0))?.scenario;
    let robot = load_robot(&robot_scenario)?;

    let t_len = cfg.network.history;
    let frame_len = Observation::new(cfg.observation).frame_len();
    let mut replay: PrioritizedReplay<StoredStep> = PrioritizedReplay::new(cfg.replay);
    // Each transition adds one frame and each episode one more, so twice
    // the replay capacity (plus a window) keeps every referenced frame.
    let mut ring = FrameRing::new(2 * cfg.replay.capacity + t_len + 2, frame_len);
    let mut batch = LearnBuffers::new(cfg.batch_size, t_len, frame_len);
    let mut nstep = NStep {
        n: cfg.n_step,
        gamma: cfg.gamma,
        pending: VecDeque::new(),
    };
    let mut complete = Vec::new();
    let mut acting = net.valid();
    let started = Instant::now();
    let wall_before = state.wall_s;
    let steps_before = state.step;
    let mut next_checkpoint = (state.step / cfg.checkpoint_every + 1) * cfg.checkpoint_every;
    let mut last_loss = f64::NAN;

    while state.step < cfg.total_steps {
        // ---- an episode of the curriculum
        let frac = state.step as f64 / cfg.total_steps as f64;
        let (draw, mut env) = draw_env(cfg, frac, &robot, &mut rng)?;
        *env.max_steps_mut() = (*env.max_steps_mut()).min(cfg.max_episode_steps);
        let temperature = if variant == Variant::A3 {
            1e9 // uniform exploration
        } else {
            cfg.temperature.at(state.episode)
        };
        let episode_seed = rng.random::<u64>();
        let (obs, _) = env.reset(episode_seed);
        let mut frame = ring.push(obs.latest(), obs.latest_vector(), true);
        let mut obs = obs.clone();
        // Only when on: a trail per episode is not work the paper's agent needs.
        let mut escape = (cfg.escape > 0.0).then(|| {
            let (w, h) = env.grid_size();
            LoopEscape::new(w, h, draw.scenario.resolution, env.goal_cell(), cfg.escape)
        });
        let (mut ret, mut steps, mut losses, mut collided) = (0.0, 0usize, (0.0, 0usize), false);
        let mut epsilon;
        let outcome = loop {
            epsilon = cfg.epsilon.at(state.step);
            let mut q = q_values(&acting, &obs, &device);
            if cfg.action_mask {
                q = masked(&q, &free_moves(&obs));
            }
            if let Some(escape) = &mut escape {
                for (v, p) in q.iter_mut().zip(escape.penalties(env.cell())) {
                    *v -= p;
                }
            }
            let action = select_action(&q, epsilon, temperature, &mut rng);
            let (next, info) = env.step(action);
            let next_frame = ring.push(next.latest(), next.latest_vector(), false);
            obs.clone_from(next);
            steps += 1;
            state.step += 1;
            collided |= info.collision;
            let terminated = info.terminated && (info.reached || cfg.collision_ends_episode);
            let ended = terminated || info.truncated || state.step >= cfg.total_steps;
            let reward = (info.reward * cfg.reward_scale) as f32;
            nstep.push(frame, action as u8, reward, ended, terminated, &mut complete);
            for s in complete.drain(..) {
                replay.push(s);
            }
            frame = next_frame;
            ret += info.reward;

            // ---- a learning step
            if state.step >= cfg.learning_starts && state.step % cfg.train_every == 0 && replay.len() >= cfg.batch_size
            {
                let (n, loss) = learn_step(
                    cfg,
                    net,
                    &target,
                    &mut opt,
                    &mut replay,
                    &ring,
                    &mut batch,
                    &mut rng,
                    state.learn_steps,
                )?;
                net = n;
                state.learn_steps += 1;
                losses = (losses.0 + loss, losses.1 + 1);
                last_loss = loss;
                acting = net.valid();
                if state.learn_steps % cfg.target_every == 0 {
                    target = net.valid();
                }
            }
            if ended {
                break info;
            }
        };
        state.episode += 1;
        let success = outcome.reached && !collided;
        state.recent.push_back(success as u8);
        if state.recent.len() > 100 {
            state.recent.pop_front();
        }
        state.wall_s = wall_before + started.elapsed().as_secs_f64();
        let mean_loss = if losses.1 > 0 {
            losses.0 / losses.1 as f64
        } else {
            f64::NAN
        };
        writeln!(
            log,
            "{},{},{},{:.3},{},{:.3},{},{},{},{:.4},{:.4},{:.5},{:.1}",
            state.episode,
            state.step,
            draw.family,
            draw.density,
            steps,
            ret,
            outcome.reached as u8,
            collided as u8,
            success as u8,
            epsilon,
            temperature.min(1e3),
            mean_loss,
            state.wall_s
        )
        .map_err(|e| Error::io(&files.episodes, e))?;
        let rate = state.recent.iter().map(|&s| s as f64).sum::<f64>() / state.recent.len() as f64;
        progress(&Progress {
            step: state.step,
            total: cfg.total_steps,
            episode: state.episode,
            success_rate: rate,
            epsilon,
            loss: last_loss,
            steps_per_s: (state.step - steps_before) as f64 / started.elapsed().as_secs_f64().max(1e-9),
            best_validation: state.best.as_ref().map(|b| b.success_rate),
        });
        let due = state.next_validation.max(cfg.validation.every);
        if cfg.validation.every > 0 && state.step >= due && state.step < cfg.total_steps {
            validate_snapshot(cfg, &net.valid(), &mut state, files, command, &robot)?;
            state.next_validation = (state.step / cfg.validation.every + 1) * cfg.validation.every;
        }
        if state.step >= next_checkpoint || state.step >= cfg.total_steps {
            log.flush().map_err(|e| Error::io(&files.episodes, e))?;
            save_checkpoint(cfg, files, &net, &target, &opt, &state)?;
            next_checkpoint += cfg.checkpoint_every;
            rng = ChaCha8Rng::seed_from_u64(cfg.seed ^ (state.step as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        }
    }
    let final_net = net.valid();
    if cfg.validation.every > 0 {
        validate_snapshot(cfg, &final_net, &mut state, files, command, &robot)?;
        // The model file holds the best snapshot's weights already; only
        // its card changes, to the run's totals.
        let card = ModelCard {
            selected: state.best.clone(),
            ..model_card(cfg, &state, command)
        };
        save_card(&card, &files.model)?;
        return Ok(TrainSummary { state, card });
    }
    let card = model_card(cfg, &state, command);
    save_model(&final_net, &card, &files.model)?;
    Ok(TrainSummary { state, card })
}

/// The card of a model of this run at `state`.
fn model_card(cfg: &TrainConfig, state: &TrainState, command: &str) -> ModelCard {
    ModelCard {
        format: MODEL_FORMAT.into(),
        network: cfg.network,
        observation: cfg.observation,
        trained_mode: cfg.mode.name().into(),
        seed: cfg.seed,
        steps: state.step,
        episodes: state.episode,
        command: command.into(),
        wall_s: state.wall_s,
        machine: machine(),
        action_mask: cfg.action_mask,
        selected: None,
    }
}

/// Drives the validation maps with `net`; when it beats the best so far,
/// writes it as the run's model (atomically) and records it in `state`.
fn validate_snapshot(
    cfg: &TrainConfig,
    net: &GundamQNet,
    state: &mut TrainState,
    files: &RunFiles,
    command: &str,
    robot: &crate::robot::DiffDrive,
) -> Result<()> {
    let v = &cfg.validation;
    let card = model_card(cfg, state, command);
    let mut policy = Policy::from_net(card.clone(), net.clone(), v.epsilon);
    policy.revisit_penalty = v.escape;
    let size = cfg.curriculum.size;
    let (mut wins, mut sr) = (0usize, 0.0);
    let scenarios = v.scenarios(size, &cfg.curriculum.urdf)?;
    for (scenario, seed) in &scenarios {
        let rec = crate::episode::learned::run_learned(scenario, robot, &policy, cfg.mode, *seed)?;
        wins += rec.success as usize;
        sr += rec.paper_sr;
    }
    let n = scenarios.len().max(1) as f64;
    let score = Selection {
        step: state.step,
        success_rate: wins as f64 / n,
        paper_sr: sr / n,
        episodes: scenarios.len(),
        maps: v.maps_label(size),
    };
    if state.best.as_ref().is_none_or(|b| score.beats(b)) {
        let card = ModelCard {
            selected: Some(score.clone()),
            ..card
        };
        save_model(net, &card, &files.model)?;
        state.best = Some(score);
    }
    Ok(())
}

/// Draws curriculum scenarios until the goal is reachable from the start.
fn draw_env(
    cfg: &TrainConfig,
    frac: f64,
    robot: &crate::robot::DiffDrive,
    rng: &mut ChaCha8Rng,
) -> Result<(super::curriculum::Draw, AnyEnv)> {
    let mut last_err = None;
    for _ in 0..50 {
        let draw = cfg.curriculum.draw(frac, rng)?;
        match AnyEnv::new(cfg.mode, &draw.scenario, robot, cfg.observation, cfg.reward) {
            Ok(env) if env.goal_reachable() => return Ok((draw, env)),
            Ok(_) => {}
            Err(e) => last_err = Some(e),
        }
    }
    Err(last_err.unwrap_or_else(|| Error::invalid("curriculum", "50 draws in a row had no reachable goal")))
}

/// Q-values of one observation (no autodiff).
pub fn q_values(net: &GundamQNet, obs: &Observation, device: &Device) -> Vec<f32> {
    let (f, v) = sequence_tensors(
        obs.frames.clone(),
        obs.vector.clone(),
        [1, obs.history, obs.window],
        device,
    );
    net.forward(f, v).into_data().try_to_vec::<f32>().expect("f32 Q-values")
}

/// Reused host buffers of a learning step: `T+1` frames for `(s_t,
/// s_{t+1})` and `T` frames for the bootstrap state `s_{t+n}`.
struct LearnBuffers {
    pair: (Vec<f32>, Vec<f32>),
    boot: (Vec<f32>, Vec<f32>),
    frame_len: usize,
    t: usize,
}

impl LearnBuffers {
    fn new(batch: usize, t: usize, frame_len: usize) -> Self {
        let bufs = |len: usize| (vec![0.0; batch * len * frame_len], vec![0.0; batch * len * VECTOR]);
        LearnBuffers {
            pair: bufs(t + 1),
            boot: bufs(t),
            frame_len,
            t,
        }
    }
}

/// `Huber_δ(x)` element-wise: `x²/2` for `|x| ≤ δ`, else `δ(|x| − δ/2)`.
fn huber(x: Tensor<2>, delta: f64) -> Tensor<2> {
    let abs = x.abs();
    let quad = abs.clone().clamp_max(delta);
    quad.clone().powf_scalar(2.0).mul_scalar(0.5) + (abs - quad).mul_scalar(delta)
}

/// One Double-DQN update on a prioritized batch; returns the new network
/// and the batch's mean loss.
#[allow(clippy::too_many_arguments)]
fn learn_step(
    cfg: &TrainConfig,
    net: GundamQNet,
    target: &GundamQNet,
    opt: &mut burn::optim::ModuleOptimizer,
    replay: &mut PrioritizedReplay<StoredStep>,
    ring: &FrameRing,
    buf: &mut LearnBuffers,
    rng: &mut ChaCha8Rng,
    learn_step: usize,
) -> Result<(GundamQNet, f64)> {
    let b = cfg.batch_size;
    let sample = replay.sample(b, learn_step, rng);
    let (fl, t) = (buf.frame_len, buf.t);
    let mut mask = vec![0.0f32; b * ACTIONS];
    let mut rewards = vec![0.0f32; b];
    let mut discount = vec![0.0f32; b];
    for (k, &i) in sample.indices.iter().enumerate() {
        let s = *replay.get(i);
        // (s_t, s_{t+1}): the T+1 frames ending one after the state's.
        let (f, v) = &mut buf.pair;
        ring.window_into(
            s.frame + 1,
            t + 1,
            &mut f[k * (t + 1) * fl..(k + 1) * (t + 1) * fl],
            &mut v[k * (t + 1) * VECTOR..(k + 1) * (t + 1) * VECTOR],
        );
        // s_{t+n}: the T frames ending `horizon` after it.
        let (f, v) = &mut buf.boot;
        ring.window_into(
            s.frame + s.horizon as u64,
            t,
            &mut f[k * t * fl..(k + 1) * t * fl],
            &mut v[k * t * VECTOR..(k + 1) * t * VECTOR],
        );
        mask[k * ACTIONS + s.action as usize] = 1.0;
        rewards[k] = s.reward;
        discount[k] = if s.terminated {
            0.0
        } else {
            cfg.gamma.powi(s.horizon as i32) as f32
        };
    }
    let train_device = net.devices()[0].clone();
    let w = cfg.network.window;
    let (frames, velocity) = sequence_tensors(buf.pair.0.clone(), buf.pair.1.clone(), [b, t + 1, w], &train_device);

    // Online network: Q(s_t, ·) with gradients; h_{t+1} for the priority.
    let (h, h_next) = net.features_pair(frames, velocity);
    let q = net.head.forward(h.clone());

    // The bootstrap state through the online network (to pick a') and the
    // target network (to value it), both without autodiff.
    let inner = target.devices()[0].clone();
    let online_now = net.valid();
    let (bf, bv) = sequence_tensors(buf.boot.0.clone(), buf.boot.1.clone(), [b, t, w], &inner);
    let q_boot_online = online_now.forward(bf.clone(), bv.clone());
    let q_boot_target = target.forward(bf, bv);

    // Double DQN: the online network picks a', the target network values it.
    let online: Vec<f32> = q_boot_online.into_data().try_to_vec().expect("f32");
    let values: Vec<f32> = q_boot_target.into_data().try_to_vec().expect("f32");
    let y: Vec<f32> = (0..b)
        .map(|k| {
            let q = &online[k * ACTIONS..(k + 1) * ACTIONS];
            let a = if cfg.action_mask {
                // The bootstrap window's newest frame decides what is free.
                let newest = &buf.boot.0[(k * t + t - 1) * fl..(k * t + t) * fl];
                argmax(&masked(q, &free_moves_in(newest, w)))
            } else {
                argmax(q)
            };
            rewards[k] + discount[k] * values[k * ACTIONS + a]
        })
        .collect();
    let y = Tensor::<1>::from_data(TensorData::new(y, [b]), &train_device).reshape([b, 1]);
    let mask = Tensor::<1>::from_data(TensorData::new(mask, [b * ACTIONS]), &train_device).reshape([b, ACTIONS]);
    let weights: Vec<f32> = sample.weights.iter().map(|&x| x as f32).collect();
    let weights = Tensor::<1>::from_data(TensorData::new(weights, [b]), &train_device).reshape([b, 1]);
    let q_taken = (q * mask).sum_dim(1);
    let td = q_taken - y;
    let loss = (huber(td.clone(), cfg.huber_delta) * weights).mean();
    let loss_value = loss.clone().into_data().try_to_vec::<f32>().expect("f32")[0] as f64;
    let grads = GradientsParams::from_grads(loss.backward(), &net);
    let net = opt.step(cfg.learning_rate, net, grads);

    // New priorities: |δ| + α · cos(h_t, h_{t+1}).
    let td: Vec<f32> = td.detach().into_data().try_to_vec().expect("f32");
    let hs: Vec<f32> = h.detach().into_data().try_to_vec().expect("f32");
    let hn: Vec<f32> = h_next.detach().into_data().try_to_vec().expect("f32");
    let hd = hs.len() / b;
    for (k, &i) in sample.indices.iter().enumerate() {
        let sim = cosine_similarity(&hs[k * hd..(k + 1) * hd], &hn[k * hd..(k + 1) * hd]);
        replay.update(i, td[k] as f64, sim);
    }
    Ok((net, loss_value))
}

/// The machine, for the model card.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    format!("{cpu}, {threads} threads")
}

// ---- checkpoints

fn checkpoint_files(dir: &Path) -> [PathBuf; 4] {
    [
        dir.join("online.bpk"),
        dir.join("target.bpk"),
        dir.join("adam.bpk"),
        dir.join("state.json"),
    ]
}

/// Writes the whole checkpoint into a fresh folder, then swaps it in, so a
/// crash leaves either the old or the new checkpoint complete.
fn save_checkpoint(
    cfg: &TrainConfig,
    files: &RunFiles,
    net: &GundamQNet,
    target: &GundamQNet,
    opt: &burn::optim::ModuleOptimizer,
    state: &TrainState,
) -> Result<()> {
    let dir = &files.checkpoint;
    let tmp = dir.with_extension("tmp");
    let old = dir.with_extension("old");
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).map_err(|e| Error::io(&tmp, e))?;
    let [online, target_file, adam, state_file] = checkpoint_files(&tmp);
    let enc = |e: burn::store::RecordError| Error::invalid(tmp.display().to_string(), format!("cannot write: {e}"));
    net.valid().into_record().save(&online).map_err(enc)?;
    target.clone().into_record().save(&target_file).map_err(enc)?;
    opt.to_record()
        .save(&adam)
        .map_err(|e| Error::invalid(adam.display().to_string(), format!("cannot write: {e}")))?;
    let json = serde_json::json!({ "config": cfg, "state": state });
    std::fs::write(&state_file, serde_json::to_string_pretty(&json).expect("serializes"))
        .map_err(|e| Error::io(&state_file, e))?;
    let _ = std::fs::remove_dir_all(&old);
    if dir.exists() {
        std::fs::rename(dir, &old).map_err(|e| Error::io(dir, e))?;
    }
    std::fs::rename(&tmp, dir).map_err(|e| Error::io(dir, e))?;
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

type Restored = (GundamQNet, GundamQNet, burn::optim::ModuleOptimizer, TrainState);

fn load_checkpoint(
    cfg: &TrainConfig,
    files: &RunFiles,
    train_device: &Device,
    device: &Device,
    net: GundamQNet,
    target: GundamQNet,
    opt: burn::optim::ModuleOptimizer,
) -> Result<Restored> {
    let mut dir = files.checkpoint.clone();
    if !dir.exists() && dir.with_extension("old").exists() {
        dir = dir.with_extension("old");
    }
    let [online, target_file, adam, state_file] = checkpoint_files(&dir);
    let text = std::fs::read_to_string(&state_file).map_err(|e| {
        Error::invalid(
            state_file.display().to_string(),
            format!("no checkpoint to resume from ({e}); run without --resume to start afresh"),
        )
    })?;
    let json: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::invalid(state_file.display().to_string(), format!("not a checkpoint state: {e}")))?;
    let saved: TrainConfig = serde_json::from_value(json["config"].clone())
        .map_err(|e| Error::invalid(state_file.display().to_string(), format!("config: {e}")))?;
    if saved.network != cfg.network || saved.mode != cfg.mode || saved.seed != cfg.seed {
        return Err(Error::invalid(
            state_file.display().to_string(),
            "the checkpoint was made with another --mode, --variant or --seed; resume with the same ones",
        ));
    }
    let state: TrainState = serde_json::from_value(json["state"].clone())
        .map_err(|e| Error::invalid(state_file.display().to_string(), format!("state: {e}")))?;
    let load = |m: GundamQNet, p: &Path| -> Result<GundamQNet> {
        let rec = ModuleRecord::load(p).map_err(|e| Error::invalid(p.display().to_string(), format!("{e}")))?;
        m.try_load_record(rec)
            .map_err(|e| Error::invalid(p.display().to_string(), format!("{e}")))
    };
    let _ = (train_device, device);
    let net = load(net, &online)?;
    let target = load(target, &target_file)?;
    let rec = burn::optim::OptimizerRecord::load(&adam)
        .map_err(|e| Error::invalid(adam.display().to_string(), format!("{e}")))?;
    let opt = opt.load_record(rec);
    Ok((net, target, opt, state))
}

/// Keeps the log's header and its first `episodes` rows (a resumed run
/// rewrites the episodes after its checkpoint).
fn truncate_episode_log(path: &Path, episodes: usize) -> Result<()> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let kept: String = text.lines().take(episodes + 1).map(|l| format!("{l}\n")).collect();
    write_file_atomic(path, kept.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn n_step_returns_discount_and_shorten_at_the_episode_end() {
        let mut n = NStep {
            n: 3,
            gamma: 0.5,
            pending: VecDeque::new(),
        };
        let mut out = Vec::new();
        for (k, r) in [1.0f32, 2.0, 4.0, 8.0].into_iter().enumerate() {
            n.push(10 + k as u64, k as u8, r, false, false, &mut out);
        }
        // Two complete 3-step returns: 1 + 0.5·2 + 0.25·4 and 2 + 0.5·4 + 0.25·8.
        assert_eq!(
            out.iter().map(|s| (s.frame, s.reward, s.horizon)).collect::<Vec<_>>(),
            [(10, 3.0, 3), (11, 6.0, 3)]
        );
        out.clear();
        // The episode ends at the goal: the rest are emitted, shorter, terminated.
        n.push(14, 4, 16.0, true, true, &mut out);
        let got: Vec<_> = out
            .iter()
            .map(|s| (s.frame, s.reward, s.horizon, s.terminated))
            .collect();
        assert_eq!(
            got,
            [
                (12, 4.0 + 4.0 + 4.0, 3, true),
                (13, 8.0 + 8.0, 2, true),
                (14, 16.0, 1, true)
            ]
        );
        assert!(n.pending.is_empty());
    }

    #[test]
    fn huber_is_quadratic_inside_delta_and_linear_outside() {
        let d = Device::flex();
        let x = Tensor::<1>::from_data(TensorData::new(vec![0.0f32, 0.5, -0.5, 2.0, -3.0], [5]), &d).reshape([5, 1]);
        let y: Vec<f32> = huber(x, 1.0).into_data().try_to_vec().unwrap();
        let expect = [0.0, 0.125, 0.125, 1.5, 2.5];
        for (a, b) in y.iter().zip(expect) {
            assert!((a - b).abs() < 1e-6, "{y:?}");
        }
    }
}
