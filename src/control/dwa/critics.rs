//! The DWA's critics, after Nav2's DWB: each scores where a rollout ends
//! from one point of view, weighted by its scale in [`DwaConfig`]; a
//! rollout's score is their sum, higher is better. [`Critic::scores`]
//! gives each critic's share, as DWB logs them.

use super::DwaConfig;

/// What the critics read of one rollout.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RolloutEnd {
    /// Cost to go along the global path from the rollout's end, m.
    pub to_go: f64,
    /// The end's distance from the path, m.
    pub off_path: f64,
    /// The end heading's angle to the path ahead, rad (≥ 0).
    pub heading_error: f64,
    /// The smallest clearance along the rollout, m.
    pub min_clearance: f64,
    /// The rollout's commanded speed, m/s.
    pub v: f64,
}

/// One critic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Critic {
    /// Less path left to drive is better (`cost_to_go` per m).
    CostToGo,
    /// Ending near the path is better (`path_distance` per m).
    PathDistance,
    /// Facing the path ahead is better (`heading` per rad).
    Heading,
    /// More clearance is better, up to `clearance_cap` (`clearance` per m).
    Clearance,
    /// Driving faster is better (`speed` per m/s).
    Speed,
}

impl Critic {
    /// Every critic, in the order their scores are summed.
    pub const ALL: [Critic; 5] = [
        Critic::CostToGo,
        Critic::PathDistance,
        Critic::Heading,
        Critic::Clearance,
        Critic::Speed,
    ];

    /// The name DWB-style logs use.
    pub fn name(self) -> &'static str {
        match self {
            Critic::CostToGo => "cost-to-go",
            Critic::PathDistance => "path-distance",
            Critic::Heading => "heading",
            Critic::Clearance => "clearance",
            Critic::Speed => "speed",
        }
    }

    /// This critic's weighted score of `end` (penalties negative).
    pub fn score(self, end: &RolloutEnd, c: &DwaConfig) -> f64 {
        match self {
            Critic::CostToGo => -(c.cost_to_go * end.to_go),
            Critic::PathDistance => -(c.path_distance * end.off_path),
            Critic::Heading => -(c.heading * end.heading_error),
            Critic::Clearance => c.clearance * end.min_clearance.min(c.clearance_cap),
            Critic::Speed => c.speed * end.v,
        }
    }

    /// Each critic's weighted score of `end`.
    ///
    /// ```
    /// use gundamq::control::dwa::{Critic, DwaConfig, RolloutEnd};
    /// let end = RolloutEnd { to_go: 2.0, min_clearance: 1.0, v: 0.5, ..Default::default() };
    /// let c = DwaConfig::default();
    /// let scores = Critic::scores(&end, &c);
    /// assert_eq!(scores[0], (Critic::CostToGo, -2.0 * c.cost_to_go));
    /// // The clearance pays only up to its cap.
    /// assert_eq!(scores[3].1, c.clearance * c.clearance_cap);
    /// assert_eq!(Critic::total(&end, &c), scores.iter().map(|s| s.1).sum::<f64>());
    /// ```
    pub fn scores(end: &RolloutEnd, c: &DwaConfig) -> [(Critic, f64); 5] {
        Critic::ALL.map(|k| (k, k.score(end, c)))
    }

    /// The rollout's score: the critics' scores summed in [`Critic::ALL`]'s order.
    pub fn total(end: &RolloutEnd, c: &DwaConfig) -> f64 {
        let [first, rest @ ..] = Critic::ALL;
        rest.iter().fold(first.score(end, c), |sum, k| sum + k.score(end, c))
    }
}
