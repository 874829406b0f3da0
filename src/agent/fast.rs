//! Batch-1 decisions without the tensor library: the trained
//! [`GundamQNet`]'s weights copied into plain `f32` arrays and its forward
//! pass written out as loops, for the one-observation-per-step case where
//! burn's per-operation overhead dominates (an LSTM step is ~25 tensor
//! operations on 64-wide vectors).
//!
//! It computes the same function as `GundamQNet::forward` (the tests hold
//! it to the burn forward within 1e-4 on every variant), with two caches
//! that are exact because of how the network is built: the encoder sees
//! each frame on its own, so each frame's embedding *and* its LSTM input
//! projections (`W_x·e + b`) are computed once, when the frame arrives;
//! the recurrences start from a zero state at the window's oldest frame,
//! as in training, so they are rerun over the cached projections at every
//! decision. Only the fusion's newest query row is needed, so attention
//! computes one row.

use super::network::{GundamQNet, TemporalBlock};
use burn::module::Param;
use burn::prelude::*;

/// A linear map `y = x·W + b` stored transposed (`[out][in]`) so each
/// output is one contiguous dot product.
#[derive(Clone, Debug)]
struct Dense {
    w: Vec<f32>,
    b: Vec<f32>,
    d_in: usize,
    d_out: usize,
}

fn values<const D: usize>(p: &Param<Tensor<D>>) -> Vec<f32> {
    p.val()
        .into_data()
        .convert::<f32>()
        .try_to_vec::<f32>()
        .expect("f32 weights")
}

impl Dense {
    fn of(l: &burn::nn::Linear) -> Dense {
        let [d_in, d_out] = l.weight.val().dims();
        let w = values(&l.weight);
        let mut t = vec![0.0; d_in * d_out];
        for i in 0..d_in {
            for o in 0..d_out {
                t[o * d_in + i] = w[i * d_out + o];
            }
        }
        Dense {
            w: t,
            b: l.bias.as_ref().map_or(vec![0.0; d_out], values),
            d_in,
            d_out,
        }
    }

    /// `out = x·W + b` (out has `d_out` values).
    fn apply(&self, x: &[f32], out: &mut [f32]) {
        debug_assert_eq!(x.len(), self.d_in);
        for (o, y) in out.iter_mut().enumerate().take(self.d_out) {
            *y = self.b[o] + dot(&self.w[o * self.d_in..(o + 1) * self.d_in], x);
        }
    }
}

/// Dot product with eight independent accumulators, which the compiler
/// turns into SIMD lanes (a single running sum would stay scalar).
#[inline]
fn dot(a: &[f32], b: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f32 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    acc.iter().sum::<f32>() + tail
}

fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

/// `tanh x = 1 − 2 / (e^{2x} + 1)`: one `exp` (the library `tanh` goes
/// through `expm1` and took a sixth of a decision); exact at ±∞ and within
/// a few ulp elsewhere.
fn tanh(x: f32) -> f32 {
    1.0 - 2.0 / ((2.0 * x).exp() + 1.0)
}

/// A 3×3, stride-2, padding-1 convolution, computed as one dot product
/// per output: the weights are stored `[c_out][ky][kx][c_in]` and each
/// output position's input patch is gathered in that order (zeros where
/// the padding is), so the 9·`c_in` products are one contiguous [`dot`]
/// without bounds tests in the inner loop.
#[derive(Clone, Debug)]
struct Conv {
    /// `[c_out][ky][kx][c_in]`.
    w: Vec<f32>,
    b: Vec<f32>,
    c_in: usize,
    c_out: usize,
}

