//! The GundamQ learner, top to bottom (the paper's "Method", in the shape
//! of CleanRL's single-file DQN): Double-DQN targets from a target network,
//! Huber loss weighted by prioritized-replay importance weights, Adam, the
//! paper's adaptive exploration. The training run that feeds it episodes
//! (curriculum, log, checkpoints, validation) is
//! `experiment::training`.
//!
//! ```text
//! act:     ε_t decides whether to explore, Boltzmann(T) how; else argmax Q
//! observe: store the frame once (FrameRing) and the transition (PER, max priority)
//! learn:   every `train_every` steps: sample B sequences of T+1 frames (s_t, s_{t+1})
//!            and the T frames of s_{t+n} (n = 1: the pair's newer window, so its
//!            online and target encodings are shared with the s_t ones)
//!          y = R^(n) + γ^n (1 − terminated) Q_target(s_{t+n}, argmax_a Q(s_{t+n}, a))
//!          with `advantage_alpha` α > 0: y −= α (max_b Q_target(s_t, b) − Q_target(s_t, a_t))
//!          loss = mean_i w_i · Huber(Q(s_i, a_i) − y_i) → Adam
//!          p_i ← |δ_i| + α · cos(h_t, h_{t+1})
//!          every `target_every` learning steps: target ← online
//!          with `polyak_tau` > 0: θ̄ ← (1 − τ) θ̄ + τ θ, the weights validated and saved
//! ```
//!
//! Every hyperparameter is a field of [`DqnConfig`], with the paper's
//! value as default where the paper gives one.

pub use super::dqn_config::DqnConfig;
use super::escape::LoopEscape;
use super::explore::{argmax, masked, select_action};
use super::frames::FrameRing;
use super::n_step::NStep;
pub use super::n_step::{EpisodeStatus, StoredStep};
use super::network::{sequence_tensors, GundamQNet};
use super::polyak::polyak_update;
use super::replay::{cosine_similarity, PrioritizedReplay};
use super::replay_file::{Reader, Writer};
use crate::env::observation::{free_moves, free_moves_in};
use crate::env::{Observation, ACTIONS, VECTOR};
use crate::grid::Cell;
use crate::Result;
use burn::grad_clipping::GradientClippingConfig;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use rand_chacha::ChaCha8Rng;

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

    /// Fills row `k` with the windows of `s`: the `T+1` frames ending one
    /// after its state's, and the `T` frames ending `horizon` after it.
    fn fill(&mut self, k: usize, s: &StoredStep, ring: &FrameRing) {
        let (fl, t) = (self.frame_len, self.t);
        let (f, v) = &mut self.pair;
        ring.window_into(
            s.frame + 1,
            t + 1,
            &mut f[k * (t + 1) * fl..(k + 1) * (t + 1) * fl],
            &mut v[k * (t + 1) * VECTOR..(k + 1) * (t + 1) * VECTOR],
        );
        let (f, v) = &mut self.boot;
        ring.window_into(
            s.frame + s.horizon as u64,
            t,
            &mut f[k * t * fl..(k + 1) * t * fl],
            &mut v[k * t * VECTOR..(k + 1) * t * VECTOR],
        );
    }

    /// The newest frame of row `k`'s bootstrap window.
    fn boot_newest(&self, k: usize) -> &[f32] {
        let (fl, t) = (self.frame_len, self.t);
        &self.boot.0[(k * t + t - 1) * fl..(k * t + t) * fl]
    }

    /// The newest frame of row `k`'s state `s_t` (the pair window's
    /// second newest).
    fn state_newest(&self, k: usize) -> &[f32] {
        let (fl, t) = (self.frame_len, self.t);
        let row = k * (t + 1);
        &self.pair.0[(row + t - 1) * fl..(row + t) * fl]
    }
}

/// `Huber_δ(x)` element-wise: `x²/2` for `|x| ≤ δ`, else `δ(|x| − δ/2)`.
fn huber(x: Tensor<2>, delta: f64) -> Tensor<2> {
    let abs = x.abs();
    let quad = abs.clone().clamp_max(delta);
    quad.clone().powf_scalar(2.0).mul_scalar(0.5) + (abs - quad).mul_scalar(delta)
}

