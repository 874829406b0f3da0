//! The memory a run will need, estimated before anything large is
//! allocated, against a stated budget (`--memory-budget`, default
//! [`DEFAULT_BUDGET_GIB`] GiB). The scenario caps bound one episode; the
//! budget bounds what `--jobs` episodes at once add up to.

use crate::episode::EpisodeRecord;
use crate::grid::Cell;
use crate::robot::DiffDrive;
use crate::scenario::Scenario;
use crate::sim::RobotState;
use crate::{Error, Result};

/// The budget when none is given, GiB.
pub const DEFAULT_BUDGET_GIB: f64 = 8.0;

/// Bytes one episode holds per grid cell at its peak: the occupancy,
/// C-space and moving layers, the planners' cost, parent and heap arrays
/// and the rasterizer's scratch: an upper estimate over the largest worlds
/// measured (docs/design-log.md, "Why the defaults are what they are").
pub const BYTES_PER_CELL: u64 = 80;

/// Upper estimate of one episode's peak memory, bytes: its grid, and its
/// stored motion at the time limit (a physics state per control period in
/// continuous mode; a cell per grid tick at top speed in grid mode).
pub fn episode_bytes(scenario: &Scenario, robot: &DiffDrive) -> u64 {
    let (w, h) = scenario.grid_size();
    let t = &scenario.timing;
    let periods = (t.time_limit / t.control_period).ceil() as u64 + 1;
    let ticks = (t.time_limit * robot.limits.max_linear_speed / scenario.resolution).ceil() as u64 + 1;
    let motion = (periods * (size_of::<RobotState>() + 16) as u64).max(ticks * (size_of::<Cell>() + 16) as u64);
    (w * h) as u64 * BYTES_PER_CELL + motion
}

/// Bytes a finished record holds without its trajectory.
pub const RECORD_BYTES: u64 = size_of::<EpisodeRecord>() as u64 + 64;

/// Refuses a run whose `workers` concurrent episodes (the largest
/// scenario's, each) and `episodes` records would need more than
/// `budget_gib`.
pub fn check_budget(largest_episode: u64, workers: usize, episodes: u64, budget_gib: f64) -> Result<()> {
    check_budget_recording(largest_episode, workers, (episodes, 0), budget_gib)
}

/// Upper estimate of one recorded timeline of `scenario`, bytes: a frame
/// per control period at the time limit, each with every moving obstacle.
pub fn timeline_bytes(scenario: &Scenario) -> u64 {
    let t = &scenario.timing;
    let periods = (t.time_limit / t.control_period).ceil() as u64 + 1;
    periods * (96 + 24 * scenario.moving.len() as u64)
}

/// [`check_budget`], with `timelines` bytes of recorded timelines held
/// until the run ends.
pub fn check_budget_recording(
    largest_episode: u64,
    workers: usize,
    (episodes, timelines): (u64, u64),
    budget_gib: f64,
) -> Result<()> {
    let need = largest_episode.saturating_mul(workers as u64) + episodes.saturating_mul(RECORD_BYTES) + timelines;
    let budget = budget_gib * (1u64 << 30) as f64;
    if need as f64 > budget {
        let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
        return Err(Error::invalid(
            "memory budget",
            format!(
                "the run needs about {:.1} GiB ({workers} episode(s) at once of up to {:.1} GiB each, plus \
                 {episodes} records and {:.1} GiB of recorded timelines) and the budget is {budget_gib} GiB; use \
                 fewer --jobs or --record-seeds, a coarser world.resolution or a shorter time_limit, or raise \
                 --memory-budget",
                gib(need),
                gib(largest_episode),
                gib(timelines)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_counts_every_worker() {
        let gib = 1u64 << 30;
        assert!(check_budget(gib, 4, 0, 8.0).is_ok());
        let err = check_budget(3 * gib, 4, 0, 8.0).unwrap_err().to_string();
        assert!(err.contains("12.0 GiB") && err.contains("--memory-budget"), "{err}");
        assert!(check_budget(3 * gib, 4, 0, 16.0).is_ok());
        assert!(check_budget(0, 1, 2_000_000_000, 8.0).is_err());
    }
}
