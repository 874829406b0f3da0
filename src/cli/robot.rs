//! `gundamq robot`: the differential-drive spec derived from a URDF.

use clap::Args;
use gundamq::robot::DiffDrive;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct RobotArgs {
    /// The URDF file (plain URDF; expand xacro first).
    pub file: PathBuf,
    /// Print exactly one JSON object.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: RobotArgs) -> anyhow::Result<()> {
    let r = DiffDrive::from_urdf(&args.file)?;
    if args.json {
        let l = r.limits;
        let v = serde_json::json!({
            "name": r.name,
            "wheel_radius": r.wheel_radius,
            "wheel_separation": r.wheel_separation,
            "footprint_radius": r.footprint_radius,
            "footprint": r.footprint,
            "max_linear_speed": l.max_linear_speed,
            "max_angular_speed": l.max_angular_speed,
            "max_linear_acceleration": l.max_linear_acceleration,
            "max_angular_acceleration": l.max_angular_acceleration,
            "mass": r.mass,
            "left_wheels": r.left_wheels,
            "right_wheels": r.right_wheels,
        });
        outln!("{v}")?;
        return Ok(());
    }
    outln!("robot             {}", r.name)?;
    outln!("wheels            left {:?}, right {:?}", r.left_wheels, r.right_wheels)?;
    outln!("wheel radius      {:.4} m", r.wheel_radius)?;
    outln!("wheel separation  {:.4} m", r.wheel_separation)?;
    outln!(
        "footprint         {} vertices, radius {:.4} m",
        r.footprint.len(),
        r.footprint_radius
    )?;
    outln!("mass              {:.3} kg", r.mass)?;
    let l = r.limits;
    outln!(
        "max speed         {:.3} m/s, {:.3} rad/s",
        l.max_linear_speed,
        l.max_angular_speed
    )?;
    outln!(
        "max acceleration  {:.3} m/s², {:.3} rad/s²",
        l.max_linear_acceleration,
        l.max_angular_acceleration
    )?;
    Ok(())
}