fn host(t: Tensor<2>) -> Vec<f32> {
    t.into_data().try_to_vec().expect("f32 tensor")
}

fn tensor(values: Vec<f32>, shape: [usize; 2], device: &Device) -> Tensor<2> {
    Tensor::<1>::from_data(TensorData::new(values, [shape[0] * shape[1]]), device).reshape(shape)
}

/// The online and target networks, the optimizer, the replay and the
/// frames it refers to: everything that learns.
pub struct Learner {
    pub cfg: DqnConfig,
    /// The online network with gradients (`None` only inside [`Self::learn`]).
    online: Option<GundamQNet>,
    pub target: GundamQNet,
    /// The online network without autodiff, for acting.
    acting: GundamQNet,
    /// The Polyak average of the online weights, when `polyak_tau` > 0.
    pub averaged: Option<GundamQNet>,
    pub optimizer: ModuleOptimizer,
    pub replay: PrioritizedReplay<StoredStep>,
    frames: FrameRing,
    nstep: NStep,
    complete: Vec<StoredStep>,
    buffers: LearnBuffers,
    /// The newest frame of the running episode.
    frame: u64,
    /// Learning steps taken.
    pub learn_steps: usize,
}

impl Learner {
    /// A fresh learner on `device` (seed the device first for reproducible
    /// weights); the online network trains on its autodiff twin.
    pub fn new(cfg: DqnConfig, device: &Device) -> Result<Learner> {
        cfg.validate()?;
        let online = cfg.network().init(&device.clone().autodiff())?;
        let adam = AdamConfig::new()
            .with_epsilon(1e-8)
            .with_grad_clipping(Some(GradientClippingConfig::Norm(cfg.max_grad_norm as f32)));
        let t = cfg.observation.history;
        let frame_len = Observation::new(cfg.observation).frame_len();
        // Each transition adds one frame and each episode one more, so twice
        // the replay capacity (plus a window) keeps every referenced frame.
        let frames = FrameRing::new(2 * cfg.replay.capacity + t + 2, frame_len);
        Ok(Learner {
            target: online.valid(),
            acting: online.valid(),
            averaged: (cfg.polyak_tau > 0.0).then(|| online.valid()),
            online: Some(online),
            optimizer: adam.init(),
            replay: PrioritizedReplay::new(cfg.replay),
            frames,
            nstep: NStep::new(cfg.n_step, cfg.gamma),
            complete: Vec::new(),
            buffers: LearnBuffers::new(cfg.batch_size, t, frame_len),
            frame: 0,
            learn_steps: 0,
            cfg,
        })
    }

    /// The online network (with gradients).
    pub fn online(&self) -> &GundamQNet {
        self.online.as_ref().expect("present outside learn")
    }

    /// Replaces the networks and the optimizer state (a checkpoint); the
    /// average restarts from `online` when the checkpoint has none.
    pub fn restore(
        &mut self,
        online: GundamQNet,
        target: GundamQNet,
        averaged: Option<GundamQNet>,
        optimizer: ModuleOptimizer,
        learn_steps: usize,
    ) {
        self.acting = online.valid();
        if self.averaged.is_some() {
            self.averaged = Some(averaged.unwrap_or_else(|| online.valid()));
        }
        self.online = Some(online);
        self.target = target;
        self.optimizer = optimizer;
        self.learn_steps = learn_steps;
    }

    /// Writes the replay memory (frames, transitions, priorities) to
    /// `path`, for a checkpoint taken at an episode's end.
    pub fn save_replay(&self, path: &std::path::Path) -> Result<()> {
        let mut w = Writer::new();
        self.frames.write(&mut w);
        self.replay.write(&mut w, |w, s| {
            w.u64(s.frame);
            w.raw(&[s.action, s.horizon, s.terminated as u8]);
            w.raw(&s.reward.to_le_bytes());
        });
        w.u64(self.frame);
        w.save(path)
    }

