//! Batch runs over many problems: the comparison run ([`compare`], the
//! main job) over the embedded suite ([`suite`]), and the MovingAI harness
//! ([`scen`]).

pub mod compare;
pub mod pictures;
pub mod reproduce;
pub mod scen;
pub mod suite;

pub use scen::{parse_scen, run_scen, ScenConfig, ScenProblem, ScenResult, ScenSummary};
