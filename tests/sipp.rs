//! SIPP against independent references: a brute-force time-expanded
//! search over (cell, integer time), sampled disc geometry, and A* on
//! static grids.

mod common;

use common::{explicit_edges, random_problem};
use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
use gundamq::plan::astar::AStar;
use gundamq::plan::sipp::{sipp, MovingDisc, Sipp, SippConfig, TimedPlan, Timeline};
use gundamq::plan::{GridPlanner, PlanError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Integer-time occupancy: `taken[t][cell]` for slots `[t, t + 1)`; after
/// the table every cell is safe.
struct Slots {
    taken: Vec<Vec<bool>>,
}

impl Slots {
    fn safe(&self, grid: &OccupancyGrid, c: Cell, t: usize) -> bool {
        self.taken.get(t).is_none_or(|row| !row[grid.index(c)])
    }
}

/// Earliest integer arrival by forward reachability over (cell, time):
/// wait one slot, or move with duration `d` occupying both cells during
/// `[t, t + d)` and being safe in the new cell at `t + d` (the module's
/// move model, written out slot by slot).
fn brute_force(grid: &OccupancyGrid, slots: &Slots, start: Cell, goal: Cell, cfg: (usize, usize)) -> Option<usize> {
    let (straight, diagonal) = cfg;
    let horizon = slots.taken.len() + grid.len() * diagonal + 4;
    let mut reach = vec![vec![false; grid.len()]; horizon + 1];
    if !slots.safe(grid, start, 0) {
        return None;
    }
    reach[0][grid.index(start)] = true;
    let mut out: Vec<Vec<(usize, f64)>> = vec![Vec::new(); grid.len()];
    for (a, b, cost) in explicit_edges(grid, Connectivity::Eight) {
        out[a].push((b, cost));
    }
    for t in 0..=horizon {
        for i in 0..grid.len() {
            if !reach[t][i] {
                continue;
            }
            let c = grid.cell(i);
            if c == goal {
                return Some(t);
            }
            if t < horizon && slots.safe(grid, c, t + 1) {
                reach[t + 1][i] = true;
            }
            for &(j, cost) in &out[i] {
                let m = grid.cell(j);
                let d = if cost > 1.0 { diagonal } else { straight };
                let clear =
                    (t..t + d).all(|k| slots.safe(grid, c, k) && slots.safe(grid, m, k)) && slots.safe(grid, m, t + d);
                if clear && t + d <= horizon {
                    reach[t + d][j] = true;
                }
            }
        }
    }
    None
}

/// Random constant-velocity discs, sampled at integer times into slots.
fn random_slots(grid: &OccupancyGrid, rng: &mut ChaCha8Rng, until: usize) -> Slots {
    let n = rng.random_range(1..=3);
    let discs: Vec<MovingDisc> = (0..n)
        .map(|_| MovingDisc {
            position: [
                rng.random_range(0.0..grid.width() as f64),
                rng.random_range(0.0..grid.height() as f64),
            ],
            velocity: [rng.random_range(-0.6..0.6), rng.random_range(-0.6..0.6)],
            radius: rng.random_range(0.4..1.2),
        })
        .collect();
    let taken = (0..until)
        .map(|t| {
            (0..grid.len())
                .map(|i| {
                    let c = grid.cell(i);
                    discs.iter().any(|d| {
                        let p = [
                            d.position[0] + d.velocity[0] * t as f64,
                            d.position[1] + d.velocity[1] * t as f64,
                        ];
                        (p[0] - (c.x as f64 + 0.5)).hypot(p[1] - (c.y as f64 + 0.5)) < d.radius
                    })
                })
                .collect()
        })
        .collect();
    Slots { taken }
}

fn timeline_of(grid: &OccupancyGrid, slots: &Slots) -> Timeline {
    let mut timeline = Timeline::new(grid);
    for (t, row) in slots.taken.iter().enumerate() {
        for (i, &taken) in row.iter().enumerate() {
            if taken {
                timeline.block(grid.cell(i), t as f64, t as f64 + 1.0);
            }
        }
    }
    timeline
}

#[test]
fn earliest_arrival_equals_a_brute_force_time_expanded_search() {
    let mut compared = (0, 0);
    for seed in 0..150u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (grid, start, goal) = random_problem(seed % 40);
        // Move durations: unit steps with long diagonals, and 5 : 7 ≈ 1 : √2.
        let durations = if seed % 2 == 0 { (1, 2) } else { (5, 7) };
        let slots = random_slots(&grid, &mut rng, 40);
        let timeline = timeline_of(&grid, &slots);
        let cfg = SippConfig {
            connectivity: Connectivity::Eight,
            straight: durations.0 as f64,
            diagonal: durations.1 as f64,
        };
        let truth = brute_force(&grid, &slots, start, goal, durations);
        match sipp(&grid, &timeline, start, goal, 0.0, &cfg) {
            Ok(plan) => {
                assert_eq!(Some(plan.arrival as usize), truth, "seed {seed}: SIPP {}", plan.arrival);
                assert_eq!(plan.arrival.fract(), 0.0);
                check_schedule(&grid, &slots, &plan);
                compared.0 += 1;
            }
            Err(PlanError::NoPath { .. }) | Err(PlanError::Blocked { .. }) => {
                assert_eq!(truth, None, "seed {seed}: SIPP found nothing")
            }
            Err(e) => panic!("seed {seed}: {e}"),
        }
        compared.1 += 1;
    }
    // The random problems must exercise both answers.
    assert!(compared.0 > 60 && compared.0 < compared.1, "{compared:?}");
}