impl Conv {
    fn of(c: &burn::nn::conv::Conv2d) -> Conv {
        let [c_out, c_in, _, _] = c.weight.val().dims();
        let burn_order = values(&c.weight); // [c_out][c_in][ky][kx]
        let mut w = vec![0.0; burn_order.len()];
        for o in 0..c_out {
            for ci in 0..c_in {
                for k in 0..9 {
                    w[(o * 9 + k) * c_in + ci] = burn_order[(o * c_in + ci) * 9 + k];
                }
            }
        }
        Conv {
            w,
            b: c.bias.as_ref().map_or(vec![0.0; c_out], values),
            c_in,
            c_out,
        }
    }

    /// `[c_in][n][n]` → `[c_out][n/2][n/2]`, ReLU applied.
    fn apply_relu(&self, x: &[f32], n: usize, out: &mut Vec<f32>) {
        let (m, c_in, len) = (n / 2, self.c_in, 9 * self.c_in);
        out.clear();
        out.resize(self.c_out * m * m, 0.0);
        let mut patch = vec![0.0f32; len];
        for oy in 0..m {
            for ox in 0..m {
                for ky in 0..3 {
                    let y = (2 * oy + ky) as i64 - 1;
                    for kx in 0..3 {
                        let xx = (2 * ox + kx) as i64 - 1;
                        let slot = &mut patch[(ky * 3 + kx) * c_in..(ky * 3 + kx + 1) * c_in];
                        if y < 0 || y >= n as i64 || xx < 0 || xx >= n as i64 {
                            slot.fill(0.0);
                        } else {
                            let at = y as usize * n + xx as usize;
                            for (ci, v) in slot.iter_mut().enumerate() {
                                *v = x[ci * n * n + at];
                            }
                        }
                    }
                }
                for o in 0..self.c_out {
                    let s = self.b[o] + dot(&self.w[o * len..(o + 1) * len], &patch);
                    out[(o * m + oy) * m + ox] = relu(s);
                }
            }
        }
    }
}

/// An LSTM's four gates, in burn's order and equations:
/// `i, f, o = σ(·)`, `g = tanh(·)`, `c = f·c + i·g`, `h = o·tanh(c)`.
#[derive(Clone, Debug)]
struct Lstm {
    /// Input transforms of i, f, o, g.
    input: [Dense; 4],
    /// Hidden transforms (with their biases) of i, f, o, g.
    hidden: [Dense; 4],
    d: usize,
}

impl Lstm {
    fn of(l: &burn::nn::Lstm) -> Lstm {
        let forget = l.forget_gate.as_ref().expect("GundamQ's LSTMs have a forget gate");
        let gates = [&l.input_gate, forget, &l.output_gate, &l.cell_gate];
        Lstm {
            input: gates.map(|g| Dense::of(&g.input_transform)),
            hidden: gates.map(|g| Dense::of(&g.hidden_transform)),
            d: l.d_hidden,
        }
    }

    /// The input part of the four gates' pre-activations, `[4][d]`.
    fn project(&self, e: &[f32]) -> Vec<f32> {
        let mut out = vec![0.0; 4 * self.d];
        for (g, dense) in self.input.iter().enumerate() {
            dense.apply(e, &mut out[g * self.d..(g + 1) * self.d]);
        }
        out
    }

    /// Runs from a zero state over the projected inputs; writes every
    /// step's `h` into `outputs` (`[steps][d]`).
    fn run<'a>(&self, projected: impl Iterator<Item = &'a [f32]>, outputs: &mut Vec<f32>) {
        let d = self.d;
        let (mut h, mut c) = (vec![0.0f32; d], vec![0.0f32; d]);
        let mut pre = vec![0.0f32; 4 * d];
        outputs.clear();
        for x in projected {
            for (g, dense) in self.hidden.iter().enumerate() {
                let slot = &mut pre[g * d..(g + 1) * d];
                dense.apply(&h, slot);
                for (p, xi) in slot.iter_mut().zip(&x[g * d..(g + 1) * d]) {
                    *p += xi;
                }
            }
            for k in 0..d {
                let (i, f, o, g) = (
                    sigmoid(pre[k]),
                    sigmoid(pre[d + k]),
                    sigmoid(pre[2 * d + k]),
                    tanh(pre[3 * d + k]),
                );
                c[k] = f * c[k] + i * g;
                h[k] = o * tanh(c[k]);
            }
            outputs.extend_from_slice(&h);
        }
    }
}

