//! Cells, moves and connectivity.

use serde::{Deserialize, Serialize};

/// √2, the cost of a diagonal move.
pub const SQRT_2: f64 = std::f64::consts::SQRT_2;

/// A grid cell; `x` is the column, `y` the row counted upward from the bottom.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Cell {
    pub x: usize,
    pub y: usize,
}

impl Cell {
    pub const fn new(x: usize, y: usize) -> Self {
        Cell { x, y }
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// Which neighbours a cell has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Connectivity {
    /// E, N, W, S at cost 1.
    Four,
    /// The four above plus NE, NW, SW, SE at cost √2. A diagonal move is
    /// allowed only when both orthogonal cells beside it are free (no corner
    /// cutting, the MovingAI/GPPC rule).
    #[default]
    Eight,
}

/// One move to a neighbouring cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Move {
    pub dx: i8,
    pub dy: i8,
    pub cost: f64,
}

impl Move {
    /// True for NE, NW, SW, SE.
    pub const fn is_diagonal(&self) -> bool {
        self.dx != 0 && self.dy != 0
    }
}

/// The 4-connected moves in action order E, N, W, S.
pub const MOVES_4: [Move; 4] = [Move::step(1, 0), Move::step(0, 1), Move::step(-1, 0), Move::step(0, -1)];

/// The 8-connected moves in the action order of DESIGN.md:
/// E, NE, N, NW, W, SW, S, SE.
pub const MOVES_8: [Move; 8] = [
    Move::step(1, 0),
    Move::step(1, 1),
    Move::step(0, 1),
    Move::step(-1, 1),
    Move::step(-1, 0),
    Move::step(-1, -1),
    Move::step(0, -1),
    Move::step(1, -1),
];

impl Move {
    /// The move by `(dx, dy)`, each in −1..=1, with its cost (√2 diagonal).
    pub const fn step(dx: i8, dy: i8) -> Move {
        Move {
            dx,
            dy,
            cost: if dx != 0 && dy != 0 { SQRT_2 } else { 1.0 },
        }
    }
}

impl Connectivity {
    /// The moves of this neighbourhood.
    pub fn moves(self) -> &'static [Move] {
        match self {
            Connectivity::Four => &MOVES_4,
            Connectivity::Eight => &MOVES_8,
        }
    }
}

/// The centres of `cells` of `res` m, in world metres.
pub fn cells_to_points(cells: &[Cell], res: f64) -> Vec<[f64; 2]> {
    cells
        .iter()
        .map(|c| [(c.x as f64 + 0.5) * res, (c.y as f64 + 0.5) * res])
        .collect()
}

/// Ticks a move between neighbours `a` and `b` lasts: one straight, √2
/// diagonally (a stand, `a == b`: one).
pub fn move_ticks(a: Cell, b: Cell) -> f64 {
    if a.x != b.x && a.y != b.y {
        SQRT_2
    } else {
        1.0
    }
}
