//! Watching an episode again: its recorded [`Timeline`] (the static world
//! once, then every step's robot, moving obstacles, plans and events), the
//! timeline file, and the self-contained HTML viewer that plays timelines
//! side by side.

pub mod file;
pub mod gif;
pub mod html;
pub mod mcap;
pub mod recorder;
pub mod timeline;

pub use recorder::Recorder;
pub use timeline::{Event, EventKind, Frame, Header, Timeline};
