//! URDF → [`DiffDrive`] (ROS "Unified Robot Description Format", read with
//! urdf-rs).
//!
//! What is derived, and from where:
//! - **driven wheels**: `continuous` joints whose child link carries a
//!   cylinder (collision geometry, else visual); left or right by the sign
//!   of the joint's lateral offset (y) in the root link's frame. Several per
//!   side (skid steer) are fine. Names can be given instead.
//! - **wheel radius**: that cylinder's radius (all wheels must agree to 1 %).
//! - **wheel separation**: mean left y − mean right y.
//! - **footprint**: every collision primitive of the links rigidly attached
//!   to the root (fixed joints), projected to the ground plane, as a convex
//!   hull; vertical cylinders and spheres become 32-gons. Expressed in the
//!   body frame, whose origin is the wheels' mean position.
//! - **mass**: the sum of all links' `<inertial>` masses.
//! - **limits**: see [`super::limits`].
//!
//! A file that still holds xacro (`${…}`, `$(…)`, `xacro:` elements) is
//! rejected: run it through `xacro` first.

use super::limits::{LimitOverrides, LIMIT_NAMES};
use super::DiffDrive;
use crate::{Error, Result};
use rapier2d::na::{Isometry3, Point3, Translation3, UnitQuaternion};
use std::collections::HashMap;
use std::path::Path;

/// How to read a URDF.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Joint names of the left wheels, instead of detecting them.
    pub left_wheels: Option<Vec<String>>,
    pub right_wheels: Option<Vec<String>>,
    /// Limits that win over the URDF's (a scenario's `[robot.limits]`).
    pub limits: LimitOverrides,
}

impl DiffDrive {
    /// Reads a differential-drive robot from a URDF file.
    pub fn from_urdf(path: &Path) -> Result<DiffDrive> {
        Self::from_urdf_with(path, &UrdfOptions::default())
    }

    /// [`Self::from_urdf`] with wheel names or limits given.
    pub fn from_urdf_with(path: &Path, options: &UrdfOptions) -> Result<DiffDrive> {
        let text = crate::io::read_text(path)?;
        parse_urdf(&text, path, options)
    }
}

/// Parses URDF text; `path` names the source in errors.
pub fn parse_urdf(text: &str, path: &Path, options: &UrdfOptions) -> Result<DiffDrive> {
    reject_xacro(text, path)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| Error::format(path, 0, "urdf", e.to_string()))?;
    let err = |field: &str, reason: String| Error::format(path, 0, field, reason);
    let tree = LinkTree::of(&robot, &err)?;
    let wheels = Wheels::of(&robot, &tree, options, &err)?;
    let footprint = convex_hull(tree.footprint_points(wheels.axle, &err)?);
    let footprint_radius = footprint.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    let mass: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
    if !(mass.is_finite() && mass > 0.0) {
        return Err(err(
            "mass",
            format!("the links' <inertial> masses sum to {mass}; give the links masses"),
        ));
    }
    let all_wheels: Vec<&urdf_rs::Joint> = wheels.left.iter().chain(&wheels.right).copied().collect();
    let wheel_limits = wheel_joint_limits(&all_wheels, wheels.radius, wheels.separation);
    let limits = options
        .limits
        .or(urdf_limit_element(text, path)?)
        .or(wheel_limits)
        .resolve();
    Ok(DiffDrive {
        name: robot.name.clone(),
        wheel_radius: wheels.radius,
        wheel_separation: wheels.separation,
        left_wheels: wheels.left.iter().map(|j| j.name.clone()).collect(),
        right_wheels: wheels.right.iter().map(|j| j.name.clone()).collect(),
        footprint,
        footprint_radius,
        mass,
        limits,
    })
}

/// How parsing names a field and a reason in its error.
type ErrFn<'e> = &'e dyn Fn(&str, String) -> Error;

/// The link tree: every link by name, its pose in the root link's frame,
/// and the links rigidly fixed to the root (the body).
struct LinkTree<'r> {
    links: HashMap<&'r str, &'r urdf_rs::Link>,
    pose: HashMap<&'r str, Isometry3<f64>>,
    rigid: Vec<&'r str>,
    root: &'r str,
}

