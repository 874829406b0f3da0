//! Grid-map files: the MovingAI `.map` format and a plain ASCII format.
//!
//! **MovingAI** (N. Sturtevant, "Benchmarks for Grid-Based Pathfinding",
//! 2012): a header `type octile`, `height H`, `width W`, `map`, then H rows of
//! W characters. `.` and `G` are passable; `@`, `O`, `T`, `S`, `W` are
//! blocked (out of bounds, trees, swamp and water are all treated as walls,
//! as the octile benchmark does). Any other character is an error. The file
//! lists rows top first with (0, 0) at the top-left; gundamq's `y` points up,
//! so file row `r` becomes grid row `H − 1 − r` (see [`movingai_to_cell`]).
//!
//! **ASCII**: rows of `.` (free), `#` (blocked), `S` (start, free) and `G`
//! (goal, free), top row first, every row the same width; blank lines at the
//! end are ignored. At most one `S` and one `G`.
//!
//! [`load_map`] tells the two apart by the first line: `type …` is MovingAI.

use crate::grid::{Cell, OccupancyGrid};
use crate::{Error, Result};
use std::path::Path;

/// A grid with the start and goal the file marks, if any.
#[derive(Clone, Debug, PartialEq)]
pub struct GridMap {
    pub grid: OccupancyGrid,
    pub start: Option<Cell>,
    pub goal: Option<Cell>,
}

/// Converts MovingAI coordinates (x right, y down from the top row) to a
/// gundamq cell (y up from the bottom row) for a map of `height` rows.
pub fn movingai_to_cell(x: usize, y: usize, height: usize) -> Cell {
    Cell::new(x, height - 1 - y)
}

/// Reads a MovingAI or ASCII map file.
pub fn load_map(path: &Path) -> Result<GridMap> {
    let text = crate::io::read_text(path)?;
    // Editors on Windows write a UTF-8 byte-order mark first.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    if text.trim_start().starts_with("type") {
        parse_movingai(text, path)
    } else {
        parse_ascii(text, path)
    }
}

/// Parses a MovingAI `.map`; `path` only names the source in errors.
pub fn parse_movingai(text: &str, path: &Path) -> Result<GridMap> {
    // Editors on Windows write a UTF-8 byte-order mark first.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
    let (width, height) = movingai_header(&mut lines, path)?;
    // Rows are collected as read (top first) rather than allocated from the
    // header, so a header declaring an absurd size cannot exhaust memory.
    let mut top_first: Vec<bool> = Vec::new();
    let mut rows = 0;
    for (no, line) in lines {
        if rows == height {
            if line.trim().is_empty() {
                continue;
            }
            return Err(Error::format(
                path,
                no,
                "map",
                format!("more than the {height} rows the header declares"),
            ));
        }
        rows += 1;
        terrain_row(line, (no, rows), width, path, &mut top_first)?;
    }
    if rows != height {
        return Err(Error::format(
            path,
            0,
            "map",
            format!("found {rows} rows, the header says height {height}"),
        ));
    }
    let blocked: Vec<bool> = top_first.chunks(width).rev().flatten().copied().collect();
    let grid = OccupancyGrid::from_blocked(width, height, 1.0, blocked)
        .map_err(|e| Error::format(path, 0, "map", e.to_string()))?;
    Ok(GridMap {
        grid,
        start: None,
        goal: None,
    })
}

/// Reads the `type octile`, `height`, `width` and `map` lines; returns
/// the width and height.
fn movingai_header<'a>(lines: &mut impl Iterator<Item = (usize, &'a str)>, path: &Path) -> Result<(usize, usize)> {
    let mut header = |field: &str| -> Result<(usize, String)> {
        let (no, line) = lines
            .next()
            .ok_or_else(|| Error::format(path, 0, field, "file ends before the header is complete"))?;
        let mut parts = line.split_whitespace();
        let key = parts.next().unwrap_or("");
        if key != field {
            return Err(Error::format(
                path,
                no,
                field,
                format!("expected a `{field}` line, found `{line}`"),
            ));
        }
        Ok((no, parts.collect::<Vec<_>>().join(" ")))
    };
    let (no, kind) = header("type")?;
    if kind != "octile" {
        return Err(Error::format(
            path,
            no,
            "type",
            format!("only `type octile` maps are supported, found `{kind}`"),
        ));
    }
    let mut number = |field: &str| -> Result<usize> {
        let (no, value) = header(field)?;
        match value.parse::<usize>() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(Error::format(
                path,
                no,
                field,
                format!("expected a positive integer, found `{value}`"),
            )),
        }
    };
    let height = number("height")?;
    let width = number("width")?;
    let (no, rest) = header("map")?;
    if !rest.is_empty() {
        return Err(Error::format(path, no, "map", "the `map` line takes no value"));
    }
    Ok((width, height))
}