/// The plan's schedule replayed slot by slot: adjacent moves of the
/// stated durations, every occupied slot safe.
fn check_schedule(grid: &OccupancyGrid, slots: &Slots, plan: &TimedPlan) {
    for i in 0..plan.steps.len() {
        let (here, arrive, leave) = (plan.steps[i].cell, plan.steps[i].time, plan.departure(i));
        assert!(leave >= arrive, "step {i} leaves before it arrives");
        for t in arrive as usize..leave as usize {
            assert!(slots.safe(grid, here, t), "waits in a taken cell {here} at {t}");
        }
        if let Some(next) = plan.steps.get(i + 1) {
            assert!(grid.can_move(here, next.cell, Connectivity::Eight));
            for t in leave as usize..next.time as usize {
                assert!(
                    slots.safe(grid, here, t) && slots.safe(grid, next.cell, t),
                    "moves through a taken slot"
                );
            }
            assert!(slots.safe(grid, next.cell, next.time as usize));
        }
    }
}

/// The distance from `p` to the square of `cell` (side 1).
fn square_distance(p: [f64; 2], cell: Cell, res: f64) -> f64 {
    let lo = [cell.x as f64 * res, cell.y as f64 * res];
    let dx = (lo[0] - p[0]).max(p[0] - lo[0] - res).max(0.0);
    let dy = (lo[1] - p[1]).max(p[1] - lo[1] - res).max(0.0);
    dx.hypot(dy)
}

#[test]
fn predicted_intervals_match_sampled_geometry() {
    let grid = OccupancyGrid::new(16, 12, 0.25).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (now, horizon) = (3.0, 4.0);
    for _ in 0..40 {
        let disc = MovingDisc {
            position: [rng.random_range(0.0..4.0), rng.random_range(0.0..3.0)],
            velocity: [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)],
            radius: rng.random_range(0.1..0.6),
        };
        let timeline = Timeline::predict(&grid, &[disc], now, horizon);
        for i in 0..grid.len() {
            let c = grid.cell(i);
            for k in 0..=800 {
                let tau = horizon * 1.25 * k as f64 / 800.0;
                let moved = tau.min(horizon);
                let p = [
                    disc.position[0] + disc.velocity[0] * moved,
                    disc.position[1] + disc.velocity[1] * moved,
                ];
                let d = square_distance(p, c, 0.25);
                let taken = !timeline.is_safe_at(c, now + tau);
                // Exact up to rounding at the boundary.
                if d < disc.radius - 1e-9 {
                    assert!(taken, "{c} at {tau}: {d} inside {} but safe", disc.radius);
                } else if d > disc.radius + 1e-9 {
                    assert!(!taken, "{c} at {tau}: {d} outside {} but taken", disc.radius);
                }
            }
        }
    }
}

/// `block_disc` takes exactly the cells whose square comes closer than the
/// radius to the centre (the sampled forecast's discs), over its interval.
#[test]
fn a_blocked_disc_takes_the_cells_its_radius_reaches() {
    let grid = OccupancyGrid::new(16, 12, 0.25).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..200 {
        // Centres also beyond the border: only cells on the grid are taken.
        let centre = [rng.random_range(-0.5..4.5), rng.random_range(-0.5..3.5)];
        let radius = rng.random_range(0.05..0.8);
        let mut timeline = Timeline::new(&grid);
        timeline.block_disc(&grid, centre, radius, 2.0, 3.0);
        for i in 0..grid.len() {
            let c = grid.cell(i);
            let d = square_distance(centre, c, 0.25);
            if (d - radius).abs() < 1e-9 {
                continue;
            }
            let inside = d < radius;
            assert_eq!(!timeline.is_safe_at(c, 2.5), inside, "{c}: {d} against {radius}");
            assert!(
                timeline.is_safe_at(c, 1.99) && timeline.is_safe_at(c, 3.0),
                "{c}: outside [2, 3)"
            );
        }
    }
}

