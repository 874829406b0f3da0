//! Where worlds come from: grid-map files and the seeded map generators.

pub mod generators;
pub mod map_io;

pub use generators::{random_map, static_map, RandomMapConfig, StaticMap};
pub use map_io::{load_map, parse_ascii, parse_movingai, GridMap};
