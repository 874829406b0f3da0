//! Safe Interval Path Planning (Phillips & Likhachev, "SIPP: Safe Interval
//! Path Planning for Dynamic Environments", ICRA 2011).
//!
//! A time-optimal search on a grid whose cells are also occupied, for
//! known stretches of time, by moving obstacles. Each cell's timeline is
//! split into *safe intervals* (maximal stretches with no collision); a
//! search state is a cell and one of its safe intervals, and its `g` is the
//! earliest arrival time in it. Since the robot may wait in a safe cell,
//! the earliest arrival dominates every later one, so the search over
//! (cell, interval) states is complete and optimal in arrival time while
//! staying about as small as a static A*.
//!
//! The move model, stated once and shared by [`sipp`] and its tests:
//!
//! - the robot waits anywhere in a safe interval of its cell, for any time;
//! - a move from `s` to an adjacent cell `m` (the same neighbourhood and
//!   no-corner-cutting rule as grid search) departs at `τ`, lasts `d`
//!   ([`SippConfig::straight`] or [`SippConfig::diagonal`]) and occupies
//!   **both** cells during `[τ, τ + d)`; the robot must also be safe in `m`
//!   at its arrival `τ + d`;
//! - collision intervals are half-open `[from, to)`.
//!
//! Heuristic: the obstacle-free travel time (octile or Manhattan distance
//! in move durations), admissible and consistent, so the first goal state
//! closed has the earliest arrival. A goal safe interval need not last
//! forever: an episode ends on arrival.
//!
//! Moving obstacles enter as [`MovingDisc`]s, a constant-velocity
//! prediction from a tracker's estimate; [`Timeline::predict`] turns them
//! into each cell's collision intervals up to a horizon, after which each
//! obstacle is assumed to stay where the prediction left it (a parked cart
//! stays parked; a walker's later moves are for the next replan).
//!
//! ```
//! use gundamq::grid::{Cell, OccupancyGrid};
//! use gundamq::plan::sipp::{sipp, SippConfig, Timeline};
//!
//! // A 5×1 corridor whose middle cell is taken during [0, 4) s.
//! let grid = OccupancyGrid::new(5, 1, 1.0).unwrap();
//! let mut timeline = Timeline::new(&grid);
//! timeline.block(Cell::new(2, 0), 0.0, 4.0);
//! let plan = sipp(&grid, &timeline, Cell::new(0, 0), Cell::new(4, 0), 0.0, &SippConfig::default()).unwrap();
//! // The robot waits next to it until 4 s (a move takes the cell it
//! // enters from its start), is in it at 5 s and at the goal at 7 s.
//! assert_eq!(plan.arrival, 7.0);
//! assert_eq!(plan.departure(1), 4.0);
//! ```

use super::{check_endpoints, GridPlanner, Plan, PlanError};
use crate::grid::{Cell, Connectivity, OccupancyGrid};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::time::{Duration, Instant};

/// A moving obstacle (or one of the discs covering its outline) predicted
/// at constant velocity: a disc of `radius` (the obstacle's disc plus the
/// robot's footprint radius: a cell is taken while its square comes
/// closer than that to the centre).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MovingDisc {
    /// Centre at the timeline's start time, m.
    pub position: [f64; 2],
    /// Estimated velocity, m/s.
    pub velocity: [f64; 2],
    pub radius: f64,
}

/// Each cell's collision intervals, sorted and disjoint.
#[derive(Clone, Debug)]
pub struct Timeline {
    width: usize,
    collisions: Vec<Vec<(f64, f64)>>,
}

impl Timeline {
    /// A timeline with no collisions on `grid`'s cells.
    pub fn new(grid: &OccupancyGrid) -> Self {
        Timeline {
            width: grid.width(),
            collisions: vec![Vec::new(); grid.len()],
        }
    }

    /// Marks `cell` taken during `[from, to)`, merging with what is there.
    pub fn block(&mut self, cell: Cell, from: f64, to: f64) {
        // NaN or empty intervals mark nothing.
        if to.partial_cmp(&from) != Some(Ordering::Greater) || cell.x >= self.width {
            return;
        }
        let Some(list) = self.collisions.get_mut(cell.y * self.width + cell.x) else {
            return;
        };
        let (mut lo, mut hi) = (from, to);
        list.retain(|&(a, b)| {
            let overlaps = a <= hi && lo <= b;
            if overlaps {
                lo = lo.min(a);
                hi = hi.max(b);
            }
            !overlaps
        });
        let at = list.partition_point(|&(a, _)| a < lo);
        list.insert(at, (lo, hi));
    }

