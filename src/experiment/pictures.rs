//! Trajectory pictures of comparison runs: every method's path over one
//! scenario in each mode (dashed: grid mode), obstacles that appear during
//! the run in red, as in the paper's Figs. 3 and 5.

use super::compare::Method;
use super::suite::ScenarioSpec;
use crate::env::Mode;
use crate::episode::EpisodeRecord;
use crate::render::world_svg::{draw_world_svg, Trail, WorldPicture, PALETTE};
use crate::scenario::{Phases, PlacedShape, Scenario};
use crate::sim::GridWorld;
use crate::Result;

/// The obstacles of `s` that appear after the start, where they stand.
pub fn appeared_obstacles(s: &Scenario) -> Vec<PlacedShape> {
    s.moving
        .iter()
        .filter(|m| m.appear > 0.0)
        .map(|m| PlacedShape {
            shape: m.shape.clone(),
            position: m.script.start(),
            angle: m.angle,
        })
        .collect()
}

/// The SVG of `seed`'s trajectories of every method and mode over the
/// scenario (its scripts' phases as the run set them: `phases`).
pub fn scenario_svg(
    (spec, phases): (&ScenarioSpec, Option<Phases>),
    records: &[EpisodeRecord],
    methods: &[Method],
    modes: &[Mode],
    seed: u64,
) -> Result<String> {
    let scenario = spec.scenario_with(seed, phases)?;
    let mut trails = Vec::new();
    for (i, method) in methods.iter().enumerate() {
        for &mode in modes {
            if let Some(r) = records
                .iter()
                .find(|r| r.method == *method && r.mode == mode && r.seed == seed)
            {
                trails.push(Trail {
                    points: &r.trajectory,
                    colour: PALETTE[i % PALETTE.len()],
                    dashed: mode == Mode::Grid,
                    label: format!("{} {}{}", method.name(), mode.name(), if r.success { "" } else { " ✗" }),
                    contacts: &r.contacts,
                });
            }
        }
    }
    let appeared = appeared_obstacles(&scenario);
    let title = format!(
        "{} · seed {seed} · dashed: grid mode{}",
        spec.name(),
        if appeared.is_empty() {
            ""
        } else {
            " · red: appeared during the run"
        }
    );
    let until = records
        .iter()
        .filter(|r| r.seed == seed)
        .map(|r| r.sim_time)
        .fold(0.0, f64::max);
    let tracks = obstacle_tracks(&scenario, seed, until)?;
    Ok(draw_world_svg(&WorldPicture {
        scan_hits: &[],
        scenario: &scenario,
        trails: &trails,
        moving: &[],
        appeared: &appeared,
        tracks: &tracks,
        robot: None,
        title: &title,
    }))
}

/// Where the scripts move each obstacle over the first `until` seconds of
/// `seed`'s episode (every 0.25 s), as the grid world runs them: in
/// continuous mode a robot that pushes an obstacle bends its path, so the
/// tracks show the scripts' intent.
fn obstacle_tracks(scenario: &Scenario, seed: u64, until: f64) -> Result<Vec<Vec<[f64; 2]>>> {
    if scenario.moving.is_empty() || until <= 0.0 {
        return Ok(Vec::new());
    }
    // The robot's footprint decides where seeded phases may start the scripts.
    let robot = scenario.robot.load()?;
    let mut world = GridWorld::new(scenario, robot.footprint_radius, seed)?;
    let mut tracks = vec![Vec::new(); scenario.moving.len()];
    loop {
        for (track, p) in tracks.iter_mut().zip(world.obstacle_positions()) {
            track.extend(p);
        }
        if world.time() >= until {
            break;
        }
        world.advance(0.25);
    }
    Ok(tracks)
}
