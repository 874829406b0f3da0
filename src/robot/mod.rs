//! Robots: the differential-drive model ([`DiffDrive`]), its kinematics, and
//! how it is read from a URDF ([`urdf`]), and the shipped robots
//! ([`shipped`]).

mod diff_drive;
pub mod limits;
pub mod shipped;
pub mod urdf;

pub use diff_drive::{DiffDrive, WheelSpeeds};
pub use limits::{LimitOverrides, Limits};
