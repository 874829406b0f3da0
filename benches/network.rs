//! GundamQ network speed: one decision (batch 1) and one training step
//! (batch 64, forward + backward + Adam) with the default sizes.
//!
//! `RAYON_NUM_THREADS=1 cargo bench --bench network` for the one-core
//! decision latency the paper quotes (0.23 ms).

use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use burn::tensor::Distribution;
use criterion::{criterion_group, criterion_main, Criterion};
use gundamq::agent::network::{NetworkConfig, Variant};
use std::hint::black_box;

fn inputs(b: usize, d: &Device) -> (Tensor<5>, Tensor<3>) {
    (
        Tensor::<5>::random([b, 10, 3, 16, 16], Distribution::Uniform(0.0, 1.0), d),
        Tensor::<3>::random([b, 10, 3], Distribution::Uniform(-1.0, 1.0), d),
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
    group.finish();
}

criterion_group!(benches, network);
criterion_main!(benches);
