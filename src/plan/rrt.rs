//! RRT, the rapidly-exploring random tree (S. M. LaValle, "Rapidly-Exploring
//! Random Trees: A New Tool for Path Planning", TR 98-11, Iowa State, 1998).
//!
//! Each iteration samples a state (the goal with probability `goal_bias`),
//! finds the nearest tree node, steers toward the sample by at most `step`
//! and adds the new state if the edge is free. The first node that can see
//! the goal within `step` ends the search. Generic over [`Space`]; seeded.
//!
//! Invariant: every tree edge, and so every returned path segment, passed
//! [`Space::edge_free`].
//!
//! ```
//! use gundamq::grid::{Cell, OccupancyGrid};
//! use gundamq::plan::{rrt::{Rrt, RrtConfig}, GridPlanner};
//!
//! let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
//! let mut rrt = Rrt::new(RrtConfig { seed: 7, ..RrtConfig::default() });
//! let plan = rrt.plan(&grid, Cell::new(0, 0), Cell::new(29, 29)).unwrap();
//! assert_eq!(plan.cells.last(), Some(&Cell::new(29, 29)));
//! ```

use super::grid_space::GridSpace;
use super::nearest::NearestIndex;
use super::space::Space;
use super::{check_endpoints, GridPlanner, Plan, PlanError};
use crate::grid::{Cell, OccupancyGrid};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// RRT parameters. `step` is in the space's distance unit (cells on a grid).
#[derive(Clone, Debug, PartialEq)]
pub struct RrtConfig {
    pub max_samples: usize,
    pub step: f64,
    pub goal_bias: f64,
    pub seed: u64,
}

impl Default for RrtConfig {
    fn default() -> Self {
        RrtConfig {
            max_samples: 20_000,
            step: 3.0,
            goal_bias: 0.05,
            seed: 0,
        }
    }
}

/// A tree node.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Node<S> {
    pub state: S,
    pub parent: u32,
    pub cost: f64,
}

/// A sampling planner's answer in the space's own states.
#[derive(Clone, Debug, PartialEq)]
pub struct TreePath<S> {
    pub states: Vec<S>,
    pub cost: f64,
    pub tree_size: usize,
    pub samples: usize,
}

/// Follows parents from `leaf` to the root.
pub(crate) fn trace<S: Copy>(nodes: &[Node<S>], leaf: usize) -> Vec<S> {
    let mut states = vec![nodes[leaf].state];
    let mut i = leaf;
    while nodes[i].parent != u32::MAX {
        i = nodes[i].parent as usize;
        states.push(nodes[i].state);
    }
    states.reverse();
    states
}

/// A bucket index over the space's bounds, with buckets one step wide.
pub(crate) fn index_for<S: Space>(space: &S, step: f64) -> NearestIndex {
    let (min, max) = space.bounds();
    NearestIndex::new(min, max, step.max(1e-6))
}

/// Runs RRT in any space.
pub fn rrt<S: Space>(space: &S, start: S::State, goal: S::State, config: &RrtConfig) -> Option<TreePath<S::State>> {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut nodes = vec![Node {
        state: start,
        parent: u32::MAX,
        cost: 0.0,
    }];
    let mut index = index_for(space, config.step);
    index.insert(space.point(&start));
    if start == goal {
        return Some(TreePath {
            states: vec![start],
            cost: 0.0,
            tree_size: 1,
            samples: 0,
        });
    }
    for sample_no in 1..=config.max_samples {
        let target = if rng.random::<f64>() < config.goal_bias {
            goal
        } else {
            space.sample(&mut rng)
        };
        let near = index.nearest(space.point(&target)).expect("tree is never empty");
        let from = nodes[near].state;
        let new = space.steer(&from, &target, config.step);
        if new == from || !space.is_free(&new) || !space.edge_free(&from, &new) {
            continue;
        }
        let cost = nodes[near].cost + space.distance(&from, &new);
        nodes.push(Node {
            state: new,
            parent: near as u32,
            cost,
        });
        index.insert(space.point(&new));
        let leaf = nodes.len() - 1;
        let to_goal = space.distance(&new, &goal);
        if new == goal || (to_goal <= config.step && space.edge_free(&new, &goal)) {
            let mut states = trace(&nodes, leaf);
            let mut total = cost;
            if new != goal {
                states.push(goal);
                total += to_goal;
            }
            return Some(TreePath {
                states,
                cost: total,
                tree_size: nodes.len(),
                samples: sample_no,
            });
        }
    }
    None
}

/// RRT on an occupancy grid through [`GridSpace`].
#[derive(Clone, Debug, Default)]
pub struct Rrt {
    pub config: RrtConfig,
}

impl Rrt {
    pub fn new(config: RrtConfig) -> Self {
        Rrt { config }
    }
}

impl GridPlanner for Rrt {
    fn name(&self) -> &'static str {
        "rrt"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        check_endpoints(grid, start, goal)?;
        let space = GridSpace::new(grid);
        let path = rrt(&space, start, goal, &self.config).ok_or(PlanError::NoPath { start, goal })?;
        Ok(Plan {
            cells: path.states,
            cost: path.cost,
            expansions: path.tree_size,
            time: t0.elapsed(),
        })
    }
}
