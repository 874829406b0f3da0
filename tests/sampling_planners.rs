//! Discrete RRT and RRT*: every edge's cells are free (checked by an
//! independent segment–square clip over all cells), seeds reproduce, and
//! RRT* improves on RRT's cost in aggregate.

mod common;

use common::{random_problem, segment_touches};
use gundamq::grid::{supercover, Cell, Connectivity, OccupancyGrid};
use gundamq::plan::{rrt::Rrt, rrt_star::RrtStar};
use gundamq::plan::{rrt::RrtConfig, rrt_star::RrtStarConfig, Algorithm, GridPlanner, PlanError};
use rand::{Rng, SeedableRng};

fn assert_edges_free(grid: &OccupancyGrid, cells: &[Cell], label: &str) {
    for pair in cells.windows(2) {
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                let c = Cell::new(x, y);
                if grid.is_blocked(c) && segment_touches(pair[0], pair[1], c) {
                    panic!("{label}: edge {} -> {} touches blocked {c}", pair[0], pair[1]);
                }
            }
        }
    }
}

#[test]
fn supercover_visits_exactly_the_cells_a_segment_touches() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for _ in 0..2000 {
        let a = Cell::new(rng.random_range(0..12), rng.random_range(0..12));
        let b = Cell::new(rng.random_range(0..12), rng.random_range(0..12));
        let mut visited = Vec::new();
        supercover(a, b, |c| {
            visited.push(c);
            true
        });
        visited.sort();
        visited.dedup();
        let mut expected = Vec::new();
        for x in 0..12 {
            for y in 0..12 {
                if segment_touches(a, b, Cell::new(x, y)) {
                    expected.push(Cell::new(x, y));
                }
            }
        }
        expected.sort();
        assert_eq!(visited, expected, "{a} -> {b}");
    }
}

#[test]
fn rrt_and_rrt_star_paths_never_touch_an_occupied_cell() {
    let mut solved = [0usize; 2];
    for seed in 0..150u64 {
        let (grid, start, goal) = random_problem(seed);
        for (k, algo) in [Algorithm::Rrt, Algorithm::RrtStar].into_iter().enumerate() {
            let mut planner = algo.planner(Connectivity::Eight, seed);
            match planner.plan(&grid, start, goal) {
                Ok(plan) => {
                    assert_eq!((plan.cells.first(), plan.cells.last()), (Some(&start), Some(&goal)));
                    assert_edges_free(&grid, &plan.cells, &format!("{algo} seed {seed}"));
                    let length = gundamq::metrics::polyline_length(&gundamq::metrics::cell_points(&plan.cells));
                    assert!((length - plan.cost).abs() < 1e-9);
                    solved[k] += 1;
                }
                Err(PlanError::NoPath { .. }) => {}
                Err(e) => panic!("{algo} seed {seed}: {e}"),
            }
        }
    }
    assert!(solved.iter().all(|&n| n > 60), "{solved:?}");
}

#[test]
fn sampling_planners_find_paths_where_one_exists_and_reproduce_by_seed() {
    let mut found = [0usize; 2];
    let mut reachable = 0;
    for seed in 0..100u64 {
        let (grid, start, goal) = random_problem(seed);
        if !grid.connected(start, goal, Connectivity::Eight) {
            continue;
        }
        reachable += 1;
        let a = Rrt::new(RrtConfig {
            seed,
            ..Default::default()
        })
        .plan(&grid, start, goal);
        let b = Rrt::new(RrtConfig {
            seed,
            ..Default::default()
        })
        .plan(&grid, start, goal);
        assert_eq!(
            a.as_ref().map(|p| &p.cells),
            b.as_ref().map(|p| &p.cells),
            "seed {seed}"
        );
        found[0] += a.is_ok() as usize;
        let c = RrtStar::new(RrtStarConfig {
            seed,
            ..Default::default()
        })
        .plan(&grid, start, goal);
        let d = RrtStar::new(RrtStarConfig {
            seed,
            ..Default::default()
        })
        .plan(&grid, start, goal);
        assert_eq!(
            c.as_ref().map(|p| &p.cells),
            d.as_ref().map(|p| &p.cells),
            "seed {seed}"
        );
        found[1] += c.is_ok() as usize;
    }
    // Probabilistic completeness with these budgets on ≤ 24×24 grids.
    assert!(
        found.iter().all(|&n| n * 100 >= reachable * 95),
        "{found:?} of {reachable}"
    );
}

#[test]
fn rrt_star_is_shorter_than_rrt_on_an_open_grid() {
    // Obstacle-free 40×40: the straight line is the optimum (any angle).
    let grid = OccupancyGrid::new(40, 40, 1.0).unwrap();
    let (start, goal) = (Cell::new(0, 0), Cell::new(39, 25));
    let optimum = (39f64).hypot(25.0);
    let (mut rrt_sum, mut star_sum) = (0.0, 0.0);
    for seed in 0..20 {
        rrt_sum += Rrt::new(RrtConfig {
            seed,
            ..Default::default()
        })
        .plan(&grid, start, goal)
        .unwrap()
        .cost;
        star_sum += RrtStar::new(RrtStarConfig {
            seed,
            ..Default::default()
        })
        .plan(&grid, start, goal)
        .unwrap()
        .cost;
    }
    let (rrt_mean, star_mean) = (rrt_sum / 20.0, star_sum / 20.0);
    assert!(star_mean < rrt_mean, "RRT* {star_mean} vs RRT {rrt_mean}");
    assert!(star_mean < optimum * 1.1, "RRT* mean {star_mean} vs optimum {optimum}");
}