    /// Forgets every collision of `cell`.
    pub fn clear(&mut self, cell: Cell) {
        if let Some(list) = self.collisions.get_mut(cell.y * self.width + cell.x) {
            list.clear();
        }
    }

    /// Marks every cell of `grid` whose square comes closer than `radius`
    /// to `centre` as taken during `[from, to)`: a disc seen at one instant
    /// of a sampled forecast.
    pub fn block_disc(&mut self, grid: &OccupancyGrid, centre: [f64; 2], radius: f64, from: f64, to: f64) {
        let res = grid.resolution();
        let span = |c: f64, n: usize| cell_span(c - radius, c + radius, res, n);
        for y in span(centre[1], grid.height()) {
            for x in span(centre[0], grid.width()) {
                // The square's point nearest the centre.
                let near = |c: f64, i: usize| c.clamp(i as f64 * res, (i + 1) as f64 * res);
                let (dx, dy) = (near(centre[0], x) - centre[0], near(centre[1], y) - centre[1]);
                if dx * dx + dy * dy < radius * radius {
                    self.block(Cell::new(x, y), from, to);
                }
            }
        }
    }

    /// Lets the robot standing in `cell` at `now` leave it: a collision
    /// interval that holds `now` (an obstacle's margin already covers the
    /// robot) is moved to begin `grace` later. Later collisions stay, so
    /// waiting in place is never taken for safe.
    pub fn release(&mut self, cell: Cell, now: f64, grace: f64) {
        if let Some(list) = self.collisions.get_mut(cell.y * self.width + cell.x) {
            list.retain_mut(|(a, b)| {
                if *a <= now && now < *b {
                    *a = now + grace;
                }
                *a < *b
            });
        }
    }

    /// The collision intervals of `cell`, sorted.
    pub fn collisions(&self, cell: Cell) -> &[(f64, f64)] {
        &self.collisions[cell.y * self.width + cell.x]
    }

    /// True when no collision interval of `cell` contains `t`.
    pub fn is_safe_at(&self, cell: Cell, t: f64) -> bool {
        !self.collisions(cell).iter().any(|&(a, b)| a <= t && t < b)
    }

    /// The safe intervals of `cell` from `t0` on: the complement of its
    /// collisions in `[t0, ∞)`.
    pub fn safe_intervals(&self, cell: Cell, t0: f64) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        let mut from = t0;
        for &(a, b) in self.collisions(cell) {
            if b <= from {
                continue;
            }
            if a > from {
                out.push((from, a));
            }
            from = from.max(b);
        }
        if from < f64::INFINITY {
            out.push((from, f64::INFINITY));
        }
        out
    }

    /// The collision timeline of `discs` on `grid` (cells of side
    /// `grid.resolution()`), starting at `now`: a cell is taken while its
    /// square is closer than a disc's radius to the disc's centre moving
    /// at constant velocity until `now + horizon`; from then on each disc
    /// stays where it got to.
    pub fn predict(grid: &OccupancyGrid, discs: &[MovingDisc], now: f64, horizon: f64) -> Self {
        let mut timeline = Timeline::new(grid);
        let res = grid.resolution();
        let horizon = horizon.max(0.0);
        for d in discs {
            let end = [
                d.position[0] + d.velocity[0] * horizon,
                d.position[1] + d.velocity[1] * horizon,
            ];
            let (x0, x1) = (
                d.position[0].min(end[0]) - d.radius,
                d.position[0].max(end[0]) + d.radius,
            );
            let (y0, y1) = (
                d.position[1].min(end[1]) - d.radius,
                d.position[1].max(end[1]) + d.radius,
            );
            // The cells the swept disc's bounding box touches, clamped to the grid.
            for y in cell_span(y0, y1, res, grid.height()) {
                for x in cell_span(x0, x1, res, grid.width()) {
                    let lo = [x as f64 * res, y as f64 * res];
                    let hi = [lo[0] + res, lo[1] + res];
                    let cell = Cell::new(x, y);
                    if let Some((a, b)) = rounded_box_crossing(d.position, d.velocity, horizon, (lo, hi), d.radius) {
                        // Still inside at the horizon: it stays there.
                        let b = if b >= horizon { f64::INFINITY } else { now + b };
                        timeline.block(cell, now + a, b);
                    }
                }
            }
        }
        timeline
    }
}

