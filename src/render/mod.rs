//! Pictures of maps and paths: ASCII for the terminal, SVG for files.

pub mod ascii;
pub mod chart;
pub mod png;
pub mod svg;
pub mod world_svg;

pub use ascii::draw_ascii;
pub use svg::draw_svg;
