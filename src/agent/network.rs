//! The GundamQ network (paper, "Method"), block by block, in burn 0.22.
//!
//! ```text
//! frames [B,T,C,W,W] ─► SpatialAttention ─► Encoder (+ vector) ─► e [B,T,E]
//!   e ─► short LSTM ──────────────┐
//!   e ─► DS ─► long LSTM ─────────┴► MHA fusion ─► h [B,H]
//!   h ─► WeightedDuelingHead ─► Q [B,A]
//! ```
//!
//! Layer sizes (the defaults of [`NetworkConfig`]) are chosen for the
//! 2-core budget: two stride-2 3×3 convolutions (16, 32 channels) shrink a
//! 16×16 window to 4×4 before one projection to a 64-wide embedding; both
//! LSTMs and the fusion are 64 wide with 4 heads. That is ~0.15 M
//! parameters, small enough for sub-millisecond decisions on one core.
//!
//! Ablations ([`Variant`]): A1 drops the spatial attention, A2 replaces the
//! multi-scale pair and its fusion by one plain LSTM, A3 changes only the
//! exploration (the network is the full one). Baselines from the same
//! code: DQN (plain LSTM, linear Q head) and D3QN (plain LSTM, mean-centred
//! dueling head; trained with prioritized replay).

use crate::env::ObservationConfig;
use burn::nn::attention::{MhaInput, MultiHeadAttention, MultiHeadAttentionConfig};
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Linear, LinearConfig, Lstm, LstmConfig, PaddingConfig2d};
use burn::prelude::*;
use burn::tensor::activation;

/// Which network and exploration to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Variant {
    Full,
    /// w/o spatial attention.
    A1,
    /// w/o multi-scale LSTM (one plain LSTM, no fusion).
    A2,
    /// w/o adaptive exploration (same network as `Full`).
    A3,
    Dqn,
    D3qn,
}

impl Variant {
    pub const ALL: [Variant; 6] = [
        Variant::Full,
        Variant::A1,
        Variant::A2,
        Variant::A3,
        Variant::Dqn,
        Variant::D3qn,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Variant::Full => "full",
            Variant::A1 => "a1",
            Variant::A2 => "a2",
            Variant::A3 => "a3",
            Variant::Dqn => "dqn",
            Variant::D3qn => "d3qn",
        }
    }

    fn spatial_attention(self) -> bool {
        matches!(self, Variant::Full | Variant::A2 | Variant::A3)
    }

    fn multi_scale(self) -> bool {
        matches!(self, Variant::Full | Variant::A1 | Variant::A3)
    }

    fn head(self) -> HeadKind {
        match self {
            Variant::Dqn => HeadKind::Plain,
            Variant::D3qn => HeadKind::Dueling,
            _ => HeadKind::Weighted,
        }
    }
}

impl std::str::FromStr for Variant {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        Variant::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| {
            crate::Error::invalid(
                "variant",
                format!("unknown variant `{s}`; expected full, a1, a2, a3, dqn or d3qn"),
            )
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum HeadKind {
    Weighted,
    Dueling,
    Plain,
}

/// The layer sizes a training run chooses; the input sizes come from the
/// observation ([`NetworkConfig::new`]). Defaults: the module doc's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Architecture {
    pub conv1: usize,
    pub conv2: usize,
    pub embed: usize,
    pub hidden: usize,
    pub heads: usize,
    /// DS: the long branch sees every `downsample`-th frame.
    pub downsample: usize,
}

impl Default for Architecture {
    fn default() -> Self {
        let n = NetworkConfig::default();
        Architecture {
            conv1: n.conv1,
            conv2: n.conv2,
            embed: n.embed,
            hidden: n.hidden,
            heads: n.heads,
            downsample: n.downsample,
        }
    }
}

/// Every size of a built network, as a model card records it (a network
/// reads exactly the frames of an observation config with the same
/// window, history and layer count).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkConfig {
    pub channels: usize,
    pub window: usize,
    pub history: usize,
    /// How many numbers of the per-frame vector the network reads: 6
    /// (velocity and goal vector, [`crate::env::VECTOR`]); models made
    /// before the goal vector existed read the velocity's 3.
    #[serde(alias = "velocity")]
    pub vector: usize,
    pub conv1: usize,
    pub conv2: usize,
    pub embed: usize,
    pub hidden: usize,
    pub heads: usize,
    /// DS: the long branch sees every `downsample`-th frame.
    pub downsample: usize,
    pub actions: usize,
    pub variant: Variant,
}

impl Default for NetworkConfig {
    fn default() -> Self {
        NetworkConfig {
            channels: crate::env::CHANNELS,
            window: 16,
            history: 10,
            vector: crate::env::VECTOR,
            conv1: 16,
            conv2: 32,
            embed: 64,
            hidden: 64,
            heads: 4,
            downsample: 2,
            actions: crate::env::ACTIONS,
            variant: Variant::Full,
        }
    }
}