    /// Reads the replay memory [`Self::save_replay`] wrote into this
    /// learner, whose replay capacity and observation must be the same.
    pub fn load_replay(&mut self, path: &std::path::Path) -> Result<()> {
        let bytes = std::fs::read(path).map_err(|e| crate::Error::io(path, e))?;
        let mut r = Reader::new(&bytes, path)?;
        self.frames.read(&mut r)?;
        let frames = self.frames.pushed();
        self.replay.read(&mut r, |r| {
            let frame = r.u64()?;
            let mut b = [0u8; 7];
            r.raw_into(&mut b)?;
            if frame >= frames || b[1] == 0 || b[2] > 1 {
                return Err(r.error(format!("a transition refers to frame {frame} of {frames}")));
            }
            Ok(StoredStep {
                frame,
                action: b[0],
                horizon: b[1],
                terminated: b[2] == 1,
                reward: f32::from_le_bytes([b[3], b[4], b[5], b[6]]),
            })
        })?;
        self.frame = r.u64()?;
        r.finish()
    }

    /// The weights a snapshot keeps, without autodiff: the Polyak average
    /// when there is one, else the online network as it is now.
    pub fn snapshot(&self) -> GundamQNet {
        self.averaged.as_ref().unwrap_or(&self.acting).clone()
    }

    /// Starts an episode at its first observation.
    pub fn begin_episode(&mut self, obs: &Observation) {
        self.frame = self.frames.push(obs.latest(), obs.latest_vector(), true);
    }

    /// The behaviour policy's action in `obs`: Q-values over the free moves
    /// (with the action mask), lowered by the loop escape when one is given
    /// (its decision cell `here`), then ε-greedy with this config's
    /// exploration at `episode`.
    pub fn act(
        &self,
        obs: &Observation,
        escape: Option<(&mut LoopEscape, Cell)>,
        (epsilon, episode): (f64, usize),
        rng: &mut ChaCha8Rng,
    ) -> usize {
        let mut q = self.acting.q_values(obs);
        if self.cfg.action_mask {
            q = masked(&q, &free_moves(obs));
        }
        if let Some((escape, here)) = escape {
            escape.lower(&mut q, here);
        }
        select_action(&q, epsilon, &self.cfg.exploration, episode, rng)
    }

    /// Stores the step `action` → `next` with its (unscaled) `reward`;
    /// `status` says whether the episode goes on, stops or ends.
    pub fn observe(&mut self, action: usize, reward: f64, next: &Observation, status: EpisodeStatus) {
        let next_frame = self.frames.push(next.latest(), next.latest_vector(), false);
        let reward = (reward * self.cfg.reward_scale) as f32;
        self.nstep
            .push((self.frame, action as u8, reward), status, &mut self.complete);
        for s in self.complete.drain(..) {
            self.replay.push(s);
        }
        self.frame = next_frame;
    }

    /// One learning step when one is due at environment step `step`;
    /// returns its mean loss.
    pub fn learn(&mut self, step: usize, rng: &mut ChaCha8Rng) -> Option<f64> {
        let c = &self.cfg;
        if step < c.learning_starts || !step.is_multiple_of(c.train_every) || self.replay.len() < c.batch_size {
            return None;
        }
        let rate = c.lr_anneal.map_or(c.learning_rate, |a| a.rate(c.learning_rate, step));
        let net = self.online.take().expect("present outside learn");
        let (net, loss) = self.update(net, rate, rng);
        self.acting = net.valid();
        self.online = Some(net);
        if let Some(avg) = self.averaged.take() {
            self.averaged = Some(polyak_update(avg, &self.acting, self.cfg.polyak_tau));
        }
        self.learn_steps += 1;
        if self.learn_steps.is_multiple_of(self.cfg.target_every) {
            self.target = self.acting.clone();
        }
        Some(loss)
    }

