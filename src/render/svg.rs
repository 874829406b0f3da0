//! A map and a path as an SVG picture: one square per blocked cell (y up, as
//! in the world frame), the path as a polyline through cell centres, start
//! and goal as discs.

use super::escape;
use crate::grid::{Cell, OccupancyGrid};
use std::fmt::Write;

/// Pixels per cell, shrunk for large maps so the picture stays ≤ ~2000 px.
fn scale(grid: &OccupancyGrid) -> f64 {
    (2000.0 / grid.width().max(grid.height()) as f64).clamp(1.0, 24.0)
}

/// An SVG document of the grid, the path and its end points, with `title`
/// as the caption.
pub fn draw_svg(grid: &OccupancyGrid, path: &[Cell], start: Cell, goal: Cell, title: &str) -> String {
    let s = scale(grid);
    let (w, h) = (grid.width() as f64 * s, grid.height() as f64 * s);
    let caption = 22.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{}" viewBox="0 0 {w} {}">"#,
        h + caption,
        h + caption
    );
    let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white" stroke="black"/>"#);
    // Screen y grows downward; world row y sits at screen row h-1-y.
    let mut blocked = String::new();
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            if grid.is_blocked(Cell::new(x, y)) {
                let sy = (grid.height() - 1 - y) as f64 * s;
                let _ = write!(blocked, "M{} {}h{s}v{s}h-{s}z", x as f64 * s, sy);
            }
        }
    }
    let _ = writeln!(out, r##"<path d="{blocked}" fill="#333"/>"##);
    let centre = |c: Cell| ((c.x as f64 + 0.5) * s, (grid.height() as f64 - 0.5 - c.y as f64) * s);
    if path.len() > 1 {
        let points: Vec<String> = path
            .iter()
            .map(|&c| {
                let (x, y) = centre(c);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(
            out,
            r##"<polyline points="{}" fill="none" stroke="#d62728" stroke-width="{:.2}" stroke-linejoin="round"/>"##,
            points.join(" "),
            (s * 0.3).max(1.0)
        );
    }
    for (c, colour) in [(start, "#2ca02c"), (goal, "#1f77b4")] {
        let (x, y) = centre(c);
        let _ = writeln!(
            out,
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" fill="{colour}"/>"#,
            (s * 0.4).max(2.0)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="4" y="{:.1}" font-family="sans-serif" font-size="14">{}</text>"#,
        h + 16.0,
        escape(title)
    );
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_square_per_blocked_cell_and_a_polyline() {
        let mut g = OccupancyGrid::new(4, 4, 1.0).unwrap();
        g.set_blocked(Cell::new(1, 1), true);
        g.set_blocked(Cell::new(2, 1), true);
        let path = [Cell::new(0, 0), Cell::new(3, 3)];
        let svg = draw_svg(&g, &path, path[0], path[1], "a < b");
        assert_eq!(svg.matches("h24v24h-24z").count(), 2);
        assert!(svg.contains("<polyline") && svg.contains("a &lt; b") && svg.ends_with("</svg>\n"));
    }
}
