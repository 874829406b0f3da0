//! URDF → [`DiffDrive`] (ROS "Unified Robot Description Format", read with
//! urdf-rs).
//!
//! What is derived, and from where:
//! - **driven wheels**: `continuous` joints whose child link carries a
//!   cylinder (collision geometry, else visual); left or right by the sign
//!   of the joint's lateral offset (y) in the root link's frame. Several per
//!   side (skid steer) are fine. Names can be given instead.
//!   Only joints that spin about the body's lateral axis count (a spinning
//!   lidar on a continuous joint spins about z and is not a wheel).
//! - **wheel radius**: that cylinder's radius (all wheels must agree to
//!   1 %; slightly different radii are averaged, and the robot's notes say
//!   so). A controller file's `wheel_radius` wins.
//! - **wheel separation**: mean left y − mean right y, or the controller
//!   file's `wheel_separation` (the notes give the difference).
//! - **footprint**: every collision primitive of the links rigidly attached
//!   to the root (fixed joints), projected to the ground plane, as a convex
//!   hull; vertical cylinders and spheres become 32-gons. Expressed in the
//!   body frame, whose origin is the wheels' mean position. Meshes are
//!   skipped (their files are rarely here); a body with only mesh collisions
//!   falls back to the primitives of every link (wheels, casters), and a
//!   scenario's `footprint_radius` replaces it with a disc.
//! - **mass**: the sum of all links' `<inertial>` masses.
//! - **limits**: see [`super::limits`].
//!
//! Elements robot makers add (`<gazebo>`, `<transmission>`, `<ros2_control>`,
//! PyBullet's `<contact>`), sensor links and mesh visuals are ignored. A
//! file that still holds xacro ([`super::xacro`]) is expanded with xacrodoc
//! when read from a file, and rejected naming the construct when given as
//! text.

use super::bounds::{check_magnitudes, check_xml_bounds, ErrFn, MAX_SIZE};
use super::controller_params::ControllerParams;
use super::footprint::{convex_hull, project_geometry};
use super::limits::{LimitOverrides, LIMIT_NAMES};
use super::xacro::{self, XacroOptions};
use super::{DiffDrive, Source, Sources};
use crate::{Error, Result};
use rapier2d::na::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// How to read a URDF.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Joint names of the left wheels, instead of detecting them.
    pub left_wheels: Option<Vec<String>>,
    pub right_wheels: Option<Vec<String>>,
    /// Limits that win over the URDF's (a scenario's `[robot.limits]`).
    pub limits: LimitOverrides,
    /// A diff_drive_controller parameter file whose limits and kinematics
    /// win over the URDF's.
    pub controller: Option<PathBuf>,
    /// A disc footprint of this radius instead of the collision geometry's.
    pub footprint_radius: Option<f64>,
    /// How to expand the file when it is xacro.
    pub xacro: XacroOptions,
    /// The scenario's `[robot.lidar]` over the description's scanner.
    pub lidar: super::lidar::LidarOverrides,
}

impl DiffDrive {
    /// Reads a differential-drive robot from a URDF file.
    pub fn from_urdf(path: &Path) -> Result<DiffDrive> {
        Self::from_urdf_with(path, &UrdfOptions::default())
    }

    /// [`Self::from_urdf`] with wheel names or limits given. A xacro file
    /// (a `.xacro` name, or unexpanded xacro inside) is expanded with
    /// xacrodoc first ([`xacro::expand`]).
    pub fn from_urdf_with(path: &Path, options: &UrdfOptions) -> Result<DiffDrive> {
        let text = crate::io::read_text(path)?;
        check_xml_bounds(&text, path)?;
        let leftover = xacro::leftover(&text).map_err(|e| xacro::xml_error(path, e))?;
        let expanded = match (&leftover, xacro::is_xacro_name(path)) {
            // Bounds and xacro checked already: parse.
            (None, false) => return parse_checked(&text, path, options),
            (_, true) => xacro::expand(path, &options.xacro)?,
            // A .urdf that still holds xacro: say what made it xacro.
            (Some(l), false) => xacro::expand(path, &options.xacro).map_err(|e| {
                let e = match e {
                    Error::Format { reason, .. } => reason,
                    other => other.to_string(),
                };
                Error::format(
                    path,
                    l.line,
                    "xacro",
                    format!(
                        "`{}` in {} is unexpanded xacro, and expanding the file failed: {e}",
                        l.construct, l.place
                    ),
                )
            })?,
        };
        let mut robot = parse_urdf(&expanded, path, options)?;
        let args: Vec<String> = options.xacro.args.iter().map(|(n, v)| format!("{n}:={v}")).collect();
        robot.notes.insert(
            0,
            format!(
                "expanded from xacro by xacrodoc ({})",
                if args.is_empty() {
                    "no arguments".to_string()
                } else {
                    args.join(" ")
                }
            ),
        );
        Ok(robot)
    }
}

