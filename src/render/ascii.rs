//! A map and a path as text: `#` blocked, `.` free, `*` path cells (for
//! sampling planners, the cells the straight segments cross), `S` and `G`.

use crate::grid::{supercover, Cell, OccupancyGrid};

/// Draws the grid top row first, with the path's cells marked.
pub fn draw_ascii(grid: &OccupancyGrid, path: &[Cell], start: Cell, goal: Cell) -> String {
    let mut on_path = vec![false; grid.len()];
    for pair in path.windows(2) {
        supercover(pair[0], pair[1], |c| {
            if grid.contains(c) {
                on_path[grid.index(c)] = true;
            }
            true
        });
    }
    let mut out = String::with_capacity((grid.width() + 1) * grid.height());
    for y in (0..grid.height()).rev() {
        for x in 0..grid.width() {
            let c = Cell::new(x, y);
            out.push(match () {
                _ if c == start => 'S',
                _ if c == goal => 'G',
                _ if grid.is_blocked(c) => '#',
                _ if on_path[grid.index(c)] => '*',
                _ => '.',
            });
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_rows_top_first_with_the_path() {
        let mut g = OccupancyGrid::new(3, 2, 1.0).unwrap();
        g.set_blocked(Cell::new(1, 1), true);
        let path = [Cell::new(0, 0), Cell::new(1, 0), Cell::new(2, 0), Cell::new(2, 1)];
        assert_eq!(draw_ascii(&g, &path, path[0], path[3]), ".#G\nS**\n");
    }
}
