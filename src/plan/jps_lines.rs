//! Jump Point Search's straight jumps, 64 cells at a time (after Harabor &
//! Grastien's block-based jumps, ICAPS 2014): the grid's blocked flags as
//! bit rows, in four orientations (rows and columns, each also mirrored)
//! so that every straight jump is a scan toward higher positions along one
//! line, with its two neighbour lines beside it.

/// One orientation of the grid: `lines` lines of `len` cells, a set bit
/// for a blocked cell; cells past `len` are set (outside counts as
/// blocked), and lines outside `0..lines` read as all blocked.
#[derive(Clone, Debug, Default)]
struct Plane {
    len: usize,
    lines: usize,
    words: usize,
    bits: Vec<u64>,
}

impl Plane {
    /// The plane whose cell `(line, pos)` is `blocked(line, pos)`.
    fn new(lines: usize, len: usize, blocked: impl Fn(usize, usize) -> bool) -> Plane {
        let words = len.div_ceil(64);
        let mut bits = vec![0u64; lines * words];
        for line in 0..lines {
            for k in 0..words {
                let mut w = 0u64;
                for i in 0..64 {
                    let pos = k * 64 + i;
                    if pos >= len || blocked(line, pos) {
                        w |= 1 << i;
                    }
                }
                bits[line * words + k] = w;
            }
        }
        Plane {
            len,
            lines,
            words,
            bits,
        }
    }

    #[inline]
    fn word(&self, line: isize, k: usize) -> u64 {
        if line < 0 || line as usize >= self.lines {
            !0
        } else {
            self.bits[line as usize * self.words + k]
        }
    }

    /// Bits of cells whose predecessor along the line is blocked and which
    /// are themselves free, in word `k` of `line`.
    #[inline]
    fn opened(&self, line: isize, k: usize) -> u64 {
        let w = self.word(line, k);
        // The cell before position 0 lies outside: blocked.
        let carry = if k == 0 { 1 } else { self.word(line, k - 1) >> 63 };
        !w & ((w << 1) | carry)
    }

    /// The first position after `from` along `line` that is a jump point
    /// (a free cell with a forced neighbour on either side line, or
    /// `goal`), or `None` when a blocked cell comes first.
    fn scan(&self, line: usize, from: usize, goal: Option<usize>) -> Option<usize> {
        let l = line as isize;
        let mut pos = from + 1;
        while pos < self.len {
            let (k, off) = (pos / 64, pos % 64);
            let blocked = self.word(l, k) >> off;
            let mut stop = (self.opened(l - 1, k) | self.opened(l + 1, k)) >> off;
            if let Some(g) = goal.filter(|&g| g >= pos && g < (k + 1) * 64) {
                stop |= 1 << (g - pos);
            }
            let (b, f) = (blocked.trailing_zeros(), stop.trailing_zeros());
            if f < b {
                return Some(pos + f as usize);
            }
            if b < 64 {
                return None;
            }
            pos = (k + 1) * 64;
        }
        None
    }
}

/// The grid's blocked flags in the four orientations, and the flags they
/// were built from (a query on the same grid reuses them).
#[derive(Clone, Debug, Default)]
pub(super) struct Lines {
    source: Vec<bool>,
    width: usize,
    height: usize,
    east: Plane,
    west: Plane,
    north: Plane,
    south: Plane,
}

impl Lines {
    /// Rebuilds the planes unless they already hold `blocked` (row-major,
    /// `width` cells a row).
    pub fn update(&mut self, blocked: &[bool], width: usize) {
        if self.width == width && self.source == blocked {
            return;
        }
        let height = blocked.len() / width;
        let at = |x: usize, y: usize| blocked[y * width + x];
        *self = Lines {
            source: blocked.to_vec(),
            width,
            height,
            east: Plane::new(height, width, |y, x| at(x, y)),
            west: Plane::new(height, width, |y, x| at(width - 1 - x, y)),
            north: Plane::new(width, height, at),
            south: Plane::new(width, height, |x, y| at(x, height - 1 - y)),
        };
    }

    /// The jump point a straight jump from `(x, y)` in `(dx, dy)` (one of
    /// them zero) reaches, if any.
    pub fn straight(
        &self,
        (x, y): (usize, usize),
        (dx, dy): (isize, isize),
        goal: (usize, usize),
    ) -> Option<(usize, usize)> {
        let (w, h) = (self.width, self.height);
        let on = |same: bool, g: usize| same.then_some(g);
        match (dx, dy) {
            (1, 0) => self.east.scan(y, x, on(goal.1 == y, goal.0)).map(|p| (p, y)),
            (-1, 0) => self
                .west
                .scan(y, w - 1 - x, on(goal.1 == y, w - 1 - goal.0))
                .map(|p| (w - 1 - p, y)),
            (0, 1) => self.north.scan(x, y, on(goal.0 == x, goal.1)).map(|p| (x, p)),
            _ => self
                .south
                .scan(x, h - 1 - y, on(goal.0 == x, h - 1 - goal.1))
                .map(|p| (x, h - 1 - p)),
        }
    }
}