/// Parses URDF text; `path` names the source in errors.
pub fn parse_urdf(text: &str, path: &Path, options: &UrdfOptions) -> Result<DiffDrive> {
    check_xml_bounds(text, path)?;
    xacro::reject(text, path)?;
    parse_checked(text, path, options)
}

/// [`parse_urdf`] of text whose bounds and xacro were checked.
fn parse_checked(text: &str, path: &Path, options: &UrdfOptions) -> Result<DiffDrive> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| Error::format(path, 0, "urdf", e.to_string()))?;
    let err = |field: &str, reason: String| Error::format(path, 0, field, reason);
    let tree = LinkTree::of(&robot, &err)?;
    let mut notes = Vec::new();
    let wheels = Wheels::of(&robot, &tree, options, &err, &mut notes)?;
    let controller = options.controller.as_deref().map(ControllerParams::load).transpose()?;
    let mut sources = Sources {
        wheel_radius: Source::Urdf,
        wheel_separation: Source::Urdf,
        footprint: Source::Urdf,
        ..Default::default()
    };
    let (radius, separation) = kinematics(&wheels, controller.as_ref(), &mut sources, &mut notes);
    let footprint = match options.footprint_radius {
        Some(r) => {
            sources.footprint = Source::Scenario;
            (0..32)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 32.0;
                    [r * a.cos(), r * a.sin()]
                })
                .collect()
        }
        None => convex_hull(tree.footprint_points(wheels.axle, &err, &mut notes)?),
    };
    let footprint_radius = footprint.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    if !(footprint_radius.is_finite() && footprint_radius <= MAX_SIZE) {
        return Err(err(
            "footprint",
            format!("reaches {footprint_radius} m from the axle: check the collision origins and sizes (at most {MAX_SIZE} m)"),
        ));
    }
    let mass = total_mass(&robot, &err)?;
    let link_names: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    let offset = |l: &str| tree.offset_from(l, wheels.axle);
    // One XML reading serves both readers of what urdf-rs skips.
    let doc = roxmltree::Document::parse(text).map_err(|e| Error::format(path, 0, "urdf", e.to_string()))?;
    let described = super::lidar::detect(&doc, path, &link_names, offset)?;
    let lidar = options.lidar.apply(described, offset, path)?;
    let all_wheels: Vec<&urdf_rs::Joint> = wheels.left.iter().chain(&wheels.right).copied().collect();
    let (limits, [v, w, a, al]) = LimitOverrides::layered(&[
        (Source::Scenario, options.limits),
        (Source::Controller, controller.map(|c| c.limits).unwrap_or_default()),
        (Source::Urdf, urdf_limit_element(&doc, path)?),
        (Source::WheelJoints, wheel_joint_limits(&all_wheels, radius, separation)),
    ]);
    (
        sources.max_linear_speed,
        sources.max_angular_speed,
        sources.max_linear_acceleration,
        sources.max_angular_acceleration,
    ) = (v, w, a, al);
    check_magnitudes(&limits, &sources, radius, separation, &err)?;
    Ok(DiffDrive {
        name: robot.name.clone(),
        wheel_radius: radius,
        wheel_separation: separation,
        left_wheels: wheels.left.iter().map(|j| j.name.clone()).collect(),
        right_wheels: wheels.right.iter().map(|j| j.name.clone()).collect(),
        footprint,
        footprint_radius,
        mass,
        limits,
        sources,
        notes,
        lidar,
    })
}

/// Wheel radius and separation: the URDF geometry's, or the controller
/// file's where it states them (times its multipliers), with a note when
/// they differ.
fn kinematics(
    wheels: &Wheels,
    controller: Option<&ControllerParams>,
    sources: &mut Sources,
    notes: &mut Vec<String>,
) -> (f64, f64) {
    let (mut radius, mut separation) = (wheels.radius, wheels.separation);
    let Some(c) = controller else {
        return (radius, separation);
    };
    let mut stated = |urdf: f64, stated: Option<f64>, multiplier: f64, what: &str| {
        let value = stated.unwrap_or(urdf) * multiplier;
        if (value - urdf).abs() > 1e-6 {
            notes.push(format!(
                "{what}: the controller file's {value:.4} m is used; the URDF's geometry gives {urdf:.4} m"
            ));
        }
        value
    };
    if c.wheel_radius.is_some() || c.wheel_radius_multiplier != 1.0 {
        radius = stated(radius, c.wheel_radius, c.wheel_radius_multiplier, "wheel radius");
        sources.wheel_radius = Source::Controller;
    }
    if c.wheel_separation.is_some() || c.wheel_separation_multiplier != 1.0 {
        separation = stated(
            separation,
            c.wheel_separation,
            c.wheel_separation_multiplier,
            "wheel separation",
        );
        sources.wheel_separation = Source::Controller;
    }
    notes.extend(c.notes.iter().map(|n| format!("controller file: {n}")));
    (radius, separation)
}

