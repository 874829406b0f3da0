//! Pictures of maps and paths: ASCII for the terminal, SVG for files.

pub mod ascii;
pub mod chart;
pub mod png;
pub mod svg;
pub mod world_svg;

pub use ascii::draw_ascii;

/// Text made safe for SVG/XML content and attributes.
pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub use svg::draw_svg;