impl<'r> LinkTree<'r> {
    fn of(robot: &'r urdf_rs::Robot, err: ErrFn) -> Result<LinkTree<'r>> {
        let links: HashMap<&str, &urdf_rs::Link> = robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
        let children: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
        let roots: Vec<&str> = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|n| !children.contains(n))
            .collect();
        let [root] = roots.as_slice() else {
            return Err(err(
                "link",
                format!("expected one root link (a link no joint has as child), found {roots:?}"),
            ));
        };
        for j in &robot.joints {
            for (role, name) in [("parent", &j.parent.link), ("child", &j.child.link)] {
                if !links.contains_key(name.as_str()) {
                    return Err(err(
                        &format!("joint `{}`", j.name),
                        format!("{role} link `{name}` does not exist"),
                    ));
                }
            }
        }
        let mut pose: HashMap<&str, Isometry3<f64>> = HashMap::from([(*root, Isometry3::identity())]);
        let mut rigid: Vec<&str> = vec![root];
        let mut frontier = vec![*root];
        while let Some(parent) = frontier.pop() {
            for j in robot.joints.iter().filter(|j| j.parent.link == parent) {
                let child = j.child.link.as_str();
                if pose.contains_key(child) {
                    return Err(err(
                        &format!("joint `{}`", j.name),
                        format!("link `{child}` has two parents"),
                    ));
                }
                pose.insert(child, pose[parent] * isometry(&j.origin));
                if matches!(j.joint_type, urdf_rs::JointType::Fixed) && rigid.contains(&parent) {
                    rigid.push(child);
                }
                frontier.push(child);
            }
        }
        Ok(LinkTree {
            links,
            pose,
            rigid,
            root,
        })
    }

    /// The pose of a joint's child link.
    fn child_pose(&self, j: &urdf_rs::Joint) -> &Isometry3<f64> {
        &self.pose[j.child.link.as_str()]
    }

    /// The body's collision primitives on the ground plane, relative to `axle`.
    fn footprint_points(&self, axle: [f64; 2], err: ErrFn) -> Result<Vec<[f64; 2]>> {
        let mut points: Vec<[f64; 2]> = Vec::new();
        for name in &self.rigid {
            for c in &self.links[name].collision {
                let frame = self.pose[name] * isometry(&c.origin);
                project_geometry(&c.geometry, &frame, &mut points)
                    .map_err(|reason| err(&format!("link `{name}` collision"), reason))?;
            }
        }
        if points.is_empty() {
            return Err(err(
                "footprint",
                format!(
                    "no collision geometry on the root link `{}` or links fixed to it, so no footprint",
                    self.root
                ),
            ));
        }
        for p in &mut points {
            p[0] -= axle[0];
            p[1] -= axle[1];
        }
        Ok(points)
    }
}

/// The radius of a wheel link's cylinder (collision first, else visual).
fn wheel_cylinder(link: &urdf_rs::Link) -> Option<f64> {
    let from = |g: &urdf_rs::Geometry| match g {
        urdf_rs::Geometry::Cylinder { radius, .. } => Some(*radius),
        _ => None,
    };
    link.collision
        .iter()
        .find_map(|c| from(&c.geometry))
        .or_else(|| link.visual.iter().find_map(|v| from(&v.geometry)))
}

/// The driven wheels: named by the options, or detected (continuous joints
/// whose child link has a cylinder, left or right of the root's x axis).
struct Wheels<'r> {
    left: Vec<&'r urdf_rs::Joint>,
    right: Vec<&'r urdf_rs::Joint>,
    radius: f64,
    separation: f64,
    /// The wheels' mean position, the robot's origin.
    axle: [f64; 2],
}

