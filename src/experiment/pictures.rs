//! Trajectory pictures of comparison runs: every method's path over one
//! scenario in each mode (dashed: grid mode), obstacles that appear during
//! the run in red, as in the paper's Figs. 3 and 5.

use super::compare::Method;
use super::suite::ScenarioSpec;
use crate::env::Mode;
use crate::episode::EpisodeRecord;
use crate::render::world_svg::{draw_world_svg, Trail, WorldPicture, PALETTE};
use crate::scenario::{PlacedShape, Scenario};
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

/// The SVG of `seed`'s trajectories of every method and mode over the scenario.
pub fn scenario_svg(
    spec: &ScenarioSpec,
    records: &[EpisodeRecord],
    methods: &[Method],
    modes: &[Mode],
    seed: u64,
) -> Result<String> {
    let scenario = spec.scenario(seed)?;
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
    Ok(draw_world_svg(&WorldPicture {
        scenario: &scenario,
        trails: &trails,
        moving: &[],
        appeared: &appeared,
        title: &title,
    }))
}
