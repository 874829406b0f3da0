//! The DWA's choice among its rollouts: the best-scored of those that
//! stay clear over the horizon, else the one that stays clear longest,
//! the passively safe ones first ([`super::PassiveSafety`]).

use super::PassiveSafety;

/// One rollout's verdict.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rollout {
    pub v: f64,
    pub w: f64,
    /// Time the rollout stays clear (the horizon when it stays clear).
    pub clear_for: f64,
    /// Smallest clearance along it, m.
    pub min_clearance: f64,
    pub score: f64,
    /// Its first period is passively safe ([`super::passive`]), or passive
    /// safety does not apply.
    pub passive: bool,
}

/// The best rollouts offered so far: the best-scored of those that stay
/// clear over the horizon, and the one that stays clear longest (then
/// with the most clearance) of those that do not.
#[derive(Default)]
struct Pick {
    safe: Option<Rollout>,
    escape: Option<Rollout>,
}

impl Pick {
    fn offer(&mut self, r: Rollout, horizon: f64) {
        if r.clear_for >= horizon - 1e-9 {
            if self.safe.is_none_or(|b| r.score > b.score) {
                self.safe = Some(r);
            }
        } else if self
            .escape
            .is_none_or(|b| (r.clear_for, r.min_clearance) > (b.clear_for, b.min_clearance))
        {
            self.escape = Some(r);
        }
    }
}

/// The picks among the passively safe rollouts (all of them while passive
/// safety does not apply) and among the rest.
pub(super) struct Best {
    passive: Pick,
    other: Pick,
    /// The rest are never sent.
    required: bool,
}

impl Best {
    pub fn new(rule: PassiveSafety) -> Self {
        Best {
            passive: Pick::default(),
            other: Pick::default(),
            required: rule == PassiveSafety::Required,
        }
    }

    pub fn offer(&mut self, r: Rollout, horizon: f64) {
        if r.passive {
            self.passive.offer(r, horizon);
        } else if !self.required {
            self.other.offer(r, horizon);
        }
    }

    /// A rollout that stays clear over the horizon was offered.
    pub fn has_safe(&self) -> bool {
        self.passive.safe.or(self.other.safe).is_some()
    }

    /// The command to send (see [`PassiveSafety`]); braking when nothing
    /// was offered.
    pub fn command(&self) -> (f64, f64) {
        let (p, o) = (&self.passive, &self.other);
        p.safe
            .or(o.safe)
            .or(p.escape)
            .or(o.escape)
            .map_or((0.0, 0.0), |r| (r.v, r.w))
    }
}
