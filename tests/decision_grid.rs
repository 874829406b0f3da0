//! The decision grid (issue 42): on worlds built from 1 m map cells the
//! learned and greedy methods decide on the map's cells, and their moves
//! are exactly the map grid's 8-connected moves under the corner rule.
//! The references are independent of the decision grid: the map's own
//! occupancy grid (the generator's cells, before any rasterization) and a
//! breadth-first search on it.

use gundamq::env::{ContinuousEnv, DecisionGrid, Env, GridEnv, ObservationConfig, RewardConfig};
use gundamq::grid::{Cell, Connectivity, OccupancyGrid, MOVES_8};
use gundamq::robot::DiffDrive;
use gundamq::scenario::{generated, MapFamily, Scenario};
use std::collections::VecDeque;
use std::path::Path;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn robot(name: &str) -> DiffDrive {
    DiffDrive::from_urdf(&repo().join("robots").join(name)).unwrap()
}

fn env(s: &Scenario, r: &DiffDrive) -> GridEnv {
    GridEnv::new(s, r, ObservationConfig::default(), RewardConfig::default()).unwrap()
}

/// Every move from every free map cell: legal on the decision grid iff the
/// map grid allows it (target free and inside, both side cells free for a
/// diagonal), for two robots' footprints and several maps.
#[test]
fn decision_moves_are_the_map_grids_moves() {
    for urdf in ["kobuki.urdf", "turtlebot3_burger.urdf"] {
        let r = robot(urdf);
        for seed in 0..6 {
            let map = MapFamily::Random.grid(20, 0.2, seed).unwrap();
            let s = generated(MapFamily::Random, 20, 0.2, seed, urdf).unwrap();
            assert_eq!(s.decision_cell, Some(1.0));
            let e = env(&s, &r);
            let (fine, d) = (&e.world().static_grid, e.decisions());
            assert_eq!((d.factor, d.width(), d.height()), (4, 20, 20));
            assert_eq!(d.occupancy.blocked_flags(), map.blocked_flags(), "{urdf} seed {seed}");
            for y in 0..20 {
                for x in 0..20 {
                    let c = Cell::new(x, y);
                    if map.is_blocked(c) {
                        continue;
                    }
                    let here = d.waypoint(c).unwrap();
                    for m in MOVES_8 {
                        let to = map.checked_cell(x as i64 + m.dx as i64, y as i64 + m.dy as i64);
                        let expect = to.filter(|&t| map.move_cost(c, t, Connectivity::Eight).is_some());
                        let walk = d.walk(fine, here, m);
                        assert_eq!(walk.is_some(), expect.is_some(), "{urdf} seed {seed} {c:?} {m:?}");
                        if let (Some(w), Some(t)) = (walk, expect) {
                            assert_eq!(d.cell_of(*w.last().unwrap()), t);
                            assert_eq!(w.len(), 4, "a move is one map cell: four fine steps");
                        }
                    }
                }
            }
        }
    }
}

/// Breadth-first search on the map grid (8-connected, corner rule): the
/// fewest moves from `a` to `b` and one path of them.
fn bfs(map: &OccupancyGrid, a: Cell, b: Cell) -> Vec<Cell> {
    let mut prev = vec![None; map.len()];
    let mut queue = VecDeque::from([a]);
    prev[map.index(a)] = Some(a);
    while let Some(c) = queue.pop_front() {
        if c == b {
            break;
        }
        for (n, _) in map.neighbours(c, Connectivity::Eight) {
            if prev[map.index(n)].is_none() {
                prev[map.index(n)] = Some(c);
                queue.push_back(n);
            }
        }
    }
    let mut path = vec![b];
    while *path.last().unwrap() != a {
        path.push(prev[map.index(*path.last().unwrap())].unwrap());
    }
    path.reverse();
    path
}

fn action(from: Cell, to: Cell) -> usize {
    let (dx, dy) = (to.x as i64 - from.x as i64, to.y as i64 - from.y as i64);
    MOVES_8
        .iter()
        .position(|m| m.dx as i64 == dx && m.dy as i64 == dy)
        .unwrap()
}

