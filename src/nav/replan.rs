//! When the global planner plans again, the same rule in both modes: at
//! once when the robot has no path or its path is blocked (a trigger),
//! but no sooner than `min_interval` after the last plan; and every
//! `period` when replanning is on. With replanning off only a missing
//! path is (re)made.
//!
//! ```
//! use gundamq::nav::ReplanPolicy;
//! let mut policy = ReplanPolicy::new(true, 1.0, 0.0);
//! assert!(policy.due(0.0, true, true)); // no path yet
//! policy.planned(0.0);
//! assert!(!policy.due(0.5, false, false)); // a path, half a period on
//! assert!(policy.due(0.5, true, false)); // the path is blocked
//! assert!(policy.due(1.0, false, false)); // a period on
//! ```

/// The replanning rule and its clock.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplanPolicy {
    /// Plan again periodically and on triggers (off: plan once, and again
    /// only when there is no path).
    pub replanning: bool,
    /// Time between periodic plans, s.
    pub period: f64,
    /// The least time between two plans a trigger may ask for, s.
    pub min_interval: f64,
    next_plan: f64,
    earliest: f64,
    plans: usize,
}

impl ReplanPolicy {
    pub fn new(replanning: bool, period: f64, min_interval: f64) -> Self {
        ReplanPolicy {
            replanning,
            period,
            min_interval,
            next_plan: 0.0,
            earliest: 0.0,
            plans: 0,
        }
    }

    /// Whether to plan at `now`: `triggered` when the path is missing or
    /// blocked, `no_path` when there is none to follow.
    pub fn due(&self, now: f64, triggered: bool, no_path: bool) -> bool {
        let triggered = triggered && now >= self.earliest - 1e-9;
        let due = triggered || (self.replanning && now >= self.next_plan - 1e-9);
        due && (self.replanning || self.plans == 0 || no_path)
    }

    /// Records a plan made at `now` (found or not).
    pub fn planned(&mut self, now: f64) {
        self.plans += 1;
        self.next_plan = now + self.period;
        self.earliest = now + self.min_interval;
    }

    /// Plans made so far.
    pub fn plans(&self) -> usize {
        self.plans
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trigger_waits_for_the_least_interval_and_periods_come_on_time() {
        let mut p = ReplanPolicy::new(true, 5.0, 1.0);
        assert!(p.due(0.0, false, false), "the first period is at 0");
        p.planned(0.0);
        assert!(!p.due(0.5, true, true), "a trigger within the least interval waits");
        assert!(p.due(1.0, true, true));
        assert!(!p.due(4.9, false, false));
        assert!(p.due(5.0 - 1e-10, false, false), "on the period, within rounding");
        assert_eq!(p.plans(), 1);
    }

    #[test]
    fn without_replanning_only_a_missing_path_is_made_again() {
        let mut p = ReplanPolicy::new(false, 1.0, 0.0);
        assert!(p.due(0.0, true, true));
        p.planned(0.0);
        assert!(!p.due(10.0, false, false), "no periodic plans");
        assert!(!p.due(10.0, true, false), "a blocked path is followed on");
        assert!(p.due(10.0, true, true), "a missing one is made");
    }
}