/// The indices of the cells of side `res` (of `n` along the axis) that
/// the interval `[lo, hi]` touches, clamped to the grid (empty when it
/// lies wholly outside).
fn cell_span(lo: f64, hi: f64, res: f64, n: usize) -> std::ops::Range<usize> {
    let lo = ((lo / res).floor() as i64).max(0);
    let hi = ((hi / res).floor() as i64).min(n as i64 - 1);
    lo as usize..(hi + 1).max(lo) as usize
}

/// The times in `[0, horizon]` at which `p + v t` is closer than `r` to the
/// box `lo..hi`, as one interval (the box grown by `r` is convex). Exact:
/// the grown box is two slabs and four corner discs, each crossed by the
/// line in one interval, and their union is convex.
fn rounded_box_crossing(
    p: [f64; 2],
    v: [f64; 2],
    horizon: f64,
    (lo, hi): ([f64; 2], [f64; 2]),
    r: f64,
) -> Option<(f64, f64)> {
    let mut span: Option<(f64, f64)> = None;
    let mut add = |i: Option<(f64, f64)>| {
        if let Some((a, b)) = i {
            let (a, b) = (a.max(0.0), b.min(horizon));
            if a <= b {
                span = Some(span.map_or((a, b), |(s, e)| (s.min(a), e.max(b))));
            }
        }
    };
    add(box_crossing(p, v, [lo[0] - r, lo[1]], [hi[0] + r, hi[1]]));
    add(box_crossing(p, v, [lo[0], lo[1] - r], [hi[0], hi[1] + r]));
    for c in [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]] {
        add(disc_crossing(p, v, c, r));
    }
    span
}

/// The times at which `p + v t` is strictly inside the box (slab method).
fn box_crossing(p: [f64; 2], v: [f64; 2], lo: [f64; 2], hi: [f64; 2]) -> Option<(f64, f64)> {
    let (mut a, mut b) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..2 {
        if v[k] == 0.0 {
            if p[k] <= lo[k] || p[k] >= hi[k] {
                return None;
            }
        } else {
            let (t0, t1) = ((lo[k] - p[k]) / v[k], (hi[k] - p[k]) / v[k]);
            a = a.max(t0.min(t1));
            b = b.min(t0.max(t1));
        }
    }
    (a < b).then_some((a, b))
}

/// The times at which `p + v t` is closer than `r` to `c`.
fn disc_crossing(p: [f64; 2], v: [f64; 2], c: [f64; 2], r: f64) -> Option<(f64, f64)> {
    let d = [p[0] - c[0], p[1] - c[1]];
    let qa = v[0] * v[0] + v[1] * v[1];
    let qb = 2.0 * (d[0] * v[0] + d[1] * v[1]);
    let qc = d[0] * d[0] + d[1] * d[1] - r * r;
    if qa == 0.0 {
        return (qc < 0.0).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let disc = qb * qb - 4.0 * qa * qc;
    if disc <= 0.0 {
        return None;
    }
    let s = disc.sqrt();
    Some(((-qb - s) / (2.0 * qa), (-qb + s) / (2.0 * qa)))
}

/// Move durations and neighbourhood; defaults are one time unit per
/// straight move (grid mode scales them by its tick).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SippConfig {
    pub connectivity: Connectivity,
    /// Duration of a straight move.
    pub straight: f64,
    /// Duration of a diagonal move.
    pub diagonal: f64,
}

impl Default for SippConfig {
    fn default() -> Self {
        SippConfig {
            connectivity: Connectivity::Eight,
            straight: 1.0,
            diagonal: std::f64::consts::SQRT_2,
        }
    }
}

