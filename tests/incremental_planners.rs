//! D* Lite and Adaptive A* after random cell changes, with the robot moving
//! along its path, must cost exactly what A* from scratch costs.

mod common;

use common::{assert_valid_path, random_problem};
use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
use gundamq::plan::adaptive_astar::AdaptiveAStar;
use gundamq::plan::astar::AStar;
use gundamq::plan::dstar_lite::DStarLite;
use gundamq::plan::{GridPlanner, PlanError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Flips `count` random cells other than `keep`, returning those flipped.
fn flip_random(grid: &mut OccupancyGrid, rng: &mut ChaCha8Rng, count: usize, keep: [Cell; 2]) -> Vec<Cell> {
    let mut changed = Vec::new();
    for _ in 0..count {
        let c = Cell::new(rng.random_range(0..grid.width()), rng.random_range(0..grid.height()));
        if keep.contains(&c) || changed.contains(&c) {
            continue;
        }
        let now = grid.is_blocked(c);
        grid.set_blocked(c, !now);
        changed.push(c);
    }
    changed
}

fn same_outcome(
    label: &str,
    ours: &Result<gundamq::plan::Plan, PlanError>,
    truth: &Result<gundamq::plan::Plan, PlanError>,
) {
    match (ours, truth) {
        (Ok(a), Ok(b)) => assert!((a.cost - b.cost).abs() < 1e-9, "{label}: {} vs A* {}", a.cost, b.cost),
        (Err(PlanError::NoPath { .. }), Err(PlanError::NoPath { .. })) => {}
        (a, b) => panic!("{label}: {a:?} vs A* {b:?}"),
    }
}

#[test]
fn dstar_lite_replans_like_astar_from_scratch() {
    for conn in [Connectivity::Eight, Connectivity::Four] {
        let mut replans = 0;
        for seed in 0..150u64 {
            let (mut grid, start, goal) = random_problem(seed);
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xD5);
            let mut dstar = DStarLite::new(&grid, start, goal, conn).unwrap();
            let mut astar = AStar::new(conn);
            let mut here = start;
            for round in 0..8 {
                let ours = dstar.replan(&grid);
                let truth = astar.plan(&grid, here, goal);
                same_outcome(&format!("{conn:?} seed {seed} round {round}"), &ours, &truth);
                replans += 1;
                let Ok(plan) = ours else { break };
                assert_valid_path(&grid, &plan.cells, here, goal, conn, plan.cost);
                // Walk a few cells (sometimes jump, as a robot re-snapped to
                // the nearest free cell does), then change the world around us.
                here = plan.cells[plan.cells.len().min(rng.random_range(1..=6)) - 1];
                dstar.move_start(here);
                let n = if rng.random_bool(0.3) {
                    rng.random_range(20..=80)
                } else {
                    rng.random_range(1..=6)
                };
                let changed = flip_random(&mut grid, &mut rng, n, [here, goal]);
                dstar.update(&grid, &changed);
            }
            assert_eq!(dstar.restarts(), 0, "{conn:?} seed {seed}: fell back to a fresh search");
        }
        assert!(replans > 600, "{replans}");
    }
}

#[test]
fn adaptive_astar_stays_optimal_as_cells_block_and_free() {
    for conn in [Connectivity::Eight, Connectivity::Four] {
        for seed in 0..150u64 {
            let (mut grid, start, goal) = random_problem(seed);
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xAA);
            let mut adaptive = AdaptiveAStar::new(conn);
            let mut astar = AStar::new(conn);
            let mut here = start;
            for round in 0..8 {
                let ours = adaptive.plan(&grid, here, goal);
                let truth = astar.plan(&grid, here, goal);
                same_outcome(&format!("{conn:?} seed {seed} round {round}"), &ours, &truth);
                if let Ok(plan) = &ours {
                    assert_valid_path(&grid, &plan.cells, here, goal, conn, plan.cost);
                    here = plan.cells[plan.cells.len().min(3) - 1];
                }
                // Sometimes many cells at once, as when a moving
                // obstacle's sweep appears or the planner falls back to
                // the obstacles' present footprint.
                let n = if rng.random_bool(0.3) {
                    rng.random_range(20..=80)
                } else {
                    rng.random_range(1..=6)
                };
                let changed = flip_random(&mut grid, &mut rng, n, [here, goal]);
                adaptive.update(&grid, &changed);
            }
        }
    }
}

