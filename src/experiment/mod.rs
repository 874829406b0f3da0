//! Batch runs over many problems: the MovingAI harness ([`scen`]).

pub mod scen;

pub use scen::{parse_scen, run_scen, ScenConfig, ScenProblem, ScenResult, ScenSummary};