impl SippConfig {
    /// 8-connected moves of `tick` seconds straight, √2 `tick` diagonal:
    /// a robot crossing a cell in `tick` at constant speed.
    pub fn at_tick(tick: f64) -> Self {
        SippConfig {
            connectivity: Connectivity::Eight,
            straight: tick,
            diagonal: tick * std::f64::consts::SQRT_2,
        }
    }

    fn duration(&self, a: Cell, b: Cell) -> f64 {
        if a.x != b.x && a.y != b.y {
            self.diagonal
        } else {
            self.straight
        }
    }

    /// The obstacle-free travel time from `a` to `b`.
    fn heuristic(&self, a: Cell, b: Cell) -> f64 {
        let (dx, dy) = (a.x.abs_diff(b.x) as f64, a.y.abs_diff(b.y) as f64);
        match self.connectivity {
            Connectivity::Four => (dx + dy) * self.straight,
            Connectivity::Eight => {
                let (lo, hi) = (dx.min(dy), dx.max(dy));
                (hi - lo) * self.straight + lo * self.diagonal.min(2.0 * self.straight)
            }
        }
    }
}

/// One cell of a timed path and when the robot gets there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimedCell {
    pub cell: Cell,
    /// Arrival time.
    pub time: f64,
}

/// A timed path: adjacent cells with their arrival times. The robot waits
/// in cell `i` until [`TimedPlan::departure`]`(i)`.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedPlan {
    pub steps: Vec<TimedCell>,
    /// Arrival time at the goal.
    pub arrival: f64,
    /// Move durations the plan was made with.
    pub config: SippConfig,
    /// (cell, interval) states closed.
    pub expansions: usize,
    pub time: Duration,
}

impl TimedPlan {
    /// When the robot leaves step `i` (its arrival when it does not wait;
    /// the arrival at the goal for the last step).
    pub fn departure(&self, i: usize) -> f64 {
        match self.steps.get(i + 1) {
            Some(next) => next.time - self.config.duration(self.steps[i].cell, next.cell),
            None => self.arrival,
        }
    }

    /// The cells of the path, waits left out.
    pub fn cells(&self) -> Vec<Cell> {
        self.steps.iter().map(|s| s.cell).collect()
    }

    /// The path as a [`Plan`]: its cells and their length in cells.
    pub fn plan(&self) -> Plan {
        let cells = self.cells();
        Plan {
            cost: super::fixed_cost::path_cost(&cells),
            cells,
            expansions: self.expansions,
            time: self.time,
        }
    }
}

#[derive(PartialEq)]
struct Open {
    f: f64,
    g: f64,
    state: usize,
}

impl Eq for Open {}

impl Ord for Open {
    // A min-heap on f, ties to the later arrival (deeper), then the older state.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f)
            .then(self.g.total_cmp(&o.g))
            .then(o.state.cmp(&self.state))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

struct State {
    cell: Cell,
    /// The safe interval's end.
    end: f64,
    g: f64,
    /// The state it was reached from (none for the start).
    parent: Option<usize>,
    closed: bool,
}

/// Plans the earliest arrival from `start` (at time `t0`) to `goal` on
/// `grid`'s free cells avoiding `timeline`'s collisions, under the move
/// model of the module docs.
///
/// Errors: an endpoint outside the grid or statically blocked, the start
/// taken at `t0` ([`PlanError::Blocked`]), or no safe path
/// ([`PlanError::NoPath`]).
pub fn sipp(
    grid: &OccupancyGrid,
    timeline: &Timeline,
    start: Cell,
    goal: Cell,
    t0: f64,
    cfg: &SippConfig,
) -> Result<TimedPlan, PlanError> {
    let clock = Instant::now();
    check_endpoints(grid, start, goal)?;
    let Some(&(_, first_end)) = timeline.safe_intervals(start, t0).first().filter(|(a, _)| *a <= t0) else {
        return Err(PlanError::Blocked {
            which: "start",
            cell: start,
        });
    };
    let mut search = Search {
        grid,
        timeline,
        cfg,
        goal,
        t0,
        states: vec![State {
            cell: start,
            end: first_end,
            g: t0,
            parent: None,
            closed: false,
        }],
        ids: HashMap::new(),
        heap: BinaryHeap::new(),
    };
    // Each cell's safe intervals, computed when first reached.
    let mut intervals_of: HashMap<usize, Vec<(f64, f64)>> = HashMap::new();
    search.ids.insert((grid.index(start), t0.to_bits()), 0);
    search.heap.push(Open {
        f: t0 + cfg.heuristic(start, goal),
        g: t0,
        state: 0,
    });
    let mut expansions = 0;
    while let Some(Open { g, state, .. }) = search.heap.pop() {
        if search.states[state].closed || g > search.states[state].g {
            continue;
        }
        search.states[state].closed = true;
        expansions += 1;
        if search.states[state].cell == goal {
            return Ok(TimedPlan {
                steps: search.steps_to(state),
                arrival: g,
                config: *cfg,
                expansions,
                time: clock.elapsed(),
            });
        }
        search.expand(state, g, &mut intervals_of);
    }
    Err(PlanError::NoPath { start, goal })
}

/// One SIPP search's open list and states: a state is a cell in one of
/// its safe intervals.
struct Search<'a> {
    grid: &'a OccupancyGrid,
    timeline: &'a Timeline,
    cfg: &'a SippConfig,
    goal: Cell,
    t0: f64,
    states: Vec<State>,
    /// (cell index, interval start bits) → state: an interval is named by its start.
    ids: HashMap<(usize, u64), usize>,
    heap: BinaryHeap<Open>,
}

