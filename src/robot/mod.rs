//! Robots: the differential-drive model ([`DiffDrive`]), its kinematics, and
//! how it is read from a URDF ([`urdf`]).

mod diff_drive;
pub mod limits;
pub mod urdf;

pub use diff_drive::{DiffDrive, WheelSpeeds};
pub use limits::{LimitOverrides, Limits};