impl NetworkConfig {
    /// The `variant` network of `architecture` over the frames and
    /// vectors of `observation`.
    pub fn new(variant: Variant, architecture: Architecture, observation: &ObservationConfig) -> Self {
        let a = architecture;
        NetworkConfig {
            channels: observation.channels(),
            window: observation.window,
            history: observation.history,
            vector: crate::env::VECTOR,
            conv1: a.conv1,
            conv2: a.conv2,
            embed: a.embed,
            hidden: a.hidden,
            heads: a.heads,
            downsample: a.downsample,
            actions: crate::env::ACTIONS,
            variant,
        }
    }
}

/// Spatial attention: `A = σ(W_c * F)`, `F_att = A ⊗ F` (1×1 convolution).
#[derive(Module, Debug)]
pub struct SpatialAttention {
    pub conv: Conv2d,
}

impl SpatialAttention {
    pub fn forward(&self, f: Tensor<4>) -> Tensor<4> {
        let a = activation::sigmoid(self.conv.forward(f.clone()));
        f * a
    }
}

/// Convolutional encoder: two stride-2 3×3 convolutions, then a projection
/// of the features and the frame's vector (velocity, goal) to the embedding.
#[derive(Module, Debug)]
pub struct Encoder {
    pub conv1: Conv2d,
    pub conv2: Conv2d,
    pub project: Linear,
}

impl Encoder {
    /// `frames [N,C,W,W]`, `vector [N,V]` → `[N,E]`.
    pub fn forward(&self, frames: Tensor<4>, vector: Tensor<2>) -> Tensor<2> {
        let x = activation::relu(self.conv1.forward(frames));
        let x = activation::relu(self.conv2.forward(x));
        let x: Tensor<2> = x.flatten(1, 3);
        activation::relu(self.project.forward(Tensor::cat(vec![x, vector], 1)))
    }
}

/// `h^short = LSTM_short(x_t)`, `h^long = LSTM_long(DS(x_t))`, fused by
/// multi-head attention over both branches' outputs, read at the newest
/// short-term step (with a residual connection).
#[derive(Module, Debug)]
pub struct MultiScaleTemporal {
    pub short: Lstm,
    pub long: Lstm,
    pub fusion: MultiHeadAttention,
}

impl MultiScaleTemporal {
    pub fn forward(&self, e: Tensor<3>, downsample: usize) -> Tensor<2> {
        let [b, t, d] = e.dims();
        let (short, _) = self.short.forward(e.clone(), None);
        let ds = downsample.max(1);
        // DS: the newest frame of every block of `ds`.
        let sub = e
            .reshape([b, t / ds, ds, d])
            .narrow(2, ds - 1, 1)
            .reshape([b, t / ds, d]);
        let (long, _) = self.long.forward(sub, None);
        let tokens = Tensor::cat(vec![short.clone(), long], 1);
        let fused = self.fusion.forward(MhaInput::self_attn(tokens)).context;
        let h = short.dims()[2];
        let last = |x: Tensor<3>| x.narrow(1, t - 1, 1).reshape([b, h]);
        last(short) + last(fused)
    }
}

/// The Q head. Weighted dueling: `Q(s,a) = V(s) + φ(a|s) · A(s,a)` with
/// `φ = w(a|s) = softmax(MLP(h))`; dueling: `V + A − mean(A)`; plain: `Q = W h`.
#[derive(Module, Debug)]
pub struct QHead {
    pub advantage: Linear,
    pub value: Option<Linear>,
    pub weight_hidden: Option<Linear>,
    pub weight_out: Option<Linear>,
}

/// `V(s) + φ(a|s) · A(s,a)`, element-wise over actions.
pub fn weighted_dueling(value: Tensor<2>, phi: Tensor<2>, advantage: Tensor<2>) -> Tensor<2> {
    value + phi * advantage
}

impl QHead {
    pub fn forward(&self, h: Tensor<2>) -> Tensor<2> {
        let adv = self.advantage.forward(h.clone());
        match (&self.value, &self.weight_hidden, &self.weight_out) {
            (Some(v), Some(w1), Some(w2)) => {
                let phi = activation::softmax(w2.forward(activation::relu(w1.forward(h.clone()))), 1);
                weighted_dueling(v.forward(h), phi, adv)
            }
            (Some(v), _, _) => {
                let mean = adv.clone().mean_dim(1);
                v.forward(h) + adv - mean
            }
            _ => adv,
        }
    }

    /// The action weights w(a|s), when the head has them.
    pub fn action_weights(&self, h: Tensor<2>) -> Option<Tensor<2>> {
        let (w1, w2) = (self.weight_hidden.as_ref()?, self.weight_out.as_ref()?);
        Some(activation::softmax(w2.forward(activation::relu(w1.forward(h))), 1))
    }
}

