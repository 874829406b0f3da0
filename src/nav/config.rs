//! The navigation stack's settings, every default visible.

use super::planner::SamplingConfig;
use crate::control::dwa::DwaConfig;
use crate::control::pure_pursuit::PurePursuitConfig;
use crate::control::tracker::Forecast;
use crate::control::Follower;
use crate::plan::Algorithm;

/// Execution settings; every default is visible here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavConfig {
    /// Periodic replanning of grid planners, s.
    pub replan_period: f64,
    /// Periodic replanning of RRT / RRT*, s.
    pub sampling_replan_period: f64,
    /// Replan at all (off: plan once and follow blindly).
    pub replanning: bool,
    /// How far ahead a moving obstacle on the path triggers a replan, m.
    pub horizon: f64,
    /// Extra clearance of the emergency stop, m.
    pub stop_margin: f64,
    /// Planning clearance added to the footprint radius, m: the follower
    /// cuts corners between waypoints, so paths keep this much extra room.
    /// (At 0.25 m cells it must stay below 0.25 − radius to keep 1 m corridors open.)
    pub clearance: f64,
    /// The same for RRT / RRT* in continuous mode, whose edges otherwise
    /// graze obstacles at exactly that clearance, m.
    pub sampling_clearance: f64,
    /// Moving obstacles are also marked where their velocity takes them
    /// within this many seconds when grid planners plan, s (0: off).
    pub prediction: f64,
    /// Stop when a moving obstacle is within stopping distance ahead.
    pub emergency_stop: bool,
    /// Line-of-sight smoothing of grid planners' cell paths in continuous
    /// mode ([`crate::plan::smooth_cells`]); off by default so the planners'
    /// own paths are what the robot follows.
    pub smooth: bool,
    pub follower: PurePursuitConfig,
    /// What drives the robot along the path in continuous mode.
    pub local: Follower,
    pub dwa: DwaConfig,
    pub sampling: SamplingConfig,
    /// How far SIPP predicts the tracked obstacles at their estimated
    /// velocity, s; afterwards each is taken to stay where it got to.
    pub sipp_horizon: f64,
    /// The speed SIPP schedules continuous-mode moves at, as a share of
    /// the top speed (turns and acceleration keep the body below it).
    pub sipp_speed: f64,
    /// Continuous mode: when no path gets past the moving obstacles'
    /// look-ahead sweep (`prediction`), plan round them where they are
    /// now and let the local planner keep the robot out of their way: it
    /// advances toward the gap the sweep closes and takes it when it
    /// opens, instead of standing where the plan failed until a whole way
    /// is clear (a barrier that lifts for a few seconds was never passed).
    /// Off: it holds. Grid mode always holds: it has no local planner, and
    /// its one-cell move check let the robot walk into a cart's lane on
    /// such a path and stand there to be struck (measured on the held-out
    /// `crosswalk`).
    pub present_fallback: bool,
    /// Grid mode: SIPP plans on the moving obstacles' **scripted** future
    /// over this many seconds instead of their tracked velocities, and
    /// replans only when its next move is blocked or every 10 s. Not a
    /// navigation method (no robot knows the scripts): an upper bound on
    /// what perfect prediction can buy, to tell a world nothing can cross
    /// from one the trackers' extrapolation fails (`compare --oracle`).
    pub sipp_oracle: Option<f64>,
    /// How the tracker forecasts moving obstacles for the DWA, SIPP and
    /// the safety layer ([`Forecast`]); the look-ahead sweep of the other
    /// planners stays at the measured velocities.
    pub forecast: Forecast,
    /// Where the continuous stack's moving obstacles come from: the
    /// physics world, or the robot's lidar ([`super::perception`]).
    pub perception: super::Perception,
    /// How far SIPP follows a replayed (periodic) obstacle's forecast, s;
    /// afterwards it is taken to be gone (its replay is as good later on,
    /// and the next replan looks again).
    pub replay_horizon: f64,
}

impl Default for NavConfig {
    fn default() -> Self {
        NavConfig {
            replan_period: 1.0,
            sampling_replan_period: 5.0,
            replanning: true,
            horizon: 2.5,
            stop_margin: 0.05,
            clearance: 0.05,
            sampling_clearance: 0.12,
            prediction: 1.0,
            emergency_stop: true,
            smooth: false,
            follower: PurePursuitConfig::default(),
            local: Follower::default(),
            dwa: DwaConfig::default(),
            sampling: SamplingConfig::default(),
            sipp_horizon: 8.0,
            sipp_speed: 0.8,
            present_fallback: true,
            sipp_oracle: None,
            forecast: Forecast::default(),
            perception: super::Perception::GroundTruth,
            replay_horizon: 30.0,
        }
    }
}

impl NavConfig {
    /// How often `algo` replans periodically, s (both modes: a sampling
    /// planner's fresh seed draws a new path each time, and a robot
    /// switching between them every second wanders).
    pub fn replan_period_of(&self, algo: Algorithm) -> f64 {
        if algo.is_sampling() {
            self.sampling_replan_period
        } else {
            self.replan_period
        }
    }

    /// The least time between two plans of `algo` that a trigger (no
    /// path, an obstacle sweeping into the path) may ask for, s: none for
    /// grid search (it is cheap), `replan_period` for a sampling planner,
    /// whose failure spends its whole sample budget and which would
    /// otherwise replan every control period while traffic crosses its path.
    pub fn min_replan_interval(&self, algo: Algorithm) -> f64 {
        if algo.is_sampling() {
            self.replan_period
        } else {
            0.0
        }
    }
}

/// How far ahead `compare --oracle` lets SIPP see the scripts, s.
pub const ORACLE_HORIZON: f64 = 30.0;

/// How often the oracle replans when nothing blocks it, s: its plan is
/// exact up to the sampling, and each plan simulates every script ahead.
pub(crate) const ORACLE_REPLAN: f64 = 10.0;