    /// One Double-DQN update on a prioritized batch; returns the new
    /// network and the batch's mean loss.
    fn update(&mut self, net: GundamQNet, rate: f64, rng: &mut ChaCha8Rng) -> (GundamQNet, f64) {
        let (b, t, w) = (self.cfg.batch_size, self.buffers.t, self.cfg.observation.window);
        let sample = self.replay.sample(b, self.learn_steps, rng);
        let mut mask = vec![0.0f32; b * ACTIONS];
        let mut rewards = vec![0.0f32; b];
        let mut discount = vec![0.0f32; b];
        let mut actions = vec![0usize; b];
        for (k, &i) in sample.indices.iter().enumerate() {
            let s = *self.replay.get(i);
            self.buffers.fill(k, &s, &self.frames);
            actions[k] = s.action as usize;
            mask[k * ACTIONS + s.action as usize] = 1.0;
            rewards[k] = s.reward;
            discount[k] = if s.terminated {
                0.0
            } else {
                self.cfg.gamma.powi(s.horizon as i32) as f32
            };
        }
        let train_device = net.devices()[0].clone();
        let (pf, pv) = self.buffers.pair.clone();
        let (frames, vector) = sequence_tensors(pf, pv, [b, t + 1, w], &train_device);

        // Online network: Q(s_t, ·) with gradients; h_{t+1} for the
        // priority. Double DQN: the online network picks a' in the
        // bootstrap state, the target network values it (without
        // autodiff). The target network's pass needs nothing of the online
        // one, so it runs beside it (the backend computes each pass on one
        // thread; the values do not depend on which thread).
        let ((h, h_next), (values, gaps)) = rayon::join(
            || net.features_pair(frames, vector),
            || self.target_values(&actions, true),
        );
        let q = net.head.forward(h.clone());
        let (hs, hn) = (host(h.clone().detach()), host(h_next.detach()));
        let hd = hs.len() / b;
        let online = self.online_values(&net.valid(), Some(&hn), b);
        let y: Vec<f32> = (0..b)
            .map(|k| {
                let q = &online[k * ACTIONS..(k + 1) * ACTIONS];
                let a = if self.cfg.action_mask {
                    // The bootstrap window's newest frame decides what is free.
                    argmax(&masked(q, &free_moves_in(self.buffers.boot_newest(k), w)))
                } else {
                    argmax(q)
                };
                let correction = gaps.as_ref().map_or(0.0, |g| self.cfg.advantage_alpha as f32 * g[k]);
                rewards[k] + discount[k] * values[k * ACTIONS + a] - correction
            })
            .collect();
        let y = tensor(y, [b, 1], &train_device);
        let mask = tensor(mask, [b, ACTIONS], &train_device);
        let weights = tensor(
            sample.weights.iter().map(|&x| x as f32).collect(),
            [b, 1],
            &train_device,
        );
        let td = (q * mask).sum_dim(1) - y;
        let loss = (huber(td.clone(), self.cfg.huber_delta) * weights).mean();
        let loss_value = loss.clone().into_data().try_to_vec::<f32>().expect("f32")[0] as f64;
        let grads = GradientsParams::from_grads(loss.backward(), &net);
        let net = self.optimizer.step(rate, net, grads);

        // New priorities: |δ| + α · cos(h_t, h_{t+1}).
        let td: Vec<f32> = td.detach().into_data().try_to_vec().expect("f32");
        for (k, &i) in sample.indices.iter().enumerate() {
            let sim = cosine_similarity(&hs[k * hd..(k + 1) * hd], &hn[k * hd..(k + 1) * hd]);
            self.replay.update(i, td[k] as f64, sim);
        }
        (net, loss_value)
    }

