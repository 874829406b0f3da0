//! The robots shipped in `robots/`, compiled into the binary, and loading
//! a robot by file name: the file when it is there, else the shipped copy
//! of the same name (so the embedded worlds run anywhere).

use super::urdf::{parse_urdf, UrdfOptions};
use super::DiffDrive;
use crate::Result;
use std::path::Path;

/// Shipped robots by file name.
pub const ROBOTS: [(&str, &str); 3] = [
    (
        "turtlebot3_burger.urdf",
        include_str!("../../robots/turtlebot3_burger.urdf"),
    ),
    ("kobuki.urdf", include_str!("../../robots/kobuki.urdf")),
    ("platform_600.urdf", include_str!("../../robots/platform_600.urdf")),
];

/// The robot of `urdf`: that file, or the shipped robot of the same file
/// name when the file is not there (the error then names the missing file).
pub fn load(urdf: &Path, options: &UrdfOptions) -> Result<DiffDrive> {
    if !urdf.exists() {
        let file = urdf.file_name().map(|f| f.to_string_lossy()).unwrap_or_default();
        if let Some((_, text)) = ROBOTS.iter().find(|(n, _)| *n == file) {
            return parse_urdf(text, urdf, options);
        }
    }
    DiffDrive::from_urdf_with(urdf, options)
}
