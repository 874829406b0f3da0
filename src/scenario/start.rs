//! Where each moving obstacle starts an episode: its script run ahead by
//! its phase ([`script_phase`]), and under seeded phases never on the
//! robot. A phase that would start an obstacle active at t = 0 within
//! [`START_CLEARANCE`] of the robot's footprint is redrawn from the same
//! seeded stream (up to [`MAX_REDRAWS`] times; a world whose every draw
//! lands there keeps the last), so the redraw is deterministic per seed,
//! the same in both modes, and a seed whose first draw was clear starts as
//! it always did. Seed 0 and `--phases as-written` start as the file
//! writes them.

use super::script::{obstacle_seed, script_phase, script_phase_draw, ScriptState};
use super::Scenario;

/// The gap an obstacle must leave between its bounding disc and the
/// robot's footprint at t = 0, m.
pub const START_CLEARANCE: f64 = 0.3;

/// How many further phases are drawn for an obstacle that starts on the robot.
pub const MAX_REDRAWS: u32 = 32;

/// Obstacle `index`'s script state at the start of an episode of `seed`
/// for a robot of footprint radius `robot_radius` at the scenario's start;
/// `blocked` as in [`ScriptState::advance`].
pub fn start_state(
    scenario: &Scenario,
    index: usize,
    seed: u64,
    robot_radius: f64,
    blocked: &mut dyn FnMut([f64; 2]) -> bool,
) -> ScriptState {
    let m = &scenario.moving[index];
    let limit = scenario.timing.time_limit;
    let run = |phase: f64, blocked: &mut dyn FnMut([f64; 2]) -> bool| {
        let mut state = ScriptState::new(&m.script, obstacle_seed(seed, index));
        state.preroll(&m.script, phase, scenario.timing.dt, blocked);
        state
    };
    let phase = script_phase(&m.script, scenario.phases, seed, index, limit);
    let first = run(phase, blocked);
    // No phase drawn (seed 0, as written, no cycle): as the file writes it.
    if phase <= 0.0 || !m.active(0.0) {
        return first;
    }
    let [sx, sy, _] = scenario.robot.start;
    let reach = m.shape.bounding_radius() + robot_radius + START_CLEARANCE;
    let on_start = |p: [f64; 2]| (p[0] - sx).hypot(p[1] - sy) < reach;
    let mut state = first;
    for attempt in 1..=MAX_REDRAWS {
        if !on_start(state.position) {
            break;
        }
        let phase = script_phase_draw(&m.script, scenario.phases, seed, index, limit, attempt);
        state = run(phase, blocked);
    }
    state
}