#[test]
fn without_traffic_sipp_is_a_star() {
    for seed in 0..60 {
        let (grid, start, goal) = random_problem(seed);
        let a = AStar::new(Connectivity::Eight).plan(&grid, start, goal);
        let s = Sipp::default().plan(&grid, start, goal);
        match (a, s) {
            (Ok(a), Ok(s)) => {
                assert!((a.cost - s.cost).abs() < 1e-9, "seed {seed}: {} vs {}", a.cost, s.cost);
                assert_eq!(s.cells.first(), Some(&start));
                assert_eq!(s.cells.last(), Some(&goal));
            }
            (Err(a), Err(s)) => assert_eq!(a, s),
            (a, s) => panic!("seed {seed}: A* {a:?}, SIPP {s:?}"),
        }
    }
}

#[test]
fn waits_for_a_walker_crossing_a_corridor_and_the_plan_never_touches_it() {
    // A 20 × 3 corridor (0.25 m cells); a walker of radius 0.3 m crosses it
    // at x = 2.5 m, going up at 0.5 m/s from below the floor.
    let res = 0.25;
    let mut grid = OccupancyGrid::new(20, 5, res).unwrap();
    for x in 0..20 {
        grid.set_blocked(Cell::new(x, 0), true);
        grid.set_blocked(Cell::new(x, 4), true);
    }
    let walker = MovingDisc {
        position: [2.5, -0.6],
        velocity: [0.0, 0.5],
        radius: 0.3,
    };
    let timeline = Timeline::predict(&grid, &[walker], 0.0, 10.0);
    let cfg = SippConfig {
        straight: 0.25,
        diagonal: 0.25 * std::f64::consts::SQRT_2,
        ..Default::default()
    };
    let (start, goal) = (Cell::new(0, 2), Cell::new(19, 2));
    let plan = sipp(&grid, &timeline, start, goal, 0.0, &cfg).unwrap();
    // Straight through would take 19 moves = 4.75 s; the walker blocks
    // the middle from about 0.3 s to 3.7 s, so the robot either passes
    // early or waits.
    assert!(plan.arrival >= 4.75 - 1e-9);
    // Replay at fine time steps against the walker itself.
    let mut t = 0.0;
    while t < plan.arrival {
        let p = [
            walker.position[0],
            walker.position[1] + walker.velocity[1] * t.min(10.0),
        ];
        let i = plan.steps.iter().rposition(|s| s.time <= t).unwrap();
        let mut occupied = vec![plan.steps[i].cell];
        if t >= plan.departure(i) {
            occupied.push(plan.steps[i + 1].cell);
        }
        for c in occupied {
            assert!(
                square_distance(p, c, res) >= walker.radius - 1e-9,
                "touches the walker at {t} in {c}"
            );
        }
        t += 0.01;
    }
    // A plan that ignores the walker collides with it.
    let blind = sipp(&grid, &Timeline::new(&grid), start, goal, 0.0, &cfg).unwrap();
    let hits = blind.steps.iter().any(|s| !timeline.is_safe_at(s.cell, s.time));
    assert!(hits, "the crossing must matter for this test");
}

#[test]
fn a_start_taken_now_is_an_error_not_a_panic() {
    let from_corner = |grid: &OccupancyGrid, timeline: &Timeline, goal: Cell, t0: f64| {
        sipp(grid, timeline, Cell::new(0, 0), goal, t0, &SippConfig::default())
    };
    let grid = OccupancyGrid::new(4, 4, 1.0).unwrap();
    let mut timeline = Timeline::new(&grid);
    timeline.block(Cell::new(0, 0), 0.0, 3.0);
    let err = from_corner(&grid, &timeline, Cell::new(3, 3), 1.0).unwrap_err();
    assert!(matches!(err, PlanError::Blocked { which: "start", .. }), "{err}");
    // Released for a move and a half, the robot may leave, but not stay.
    timeline.release(Cell::new(0, 0), 1.0, 1.5);
    assert_eq!(timeline.collisions(Cell::new(0, 0)), &[(2.5, 3.0)]);
    let plan = from_corner(&grid, &timeline, Cell::new(3, 3), 1.0).unwrap();
    assert!(plan.departure(0) <= 1.0 + 1e-9);
    // A goal reachable only by waiting in the released cell past 1.5 s is out.
    let corridor = OccupancyGrid::new(3, 1, 1.0).unwrap();
    let mut t = Timeline::new(&corridor);
    t.block(Cell::new(0, 0), 0.0, 5.0);
    t.block(Cell::new(1, 0), 0.0, 3.0);
    t.release(Cell::new(0, 0), 0.0, 1.0);
    let err = from_corner(&corridor, &t, Cell::new(2, 0), 0.0).unwrap_err();
    assert!(matches!(err, PlanError::NoPath { .. }), "{err}");
}