#[derive(Clone, Debug)]
struct Attention {
    query: Dense,
    key: Dense,
    value: Dense,
    output: Dense,
    heads: usize,
}

#[derive(Clone, Debug)]
enum Temporal {
    /// Short and long LSTM fused by attention, read at the newest short step.
    MultiScale {
        short: Box<Lstm>,
        long: Box<Lstm>,
        fusion: Box<Attention>,
        downsample: usize,
    },
    Plain(Box<Lstm>),
}

#[derive(Clone, Debug)]
enum Head {
    Weighted {
        adv: Dense,
        value: Dense,
        w1: Dense,
        w2: Dense,
    },
    Dueling {
        adv: Dense,
        value: Dense,
    },
    Plain(Dense),
}

/// The network as plain arrays; build it with [`FastNet::of`].
#[derive(Clone, Debug)]
pub struct FastNet {
    attention: Option<(Vec<f32>, f32)>,
    conv1: Conv,
    conv2: Conv,
    project: Dense,
    temporal: Temporal,
    head: Head,
    channels: usize,
    window: usize,
    history: usize,
    vector: usize,
}

/// What one cached frame keeps: the LSTM input projections of its embedding.
#[derive(Clone, Debug)]
struct Cached {
    /// Short (or plain) LSTM input projection.
    first: Vec<f32>,
    /// Long LSTM input projection (multi-scale only).
    second: Vec<f32>,
}

/// Per-episode cache of a [`FastNet`]: the projections of the window's frames.
#[derive(Clone, Debug, Default)]
pub struct FastMemory {
    frames: std::collections::VecDeque<Cached>,
}

impl FastNet {
    /// Copies the weights of `net` (read `vector` numbers of each frame's
    /// vector, as its config says).
    pub fn of(net: &GundamQNet, cfg: &super::network::NetworkConfig) -> FastNet {
        let temporal = match net.temporal_block() {
            TemporalBlock::MultiScale(ms) => Temporal::MultiScale {
                short: Box::new(Lstm::of(&ms.short)),
                long: Box::new(Lstm::of(&ms.long)),
                fusion: Box::new(Attention {
                    query: Dense::of(&ms.fusion.query),
                    key: Dense::of(&ms.fusion.key),
                    value: Dense::of(&ms.fusion.value),
                    output: Dense::of(&ms.fusion.output),
                    heads: ms.fusion.n_heads,
                }),
                downsample: cfg.downsample.max(1),
            },
            TemporalBlock::Plain(l) => Temporal::Plain(Box::new(Lstm::of(l))),
        };
        let h = &net.head;
        let head = match (&h.value, &h.weight_hidden, &h.weight_out) {
            (Some(v), Some(w1), Some(w2)) => Head::Weighted {
                adv: Dense::of(&h.advantage),
                value: Dense::of(v),
                w1: Dense::of(w1),
                w2: Dense::of(w2),
            },
            (Some(v), _, _) => Head::Dueling {
                adv: Dense::of(&h.advantage),
                value: Dense::of(v),
            },
            _ => Head::Plain(Dense::of(&h.advantage)),
        };
        FastNet {
            attention: net.attention.as_ref().map(|a| {
                let w = values(&a.conv.weight);
                let b = a.conv.bias.as_ref().map_or(0.0, |b| values(b)[0]);
                (w, b)
            }),
            conv1: Conv::of(&net.encoder.conv1),
            conv2: Conv::of(&net.encoder.conv2),
            project: Dense::of(&net.encoder.project),
            temporal,
            head,
            channels: cfg.channels,
            window: cfg.window,
            history: cfg.history,
            vector: cfg.vector,
        }
    }