/// The whole network.
///
/// Exactly one of `temporal` and `plain` is present ([`NetworkConfig::init`]
/// is the only constructor, the fields are private; [`Self::temporal_block`]
/// reads them). They are two options rather than one enum because their
/// names are the record layout of the model files already made.
#[derive(Module, Debug)]
pub struct GundamQNet {
    pub attention: Option<SpatialAttention>,
    pub encoder: Encoder,
    temporal: Option<MultiScaleTemporal>,
    /// The plain LSTM of A2, DQN and D3QN.
    plain: Option<Lstm>,
    pub head: QHead,
    downsample: usize,
    /// Leading numbers of the per-frame vector the encoder reads.
    vector: usize,
}

impl NetworkConfig {
    /// Checks that the sizes fit together.
    pub fn validate(&self) -> crate::Result<()> {
        let bad = |f: &str, r: String| Err(crate::Error::invalid(f, r));
        if !self.window.is_multiple_of(4) || self.window == 0 {
            return bad(
                "window",
                format!(
                    "must be a positive multiple of 4 (two stride-2 convolutions), got {}",
                    self.window
                ),
            );
        }
        if self.downsample == 0 || !self.history.is_multiple_of(self.downsample) {
            return bad(
                "downsample",
                format!("must divide the history {}, got {}", self.history, self.downsample),
            );
        }
        if self.heads == 0 || !self.hidden.is_multiple_of(self.heads) {
            return bad(
                "heads",
                format!("must divide the hidden size {}, got {}", self.hidden, self.heads),
            );
        }
        Ok(())
    }

    /// A freshly initialized network (seed the device for reproducibility).
    pub fn init(&self, device: &Device) -> crate::Result<GundamQNet> {
        self.validate()?;
        let v = self.variant;
        let pad = || PaddingConfig2d::Explicit(1, 1, 1, 1);
        let feat = self.conv2 * (self.window / 4) * (self.window / 4);
        let lstm = |d_in: usize| LstmConfig::new(d_in, self.hidden, true).init(device);
        let head = match v.head() {
            HeadKind::Weighted => QHead {
                advantage: LinearConfig::new(self.hidden, self.actions).init(device),
                value: Some(LinearConfig::new(self.hidden, 1).init(device)),
                weight_hidden: Some(LinearConfig::new(self.hidden, self.hidden).init(device)),
                weight_out: Some(LinearConfig::new(self.hidden, self.actions).init(device)),
            },
            HeadKind::Dueling => QHead {
                advantage: LinearConfig::new(self.hidden, self.actions).init(device),
                value: Some(LinearConfig::new(self.hidden, 1).init(device)),
                weight_hidden: None,
                weight_out: None,
            },
            HeadKind::Plain => QHead {
                advantage: LinearConfig::new(self.hidden, self.actions).init(device),
                value: None,
                weight_hidden: None,
                weight_out: None,
            },
        };
        Ok(GundamQNet {
            attention: v.spatial_attention().then(|| SpatialAttention {
                conv: Conv2dConfig::new([self.channels, 1], [1, 1]).init(device),
            }),
            encoder: Encoder {
                conv1: Conv2dConfig::new([self.channels, self.conv1], [3, 3])
                    .with_stride([2, 2])
                    .with_padding(pad())
                    .init(device),
                conv2: Conv2dConfig::new([self.conv1, self.conv2], [3, 3])
                    .with_stride([2, 2])
                    .with_padding(pad())
                    .init(device),
                project: LinearConfig::new(feat + self.vector, self.embed).init(device),
            },
            temporal: v.multi_scale().then(|| MultiScaleTemporal {
                short: lstm(self.embed),
                long: lstm(self.embed),
                fusion: MultiHeadAttentionConfig::new(self.hidden, self.heads)
                    .with_dropout(0.0)
                    .init(device),
            }),
            plain: (!v.multi_scale()).then(|| lstm(self.embed)),
            head,
            downsample: self.downsample,
            vector: self.vector,
        })
    }
}

