//! Queries over episode records: the success rate, paper SR and means of
//! one (method, mode), computed one way for every table and summary.

use crate::env::Mode;
use crate::episode::{EpisodeRecord, Method};

/// A set of episode records to query by (method, mode).
#[derive(Clone, Copy, Debug)]
pub struct Records<'a> {
    pub all: &'a [EpisodeRecord],
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

impl<'a> Records<'a> {
    pub fn new(all: &'a [EpisodeRecord]) -> Self {
        Records { all }
    }

    /// The episodes of `method` in `mode`, in record order.
    pub fn of(&self, method: Method, mode: Mode) -> impl Iterator<Item = &'a EpisodeRecord> + 'a {
        self.all.iter().filter(move |r| r.method == method && r.mode == mode)
    }

    pub fn episodes(&self, method: Method, mode: Mode) -> usize {
        self.of(method, mode).count()
    }

    pub fn successes(&self, method: Method, mode: Mode) -> usize {
        self.of(method, mode).filter(|r| r.success).count()
    }

    /// The share of successful episodes (0 when there are none).
    pub fn success(&self, method: Method, mode: Mode) -> f64 {
        self.successes(method, mode) as f64 / self.episodes(method, mode).max(1) as f64
    }

    /// The mean of `f` over every episode (0 when there are none).
    pub fn mean(&self, method: Method, mode: Mode, f: impl Fn(&EpisodeRecord) -> f64) -> f64 {
        let n = self.episodes(method, mode);
        self.of(method, mode).map(f).sum::<f64>() / n.max(1) as f64
    }

    /// The sum of `f` over the episodes.
    pub fn total(&self, method: Method, mode: Mode, f: impl Fn(&EpisodeRecord) -> usize) -> usize {
        self.of(method, mode).map(f).sum()
    }

    /// The mean paper SR (valid-progress reading; 1 on success).
    pub fn paper_sr(&self, method: Method, mode: Mode) -> f64 {
        self.mean(method, mode, |r| r.paper_sr)
    }

    /// The values of `f` over the successful episodes, where defined.
    pub fn of_successes(&self, method: Method, mode: Mode, f: impl Fn(&EpisodeRecord) -> Option<f64>) -> Vec<f64> {
        self.of(method, mode).filter(|r| r.success).filter_map(f).collect()
    }

    /// The mean of `f` over the successful episodes (`None` without any).
    pub fn mean_of_successes(
        &self,
        method: Method,
        mode: Mode,
        f: impl Fn(&EpisodeRecord) -> Option<f64>,
    ) -> Option<f64> {
        mean(&self.of_successes(method, mode, f))
    }
}

/// The sample standard deviation (`None` below two values).
pub fn std_dev(v: &[f64]) -> Option<f64> {
    let m = mean(v)?;
    (v.len() > 1).then(|| (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Algorithm;

    fn record(method: Method, mode: Mode, success: bool, length: f64) -> EpisodeRecord {
        EpisodeRecord {
            scenario: "s".into(),
            method,
            mode,
            seed: 0,
            success,
            reached: success,
            collisions: 0,
            struck_while_stopped: 0,
            drove_into: 0,
            met: 0,
            appeared: 0,
            paper_sr: if success { 1.0 } else { 0.25 },
            length,
            optimal: Some(10.0),
            ratio: success.then_some(length / 10.0),
            planning_ms: 2.0,
            planning_ms_total: 2.0,
            plans: 1,
            smoothness: 0.0,
            direction_changes: 0,
            mean_jerk: 0.0,
            sim_time: 0.0,
            wall_ms: 0.0,
            final_distance: 0.0,
            trajectory: vec![],
            contacts: vec![],
            appear_delays: vec![],
            timeline: None,
            at_fault: 0,
            traffic: Default::default(),
        }
    }

    #[test]
    fn queries_select_one_method_and_mode() {
        let a = Method::Planner(Algorithm::Astar);
        let (g, c) = (Mode::Grid, Mode::Continuous);
        let all = [
            record(a, g, true, 12.0),
            record(a, g, false, 30.0),
            record(a, g, true, 14.0),
            record(a, c, false, 5.0),
            record(Method::GundamQ, g, true, 20.0),
        ];
        let r = Records::new(&all);
        assert_eq!(r.episodes(a, g), 3);
        assert!((r.success(a, g) - 2.0 / 3.0).abs() < 1e-12);
        assert!((r.paper_sr(a, g) - 2.25 / 3.0).abs() < 1e-12);
        assert_eq!(r.mean_of_successes(a, g, |e| Some(e.length)), Some(13.0));
        assert_eq!(r.success(a, c), 0.0);
        assert_eq!(r.mean_of_successes(a, c, |e| Some(e.length)), None);
        assert_eq!(r.success(Method::Planner(Algorithm::Bfs), g), 0.0);
        assert_eq!(std_dev(&[12.0, 14.0]), Some(2f64.sqrt()));
        assert_eq!(std_dev(&[1.0]), None);
    }
}
