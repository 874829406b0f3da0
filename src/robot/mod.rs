//! Robots: the differential-drive model ([`DiffDrive`]), its kinematics, and
//! how it is read from a URDF ([`urdf`], xacro expanded by [`xacro`]) with
//! the limits a controller file states ([`controller_params`]), and the
//! shipped robots ([`shipped`]).

pub mod bounds;
pub mod controller_params;
mod diff_drive;
mod footprint;
pub mod lidar;
pub mod limits;
pub mod shipped;
pub mod urdf;
pub mod xacro;

pub use diff_drive::{DiffDrive, Source, Sources, WheelSpeeds};
pub use limits::{LimitOverrides, Limits};