    /// The target network's part of the filled batch's targets:
    /// Q̄(s_{t+n}, ·) and, with advantage learning, its gaps in s_t.
    ///
    /// With one-step returns the bootstrap window s_{t+1} and the state
    /// window s_t are the two windows of the pair, so with advantage
    /// learning the target network encodes the pair's `T+1` frames once for
    /// both; otherwise each window gets its own pass. The two ways give the
    /// same values (a test holds them equal).
    fn target_values(&self, actions: &[usize], shared: bool) -> (Vec<f32>, Option<Vec<f32>>) {
        let (b, t, w) = (actions.len(), self.buffers.t, self.cfg.observation.window);
        let inner = self.target.devices()[0].clone();
        let pair = || {
            let (pf, pv) = self.buffers.pair.clone();
            sequence_tensors(pf, pv, [b, t + 1, w], &inner)
        };
        let advantage = self.cfg.advantage_alpha != 0.0;
        if shared && self.cfg.n_step == 1 && advantage {
            let (pf, pv) = pair();
            let (th, th_next) = self.target.features_pair(pf, pv);
            let values = host(self.target.head.forward(th_next));
            let gaps = self.action_gaps(actions, &host(self.target.head.forward(th)));
            return (values, Some(gaps));
        }
        let (bf, bv) = self.buffers.boot.clone();
        let (bf, bv) = sequence_tensors(bf, bv, [b, t, w], &inner);
        let values = host(self.target.forward(bf, bv));
        let gaps = advantage.then(|| {
            let (pf, pv) = pair();
            let q = self.target.forward(pf.narrow(1, 0, t), pv.narrow(1, 0, t));
            self.action_gaps(actions, &host(q))
        });
        (values, gaps)
    }

    /// The online network `acting`'s Q(s_{t+n}, ·) of the filled batch,
    /// for the Double-DQN pick. With one-step returns s_{t+1} is the pair
    /// window's newest, whose features `h_next` (`[B, H]`, flat) the
    /// learning step's own pass has computed: the values are the head on
    /// them. Otherwise (or without `h_next`) a pass over the bootstrap
    /// windows.
    fn online_values(&self, acting: &GundamQNet, h_next: Option<&[f32]>, b: usize) -> Vec<f32> {
        let (t, w) = (self.buffers.t, self.cfg.observation.window);
        let inner = self.target.devices()[0].clone();
        match h_next {
            Some(hn) if self.cfg.n_step == 1 => {
                host(acting.head.forward(tensor(hn.to_vec(), [b, hn.len() / b], &inner)))
            }
            _ => {
                let (bf, bv) = self.buffers.boot.clone();
                let (bf, bv) = sequence_tensors(bf, bv, [b, t, w], &inner);
                host(acting.forward(bf, bv))
            }
        }
    }

