//! The robot's footprint: collision primitives projected onto the ground
//! plane, and their convex hull.

use rapier2d::na::{Isometry3, Point3};

/// Adds the ground-plane outline points of one collision primitive.
/// Returns `false` for a mesh, which cannot be projected without loading
/// it (mesh files are often not there: `package://` paths of another
/// machine).
pub(super) fn project_geometry(
    g: &urdf_rs::Geometry,
    frame: &Isometry3<f64>,
    out: &mut Vec<[f64; 2]>,
) -> Result<bool, String> {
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
        urdf_rs::Geometry::Mesh { .. } => return Ok(false),
    }
    Ok(true)
}

/// Andrew's monotone chain; counter-clockwise, no repeated or collinear points.
pub(super) fn convex_hull(mut points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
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
