//! The learning agent: the GundamQ network ([`network`], and its
//! plain-array copy for decisions, [`fast`]), prioritized replay
//! ([`replay`]) over frames stored once ([`frames`]), adaptive exploration
//! ([`explore`]), the learner ([`dqn`]) with its weight average
//! ([`polyak`]), its learning-rate anneal ([`lr_anneal`]) and its
//! [`checkpoint`]s, the
//! training maps ([`curriculum`]), trained models and the policy that runs
//! them ([`model`]) with its loop escape at decision time ([`escape`]), and
//! the greedy baseline on the same observations ([`greedy`]).
//! Episodes of training and validation are run one layer up, in
//! `experiment::training`.

pub mod checkpoint;
pub mod curriculum;
pub mod dqn;
pub mod dqn_config;
pub mod escape;
pub mod explore;
pub mod fast;
pub mod frames;
pub mod greedy;
pub mod lr_anneal;
pub mod model;
pub mod n_step;
pub mod network;
pub mod polyak;
pub mod replay;
mod replay_file;

/// The device networks run on: burn's `flex` CPU backend, or, built with
/// `--features cuda` / `--features libtorch`, burn's CUDA or LibTorch
/// backend (the model code is the same; only this choice changes).
pub fn compute_device() -> burn::prelude::Device {
    #[cfg(feature = "cuda")]
    return burn::prelude::Device::cuda(0);
    #[cfg(all(feature = "libtorch", not(feature = "cuda")))]
    return burn::prelude::Device::libtorch();
    #[cfg(not(any(feature = "cuda", feature = "libtorch")))]
    burn::prelude::Device::flex()
}