    /// One frame's embedding (spatial attention, two convolutions, projection).
    fn embed(&self, frame: &[f32], vector: &[f32]) -> Vec<f32> {
        let (c, n) = (self.channels, self.window);
        let mut x = frame.to_vec();
        if let Some((w, b)) = &self.attention {
            for p in 0..n * n {
                let a = sigmoid(b + (0..c).map(|k| w[k] * frame[k * n * n + p]).sum::<f32>());
                for k in 0..c {
                    x[k * n * n + p] *= a;
                }
            }
        }
        let (mut y1, mut y2) = (Vec::new(), Vec::new());
        self.conv1.apply_relu(&x, n, &mut y1);
        self.conv2.apply_relu(&y1, n / 2, &mut y2);
        y2.extend_from_slice(&vector[..self.vector.min(vector.len())]);
        let mut e = vec![0.0; self.project.d_out];
        self.project.apply(&y2, &mut e);
        e.iter_mut().for_each(|v| *v = relu(*v));
        e
    }

    fn cache(&self, frame: &[f32], vector: &[f32]) -> Cached {
        let e = self.embed(frame, vector);
        match &self.temporal {
            Temporal::MultiScale { short, long, .. } => Cached {
                first: short.project(&e),
                second: long.project(&e),
            },
            Temporal::Plain(l) => Cached {
                first: l.project(&e),
                second: Vec::new(),
            },
        }
    }

    /// Q-values of an observation window; `memory` carries the frames'
    /// projections between the steps of one episode (clear it at a reset).
    pub fn q_values(&self, memory: &mut FastMemory, obs: &crate::env::Observation) -> Vec<f32> {
        let t = self.history;
        if memory.frames.len() == t {
            memory.frames.pop_front();
            memory.frames.push_back(self.cache(obs.latest(), obs.latest_vector()));
        } else {
            memory.frames.clear();
            for k in 0..t {
                memory.frames.push_back(self.cache(obs.frame(k), obs.vector_at(k)));
            }
        }
        let h = self.features(&memory.frames);
        self.head(&h)
    }

    fn features(&self, frames: &std::collections::VecDeque<Cached>) -> Vec<f32> {
        let t = frames.len();
        match &self.temporal {
            Temporal::Plain(l) => {
                let mut out = Vec::new();
                l.run(frames.iter().map(|f| f.first.as_slice()), &mut out);
                out[(t - 1) * l.d..].to_vec()
            }
            Temporal::MultiScale {
                short,
                long,
                fusion,
                downsample,
            } => {
                let d = short.d;
                let (mut s, mut lo) = (Vec::new(), Vec::new());
                short.run(frames.iter().map(|f| f.first.as_slice()), &mut s);
                let ds = *downsample;
                long.run(
                    frames.iter().skip(ds - 1).step_by(ds).map(|f| f.second.as_slice()),
                    &mut lo,
                );
                let tokens: Vec<&[f32]> = s.chunks(d).chain(lo.chunks(d)).collect();
                let fused = fusion.newest_row(&tokens, t - 1);
                s[(t - 1) * d..].iter().zip(&fused).map(|(a, b)| a + b).collect()
            }
        }
    }

    fn head(&self, h: &[f32]) -> Vec<f32> {
        let apply = |l: &Dense| {
            let mut o = vec![0.0; l.d_out];
            l.apply(h, &mut o);
            o
        };
        match &self.head {
            Head::Plain(a) => apply(a),
            Head::Dueling { adv, value } => {
                let (a, v) = (apply(adv), apply(value)[0]);
                let mean = a.iter().sum::<f32>() / a.len() as f32;
                a.iter().map(|x| v + x - mean).collect()
            }
            Head::Weighted { adv, value, w1, w2 } => {
                let (a, v) = (apply(adv), apply(value)[0]);
                let mut hidden = apply(w1);
                hidden.iter_mut().for_each(|x| *x = relu(*x));
                let mut logits = vec![0.0; w2.d_out];
                w2.apply(&hidden, &mut logits);
                let m = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                let z: f32 = logits.iter().map(|l| (l - m).exp()).sum();
                a.iter()
                    .zip(&logits)
                    .map(|(ai, l)| v + (l - m).exp() / z * ai)
                    .collect()
            }
        }
    }
}

