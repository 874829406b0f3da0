//! The two worlds an episode can run in.

use serde::{Deserialize, Serialize};

/// Which world an episode runs in: the discrete grid (a cell per tick) or
/// the Rapier physics world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    Grid,
    Continuous,
}

impl Mode {
    /// Both modes, grid first (the order of every table).
    pub const ALL: [Mode; 2] = [Mode::Grid, Mode::Continuous];

    pub fn name(self) -> &'static str {
        match self {
            Mode::Grid => "grid",
            Mode::Continuous => "continuous",
        }
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Mode {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        Mode::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| crate::Error::invalid("mode", format!("unknown mode `{s}`; expected grid or continuous")))
    }
}
