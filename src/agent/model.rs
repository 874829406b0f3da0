//! Trained models on disk and the greedy policy that runs them.
//!
//! A model is two files side by side: `NAME.bpk`, burn's burnpack record
//! of the network's weights, and `NAME.json`, a [`ModelCard`] with the
//! network and observation sizes needed to rebuild the network before the
//! weights load, and the training recipe (command, seed, steps, wall time)
//! that produced it. Both are written atomically.

use super::escape::LoopEscape;
use super::explore::{argmax, masked};
use super::fast::{FastMemory, FastNet};
use super::network::{GundamQNet, NetworkConfig};
use crate::env::observation::free_moves;
use crate::env::{Env, Mode, Observation, ObservationConfig};
use crate::grid::Cell;
use crate::io::write_file_atomic;
use crate::{Error, Result};
use burn::module::Module;
use burn::store::ModuleRecord;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The format tag of [`ModelCard`].
pub const MODEL_FORMAT: &str = "gundamq-model/1";

/// What a model is and how it was made.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelCard {
    pub format: String,
    pub network: NetworkConfig,
    pub observation: ObservationConfig,
    /// The mode it was trained in.
    pub trained_mode: Mode,
    /// Cell size of the maps it was trained on, m. Its window, goal vector
    /// and moves are counted in cells, so it observes and moves on a grid
    /// of this size in every world (cards from before the field: the
    /// generated maps' 0.25 m).
    #[serde(default = "generated_resolution")]
    pub resolution: f64,
    /// The decision cell it was trained on, m ([`crate::env::DecisionGrid`]):
    /// it observes and moves on cells of this size, and refuses a world
    /// that fixes another. `None` (cards from before the field): it decides
    /// on the `resolution` raster in every world.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decision_cell: Option<f64>,
    pub seed: u64,
    /// Environment steps and episodes trained.
    pub steps: usize,
    pub episodes: usize,
    /// The command that trained it.
    pub command: String,
    /// Training wall time, s, and the machine it ran on.
    pub wall_s: f64,
    pub machine: String,
    /// Whether the policy acts only over the moves its observation shows
    /// free ([`free_moves`]), as it
    /// was trained; models from before the mask existed act unmasked.
    #[serde(default)]
    pub action_mask: bool,
    /// When training validated its snapshots: the one these weights are.
    #[serde(default)]
    pub selected: Option<Selection>,
    /// The weights are the Polyak average of the online network with this
    /// τ ([`super::polyak`]); 0 (and cards from before the field): the
    /// online weights.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub polyak_tau: f64,
    /// Every validation of the run, in order: the curve `selected` was
    /// picked from (cards from before the field: empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub validations: Vec<ValidationPoint>,
    /// The loop escape's constant tuned for these weights (`gundamq
    /// tune-escape`): the default [`Policy::revisit_penalty`]. The escape
    /// subtracts it in Q units, and how far apart a network's Q-values lie
    /// depends on how it was trained; cards without it use
    /// [`REVISIT_PENALTY`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loop_escape: Option<EscapeTuning>,
}

/// How the loop escape's constant was tuned for a model: every candidate's
/// score on tuning maps that no test or validation uses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EscapeTuning {
    /// The chosen constant: the most successes, the smaller on a tie.
    pub penalty: f32,
    /// The tuning maps and mode, e.g. `grid: maze 2000..2020, …`.
    pub maps: String,
    /// The command that tuned it.
    pub command: String,
    pub scores: Vec<EscapeScore>,
}

/// One candidate constant's successes on the tuning maps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EscapeScore {
    pub penalty: f32,
    pub successes: usize,
    pub episodes: usize,
}

/// One validation's score (the maps are `selected`'s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidationPoint {
    pub step: usize,
    pub success_rate: f64,
    pub paper_sr: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn generated_resolution() -> f64 {
    crate::scenario::GENERATED_RESOLUTION
}

/// A validated training snapshot: where it was taken and how it scored on
/// the validation maps (held out from training and from the test seeds).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Selection {
    /// Training step of the snapshot.
    pub step: usize,
    pub success_rate: f64,
    pub paper_sr: f64,
    pub episodes: usize,
    /// The validation maps, e.g. `random 20 m 15 %, seeds 1000..1020`.
    pub maps: String,
}

