//! The GundamQ network: shapes, the head's formulas, ablation switches,
//! checkpoints.

mod common;

use burn::module::Module;
use burn::prelude::*;
use burn::tensor::Distribution;
use gundamq::agent::network::{batch_tensors, weighted_dueling, NetworkConfig, TemporalBlock, Variant};
use gundamq::env::{Env, GridEnv, ObservationConfig, RewardConfig};

fn device(seed: u64) -> Device {
    let d = Device::flex();
    d.seed(seed);
    d
}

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

fn values(t: Tensor<2>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().unwrap()
}

#[test]
fn every_variant_gives_one_q_per_action() {
    let d = device(1);
    let (f, v) = inputs(3, &d);
    for variant in Variant::ALL {
        let net = NetworkConfig {
            variant,
            ..Default::default()
        }
        .init(&d)
        .unwrap();
        let q = net.forward(f.clone(), v.clone());
        assert_eq!(q.dims(), [3, 8], "{variant:?}");
        assert!(values(q).iter().all(|x| x.is_finite()));
    }
}

#[test]
fn weighted_dueling_on_hand_built_values() {
    let d = device(0);
    let v = Tensor::<2>::from_floats([[1.0], [2.0]], &d);
    let phi = Tensor::<2>::from_floats([[0.5, 0.5], [0.1, 0.9]], &d);
    let a = Tensor::<2>::from_floats([[2.0, 4.0], [10.0, 0.0]], &d);
    assert_eq!(values(weighted_dueling(v, phi, a)), [2.0, 3.0, 3.0, 2.0]);
}

#[test]
fn the_head_computes_v_plus_weighted_advantage() {
    let d = device(2);
    let net = NetworkConfig::default().init(&d).unwrap();
    let (f, v) = inputs(2, &d);
    let h = net.features(f.clone(), v.clone());
    let value = values(net.head.value.as_ref().unwrap().forward(h.clone()));
    let adv = values(net.head.advantage.forward(h.clone()));
    let w = values(net.head.action_weights(h).unwrap());
    let q = values(net.forward(f, v));
    for b in 0..2 {
        let s: f32 = w[b * 8..b * 8 + 8].iter().sum();
        assert!((s - 1.0).abs() < 1e-5, "weights sum to {s}");
        for a in 0..8 {
            let expected = value[b] + w[b * 8 + a] * adv[b * 8 + a];
            assert!((q[b * 8 + a] - expected).abs() < 1e-5);
        }
    }
    // D3QN: Q − V is mean-centred over actions.
    let net = NetworkConfig {
        variant: Variant::D3qn,
        ..Default::default()
    }
    .init(&d)
    .unwrap();
    let (f, v) = inputs(2, &d);
    let h = net.features(f.clone(), v.clone());
    let value = values(net.head.value.as_ref().unwrap().forward(h));
    let q = values(net.forward(f, v));
    for b in 0..2 {
        let mean: f32 = q[b * 8..b * 8 + 8].iter().map(|x| x - value[b]).sum::<f32>() / 8.0;
        assert!(mean.abs() < 1e-5);
    }
}

#[test]
fn ablation_switches_remove_their_blocks() {
    let d = device(3);
    let net = |variant| {
        NetworkConfig {
            variant,
            ..Default::default()
        }
        .init(&d)
        .unwrap()
    };
    let (full, a1, a2, a3) = (net(Variant::Full), net(Variant::A1), net(Variant::A2), net(Variant::A3));
    let multi_scale =
        |n: &gundamq::agent::network::GundamQNet| matches!(n.temporal_block(), TemporalBlock::MultiScale(_));
    assert!(full.attention.is_some() && multi_scale(&full));
    assert!(a1.attention.is_none() && multi_scale(&a1));
    assert!(a2.attention.is_some() && !multi_scale(&a2));
    assert_eq!(a3.num_params(), full.num_params());
    // A1 drops exactly the 1×1 convolution (one weight per channel + 1 bias).
    assert_eq!(full.num_params() - a1.num_params(), gundamq::env::CHANNELS + 1);
    assert!(a2.num_params() < full.num_params());
    let dqn = net(Variant::Dqn);
    assert!(dqn.head.value.is_none() && dqn.head.weight_hidden.is_none() && dqn.attention.is_none());
    assert!(NetworkConfig {
        window: 10,
        ..Default::default()
    }
    .init(&d)
    .is_err());
}

#[test]
fn checkpoints_round_trip_and_bad_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("net.bpk");
    let d = device(4);
    let net = NetworkConfig::default().init(&d).unwrap();
    let (f, v) = inputs(2, &d);
    let q = values(net.forward(f.clone(), v.clone()));
    net.save_file(&path).unwrap();
    let other = NetworkConfig::default().init(&device(99)).unwrap();
    assert_ne!(values(other.forward(f.clone(), v.clone())), q);
    let loaded = other.load_file(&path);
    assert_eq!(values(loaded.forward(f, v)), q);
    let bad = dir.path().join("bad.bpk");
    std::fs::write(&bad, b"not a model").unwrap();
    let err = NetworkConfig::default()
        .init(&d)
        .unwrap()
        .try_load_file(&bad)
        .unwrap_err();
    assert!(err.to_string().contains("Record"), "{err}");
}

#[test]
fn environment_observations_feed_the_network() {
    let s = common::worlds::scenario("kobuki.urdf", [5.0, 5.0, 0.0], "");
    let r = gundamq::robot::DiffDrive::from_urdf(&s.robot.urdf).unwrap();
    let mut env = GridEnv::new(&s, &r, ObservationConfig::default(), RewardConfig::default()).unwrap();
    let first = env.reset(0).0.clone();
    let second = env.step(0).0.clone();
    let d = device(5);
    let (f, v) = batch_tensors(&[&first, &second], &d);
    assert_eq!(f.dims(), [2, 10, gundamq::env::CHANNELS, 16, 16]);
    let q = NetworkConfig::default().init(&d).unwrap().forward(f, v);
    assert_eq!(q.dims(), [2, 8]);
}
