//! The paper's hierarchical reward (Eq. "R_t"):
//!
//! `R_t = ω_p · η · (d_{t−1} − d_t) + ω_c · R_c − ω_s · β · ‖Δ²a_t‖`
//!
//! with `d` the Manhattan distance to the goal in cells (the paper's; or,
//! with [`ProgressDistance::Geodesic`], the 4-connected path length around
//! the static obstacles, which is the Manhattan distance wherever nothing
//! is in the way), `R_c` the
//! collision penalty (negative on collision, else 0), and
//! `Δ²a_t = a_t − 2a_{t−1} + a_{t−2}`: in continuous mode `a` is the robot
//! body's measured acceleration over the control period (m/s²), in grid
//! mode the cell displacement of the step. The paper's terminal terms are
//! added unweighted: `+goal` on reaching the goal and `+movement` on every
//! other step (its "goal +200, collision −5, movement +0.2").

use serde::Serialize;

/// What the progress term's `d` measures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProgressDistance {
    /// The paper's: Manhattan distance to the goal, through obstacles.
    #[default]
    Manhattan,
    /// The fewest 4-connected moves to the goal on the static C-space grid:
    /// the Manhattan distance measured around the static obstacles (equal
    /// to it in open space). Why: with the straight-line measure a step
    /// back towards the goal pays even when the goal lies behind a wall, so
    /// a policy learns to shuttle in front of concave obstacles, and a
    /// detour that starts by moving away is paid for only by the goal
    /// reward far ahead. A training signal only: the observation is
    /// unchanged, so no search result reaches the policy (DESIGN.md).
    Geodesic,
}

impl ProgressDistance {
    pub const ALL: [ProgressDistance; 2] = [ProgressDistance::Manhattan, ProgressDistance::Geodesic];

    pub fn name(self) -> &'static str {
        match self {
            ProgressDistance::Manhattan => "manhattan",
            ProgressDistance::Geodesic => "geodesic",
        }
    }
}

impl std::str::FromStr for ProgressDistance {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        ProgressDistance::ALL
            .into_iter()
            .find(|d| d.name() == s)
            .ok_or_else(|| {
                crate::Error::invalid(
                    "progress",
                    format!("unknown distance `{s}`; expected manhattan or geodesic"),
                )
            })
    }
}

/// Reward weights and terms; the paper's values as defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct RewardConfig {
    /// Path-progression weight ω_p.
    pub omega_p: f64,
    /// Collision weight ω_c (the paper fixes 0.3).
    pub omega_c: f64,
    /// Smoothness weight ω_s; ω_p + ω_c + ω_s = 1.
    pub omega_s: f64,
    /// Progress intensity η (per cell).
    pub eta: f64,
    /// Smoothness penalty intensity β.
    pub beta: f64,
    /// R_c on a collision.
    pub collision: f64,
    /// Added on reaching the goal.
    pub goal: f64,
    /// Added on every step that neither reaches the goal nor collides.
    pub movement: f64,
    /// What `d` measures (default the paper's Manhattan distance).
    #[serde(default)]
    pub distance: ProgressDistance,
}

impl Default for RewardConfig {
    /// ω_c = 0.3 as in the paper; the paper leaves the split of the other
    /// 0.7 open: ω_p = 0.5, ω_s = 0.2 here; η = β = 1.
    fn default() -> Self {
        RewardConfig {
            omega_p: 0.5,
            omega_c: 0.3,
            omega_s: 0.2,
            eta: 1.0,
            beta: 1.0,
            collision: -5.0,
            goal: 200.0,
            movement: 0.2,
            distance: ProgressDistance::Manhattan,
        }
    }
}

/// One step's reward, term by term.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RewardTerms {
    /// ω_p · η · (d_{t−1} − d_t)
    pub progress: f64,
    /// ω_c · R_c
    pub collision: f64,
    /// −ω_s · β · ‖Δ²a_t‖
    pub smoothness: f64,
    /// +goal or +movement
    pub terminal: f64,
}

impl RewardTerms {
    pub fn total(&self) -> f64 {
        self.progress + self.collision + self.smoothness + self.terminal
    }
}

/// ‖a_t − 2a_{t−1} + a_{t−2}‖ for the last three samples (oldest first).
pub fn second_difference(a: [[f64; 2]; 3]) -> f64 {
    (a[2][0] - 2.0 * a[1][0] + a[0][0]).hypot(a[2][1] - 2.0 * a[1][1] + a[0][1])
}

/// The largest reward magnitude a setting may have: past it, returns
/// leave the range where an `f32` network learns anything.
pub const MAX_REWARD: f64 = 1e6;

impl RewardConfig {
    /// Every setting finite and in range (weights in [0, 1], intensities
    /// ≥ 0, rewards within ±[`MAX_REWARD`]); the error names the field.
    pub fn validate(&self) -> crate::Result<()> {
        let bad = |field: &str, why: String| Err(crate::Error::invalid(format!("reward.{field}"), why));
        for (field, v) in [
            ("omega_p", self.omega_p),
            ("omega_c", self.omega_c),
            ("omega_s", self.omega_s),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return bad(field, format!("must be in [0, 1], got {v}"));
            }
        }
        for (field, v) in [("eta", self.eta), ("beta", self.beta)] {
            if !(v.is_finite() && (0.0..=MAX_REWARD).contains(&v)) {
                return bad(field, format!("must be a finite number in [0, {MAX_REWARD}], got {v}"));
            }
        }
        for (field, v) in [
            ("collision", self.collision),
            ("goal", self.goal),
            ("movement", self.movement),
        ] {
            if !(v.is_finite() && v.abs() <= MAX_REWARD) {
                return bad(field, format!("must be a finite number within ±{MAX_REWARD}, got {v}"));
            }
        }
        Ok(())
    }

    /// The reward of a step that moved the distance `d` from
    /// `d_before` to `d_after` (cells), with the last three `a` samples.
    pub fn step(&self, d_before: f64, d_after: f64, a: [[f64; 2]; 3], collided: bool, reached: bool) -> RewardTerms {
        RewardTerms {
            progress: self.omega_p * self.eta * (d_before - d_after),
            collision: if collided { self.omega_c * self.collision } else { 0.0 },
            smoothness: -self.omega_s * self.beta * second_difference(a),
            terminal: if reached {
                self.goal
            } else if collided {
                0.0
            } else {
                self.movement
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_transitions() {
        let r = RewardConfig::default();
        // One cell closer, straight line at constant displacement: no jerk.
        let t = r.step(10.0, 9.0, [[1.0, 0.0], [1.0, 0.0], [1.0, 0.0]], false, false);
        assert_eq!(
            t,
            RewardTerms {
                progress: 0.5,
                collision: 0.0,
                smoothness: -0.0,
                terminal: 0.2
            }
        );
        assert!((t.total() - 0.7).abs() < 1e-12);
        // A right-angle turn: Δ²a = (0,1) − 2(1,0) + (1,0) = (−1, 1).
        let t = r.step(5.0, 5.0, [[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]], false, false);
        assert!((t.smoothness + 0.2 * 2f64.sqrt()).abs() < 1e-12);
        // A collision: ω_c · (−5), no movement bonus; the goal: +200.
        let t = r.step(5.0, 5.0, [[0.0; 2]; 3], true, false);
        assert_eq!((t.collision, t.terminal), (-1.5, 0.0));
        let t = r.step(1.0, 0.0, [[0.0; 2]; 3], false, true);
        assert_eq!((t.progress, t.terminal), (0.5, 200.0));
        assert!((r.omega_p + r.omega_c + r.omega_s - 1.0).abs() < 1e-12);
    }
}