impl Selection {
    /// Better: a higher success rate, then a higher paper-SR.
    pub fn beats(&self, other: &Selection) -> bool {
        (self.success_rate, self.paper_sr) > (other.success_rate, other.paper_sr)
    }
}

/// The `.json` beside a `.bpk` model file.
pub fn card_path(model: &Path) -> PathBuf {
    model.with_extension("json")
}

/// Writes `NAME.bpk` and `NAME.json` (each atomically).
pub fn save_model(net: &GundamQNet, card: &ModelCard, path: &Path) -> Result<()> {
    let bytes = net
        .clone()
        .into_record()
        .into_bytes()
        .map_err(|e| Error::model_file(path, format!("cannot encode the network: {e}")))?;
    write_file_atomic(path, &bytes)?;
    save_card(card, path)
}

/// Writes only the card `NAME.json` of the model `path` (atomically).
pub fn save_card(card: &ModelCard, path: &Path) -> Result<()> {
    let json = serde_json::to_string_pretty(card).expect("a card serializes");
    write_file_atomic(&card_path(path), json.as_bytes())
}

/// Whether a network reads the frames an observation config makes: the
/// same window, history and layer count; the reason when it does not.
pub fn check_shapes(obs: &ObservationConfig, net: &NetworkConfig) -> std::result::Result<(), String> {
    if obs.window != net.window || obs.history != net.history {
        return Err(format!(
            "the observation's window/history ({}/{}) differ from the network's ({}/{})",
            obs.window, obs.history, net.window, net.history
        ));
    }
    if obs.channels() != net.channels {
        return Err(format!(
            "the observation has {} layers (trail {}) but the network reads {}",
            obs.channels(),
            obs.trail,
            net.channels
        ));
    }
    Ok(())
}

/// The evaluation ε of every [`Policy`] constructor.
pub const EVAL_EPSILON: f64 = 0.05;

pub use super::escape::REVISIT_PENALTY;

/// A network with its card and how it decides in an episode: greedily
/// over the Q-values the loop escape has lowered, or with probability
/// [`epsilon`](Self::epsilon) uniformly among the allowed moves.
///
/// Every constructor gives the evaluation defaults: ε = [`EVAL_EPSILON`]
/// (DQN's evaluation protocol) and the loop escape at the card's tuned
/// constant ([`ModelCard::loop_escape`]), else [`REVISIT_PENALTY`]; set the
/// fields for others (0 and 0: the network alone, greedy).
#[derive(Clone, Debug)]
pub struct Policy {
    pub card: ModelCard,
    pub net: GundamQNet,
    /// The same network as plain arrays, for incremental decisions.
    fast: FastNet,
    /// Evaluation ε: the share of decisions that take a uniformly random
    /// allowed action instead of the greedy one (0 is purely greedy). The
    /// draws come from the episode's seed.
    pub epsilon: f64,
    /// Loop escape at decision time: subtracted from an action's Q-value
    /// per earlier entry into the cell it leads to this episode, and per
    /// weighted mean entry around that cell (0 = off: the network's choice
    /// alone). See [`revisit_penalties`](super::escape::revisit_penalties).
    pub revisit_penalty: f32,
    /// FNV-1a 64 of the card's and the weights' bytes, in hex: which
    /// model a run used (`in-memory` for a network not read from files).
    pub fingerprint: String,
    /// The model file, named in run-time errors (`in-memory` for a network
    /// not read from files).
    pub origin: PathBuf,
}

impl Policy {
    /// Loads `FILE.bpk` and its `FILE.json`; errors name the file and say what is wrong.
    pub fn load(path: &Path) -> Result<Policy> {
        let card_file = card_path(path);
        let text = std::fs::read_to_string(&card_file).map_err(|e| {
            Error::model_file(
                &card_file,
                format!(
                    "cannot read the model card that must sit beside {}: {e}",
                    path.display()
                ),
            )
        })?;
        let bytes = std::fs::read(path).map_err(|e| Error::model_file(path, format!("cannot read the model: {e}")))?;
        Policy::from_parts(&text, bytes, path)
    }