/// Following the map's BFS path, one decision per map cell reaches the
/// goal in exactly the path's moves, one fine tick per fine step (√2
/// diagonally) on the clock, and the reward's `d` counts map cells.
#[test]
fn a_bfs_path_on_the_map_is_walked_one_decision_per_cell() {
    let r = robot("kobuki.urdf");
    let s = Scenario::load(&repo().join("worlds/maze.toml")).unwrap();
    assert_eq!(s.decision_cell, Some(1.0));
    let mut e = env(&s, &r);
    let d = e.decisions().clone();
    let map = d.occupancy.clone();
    let (_, info) = e.reset(0);
    assert_eq!(info.distance, 24.0, "Manhattan from (1, 1) to (13, 13) in map cells");
    let path = bfs(&map, e.decision_cell(), e.goal_cell());
    let mut ticks = 0.0;
    let mut steps = 0;
    for w in path.windows(2) {
        let (_, info) = e.step(action(w[0], w[1]));
        assert!(!info.collision, "{w:?}");
        assert_eq!(e.decision_cell(), w[1]);
        ticks += 4.0 * gundamq::grid::move_ticks(w[0], w[1]);
        assert!((info.time - ticks * e.tick()).abs() < 1e-6 * ticks.max(1.0));
        assert_eq!(info.reached, w[1] == *path.last().unwrap());
        steps = info.steps;
    }
    assert_eq!(steps, path.len() - 1);
    // From the start, a move into the maze's outer wall is refused: a
    // collision, and the robot stands where it was.
    e.reset(0);
    let here = e.cell();
    let (_, info) = e.step(action(Cell::new(1, 1), Cell::new(0, 0)));
    assert!(info.collision && info.terminated);
    assert_eq!(e.cell(), here);
}

/// Continuous mode drives one decision cell per action: from the maze's
/// start an east move ends about 1 m east, on the next map cell's waypoint.
#[test]
fn a_continuous_cell_move_drives_one_map_cell() {
    let r = robot("kobuki.urdf");
    let s = Scenario::load(&repo().join("worlds/maze.toml")).unwrap();
    let mut e = ContinuousEnv::new(&s, &r, ObservationConfig::default(), RewardConfig::default()).unwrap();
    e.actions = gundamq::env::ActionMeaning::CellMove;
    e.reset(0);
    let start = e.decision_cell();
    let map = e.decisions().occupancy.clone();
    let m = MOVES_8
        .iter()
        .position(|m| {
            let to = map.checked_cell(start.x as i64 + m.dx as i64, start.y as i64 + m.dy as i64);
            m.dy == 0 && to.is_some_and(|t| map.is_free(t))
        })
        .expect("a free neighbour east or west of the start");
    let (_, info) = e.step(m);
    assert!(!info.collision);
    let want = start.x as i64 + MOVES_8[m].dx as i64;
    assert_eq!(e.decision_cell(), Cell::new(want as usize, start.y));
    // The next decision falls due while the robot brakes onto the
    // waypoint 1 m along: most of the way there.
    let x0 = s.robot.start[0];
    let p = e.world().state();
    let moved = (p.x - x0).abs();
    assert!(moved > 0.4 && moved < 1.3, "moved {moved} m on one decision");
}

/// The observation is at the decision cell: the 16-cell window shows the
/// whole 15 m maze, each window cell one map cell.
#[test]
fn the_window_shows_map_cells() {
    let r = robot("kobuki.urdf");
    let s = Scenario::load(&repo().join("worlds/maze.toml")).unwrap();
    let mut e = env(&s, &r);
    e.reset(0);
    let obs = e.observation();
    let w = obs.window;
    let here = e.decision_cell();
    let map = &e.decisions().occupancy;
    let frame = obs.latest();
    for j in 0..w {
        for i in 0..w {
            let (x, y) = (here.x as i64 + i as i64 - 8, here.y as i64 + j as i64 - 8);
            let blocked = map.checked_cell(x, y).is_none_or(|c| map.is_blocked(c));
            assert_eq!(frame[j * w + i] == 1.0, blocked, "window ({i}, {j})");
        }
    }
}

