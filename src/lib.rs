//! gundamq — a navigation simulator and planner suite for mobile robots.
//!
//! The crate is layered bottom up (each layer imports only those below it):
//! [`grid`] and [`metrics`] (pure data and functions) → [`scenario`] (map
//! sources and generators) and [`plan`] (grid and sampling planners) →
//! [`render`] → [`experiment`] (batch runs such as the MovingAI harness) → the
//! `gundamq` binary, a thin CLI over this library.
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
pub mod io;
pub mod metrics;
pub mod plan;
pub mod render;
pub mod robot;
pub mod scenario;
pub mod sim;

pub use error::{Error, Result};