impl Search<'_> {
    /// Opens every safe interval of every neighbour that a move leaving
    /// `state` (reached at `g`) can arrive in before either interval ends.
    fn expand(&mut self, state: usize, g: f64, intervals_of: &mut HashMap<usize, Vec<(f64, f64)>>) {
        let (cell, end) = (self.states[state].cell, self.states[state].end);
        let mut next = Vec::with_capacity(8);
        self.grid
            .for_each_neighbour_xy(cell.x, cell.y, self.cfg.connectivity, |i, x, y, _| {
                next.push((i, Cell::new(x, y)))
            });
        for (index, m) in next {
            let d = self.cfg.duration(cell, m);
            let (timeline, t0) = (self.timeline, self.t0);
            let safe = intervals_of
                .entry(index)
                .or_insert_with(|| timeline.safe_intervals(m, t0));
            for &(a, b) in safe.iter() {
                if a + d > end {
                    break;
                }
                let arrive = g.max(a) + d;
                if arrive > end || arrive >= b {
                    continue;
                }
                self.reach((index, m), (a, b), arrive, state);
            }
        }
    }

    /// Cell `m` (grid index `index`) in its safe interval `(a, b)` reached
    /// at `arrive` from `parent`, when that is earlier than known.
    fn reach(&mut self, (index, m): (usize, Cell), (a, b): (f64, f64), arrive: f64, parent: usize) {
        let states = &mut self.states;
        let id = *self.ids.entry((index, a.to_bits())).or_insert_with(|| {
            states.push(State {
                cell: m,
                end: b,
                g: f64::INFINITY,
                parent: None,
                closed: false,
            });
            states.len() - 1
        });
        if arrive < self.states[id].g {
            self.states[id].g = arrive;
            self.states[id].parent = Some(parent);
            self.heap.push(Open {
                f: arrive + self.cfg.heuristic(m, self.goal),
                g: arrive,
                state: id,
            });
        }
    }

    /// The timed cells from the start to `state`.
    fn steps_to(&self, state: usize) -> Vec<TimedCell> {
        let mut steps = Vec::new();
        let mut s = Some(state);
        while let Some(k) = s {
            steps.push(TimedCell {
                cell: self.states[k].cell,
                time: self.states[k].g,
            });
            s = self.states[k].parent;
        }
        steps.reverse();
        steps
    }
}

/// SIPP as a [`GridPlanner`] on a static grid (no collisions known): a
/// time-optimal A*, so `gundamq plan --algo sipp` answers like A*. The
/// episodes give it the moving obstacles' [`Timeline`] instead.
#[derive(Clone, Debug, Default)]
pub struct Sipp {
    pub config: SippConfig,
}

impl GridPlanner for Sipp {
    fn name(&self) -> &'static str {
        "sipp"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        sipp(grid, &Timeline::new(grid), start, goal, 0.0, &self.config).map(|p| p.plan())
    }
}
