//! The safety layer under a policy's decided moves in continuous mode
//! (GundamQ and the greedy baselines driving the cell-step controller):
//! the same protection the planners' stack has, applied to a command that
//! a policy, not a path follower, produced.
//!
//! Every control period the tracker observes the moving obstacles
//! ([`Tracker`]: positions and finite-difference velocities, never
//! scripts). The move's own command passes when the robot could still
//! stop safely after it: held for one period and then braked at the
//! robot's acceleration limits, the robot keeps the DWA's margin from
//! every tracked obstacle extrapolated at its estimated velocity over the
//! DWA's horizon, and touches no static obstacle ([`stop_is_clear`]). So
//! a walker crossing far ahead changes nothing, one coming at a robot
//! that stands fails the test, and the grid's decisions keep the robot on
//! their cells. Otherwise the DWA takes over for that period,
//! following the move's segment, and when no arc stays clear it takes
//! the one that stays clear longest, backing off or turning aside out of
//! the way ([`Dwa::choose`]). The emergency stop stays the last resort
//! for a command that drives forward. With the DWA switched off
//! (`--follower pure-pursuit`) only the emergency stop remains, as for the
//! planners.

use super::dwa::{toward, Dwa, DwaConfig};
use super::safety::imminent_collision;
use super::track::Track;
use super::tracker::{Forecast, Tracker};
use crate::grid::DistanceField;
use crate::robot::{DiffDrive, WheelSpeeds};
use crate::scenario::Scenario;
use crate::sim::{PhysicsWorld, Rasterizer, RobotState};
use crate::Result;

pub struct Shield {
    /// The local planner that replaces an unsafe command; `None`: the
    /// emergency stop alone.
    local: Option<(Dwa, DistanceField)>,
    /// Whether the emergency stop is on.
    pub emergency_stop: bool,
    /// Clearance the emergency stop looks ahead beyond the stopping distance, m.
    pub stop_margin: f64,
    tracker: Tracker,
}

impl Shield {
    /// The shield for `scenario`, with the DWA of `dwa` or, for `None`,
    /// the emergency stop alone.
    pub fn new(scenario: &Scenario, dwa: Option<DwaConfig>) -> Result<Self> {
        let local = match dwa {
            Some(c) => Some((
                Dwa::new(c),
                DistanceField::new(Rasterizer::new(scenario, 0.0)?.static_grid()),
            )),
            None => None,
        };
        Ok(Shield {
            local,
            emergency_stop: true,
            stop_margin: 0.05,
            tracker: Tracker::default(),
        })
    }

    /// Forgets the tracks (a new episode).
    pub fn reset(&mut self) {
        self.tracker.reset();
    }

    /// Forecasts the tracked obstacles with `forecast` from now on (and
    /// forgets the tracks).
    pub fn set_forecast(&mut self, forecast: Forecast) {
        self.tracker = Tracker::new(forecast);
    }

    /// The wheel speeds to hold for the next period, given the move's own
    /// body command `nominal` and the route points `ahead` it follows
    /// (after the robot's position).
    pub fn filter(
        &mut self,
        world: &PhysicsWorld,
        s: &RobotState,
        nominal: (f64, f64),
        ahead: &[[f64; 2]],
        robot: &DiffDrive,
    ) -> WheelSpeeds {
        let mut body = nominal;
        if let Some((dwa, field)) = &self.local {
            let tracks: Vec<Track> = self.tracker.observe(world);
            let limit = dwa.clearance_limit(robot.footprint_radius, world.scenario.resolution);
            let clearance = |p: [f64; 2]| field.clearance_within(p, limit);
            let period = world.scenario.timing.control_period;
            if !stop_is_clear(s, nominal, robot, period, &dwa.config, &clearance, &tracks) {
                // The DWA's path starts at the robot.
                let path: Vec<[f64; 2]> = std::iter::once([s.x, s.y]).chain(ahead.iter().copied()).collect();
                body = dwa.choose(s, robot, period, &path, &clearance, &tracks);
            }
        }
        // As for the planners: under the DWA only for a command that
        // drives forward (one that backs away must not be stopped).
        let applies = self.local.is_none() || body.0 > 0.0;
        if self.emergency_stop && applies && imminent_collision(world, s, robot, self.stop_margin) {
            return WheelSpeeds::default();
        }
        robot.wheel_speeds(body.0, body.1)
    }
}