/// Appends the blocked flags of map row number `row` (file line `no`).
fn terrain_row(line: &str, (no, row): (usize, usize), width: usize, path: &Path, out: &mut Vec<bool>) -> Result<()> {
    let cells: Vec<char> = line.chars().collect();
    if cells.len() != width {
        return Err(Error::format(
            path,
            no,
            "map",
            format!(
                "row {row} has {} characters, the header says width {width}",
                cells.len()
            ),
        ));
    }
    for (x, ch) in cells.into_iter().enumerate() {
        out.push(match ch {
            '.' | 'G' => false,
            '@' | 'O' | 'T' | 'S' | 'W' => true,
            other => {
                return Err(Error::format(
                    path,
                    no,
                    "map",
                    format!(
                        "unknown terrain `{other}` at column {}; expected one of . G @ O T S W",
                        x + 1
                    ),
                ))
            }
        });
    }
    Ok(())
}

/// Parses the plain ASCII format; `path` only names the source in errors.
pub fn parse_ascii(text: &str, path: &Path) -> Result<GridMap> {
    let rows: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .collect();
    let last = rows.iter().rposition(|(_, l)| !l.trim().is_empty());
    let Some(last) = last else {
        return Err(Error::format(path, 0, "map", "the file holds no rows"));
    };
    let rows = &rows[..=last];
    let height = rows.len();
    let width = rows[0].1.chars().count();
    let mut blocked = vec![false; width * height];
    let (mut start, mut goal) = (None, None);
    for (r, &(no, line)) in rows.iter().enumerate() {
        let n = line.chars().count();
        if n != width {
            return Err(Error::format(
                path,
                no,
                "map",
                format!("row {} has {n} characters, the first row has {width}", r + 1),
            ));
        }
        let y = height - 1 - r;
        for (x, ch) in line.chars().enumerate() {
            let cell = Cell::new(x, y);
            match ch {
                '.' => {}
                '#' => blocked[y * width + x] = true,
                'S' | 'G' => {
                    let slot = if ch == 'S' { &mut start } else { &mut goal };
                    let field = if ch == 'S' { "start" } else { "goal" };
                    if slot.replace(cell).is_some() {
                        return Err(Error::format(
                            path,
                            no,
                            field,
                            format!("more than one `{ch}` in the map"),
                        ));
                    }
                }
                other => {
                    return Err(Error::format(
                        path,
                        no,
                        "map",
                        format!("unknown character `{other}` at column {}; expected . # S G", x + 1),
                    ))
                }
            }
        }
    }
    let grid = OccupancyGrid::from_blocked(width, height, 1.0, blocked)
        .map_err(|e| Error::format(path, 0, "map", e.to_string()))?;
    Ok(GridMap { grid, start, goal })
}

/// Writes a grid in the ASCII format (the inverse of [`parse_ascii`]).
pub fn to_ascii(grid: &OccupancyGrid, start: Option<Cell>, goal: Option<Cell>) -> String {
    let mut out = String::with_capacity((grid.width() + 1) * grid.height());
    for y in (0..grid.height()).rev() {
        for x in 0..grid.width() {
            let c = Cell::new(x, y);
            out.push(if Some(c) == start {
                'S'
            } else if Some(c) == goal {
                'G'
            } else if grid.is_blocked(c) {
                '#'
            } else {
                '.'
            });
        }
        out.push('\n');
    }
    out
}