/// The scenario field: a whole number of grid cells, named in the error.
#[test]
fn the_decision_cell_field_is_checked() {
    let base = std::fs::read_to_string(repo().join("worlds/maze.toml")).unwrap();
    let path = repo().join("worlds/maze.toml");
    let with = |extra: &str| Scenario::from_toml(&format!("{base}\n[gundamq]\n{extra}\n"), &path);
    assert_eq!(with("decision_cell = 0.5").unwrap().decision_cell, Some(0.5));
    for (bad, why) in [
        ("decision_cell = 0.3", "whole number"),
        ("decision_cell = -1.0", "decision_cell"),
        ("decision_cell = 40.0", "larger than"),
        ("decision_cel = 1.0", "unknown field"),
    ] {
        let e = with(bad).unwrap_err().to_string();
        assert!(e.contains("maze.toml") && e.contains(why), "{bad}: {e}");
    }
    // A world without a map or field: the footprint's default, a whole
    // number of cells the robot's disc fits in.
    let empty = Scenario::load(&repo().join("worlds/empty.toml")).unwrap();
    assert_eq!(empty.decision_cell, None);
    let r = robot("kobuki.urdf");
    let cell = empty.decision_cell_for(r.footprint_radius);
    assert!(cell >= 2.0 * r.footprint_radius && cell < 2.0 * r.footprint_radius + empty.resolution);
    // A decision cell that is not a whole number of fine cells is refused.
    let fine = OccupancyGrid::new(8, 8, 0.25).unwrap();
    let e = DecisionGrid::new(&fine, 0.6, Cell::new(1, 1)).unwrap_err().to_string();
    assert!(e.contains("gundamq.decision_cell"), "{e}");
}

/// A model trained on one decision cell refuses a world that fixes
/// another, naming both; a card without the field runs on its raster.
#[test]
fn a_model_refuses_another_decision_cell() {
    use gundamq::agent::model::{ModelCard, Policy};
    use gundamq::episode::learned::run_learned;
    let models = repo().join("models");
    let json = std::fs::read_to_string(models.join("gundamq-default.json")).unwrap();
    let weights = std::fs::read(models.join("gundamq-default.bpk")).unwrap();
    let card: ModelCard = serde_json::from_str(&json).unwrap();
    let r = robot("kobuki.urdf");
    let s = Scenario::load(&repo().join("worlds/maze.toml")).unwrap();
    let nav = Default::default();
    let mode = (gundamq::env::Mode::Grid, 0);
    let half = ModelCard {
        decision_cell: Some(0.5),
        ..card.clone()
    };
    let p = Policy::from_parts(
        &serde_json::to_string(&half).unwrap(),
        weights.clone(),
        Path::new("half.bpk"),
    )
    .unwrap();
    let e = run_learned(&s, &r, &p, mode, &nav).unwrap_err().to_string();
    assert!(
        e.contains("decision_cell") && e.contains("1 m") && e.contains("0.5 m"),
        "{e}"
    );
    if card.decision_cell.is_none() {
        let p = Policy::from_parts(&json, weights, Path::new("raster.bpk")).unwrap();
        assert!(run_learned(&s, &r, &p, mode, &nav).is_ok());
    }
}

/// With no moving obstacle the sweep excludes nothing: in both modes the
/// action mask with the sweep is the static one, the moves whose decision
/// cell is free by the map grid's rule. (A sweep that counted the static
/// C-space as moving masked every cell near a wall in continuous mode.)
#[test]
fn without_movers_the_sweep_masks_nothing_in_either_mode() {
    use gundamq::env::observation::{free_moves, free_moves_in};
    use gundamq::env::ActionMeaning;
    let r = robot("kobuki.urdf");
    for seed in 0..4 {
        let s = generated(MapFamily::Random, 20, 0.15, seed, "robots/kobuki.urdf").unwrap();
        let mut grid = env(&s, &r);
        let mut cont = ContinuousEnv::new(&s, &r, ObservationConfig::default(), RewardConfig::default()).unwrap();
        cont.actions = ActionMeaning::CellMove;
        grid.set_sweep_mask(1.0);
        cont.set_sweep_mask(1.0);
        grid.reset(seed);
        cont.reset(seed);
        for _ in 0..6 {
            let (g, c) = (grid.observation(), cont.observation());
            let w = g.window;
            let alone = |o: &gundamq::env::Observation| free_moves_in(o.latest(), w);
            assert_eq!(cont.decision_cell(), grid.decision_cell(), "seed {seed}: the same walk");
            assert_eq!(free_moves(g), alone(g), "seed {seed}: grid");
            assert_eq!(
                free_moves(c),
                alone(c),
                "seed {seed}: continuous at {:?}",
                cont.decision_cell()
            );
            assert_eq!(
                g.sweep_free, c.sweep_free,
                "seed {seed}: the sweep is the same in both modes"
            );
            // The greedy move: the free one nearest the goal, the same in both.
            let a = gundamq::agent::greedy::Greedy::for_env(&grid, None).act(g, grid.decision_cell());
            grid.step(a);
            cont.step(a);
        }
    }
}