/// Whether the robot, steering from its measured velocity in `s` toward
/// the body command `(v, ω)` for one `period` and then braking, both at
/// its acceleration limits, stays clear
/// of every static obstacle (`static_clearance`, the distance from a point
/// to the nearest) and keeps `config.margin` from every track over
/// `config.horizon` (standing where it stopped for the rest of it).
pub fn stop_is_clear(
    s: &RobotState,
    (v, w): (f64, f64),
    robot: &DiffDrive,
    period: f64,
    config: &DwaConfig,
    static_clearance: &dyn Fn([f64; 2]) -> f64,
    tracks: &[Track],
) -> bool {
    let lim = robot.limits;
    let r = robot.footprint_radius;
    let dt = config.step.min(period).max(1e-3);
    let (mut x, mut y, mut th) = (s.x, s.y, s.theta);
    // From the measured velocity: toward the command at the acceleration
    // limits for one period, then toward rest.
    let (mut t, mut v_now, mut w_now) = (0.0, s.v, s.omega);
    while t < config.horizon - 1e-9 {
        let (v_to, w_to) = if t < period - 1e-9 { (v, w) } else { (0.0, 0.0) };
        v_now = toward(v_now, v_to, lim.max_linear_acceleration * dt);
        w_now = toward(w_now, w_to, lim.max_angular_acceleration * dt);
        x += v_now * dt * th.cos();
        y += v_now * dt * th.sin();
        th += w_now * dt;
        t += dt;
        if v_now != 0.0 && static_clearance([x, y]) < r {
            return false;
        }
        if tracks.iter().any(|o| {
            o.distance_at([x, y], t, r + config.margin)
                .is_some_and(|d| d - r < config.margin)
        }) {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> DiffDrive {
        crate::robot::shipped::load("kobuki.urdf".as_ref(), &Default::default()).unwrap()
    }

    /// A wall across the robot's way is safe exactly while the robot can
    /// still stop short of it: one period at the command, then braking at
    /// its limit, `v·T + v²/2a` (within one integration step).
    #[test]
    fn driving_at_a_wall_is_clear_while_the_stop_fits_before_it() {
        let r = robot();
        let (v, period) = (0.6, 0.1);
        let a = r.limits.max_linear_acceleration;
        let stop = v * period + v * v / (2.0 * a);
        let cfg = DwaConfig::default();
        let s = RobotState {
            v,
            ..Default::default()
        };
        for (gap, clear) in [(stop + 0.05, true), (stop - 0.05, false)] {
            // The wall's face at x = radius + gap: distance from p is face − x.
            let face = r.footprint_radius + gap;
            let wall = move |p: [f64; 2]| face - p[0];
            assert_eq!(
                stop_is_clear(&s, (v, 0.0), &r, period, &cfg, &wall, &[]),
                clear,
                "gap {gap:.3} m against a stop of {stop:.3} m"
            );
        }
    }

    /// A robot standing still is not safe from a walker heading for it,
    /// and is from one walking past out of reach.
    #[test]
    fn standing_still_in_a_walkers_way_is_not_clear() {
        let r = robot();
        let s = RobotState::default();
        let open = |_: [f64; 2]| 10.0;
        let cfg = DwaConfig::default();
        let coming = Track::disc([1.5, 0.0], [-1.0, 0.0], 0.3);
        let passing = Track::disc([1.5, 1.5], [0.0, 1.0], 0.3);
        assert!(!stop_is_clear(&s, (0.0, 0.0), &r, 0.1, &cfg, &open, &[coming]));
        assert!(stop_is_clear(&s, (0.0, 0.0), &r, 0.1, &cfg, &open, &[passing]));
    }

    /// A forklift (1 m × 0.6 m) passing alongside, its side 0.3 m from
    /// the robot's centre: clear against its outline (0.3 − radius ≥ the
    /// margin), not against the disc that bounds it (0.58 m).
    #[test]
    fn a_box_track_is_judged_by_its_outline() {
        let r = robot();
        let s = RobotState::default();
        let open = |_: [f64; 2]| 10.0;
        let cfg = DwaConfig::default();
        let gap = 0.3 - r.footprint_radius;
        assert!(gap > cfg.margin, "the test needs room: {gap}");
        let half: [f64; 2] = [0.5, 0.3];
        let disc = Track::disc([1.5, 0.6], [-0.6, 0.0], half[0].hypot(half[1]));
        let forklift = Track {
            shape: crate::scenario::Shape::Box { half },
            ..disc.clone()
        };
        assert!(stop_is_clear(
            &s,
            (0.0, 0.0),
            &r,
            0.1,
            &cfg,
            &open,
            std::slice::from_ref(&forklift)
        ));
        assert!(!stop_is_clear(&s, (0.0, 0.0), &r, 0.1, &cfg, &open, &[disc]));
        // Turned 90° the same box reaches 0.5 m across: now in the way.
        let turned = Track {
            angle: std::f64::consts::FRAC_PI_2,
            ..forklift
        };
        assert!(!stop_is_clear(&s, (0.0, 0.0), &r, 0.1, &cfg, &open, &[turned]));
    }
}
