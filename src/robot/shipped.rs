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

/// The shipped robot `urdf` names when there is no such file: by its file
/// name (`kobuki.urdf`) or by the robot's name alone (`kobuki`).
pub fn shipped(urdf: &Path) -> Option<&'static str> {
    let file = urdf.file_name()?.to_string_lossy();
    ROBOTS
        .iter()
        .find(|(n, _)| *n == file || n.strip_suffix(".urdf") == Some(&file))
        .map(|(_, text)| *text)
}

/// The shipped robots' names, for messages.
pub fn names() -> String {
    let mut names: Vec<&str> = ROBOTS.iter().filter_map(|(n, _)| n.strip_suffix(".urdf")).collect();
    names.sort_unstable();
    names.join(", ")
}

/// Why `urdf` cannot be loaded, when it is neither a file nor a shipped
/// robot's name: the resolved path (absolute, so a world in the working
/// folder says where it looked too) and the shipped names.
pub fn missing(urdf: &Path) -> Option<String> {
    (!urdf.exists() && shipped(urdf).is_none()).then(|| {
        let resolved = std::path::absolute(urdf).unwrap_or_else(|_| urdf.to_path_buf());
        format!(
            "{} is not a file, nor the name of a shipped robot ({}); give a path relative to the world file, or a shipped robot's name",
            resolved.display(),
            names()
        )
    })
}

/// The robot of `urdf`: that file, or the shipped robot it names when the
/// file is not there ([`shipped`]).
pub fn load(urdf: &Path, options: &UrdfOptions) -> Result<DiffDrive> {
    if !urdf.exists() {
        if let Some(text) = shipped(urdf) {
            return parse_urdf(text, urdf, options);
        }
        if let Some(why) = missing(urdf) {
            return Err(crate::Error::invalid("robot.urdf", why));
        }
    }
    DiffDrive::from_urdf_with(urdf, options)
}
