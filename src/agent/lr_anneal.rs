//! A linear learning-rate anneal for the end of training (not in the
//! paper, whose Adam rate is constant).
//!
//! Why: late in training the greedy policy of a constant-rate DQN swings
//! between snapshots (a validation curve in docs/design-log.md), so the
//! snapshot kept is a draw from that swing. Lowering the step size at the end is the usual remedy: the
//! weights then settle instead of wandering.
//!
//! ```
//! use gundamq::agent::lr_anneal::LrAnneal;
//! let a = LrAnneal { start: 100, end: 300, final_rate: 1e-4 };
//! assert_eq!(a.rate(1e-3, 50), 1e-3); // before `start`: the base rate
//! assert!((a.rate(1e-3, 200) - 5.5e-4).abs() < 1e-12); // halfway
//! assert_eq!(a.rate(1e-3, 400), 1e-4); // after `end`: the final rate
//! ```

use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Adam's rate is the base rate until environment step `start`, then falls
/// linearly to `final_rate` at step `end` (the run's `--steps`) and stays
/// there.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LrAnneal {
    pub start: usize,
    pub end: usize,
    pub final_rate: f64,
}

impl LrAnneal {
    /// The rate at environment step `step`, from the base rate `base`.
    pub fn rate(&self, base: f64, step: usize) -> f64 {
        if step <= self.start {
            return base;
        }
        if step >= self.end {
            return self.final_rate;
        }
        let f = (step - self.start) as f64 / (self.end - self.start) as f64;
        base + (self.final_rate - base) * f
    }

    /// Checks the values; the error names the field.
    pub fn validate(&self) -> Result<()> {
        if !(self.final_rate.is_finite() && self.final_rate > 0.0 && self.final_rate < 1.0) {
            return Err(Error::invalid("lr_anneal", "the final rate must be in (0, 1)"));
        }
        if self.start >= self.end {
            return Err(Error::invalid(
                "lr_anneal",
                format!("starts at step {} but training ends at {}", self.start, self.end),
            ));
        }
        Ok(())
    }

    /// Whether a run with `a` and one with `b` (over the same base rate)
    /// used the same rate at every step before `step`: a checkpoint taken
    /// at `step` may then be resumed with the other one.
    pub fn agree_before(a: Option<&LrAnneal>, b: Option<&LrAnneal>, step: usize) -> bool {
        let start = |x: Option<&LrAnneal>| x.map_or(usize::MAX, |x| x.start);
        a == b || (start(a) >= step && start(b) >= step)
    }
}

/// `START:FINAL` as the command line and sweep files write it
/// (`160000:1e-4`); the end is the run's `--steps`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LrAnnealSpec {
    pub start: usize,
    pub final_rate: f64,
}

impl std::str::FromStr for LrAnnealSpec {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let err =
            || format!("`{s}` is not START:FINAL (the step the anneal starts at and the final rate: 160000:1e-4)");
        let (start, rate) = s.split_once(':').ok_or_else(err)?;
        let start = start.trim().parse().map_err(|_| err())?;
        let final_rate: f64 = rate.trim().parse().map_err(|_| err())?;
        Ok(LrAnnealSpec { start, final_rate })
    }
}

impl<'de> Deserialize<'de> for LrAnnealSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        String::deserialize(d)?.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rate_is_continuous_and_monotone_through_the_anneal() {
        let a = LrAnneal {
            start: 1000,
            end: 2000,
            final_rate: 1e-4,
        };
        let rates: Vec<f64> = (0..=3000).map(|s| a.rate(1e-3, s)).collect();
        assert!(rates.windows(2).all(|w| w[1] <= w[0] && w[0] - w[1] < 1e-6));
        assert_eq!((rates[1000], rates[2000]), (1e-3, 1e-4));
    }

    #[test]
    fn a_checkpoint_resumes_with_an_anneal_only_if_it_starts_after_the_checkpoint() {
        let at = |start| LrAnneal {
            start,
            end: 5000,
            final_rate: 1e-4,
        };
        assert!(LrAnneal::agree_before(None, Some(&at(3000)), 3000));
        assert!(!LrAnneal::agree_before(None, Some(&at(2999)), 3000));
        assert!(LrAnneal::agree_before(Some(&at(1000)), Some(&at(1000)), 3000));
        // The same start, another end: the rates differed after step 1000.
        let longer = LrAnneal { end: 6000, ..at(1000) };
        assert!(!LrAnneal::agree_before(Some(&at(1000)), Some(&longer), 3000));
        let later = LrAnneal { end: 6000, ..at(4000) };
        assert!(LrAnneal::agree_before(Some(&at(4000)), Some(&later), 3000));
    }

    #[test]
    fn specs_parse_and_bad_ones_say_the_form() {
        let s: LrAnnealSpec = "160000:1e-4".parse().unwrap();
        assert_eq!((s.start, s.final_rate), (160_000, 1e-4));
        for bad in ["1e-4", "x:1e-4", "100:", ""] {
            let e = bad.parse::<LrAnnealSpec>().unwrap_err();
            assert!(e.contains("START:FINAL"), "{e}");
        }
    }
}
