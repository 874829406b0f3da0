//! Episodes: run a controller or a planner in a world and record what happened.

pub mod learned;
pub mod method;
pub mod navigate;
pub mod record;

pub use method::Method;
pub use record::EpisodeRecord;

use crate::control::Controller;
use crate::metrics::mean_second_difference;
use crate::sim::{PhysicsWorld, RobotState};
use crate::{Error, Result};
use serde::Serialize;
use std::fmt::Write;
use std::time::Instant;

/// What an episode came to.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EpisodeSummary {
    /// Within the goal tolerance before the time limit (collisions allowed).
    pub reached: bool,
    /// Reached without any collision: the headline success.
    pub success: bool,
    /// Contact starts involving the robot (rapier collision events).
    pub collisions: usize,
    /// Control steps during which the robot touched something.
    pub collision_steps: usize,
    /// Simulated seconds.
    pub sim_time: f64,
    /// Distance driven, m.
    pub path_length: f64,
    /// Control steps.
    pub steps: usize,
    /// Wall-clock milliseconds for the episode.
    pub wall_ms: f64,
    /// Simulated time over wall time.
    pub real_time_factor: f64,
    /// Mean ‖Δ²a‖ of the measured accelerations, m/s².
    pub mean_jerk: f64,
    /// Distance from the goal at the end, m.
    pub final_distance: f64,
}

/// An episode's trace and summary.
#[derive(Clone, Debug)]
pub struct Episode {
    /// The measured state at t = 0 and after every control step.
    pub states: Vec<RobotState>,
    pub summary: EpisodeSummary,
}

/// Runs `controller` until the goal is reached or the time limit passes.
pub fn run_episode(world: &mut PhysicsWorld, controller: &mut dyn Controller) -> Episode {
    run_episode_observed(world, controller, &mut |_| {})
}

/// [`run_episode`], showing `observe` the world at the start and after
/// every control step (a sensor's reading, a recording).
pub fn run_episode_observed(
    world: &mut PhysicsWorld,
    controller: &mut dyn Controller,
    observe: &mut dyn FnMut(&PhysicsWorld),
) -> Episode {
    let t0 = Instant::now();
    let goal = world.scenario.goal;
    let limit = world.scenario.timing.time_limit;
    let mut states = vec![world.state()];
    let dist = |s: &RobotState| (s.x - goal.position[0]).hypot(s.y - goal.position[1]);
    let mut reached = dist(&states[0]) <= goal.tolerance;
    observe(world);
    while !reached && world.time() < limit - 1e-9 {
        let s = *states.last().expect("non-empty");
        let cmd = controller.command(&s, goal.position, &world.robot);
        world.set_wheel_speeds(cmd);
        let next = world.control_step();
        observe(world);
        reached = dist(&next) <= goal.tolerance;
        states.push(next);
    }
    let wall = t0.elapsed().as_secs_f64();
    let last = *states.last().expect("non-empty");
    let accels: Vec<[f64; 2]> = states.iter().skip(1).map(|s| s.accel).collect();
    let collisions = world.collision_events();
    let summary = EpisodeSummary {
        reached,
        success: reached && collisions == 0,
        collisions,
        collision_steps: states.iter().filter(|s| s.collision).count(),
        sim_time: last.t,
        path_length: states
            .windows(2)
            .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y))
            .sum(),
        steps: states.len() - 1,
        wall_ms: wall * 1e3,
        real_time_factor: if wall > 0.0 { last.t / wall } else { f64::INFINITY },
        mean_jerk: mean_second_difference(&accels),
        final_distance: dist(&last),
    };
    Episode { states, summary }
}

/// The trace header: measured values per control step.
pub const TRACE_HEADER: &str = "t,x,y,theta,v,omega,a,collision,v_lateral,ax,ay,alpha";

/// The trace as CSV, one row per control step (t = 0 first).
pub fn trace_csv(states: &[RobotState]) -> String {
    let mut out = String::from(TRACE_HEADER);
    out.push('\n');
    for s in states {
        let _ = writeln!(
            out,
            "{:.4},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{},{:.6},{:.6},{:.6},{:.6}",
            s.t,
            s.x,
            s.y,
            s.theta,
            s.v,
            s.omega,
            s.a,
            u8::from(s.collision),
            s.v_lateral,
            s.accel[0],
            s.accel[1],
            s.alpha
        );
    }
    out
}

/// Fails when the episode's numbers are not finite (a diverged simulation).
pub fn check_finite(e: &Episode) -> Result<()> {
    if e.states
        .iter()
        .any(|s| ![s.x, s.y, s.theta, s.v, s.omega].iter().all(|v| v.is_finite()))
    {
        return Err(Error::invalid("simulation", "diverged (non-finite robot state)"));
    }
    Ok(())
}
