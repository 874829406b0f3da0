//! SIPP's timelines: the cells the moving obstacles occupy over time, from
//! the tracker's forecast (a robot's view) or from the scripts themselves
//! (`compare --oracle`, an upper bound no robot can reach).

use super::NavConfig;
use crate::control::track::Track;
use crate::grid::OccupancyGrid;
use crate::plan::sipp::{MovingDisc, Timeline};
use crate::sim::GridWorld;

/// The cells the moving obstacles' scripts really cover over `horizon` s
/// (see [`NavConfig::sipp_oracle`]), sampled finely enough that no
/// obstacle moves more than half a cell between samples or half a
/// `tick`, each sample blocking its cells for a step either side.
pub fn scripted_timeline(gw: &GridWorld, horizon: f64, tick: f64) -> Timeline {
    let res = gw.scenario.resolution;
    let fastest = gw
        .scenario
        .moving
        .iter()
        .map(|m| m.script.max_speed())
        .fold(0.0, f64::max);
    let step = (0.5 * tick).min(0.5 * res / fastest.max(1e-9));
    let mut timeline = Timeline::new(&gw.static_grid);
    gw.scripted_future(horizon, step, |c, t| timeline.block(c, t - step, t + step));
    timeline
}

/// SIPP's timeline of the tracks from `now`: a replayed (periodic) track
/// is sampled along its replay over `cfg.replay_horizon` s, each sample's
/// discs taken for a sample's time either side (samples lie at most half a
/// cell and half a `tick` apart); the rest are predicted at constant
/// velocity over `cfg.sipp_horizon` s ([`Timeline::predict`]).
pub fn forecast_timeline(
    grid: &OccupancyGrid,
    tracks: &[Track],
    radius: f64,
    now: f64,
    tick: f64,
    cfg: &NavConfig,
) -> Timeline {
    let (replayed, extrapolated): (Vec<&Track>, Vec<&Track>) = tracks.iter().partition(|t| t.replay.is_some());
    let mut timeline = Timeline::predict(grid, &moving_discs(extrapolated, radius), now, cfg.sipp_horizon);
    for track in replayed {
        let step = (0.5 * tick).min(0.5 * grid.resolution() / track.speed_bound().max(1e-9));
        let samples = (cfg.replay_horizon / step).ceil() as usize;
        for k in 0..=samples {
            let t = k as f64 * step;
            for (centre, r) in track.at(t).covering_discs() {
                timeline.block_disc(grid, centre, r + radius, now + t - step, now + t + step);
            }
        }
    }
    timeline
}

/// Tracks as SIPP's discs: the discs covering each outline, grown by the
/// robot's radius, moving at the track's velocity.
fn moving_discs<'a>(tracks: impl IntoIterator<Item = &'a Track>, radius: f64) -> Vec<MovingDisc> {
    tracks
        .into_iter()
        .flat_map(|t| {
            t.covering_discs().into_iter().map(|(position, r)| MovingDisc {
                position,
                velocity: t.velocity,
                radius: r + radius,
            })
        })
        .collect()
}
