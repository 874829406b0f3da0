//! gundamq — a navigation simulator and planner suite for mobile robots.
//!
//! The crate is layered bottom up; each layer imports only those below it
//! (never one above, and no cycle):
//!
//! 1. [`error`] and [`io`] (typed errors, file reading and atomic writing);
//! 2. [`grid`] (occupancy grids, cells, inflation), then [`metrics`] (pure
//!    functions over paths) and [`robot`] (URDF → differential drive, the
//!    shipped robots);
//! 3. [`scenario`] (scenario files, scripts, map files, generators, the
//!    scenario builder) and [`plan`] (grid and sampling planners);
//! 4. [`sim`] (the Rapier world, the grid world, the rasterizer);
//! 5. [`control`] (controllers, the DWA, the tracker and the continuous
//!    stack's safety geometry), then [`nav`] (the navigation stack: global
//!    planner, replan policy, local controller, safety filter, recovery, in
//!    both modes) and [`env`](mod@env) (the RL environment in both modes,
//!    [`env::Mode`]);
//! 6. [`agent`] (the GundamQ network, replay, exploration, the learner and
//!    its checkpoints, models and the policy with its loop escape);
//! 7. [`episode`] (one episode of a planner or a policy in either mode,
//!    recorded the same way: [`episode::EpisodeRecord`], [`episode::Method`]);
//! 8. [`render`] (ASCII, SVG, PNG, charts);
//! 9. [`experiment`] (comparison runs, the MovingAI harness, the training
//!    run and its model selection, the paper's report, one planning query);
//! 10. [`gym`] (the environment as the Python package sees it: scenario
//!     arguments, named observation fields, velocity actions, frames, the
//!     vector environment);
//!
//! and the `gundamq` binary, a thin CLI over this library.
//!
//! ```
//! use gundamq::grid::Connectivity;
//! use gundamq::plan::{astar::AStar, GridPlanner};
//! use gundamq::scenario::generators::{self, StaticMap};
//!
//! let map = generators::static_map(StaticMap::Simple, 0);
//! let plan = AStar::new(Connectivity::Eight)
//!     .plan(&map.grid, map.start, map.goal)
//!     .expect("the simple map is solvable");
//! assert_eq!(plan.cells.first(), Some(&map.start));
//! assert_eq!(plan.cells.last(), Some(&map.goal));
//! ```

pub mod agent;
pub mod control;
pub mod env;
pub mod episode;
pub mod error;
pub mod experiment;
pub mod grid;
pub mod gym;
pub mod io;
pub mod metrics;
pub mod nav;
pub mod plan;
pub mod render;
pub mod replay;
pub mod robot;
pub mod scenario;
pub mod sim;

pub use error::{Error, Result};
