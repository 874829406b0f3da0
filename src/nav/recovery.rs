//! The grid robot's recovery behaviour: held where something is coming,
//! it steps aside to the free neighbour nearest the goal, as the
//! continuous robot's local planner does, rather than wait to be struck.

use crate::grid::{Cell, Connectivity, OccupancyGrid};

/// How much longer than the planners' look-ahead a grid robot's evasive
/// step looks for a refuge.
pub const EVADE_LOOK_AHEAD: f64 = 3.0;

/// The neighbour of `here` a move may reach on the static grid (the corner
/// rule) that the first look-ahead layer of `layers` shows free, else the
/// second, nearest `goal` among them.
pub fn evasive_cell(statics: &OccupancyGrid, layers: [&OccupancyGrid; 2], here: Cell, goal: Cell) -> Option<Cell> {
    let d = |c: Cell| (c.x as f64 - goal.x as f64).hypot(c.y as f64 - goal.y as f64);
    let moves = statics.neighbours(here, Connectivity::Eight);
    layers.iter().find_map(|layer| {
        moves
            .iter()
            .map(|&(n, _)| n)
            .filter(|&n| layer.is_free(n))
            .min_by(|&a, &b| d(a).total_cmp(&d(b)))
    })
}