#[test]
fn adaptive_astar_learns_fewer_expansions_on_repeated_queries() {
    // A cup open to the west with the goal east of it: octile h pulls A*
    // into the cup's bottom. After one search the learned h knows the cup is
    // a dead end, so the next search from a nearby cell closes fewer
    // cells than plain A* from that cell (a third fewer at least), for the
    // same optimal cost.
    let mut grid = OccupancyGrid::new(60, 60, 1.0).unwrap();
    for t in 10..=50 {
        grid.set_blocked(Cell::new(40, t), true); // bottom of the cup
        grid.set_blocked(Cell::new(t.min(40), 10), true);
        grid.set_blocked(Cell::new(t.min(40), 50), true);
    }
    let goal = Cell::new(55, 30);
    let (first_start, next_start) = (Cell::new(30, 30), Cell::new(29, 30));
    let mut adaptive = AdaptiveAStar::new(Connectivity::Eight);
    adaptive.plan(&grid, first_start, goal).unwrap();
    let learned = adaptive.plan(&grid, next_start, goal).unwrap();
    let plain = AStar::new(Connectivity::Eight).plan(&grid, next_start, goal).unwrap();
    assert!((learned.cost - plain.cost).abs() < 1e-9);
    assert!(
        learned.expansions * 3 < plain.expansions * 2,
        "adaptive {} vs A* {}",
        learned.expansions,
        plain.expansions
    );
}

#[test]
fn dstar_lite_follows_a_moving_block_like_astar() {
    // A 6×12 block slides one cell per step across the straight line while
    // the robot advances along it: many cells free and block at once.
    let (w, h) = (120, 50);
    let goal = Cell::new(110, 25);
    let mut grid = OccupancyGrid::new(w, h, 1.0).unwrap();
    let mut dstar = DStarLite::new(&grid, Cell::new(5, 25), goal, Connectivity::Eight).unwrap();
    let mut astar = AStar::new(Connectivity::Eight);
    let block = |g: &mut OccupancyGrid, top: usize, on: bool| {
        for y in top.saturating_sub(12)..top {
            for x in 60..66 {
                g.set_blocked(Cell::new(x, y), on);
            }
        }
    };
    for k in 0..45usize {
        let top = h - k.min(h - 13);
        let before = grid.clone();
        block(&mut grid, top + 1, false);
        block(&mut grid, top, true);
        let changed: Vec<Cell> = (0..grid.len())
            .filter(|&i| grid.is_blocked_index(i) != before.is_blocked_index(i))
            .map(|i| grid.cell(i))
            .collect();
        let here = Cell::new(5 + k, 25);
        dstar.move_start(here);
        dstar.update(&grid, &changed);
        same_outcome(
            &format!("step {k}"),
            &dstar.replan(&grid),
            &astar.plan(&grid, here, goal),
        );
    }
    // The repair alone got there: the from-scratch safety net never had to.
    assert_eq!(dstar.restarts(), 0);
}

/// A grid of another size than the one D* Lite's search was built on is
/// refused as such (not as an endpoint out of bounds).
#[test]
fn dstar_lite_refuses_a_grid_of_another_size() {
    let grid = OccupancyGrid::new(10, 8, 1.0).unwrap();
    let mut dstar = DStarLite::new(&grid, Cell::new(0, 0), Cell::new(9, 7), Connectivity::Eight).unwrap();
    let other = OccupancyGrid::new(12, 8, 1.0).unwrap();
    let err = dstar.replan(&other).unwrap_err();
    assert_eq!(
        err,
        PlanError::GridChanged {
            width: 12,
            height: 8,
            expected_width: 10,
            expected_height: 8
        }
    );
    assert!(
        err.to_string().contains("12×8") && err.to_string().contains("10×8"),
        "{err}"
    );
    assert!(dstar.replan(&grid).is_ok());
}
