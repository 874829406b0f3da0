//! Polyak averaging of the online weights (Polyak & Juditsky, "Acceleration
//! of Stochastic Approximation by Averaging", SIAM J. Control Optim. 1992;
//! in its exponential form, as deep learning uses it): after each learning
//! step `θ̄ ← (1 − τ) θ̄ + τ θ`, so `θ̄` weighs the last ~1/τ steps.
//!
//! Not in the paper. A run's snapshots swing between 0 % and 44 % success
//! within a few hundred learning steps (docs/model-log.md, the 100-map
//! validations); the average was meant to follow the weights' trend
//! without the swing. Measured over three seeds at τ = 0.001 it does not
//! (docs/model-log.md, "What was tried"), so it is off by default. It is only
//! read, never trained: the behaviour policy and the targets keep the
//! online network, so training itself is unchanged.
//!
//! Invariant: the average and the online network share their parameter
//! ids (the average starts as a copy), which is how each averaged
//! parameter finds its online twin, whatever the tensors' ranks.

use super::network::GundamQNet;
use burn::module::{Module, ModuleMapper, ModuleVisitor, Param, ParamId};
use burn::prelude::*;
use std::collections::HashMap;

/// `averaged` moved a fraction `tau` of the way to `online`, parameter by
/// parameter. A parameter of `averaged` without a twin in `online` (not
/// the same network) is left as it is.
pub fn polyak_update(averaged: GundamQNet, online: &GundamQNet, tau: f64) -> GundamQNet {
    let mut twins = Twins::default();
    online.visit(&mut twins);
    averaged.map(&mut Blend { twins, tau })
}

/// The online network's float parameters by id, flattened.
#[derive(Default)]
struct Twins(HashMap<ParamId, Tensor<1>>);

impl ModuleVisitor for Twins {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.insert(param.id, param.val().flatten(0, D - 1));
    }
}

struct Blend {
    twins: Twins,
    tau: f64,
}

impl ModuleMapper for Blend {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let Some(twin) = self.twins.0.remove(&param.id) else {
            return param;
        };
        let tau = self.tau;
        param.map(|avg| {
            let shape = avg.shape();
            avg.mul_scalar(1.0 - tau) + twin.reshape(shape).mul_scalar(tau)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::network::{Architecture, NetworkConfig, Variant};
    use crate::env::ObservationConfig;

    /// Every float parameter, flattened into one list, in visiting order.
    fn weights(net: &GundamQNet) -> Vec<f32> {
        struct All(Vec<f32>);
        impl ModuleVisitor for All {
            fn visit_float<const D: usize>(&mut self, p: &Param<Tensor<D>>) {
                self.0.extend(p.val().into_data().try_to_vec::<f32>().expect("f32"));
            }
        }
        let mut all = All(Vec::new());
        net.visit(&mut all);
        all.0
    }

    /// Adds `delta` to every float parameter, keeping the ids.
    fn shifted(net: GundamQNet, delta: f64) -> GundamQNet {
        struct Shift(f64);
        impl ModuleMapper for Shift {
            fn map_float<const D: usize>(&mut self, p: Param<Tensor<D>>) -> Param<Tensor<D>> {
                let d = self.0;
                p.map(|t| t.add_scalar(d))
            }
        }
        net.map(&mut Shift(delta))
    }

    #[test]
    fn the_average_is_the_convex_blend_of_every_weight() {
        let device = Device::flex();
        let cfg = NetworkConfig::new(Variant::Full, Architecture::default(), &ObservationConfig::default());
        let averaged = cfg.init(&device).expect("network");
        let online = shifted(averaged.clone(), 1.0);
        let (a, o) = (weights(&averaged), weights(&online));
        assert!(a.len() > 1000, "the network has {} weights", a.len());

        let blended = weights(&polyak_update(averaged.clone(), &online, 0.25));
        assert_eq!(blended.len(), a.len());
        for ((b, a), o) in blended.iter().zip(&a).zip(&o) {
            assert!(
                (b - (0.75 * a + 0.25 * o)).abs() < 1e-5,
                "{b} is not 0.75·{a} + 0.25·{o}"
            );
        }
        // τ = 1 is the online network, τ = 0 the average unchanged.
        assert_eq!(weights(&polyak_update(averaged.clone(), &online, 1.0)), o);
        assert_eq!(weights(&polyak_update(averaged.clone(), &online, 0.0)), a);
        // Another network (fresh ids) has no twins: nothing moves.
        let stranger = shifted(cfg.init(&device).expect("network"), 5.0);
        assert_eq!(weights(&polyak_update(averaged, &stranger, 0.5)), a);
    }
}