/// The links' total mass; every link's must be finite and ≥ 0, the sum > 0.
fn total_mass(robot: &urdf_rs::Robot, err: ErrFn) -> Result<f64> {
    if let Some(l) = robot
        .links
        .iter()
        .find(|l| !(l.inertial.mass.value.is_finite() && l.inertial.mass.value >= 0.0))
    {
        return Err(err(
            &format!("link `{}`", l.name),
            format!("mass {} must be a finite number ≥ 0", l.inertial.mass.value),
        ));
    }
    let mass: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
    if !(mass.is_finite() && mass > 0.0) {
        return Err(err(
            "mass",
            format!("the links' <inertial> masses sum to {mass}; give the links masses"),
        ));
    }
    Ok(mass)
}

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
        if let Some(l) = robot.links.iter().find(|l| !pose.contains_key(l.name.as_str())) {
            return Err(err(
                &format!("link `{}`", l.name),
                "is not connected to the root link (a joint cycle or a detached part)".into(),
            ));
        }
        Ok(LinkTree {
            links,
            pose,
            rigid,
            root,
        })
    }

    /// A link's pose relative to the wheel axle at `axle` (x, y in the
    /// root frame): x, y and yaw.
    fn offset_from(&self, link: &str, axle: [f64; 2]) -> Option<[f64; 3]> {
        let p = self.pose.get(link)?;
        let t = p.translation.vector;
        let (_, _, yaw) = p.rotation.euler_angles();
        Some([t.x - axle[0], t.y - axle[1], yaw])
    }

    /// The pose of a joint's child link.
    fn child_pose(&self, j: &urdf_rs::Joint) -> &Isometry3<f64> {
        &self.pose[j.child.link.as_str()]
    }

    /// Whether a joint spins about the body's lateral (y) axis, within
    /// 25°: a wheel does, a spinning lidar (about z) does not. The axis is
    /// in the joint frame, which the child link's pose carries
    /// (`rpy="-1.57 0 0"` with `axis="0 0 1"` is a wheel).
    fn spins_laterally(&self, j: &urdf_rs::Joint) -> bool {
        let [x, y, z] = j.axis.xyz.0;
        let axis = self.child_pose(j).rotation * Vector3::new(x, y, z);
        axis.norm() > 0.0 && axis.y.abs() >= 25f64.to_radians().cos() * axis.norm()
    }

    /// The body's collision primitives on the ground plane, relative to
    /// `axle`; every link's when the body has only meshes.
    fn footprint_points(&self, axle: [f64; 2], err: ErrFn, notes: &mut Vec<String>) -> Result<Vec<[f64; 2]>> {
        let mut points = self.project(&self.rigid, err, notes)?;
        if points.is_empty() {
            let all: Vec<&str> = self.links.keys().copied().collect();
            points = self.project(&all, err, &mut Vec::new())?;
            if !points.is_empty() {
                notes.push(format!(
                    "the body (`{}` and the links fixed to it) has no box, cylinder or sphere collision: the footprint \
                     is the hull of every link's (wheels, casters); set [robot] footprint_radius for the true one",
                    self.root
                ));
            }
        }
        if points.is_empty() {
            return Err(err(
                "footprint",
                format!(
                    "no box, cylinder or sphere collision geometry on any link (root `{}`), so no footprint; \
                     set the scenario's [robot] footprint_radius",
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

    /// The ground-plane points of `links`' collision primitives; meshes are
    /// counted into a note.
    fn project(&self, links: &[&str], err: ErrFn, notes: &mut Vec<String>) -> Result<Vec<[f64; 2]>> {
        let mut points: Vec<[f64; 2]> = Vec::new();
        let mut meshes = 0;
        for name in links {
            for c in &self.links[name].collision {
                let frame = self.pose[name] * isometry(&c.origin);
                let projected = project_geometry(&c.geometry, &frame, &mut points)
                    .map_err(|reason| err(&format!("link `{name}` collision"), reason))?;
                meshes += !projected as usize;
            }
        }
        if meshes > 0 {
            notes.push(format!(
                "{meshes} mesh collision(s) skipped for the footprint (meshes are not loaded)"
            ));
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
    fn of(
        robot: &'r urdf_rs::Robot,
        tree: &LinkTree,
        options: &UrdfOptions,
        err: ErrFn,
        notes: &mut Vec<String>,
    ) -> Result<Wheels<'r>> {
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
                    && tree.spins_laterally(j)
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
        let radius = Self::radius(left.iter().chain(&right).copied(), tree, err, notes)?;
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
    fn radius<'j>(
        wheels: impl Iterator<Item = &'j urdf_rs::Joint>,
        tree: &LinkTree,
        err: ErrFn,
        notes: &mut Vec<String>,
    ) -> Result<f64> {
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
        if radii.iter().any(|r| (r - radius).abs() > 1e-9) {
            notes.push(format!(
                "wheel radii differ ({radii:?} m): their mean {radius:.4} m is used"
            ));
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

fn isometry(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(r, pi, ya))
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
fn urdf_limit_element(doc: &roxmltree::Document, path: &Path) -> Result<LimitOverrides> {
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