    /// Advantage learning's gaps `V̄(s_t) − Q̄(s_t, a_t)` of the filled
    /// batch from the target network's values `q` of `s_t` (`[B, A]`,
    /// flat), the maximum over the moves free in `s_t` under the action
    /// mask.
    fn action_gaps(&self, actions: &[usize], q: &[f32]) -> Vec<f32> {
        let w = self.cfg.observation.window;
        let gaps = actions.iter().enumerate().map(|(k, &a)| {
            let mut qk = q[k * ACTIONS..(k + 1) * ACTIONS].to_vec();
            if self.cfg.action_mask {
                qk = masked(&qk, &free_moves_in(self.buffers.state_newest(k), w));
            }
            qk[argmax(&qk)] - q[k * ACTIONS + a]
        });
        gaps.collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small learner (α = 0.9) that has stored `steps` steps of a fixed
    /// walk of free moves in a 6 m room, with every observation seen.
    fn learner_after_a_walk(steps: usize, device: &Device) -> (Learner, Vec<Observation>) {
        use crate::env::{Env, GridEnv, RewardConfig};
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = format!(
            "name = \"room\"\n[world]\nsize = [6.0, 6.0]\nresolution = 0.5\n[timing]\ntime_limit = 60.0\n\
             [robot]\nurdf = {:?}\nstart = [0.75, 0.75, 0.0]\n[goal]\nposition = [5.25, 5.25]\ntolerance = 0.3\n\
             [[obstacles]]\nkind = \"box\"\ncenter = [2.0, 1.0]\nsize = [1.0, 1.0]\n",
            root.join("robots/kobuki.urdf").display().to_string()
        );
        let scenario = crate::scenario::Scenario::from_toml(&text, std::path::Path::new("room.toml")).unwrap();
        let robot = crate::robot::DiffDrive::from_urdf(&scenario.robot.urdf).unwrap();
        let mut cfg = DqnConfig::small_for_tests(1_000);
        cfg.advantage_alpha = 0.9;
        cfg.batch_size = steps;
        cfg.replay.capacity = 64;
        let mut learner = Learner::new(cfg.clone(), device).unwrap();
        let mut env = GridEnv::new(&scenario, &robot, cfg.observation, RewardConfig::default()).unwrap();
        let (obs, _) = env.reset(0);
        learner.begin_episode(obs);
        let mut seen = vec![obs.clone()];
        // A fixed walk of free moves, so no step ends the episode.
        for k in 0..steps {
            let free = free_moves(seen.last().unwrap());
            let a = (0..ACTIONS).cycle().skip(k * 3).find(|&a| free[a]).unwrap();
            let (obs, info) = env.step(a);
            assert!(!info.terminated, "the walk stays in the room");
            learner.observe(a, 0.0, obs, EpisodeStatus::Running);
            seen.push(obs.clone());
        }
        (learner, seen)
    }

    /// Advantage learning's gap must be read in the transition's own state
    /// `s_t` (not `s_{t+1}`, the pair window's newest frame), over the
    /// moves free there: checked against the target network's Q-values of
    /// the observations the environment gave, one at a time.
    #[test]
    fn action_gaps_are_the_target_networks_gaps_in_the_state_acted_in() {
        let steps = 12;
        let device = Device::flex();
        let (mut learner, seen) = learner_after_a_walk(steps, &device);
        assert_eq!(learner.replay.len(), steps);
        let mut actions = Vec::new();
        for k in 0..steps {
            let s = *learner.replay.get(k);
            learner.buffers.fill(k, &s, &learner.frames);
            actions.push(s.action as usize);
        }
        // Each window its own pass, and the shared passes of one-step
        // returns (the pair encoded once, the online h_{t+1} reused): the
        // same values to the bit, so a run trains the same weights either
        // way (every frame is encoded on its own, and each window's
        // recurrence reads the same embeddings).
        let (values, separate_gaps) = learner.target_values(&actions, false);
        let (shared_values, gaps) = learner.target_values(&actions, true);
        let separate_online = learner.online_values(&learner.acting, None, steps);
        let (pf, pv) = learner.buffers.pair.clone();
        let (pf, pv) = sequence_tensors(pf, pv, [steps, 5, 8], &device);
        let (_, h_next) = learner.acting.features_pair(pf, pv);
        let online = learner.online_values(&learner.acting, Some(&host(h_next)), steps);
        let gaps = gaps.unwrap();
        for (name, a, b) in [
            ("online", &separate_online, &online),
            ("target", &values, &shared_values),
            ("gaps", separate_gaps.as_ref().unwrap(), &gaps),
        ] {
            assert_eq!(a, b, "{name}");
        }
        for (k, &gap) in gaps.iter().enumerate() {
            let s = *learner.replay.get(k);
            let state = &seen[s.frame as usize];
            let q = learner.target.q_values(state);
            let free = masked(&q, &free_moves(state));
            let best = free.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let want = best - q[s.action as usize];
            assert!(want >= 0.0, "the move taken was free");
            assert!((gap - want).abs() < 1e-4, "step {k}: {gap} against {want}");
        }
        assert!(
            gaps.iter().any(|&g| g > 1e-3),
            "some moves taken were not the best: {gaps:?}"
        );
        learner.cfg.advantage_alpha = 0.0;
        assert!(
            learner.target_values(&actions, true).1.is_none(),
            "off: the paper's target"
        );
    }

    #[test]
    fn huber_is_quadratic_inside_delta_and_linear_outside() {
        let d = Device::flex();
        let x = tensor(vec![0.0f32, 0.5, -0.5, 2.0, -3.0], [5, 1], &d);
        let y: Vec<f32> = host(huber(x, 1.0));
        let expect = [0.0, 0.125, 0.125, 1.5, 2.5];
        for (a, b) in y.iter().zip(expect) {
            assert!((a - b).abs() < 1e-6, "{y:?}");
        }
    }
}