/// The temporal block of a network.
#[derive(Clone, Copy, Debug)]
pub enum TemporalBlock<'a> {
    /// Short and long LSTMs fused by multi-head attention (GundamQ, A1, A3).
    MultiScale(&'a MultiScaleTemporal),
    /// One LSTM (A2, DQN, D3QN).
    Plain(&'a Lstm),
}

/// Whether every weight of `module` is a finite number (a diverged run
/// leaves NaN or ∞ behind; a loader refuses such weights).
pub fn all_finite<M: Module>(module: &M) -> bool {
    struct Finite(bool);
    impl burn::module::ModuleVisitor for Finite {
        fn visit_float<const D: usize>(&mut self, param: &burn::module::Param<Tensor<D>>) {
            if self.0 {
                self.0 = param.val().is_finite().all().into_scalar::<bool>();
            }
        }
    }
    let mut check = Finite(true);
    module.visit(&mut check);
    check.0
}

impl GundamQNet {
    /// The network's temporal block.
    pub fn temporal_block(&self) -> TemporalBlock<'_> {
        match (&self.temporal, &self.plain) {
            (Some(ms), _) => TemporalBlock::MultiScale(ms),
            (None, Some(lstm)) => TemporalBlock::Plain(lstm),
            (None, None) => unreachable!("NetworkConfig::init always builds one temporal block"),
        }
    }

    /// Q-values of one observation (no autodiff), on the network's device.
    pub fn q_values(&self, obs: &crate::env::Observation) -> Vec<f32> {
        let device = &self.devices()[0];
        let (f, v) = sequence_tensors(
            obs.frames.clone(),
            obs.vector.clone(),
            [1, obs.history, obs.window],
            device,
        );
        self.forward(f, v)
            .into_data()
            .try_to_vec::<f32>()
            .expect("f32 Q-values")
    }

    /// Per-frame embeddings `e [B,T,E]`: spatial attention and the encoder
    /// see each frame on its own.
    pub fn encode(&self, frames: Tensor<5>, vector: Tensor<3>) -> Tensor<3> {
        let [b, t, c, h, w] = frames.dims();
        let mut f = frames.reshape([b * t, c, h, w]);
        if let Some(att) = &self.attention {
            f = att.forward(f);
        }
        let n = self.vector.min(vector.dims()[2]);
        let vector = vector.narrow(2, 0, n).reshape([b * t, n]);
        let e = self.encoder.forward(f, vector);
        let e_dims = e.dims()[1];
        e.reshape([b, t, e_dims])
    }

    /// The temporal feature `h [B,H]` of a batch of observation windows.
    pub fn features(&self, frames: Tensor<5>, vector: Tensor<3>) -> Tensor<2> {
        self.temporal_features(self.encode(frames, vector))
    }

    /// Features of the windows `e[.., 0..T]` and `e[.., 1..T+1]` of
    /// `T+1`-frame sequences (a transition's state and next state), with
    /// every frame encoded once.
    pub fn features_pair(&self, frames: Tensor<5>, vector: Tensor<3>) -> (Tensor<2>, Tensor<2>) {
        let e = self.encode(frames, vector);
        let t = e.dims()[1] - 1;
        (
            self.temporal_features(e.clone().narrow(1, 0, t)),
            self.temporal_features(e.narrow(1, 1, t)),
        )
    }

    /// `h [B,H]` from per-frame embeddings `e [B,T,E]`.
    pub fn temporal_features(&self, e: Tensor<3>) -> Tensor<2> {
        let [b, t, _] = e.dims();
        match self.temporal_block() {
            TemporalBlock::MultiScale(ms) => ms.forward(e, self.downsample),
            TemporalBlock::Plain(lstm) => {
                let (out, _) = lstm.forward(e, None);
                let hd = out.dims()[2];
                out.narrow(1, t - 1, 1).reshape([b, hd])
            }
        }
    }

    /// Q-values `[B, A]` of `frames [B,T,C,W,W]` and `vector [B,T,V]`.
    pub fn forward(&self, frames: Tensor<5>, vector: Tensor<3>) -> Tensor<2> {
        self.head.forward(self.features(frames, vector))
    }
}

/// Stacks observations into the network's input tensors.
pub fn batch_tensors(observations: &[&crate::env::Observation], device: &Device) -> (Tensor<5>, Tensor<3>) {
    let o = observations[0];
    let mut frames = Vec::with_capacity(observations.len() * o.frames.len());
    let mut vector = Vec::with_capacity(observations.len() * o.vector.len());
    for obs in observations {
        frames.extend_from_slice(&obs.frames);
        vector.extend_from_slice(&obs.vector);
    }
    sequence_tensors(frames, vector, [observations.len(), o.history, o.window], device)
}

/// Input tensors from flat buffers of `[batch, length, window]` sequences
/// (`frames` as `[B,T,C,W,W]`, C read off the length, `vector` as `[B,T,VECTOR]`).
pub fn sequence_tensors(
    frames: Vec<f32>,
    vector: Vec<f32>,
    [b, t, w]: [usize; 3],
    device: &Device,
) -> (Tensor<5>, Tensor<3>) {
    let v = crate::env::VECTOR;
    let c = frames.len() / (b * t * w * w).max(1);
    (
        Tensor::<1>::from_data(TensorData::new(frames, [b * t * c * w * w]), device).reshape([b, t, c, w, w]),
        Tensor::<1>::from_data(TensorData::new(vector, [b * t * v]), device).reshape([b, t, v]),
    )
}