impl Attention {
    /// Row `row` of multi-head self-attention over `tokens`, after the output projection.
    fn newest_row(&self, tokens: &[&[f32]], row: usize) -> Vec<f32> {
        let d = self.query.d_out;
        let dk = d / self.heads;
        let mut q = vec![0.0; d];
        self.query.apply(tokens[row], &mut q);
        let (mut keys, mut vals) = (vec![0.0; tokens.len() * d], vec![0.0; tokens.len() * d]);
        for (j, tok) in tokens.iter().enumerate() {
            self.key.apply(tok, &mut keys[j * d..(j + 1) * d]);
            self.value.apply(tok, &mut vals[j * d..(j + 1) * d]);
        }
        let scale = 1.0 / (dk as f32).sqrt();
        let mut context = vec![0.0; d];
        let mut scores = vec![0.0; tokens.len()];
        for hd in 0..self.heads {
            let cols = hd * dk..(hd + 1) * dk;
            for (j, s) in scores.iter_mut().enumerate() {
                *s = dot(&q[cols.clone()], &keys[j * d + cols.start..j * d + cols.end]) * scale;
            }
            let m = scores.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let z: f32 = scores.iter().map(|s| (s - m).exp()).sum();
            for (j, s) in scores.iter().enumerate() {
                let w = (s - m).exp() / z;
                for (c, vv) in context[cols.clone()]
                    .iter_mut()
                    .zip(&vals[j * d + cols.start..j * d + cols.end])
                {
                    *c += w * vv;
                }
            }
        }
        let mut out = vec![0.0; self.output.d_out];
        self.output.apply(&context, &mut out);
        out
    }
}

/// ReLU that keeps NaN, as burn's does (`f32::max` would turn it into 0
/// and hide a non-finite input from the Q-value check).
fn relu(v: f32) -> f32 {
    if v < 0.0 {
        0.0
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::network::{batch_tensors, NetworkConfig, Variant};
    use crate::env::{Observation, ObservationConfig};
    use rand::{Rng, SeedableRng};

    /// Along a stream of random frames, the cached plain-array forward
    /// equals burn's whole-window forward for every variant.
    #[test]
    fn equals_the_burn_forward_for_every_variant_along_an_episode() {
        let device = Device::flex();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for variant in Variant::ALL {
            device.seed(7);
            let cfg = NetworkConfig {
                variant,
                ..Default::default()
            };
            let net = cfg.init(&device).unwrap();
            let fast = FastNet::of(&net, &cfg);
            let mut obs = Observation::new(ObservationConfig::default());
            let mut memory = FastMemory::default();
            for step in 0..14 {
                let mut vector = [0.0f32; crate::env::VECTOR];
                vector.iter_mut().for_each(|v| *v = rng.random_range(-1.0..1.0));
                obs.push(vector, |f| {
                    for x in f.iter_mut() {
                        *x = match rng.random_range(0..4) {
                            0 => 1.0,
                            1 => rng.random_range(0..16) as f32 / 16.0,
                            _ => 0.0,
                        };
                    }
                });
                if step == 0 {
                    obs.repeat_latest();
                }
                let (f, v) = batch_tensors(&[&obs], &device);
                let want: Vec<f32> = net.forward(f, v).into_data().try_to_vec().unwrap();
                let got = fast.q_values(&mut memory, &obs);
                for (a, b) in want.iter().zip(&got) {
                    assert!((a - b).abs() < 1e-4, "{variant:?} step {step}: {want:?} vs {got:?}");
                }
            }
        }
    }
}