impl<'r> Wheels<'r> {
    fn of(robot: &'r urdf_rs::Robot, tree: &LinkTree, options: &UrdfOptions, err: ErrFn) -> Result<Wheels<'r>> {
        let named = |names: &Option<Vec<String>>| -> Result<Option<Vec<&urdf_rs::Joint>>> {
            let Some(names) = names else { return Ok(None) };
            names
                .iter()
                .map(|n| {
                    robot.joints.iter().find(|j| &j.name == n).ok_or_else(|| {
                        err(
                            "wheels",
                            format!("no joint named `{n}`; joints: {}", joint_names(robot)),
                        )
                    })
                })
                .collect::<Result<Vec<_>>>()
                .map(Some)
        };
        let detected: Vec<&urdf_rs::Joint> = robot
            .joints
            .iter()
            .filter(|j| {
                matches!(j.joint_type, urdf_rs::JointType::Continuous)
                    && wheel_cylinder(tree.links[j.child.link.as_str()]).is_some()
            })
            .collect();
        let lateral = |j: &urdf_rs::Joint| tree.child_pose(j).translation.vector.y;
        let on_side = |j: &urdf_rs::Joint, left: bool| if left { lateral(j) > 0.0 } else { lateral(j) < 0.0 };
        let side = |names: &Option<Vec<String>>, left: bool| -> Result<Vec<&urdf_rs::Joint>> {
            let detected_side = || detected.iter().copied().filter(|j| on_side(j, left)).collect();
            Ok(named(names)?.unwrap_or_else(detected_side))
        };
        let (left, right) = (side(&options.left_wheels, true)?, side(&options.right_wheels, false)?);
        if left.is_empty() || right.is_empty() {
            return Err(err(
                "wheels",
                format!(
                    "found {} left and {} right driven wheel(s) (continuous joints whose child link has a cylinder); \
                     a differential drive needs at least one on each side",
                    left.len(),
                    right.len()
                ),
            ));
        }
        let radius = Self::radius(left.iter().chain(&right).copied(), tree, err)?;
        let mean = |js: &[&urdf_rs::Joint], f: &dyn Fn(&Isometry3<f64>) -> f64| {
            js.iter().map(|j| f(tree.child_pose(j))).sum::<f64>() / js.len() as f64
        };
        let separation = mean(&left, &|p| p.translation.vector.y) - mean(&right, &|p| p.translation.vector.y);
        if separation.is_nan() || separation <= 1e-6 {
            return Err(err(
                "wheels",
                format!("left wheels must be left of the right ones (separation {separation})"),
            ));
        }
        let all: Vec<&urdf_rs::Joint> = left.iter().chain(&right).copied().collect();
        let axle = [
            mean(&all, &|p| p.translation.vector.x),
            mean(&all, &|p| p.translation.vector.y),
        ];
        Ok(Wheels {
            left,
            right,
            radius,
            separation,
            axle,
        })
    }

    /// The wheels' common radius (they may differ by 1 % at most).
    fn radius<'j>(wheels: impl Iterator<Item = &'j urdf_rs::Joint>, tree: &LinkTree, err: ErrFn) -> Result<f64> {
        let mut radii = Vec::new();
        for j in wheels {
            let r = wheel_cylinder(tree.links[j.child.link.as_str()]).ok_or_else(|| {
                err(
                    &format!("joint `{}`", j.name),
                    "its child link has no cylinder for a wheel radius".into(),
                )
            })?;
            if !(r.is_finite() && r > 0.0) {
                return Err(err(
                    &format!("joint `{}`", j.name),
                    format!("wheel radius {r} must be positive"),
                ));
            }
            radii.push(r);
        }
        let radius = radii.iter().sum::<f64>() / radii.len() as f64;
        if radii.iter().any(|r| (r - radius).abs() > 0.01 * radius) {
            return Err(err("wheels", format!("wheel radii differ by more than 1 %: {radii:?}")));
        }
        Ok(radius)
    }
}