    /// Builds a policy from a card's JSON text and the weights' bytes;
    /// `origin` names them in errors.
    pub fn from_parts(card_json: &str, weights: Vec<u8>, origin: &Path) -> Result<Policy> {
        let card_file = card_path(origin);
        let card: ModelCard = serde_json::from_str(card_json)
            .map_err(|e| Error::model_file(&card_file, format!("not a gundamq model card: {e}")))?;
        if card.format != MODEL_FORMAT {
            return Err(Error::model_file(
                &card_file,
                format!("format `{}` is not {MODEL_FORMAT}", card.format),
            ));
        }
        check_shapes(&card.observation, &card.network).map_err(|r| Error::model_file(&card_file, r))?;
        let net = card
            .network
            .init(&super::compute_device())
            .map_err(|e| Error::model_file(&card_file, format!("network: {e}")))?;
        let fingerprint = crate::io::fnv1a(&[card_json.as_bytes(), &weights]);
        let record = ModuleRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(weights))
            .map_err(|e| Error::model_file(origin, format!("not a burnpack model file: {e}")))?;
        let net = net.try_load_record(record).map_err(|e| {
            Error::model_file(
                origin,
                format!("weights do not fit the network its card describes: {e}"),
            )
        })?;
        let policy = Policy {
            fingerprint,
            origin: origin.to_path_buf(),
            ..Policy::from_net(card, net)
        };
        // Every weight takes part in a forward pass, and NaN or ∞ times
        // anything (0 included) is not finite: a probe finds them all.
        if policy.q_values(&policy.observation()).iter().any(|q| !q.is_finite()) {
            return Err(Error::model_file(
                origin,
                "the weights hold non-finite numbers (a diverged training run?); retrain or pick another snapshot",
            ));
        }
        Ok(policy)
    }

    /// A policy over a network in memory (validation during training).
    pub fn from_net(card: ModelCard, net: GundamQNet) -> Policy {
        Policy {
            fast: FastNet::of(&net, &card.network),
            revisit_penalty: card.loop_escape.as_ref().map_or(REVISIT_PENALTY, |t| t.penalty),
            card,
            net,
            epsilon: EVAL_EPSILON,
            fingerprint: "in-memory".into(),
            origin: PathBuf::from("in-memory"),
        }
    }

    /// The shipped `models/gundamq-default` (compiled into the binary).
    pub fn shipped() -> Result<Policy> {
        Policy::from_parts(
            include_str!("../../models/gundamq-default.json"),
            include_bytes!("../../models/gundamq-default.bpk").to_vec(),
            Path::new("models/gundamq-default.bpk"),
        )
    }

    /// A fresh observation buffer of the model's sizes.
    pub fn observation(&self) -> Observation {
        Observation::new(self.card.observation)
    }

    /// Q-values of one observation (burn's forward over the whole window).
    pub fn q_values(&self, obs: &Observation) -> Vec<f32> {
        self.net.q_values(obs)
    }

    /// `q` restricted to the free moves of `obs` when the model was
    /// trained with the action mask.
    fn allowed(&self, q: Vec<f32>, obs: &Observation) -> Vec<f32> {
        if self.card.action_mask {
            masked(&q, &free_moves(obs))
        } else {
            q
        }
    }

    /// The greedy action of the network alone (over the free moves when the
    /// model is masked): no ε, no loop escape.
    pub fn greedy_action(&self, obs: &Observation) -> Result<usize> {
        Ok(argmax(&self.greedy_q_values(obs)?))
    }

    /// The Q-values [`greedy_action`](Self::greedy_action) takes the
    /// argmax of: checked finite, and −∞ on the moves the mask rules out
    /// when the model was trained with it.
    pub fn greedy_q_values(&self, obs: &Observation) -> Result<Vec<f32>> {
        let q = self.finite(self.q_values(obs))?;
        Ok(self.allowed(q, obs))
    }

    /// `q`, or an error naming the model when a Q-value is NaN or ∞: the
    /// load-time probe passed, so some input drives the network out of
    /// range, and acting on it would score silently wrong.
    fn finite(&self, q: Vec<f32>) -> Result<Vec<f32>> {
        match q.iter().position(|v| !v.is_finite()) {
            None => Ok(q),
            Some(a) => Err(Error::model_file(
                &self.origin,
                format!(
                    "the network's Q-value for action {a} is {} on this observation; the model is unusable here \
                     (retrain it, or pick another snapshot)",
                    q[a]
                ),
            )),
        }
    }

    /// Q-values like [`q_values`](Self::q_values), computed by the
    /// plain-array copy of the network ([`FastNet`]) with `memory`
    /// carrying each frame's embedding projections from the previous call:
    /// each call after the first of an episode encodes only the newest
    /// frame (the observation must be the previous one shifted by one
    /// step). Exact: the encoder sees frames one by one; the LSTMs and the
    /// fusion still run over the whole window, because the network was
    /// trained on windows that start from a zero LSTM state.
    pub fn q_values_incremental(&self, memory: &mut Memory, obs: &Observation) -> Vec<f32> {
        self.fast.q_values(&mut memory.frames, obs)
    }

    /// The memory of one episode of `env`: ε's draws from `seed`, and the
    /// loop escape at this policy's [`revisit_penalty`](Self::revisit_penalty)
    /// over `env`'s grid.
    pub fn episode_memory(&self, env: &impl Env, seed: u64) -> Memory {
        Memory {
            escape: Some(LoopEscape::for_env(env, self.revisit_penalty)),
            ..Memory::new(seed)
        }
    }

    /// The episode's action in `obs`, decided in cell `here`, through
    /// [`q_values_incremental`](Self::q_values_incremental): over the
    /// allowed moves, lowered by the memory's loop escape, then with
    /// probability [`epsilon`](Self::epsilon) uniformly random, else greedy.
    /// An error names the model when a Q-value is not finite.
    pub fn act_epsilon_greedy(&self, memory: &mut Memory, obs: &Observation, here: Cell) -> Result<usize> {
        self.act_valued(memory, obs, here).map(|(a, _)| a)
    }

    /// [`act_epsilon_greedy`](Self::act_epsilon_greedy)'s action and the
    /// network's Q-values it was chosen from (before mask and escape).
    pub fn act_valued(&self, memory: &mut Memory, obs: &Observation, here: Cell) -> Result<(usize, Vec<f32>)> {
        let values = self.finite(self.q_values_incremental(memory, obs))?;
        let action = self.choose(memory, values.clone(), obs, here);
        Ok((action, values))
    }

    fn choose(&self, memory: &mut Memory, q: Vec<f32>, obs: &Observation, here: Cell) -> usize {
        let mut q = self.allowed(q, obs);
        if let Some(escape) = &mut memory.escape {
            escape.lower(&mut q, here);
        }
        if self.epsilon > 0.0 && memory.rng.random_bool(self.epsilon.min(1.0)) {
            let choices: Vec<usize> = (0..q.len()).filter(|&a| q[a] > f32::NEG_INFINITY).collect();
            // With every move masked there is nothing to draw from: the
            // greedy pick below stands still in the same way.
            if !choices.is_empty() {
                return choices[memory.rng.random_range(0..choices.len())];
            }
        }
        argmax(&q)
    }
}

/// What a policy carries between decisions of one episode: the per-frame
/// encodings, the seeded draws of its evaluation ε and the loop escape's
/// trail.
#[derive(Clone, Debug)]
pub struct Memory {
    frames: FastMemory,
    rng: ChaCha8Rng,
    escape: Option<LoopEscape>,
}

impl Default for Memory {
    fn default() -> Self {
        Memory::new(0)
    }
}

impl Memory {
    /// An empty memory whose random draws come from `seed`, without a
    /// loop escape.
    pub fn new(seed: u64) -> Self {
        Memory {
            frames: FastMemory::default(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x6A5D_E7E5),
            escape: None,
        }
    }

    /// This memory deciding with `escape`.
    pub fn with_escape(self, escape: LoopEscape) -> Self {
        Memory {
            escape: Some(escape),
            ..self
        }
    }

    /// Forgets the episode's encodings (call before its first decision).
    pub fn clear(&mut self) {
        self.frames = FastMemory::default();
    }
}
