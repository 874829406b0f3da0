//! GundamQ network speed: one decision (batch 1) and one training step
//! (batch 64, forward + backward + Adam) with the default sizes.
//!
//! `RAYON_NUM_THREADS=1 cargo bench --bench network` for the one-core
//! decision latency the paper quotes (0.23 ms). The training group times
//! whole short runs of `train` with one learning step per environment step.

use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use burn::tensor::Distribution;
use criterion::{criterion_group, criterion_main, Criterion};
use gundamq::agent::escape::{revisit_penalties, Neighbourhood};
use gundamq::agent::model::{Memory, Policy};
use gundamq::agent::network::{NetworkConfig, Variant};
use gundamq::env::Mode;
use gundamq::env::{Env, GridEnv, RewardConfig, Trail};
use gundamq::experiment::training::{self, RunFiles, TrainConfig};
use gundamq::grid::Cell;
use gundamq::scenario::MapFamily;
use std::hint::black_box;

fn inputs(b: usize, d: &Device) -> (Tensor<5>, Tensor<3>) {
    (
        Tensor::<5>::random(
            [b, 10, gundamq::env::CHANNELS, 16, 16],
            Distribution::Uniform(0.0, 1.0),
            d,
        ),
        Tensor::<3>::random([b, 10, gundamq::env::VECTOR], Distribution::Uniform(-1.0, 1.0), d),
    )
}

fn network(c: &mut Criterion) {
    let device = Device::flex();
    device.seed(0);
    let mut group = c.benchmark_group("gundamq network");
    group.sample_size(20);
    for variant in [Variant::Full, Variant::A2, Variant::Dqn] {
        let net = NetworkConfig {
            variant,
            ..Default::default()
        }
        .init(&device)
        .unwrap();
        let (f, v) = inputs(1, &device);
        group.bench_function(format!("decision B=1 {}", variant.name()), |b| {
            b.iter(|| black_box(net.forward(f.clone(), v.clone()).into_data()))
        });
    }
    let train = device.clone().autodiff();
    let mut net = NetworkConfig::default().init(&train).unwrap();
    let mut opt = AdamConfig::new().init();
    let (f, v) = inputs(64, &train);
    let target = Tensor::<2>::zeros([64, 8], &train);
    group.bench_function("train step B=64 full", |b| {
        b.iter(|| {
            let loss = (net.forward(f.clone(), v.clone()) - target.clone())
                .powf_scalar(2.0)
                .mean();
            let grads = GradientsParams::from_grads(loss.backward(), &net);
            net = opt.step(1e-3, net.clone(), grads);
        })
    });
    // A decision of a trained model: burn over the whole window vs the
    // plain-array copy with each frame's projections carried from the
    // previous decision (what `eval` and `compare` use).
    let mut policy = Policy::shipped().unwrap();
    policy.epsilon = 0.0;
    let s = gundamq::scenario::generated(MapFamily::Random, 20, 0.15, 1, "robots/kobuki.urdf").unwrap();
    let robot = s.robot.load().unwrap();
    let mut env = GridEnv::new(&s, &robot, policy.card.observation, RewardConfig::default()).unwrap();
    let obs = env.reset(0).0.clone();
    group.bench_function("policy decision B=1 whole window", |b| {
        b.iter(|| black_box(policy.greedy_action(&obs)))
    });
    // Without a loop escape: the network's share (the escape's is below).
    let mut memory = Memory::default();
    let here = env.decision_cell();
    policy.act_epsilon_greedy(&mut memory, &obs, here).unwrap();
    group.bench_function("policy decision B=1 incremental, plain arrays", |b| {
        b.iter(|| black_box(policy.act_epsilon_greedy(&mut memory, &obs, here)))
    });
    // The loop escape's share of a decision: its penalties over a trail of
    // a swept 10 m × 10 m region (every cell entered), at 0.25 m cells.
    let mut trail = Trail::new(80, 80);
    for y in 0..40 {
        for x in 0..40 {
            trail.visit(Cell::new(x, y));
        }
    }
    let near = Neighbourhood::for_resolution(0.25);
    group.bench_function("loop escape penalties (8 moves)", |b| {
        b.iter(|| {
            black_box(revisit_penalties(
                &trail,
                black_box(Cell::new(20, 20)),
                Cell::new(79, 79),
                1.0,
                &near,
            ))
        })
    });
    group.finish();

    // Training throughput with one learning step per environment step:
    // 128 steps of the default recipe, learning from step 64, with the
    // allocator setting `gundamq train` makes (freed tensor memory kept).
    gundamq::io::keep_freed_memory();
    let mut slow = c.benchmark_group("gundamq training");
    slow.sample_size(10);
    // The same with advantage learning, whose gaps are read from the
    // target network's pass over the pair window it encodes anyway: the
    // ratio of the two is its cost.
    for (name, alpha) in [
        ("128 env steps, 1 learning step each after 64", 0.0),
        ("128 env steps, 1 learning step each after 64, advantage learning", 0.9),
    ] {
        slow.bench_function(name, |b| {
            b.iter(|| {
                let dir = tempfile::tempdir().unwrap();
                let mut cfg = TrainConfig::new(Mode::Grid, Variant::Full, 128, 0);
                cfg.dqn.train_every = 1;
                cfg.dqn.learning_starts = 64;
                cfg.dqn.advantage_alpha = alpha;
                training::train(&cfg, &RunFiles::new(dir.path(), "bench"), false, "bench", &mut |_| {}).unwrap()
            })
        });
    }
    slow.finish();
}

criterion_group!(benches, network);
criterion_main!(benches);