fn joint_names(robot: &urdf_rs::Robot) -> String {
    robot
        .joints
        .iter()
        .map(|j| j.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

fn reject_xacro(text: &str, path: &Path) -> Result<()> {
    for (i, line) in text.lines().enumerate() {
        if let Some(m) = ["${", "$(", "xacro:"].into_iter().find(|m| line.contains(m)) {
            return Err(Error::format(
                path,
                i + 1,
                "xacro",
                format!(
                    "the file still holds xacro (`{m}`); expand it first, e.g. `xacro robot.urdf.xacro > robot.urdf`"
                ),
            ));
        }
    }
    Ok(())
}

fn isometry(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(r, pi, ya))
}

/// Adds the ground-plane outline points of one collision primitive.
fn project_geometry(g: &urdf_rs::Geometry, frame: &Isometry3<f64>, out: &mut Vec<[f64; 2]>) -> Result<(), String> {
    let mut push = |p: Point3<f64>| {
        let q = frame * p;
        out.push([q.x, q.y]);
    };
    let positive = |v: f64, what: &str| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(format!("{what} must be positive, got {v}"))
        }
    };
    match g {
        urdf_rs::Geometry::Box { size } => {
            let [sx, sy, sz] = size.0;
            let (hx, hy, hz) = (
                positive(sx, "box size")? / 2.0,
                positive(sy, "box size")? / 2.0,
                positive(sz, "box size")? / 2.0,
            );
            for dx in [-hx, hx] {
                for dy in [-hy, hy] {
                    for dz in [-hz, hz] {
                        push(Point3::new(dx, dy, dz));
                    }
                }
            }
        }
        urdf_rs::Geometry::Cylinder { radius, length } | urdf_rs::Geometry::Capsule { radius, length } => {
            let (r, h) = (
                positive(*radius, "cylinder radius")?,
                positive(*length, "cylinder length")? / 2.0,
            );
            // A cylinder's axis is its local z; sample both end circles so
            // any orientation projects correctly.
            for k in 0..32 {
                let a = k as f64 * std::f64::consts::TAU / 32.0;
                for z in [-h, h] {
                    push(Point3::new(r * a.cos(), r * a.sin(), z));
                }
            }
        }
        urdf_rs::Geometry::Sphere { radius } => {
            let r = positive(*radius, "sphere radius")?;
            let centre = frame * Point3::origin();
            for k in 0..32 {
                let a = k as f64 * std::f64::consts::TAU / 32.0;
                out.push([centre.x + r * a.cos(), centre.y + r * a.sin()]);
            }
        }
        urdf_rs::Geometry::Mesh { filename, .. } => {
            return Err(format!(
                "mesh `{filename}` cannot be projected; use box, cylinder or sphere collision geometry"
            ));
        }
    }
    Ok(())
}

/// Andrew's monotone chain; counter-clockwise, no repeated or collinear points.
fn convex_hull(mut points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(points.len() * 2);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 1e-12 {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Base limits implied by the wheel joints' `<limit>` (the slowest wheel).
fn wheel_joint_limits(wheels: &[&urdf_rs::Joint], r: f64, b: f64) -> LimitOverrides {
    let usable = |v: f64| v.is_finite() && v > 0.0;
    let min_of = |f: &dyn Fn(&urdf_rs::JointLimit) -> f64| {
        let vals: Vec<f64> = wheels.iter().map(|j| f(&j.limit)).collect();
        vals.iter()
            .all(|&v| usable(v))
            .then(|| vals.iter().copied().fold(f64::INFINITY, f64::min))
    };
    let w = min_of(&|l| l.velocity);
    let a = min_of(&|l| l.acceleration);
    LimitOverrides {
        max_linear_speed: w.map(|w| r * w),
        max_angular_speed: w.map(|w| 2.0 * r * w / b),
        max_linear_acceleration: a.map(|a| r * a),
        max_angular_acceleration: a.map(|a| 2.0 * r * a / b),
    }
}

/// The optional `<gundamq><limit name=".." value=".."/></gundamq>` element.
fn urdf_limit_element(text: &str, path: &Path) -> Result<LimitOverrides> {
    let doc = roxmltree::Document::parse(text).map_err(|e| Error::format(path, 0, "urdf", e.to_string()))?;
    let mut out = LimitOverrides::default();
    let Some(block) = doc.root_element().children().find(|n| n.has_tag_name("gundamq")) else {
        return Ok(out);
    };
    for limit in block.children().filter(|n| n.is_element()) {
        let line = doc.text_pos_at(limit.range().start).row as usize;
        let field = format!("gundamq/{}", limit.tag_name().name());
        if !limit.has_tag_name("limit") {
            return Err(Error::format(
                path,
                line,
                field,
                "expected <limit name=\"…\" value=\"…\"/>",
            ));
        }
        let name = limit.attribute("name").unwrap_or("");
        let value: f64 = limit
            .attribute("value")
            .and_then(|v| v.trim().parse().ok())
            .filter(|v: &f64| v.is_finite() && *v > 0.0)
            .ok_or_else(|| Error::format(path, line, format!("limit `{name}`"), "value must be a positive number"))?;
        if !out.set(name, value) {
            return Err(Error::format(
                path,
                line,
                "limit name",
                format!("unknown limit `{name}`; expected one of {}", LIMIT_NAMES.join(", ")),
            ));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_interior_points() {
        let h = convex_hull(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.5],
            [0.5, 0.0],
        ]);
        assert_eq!(h, vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    }
}
