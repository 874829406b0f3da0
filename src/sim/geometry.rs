//! Scenario shapes → parry shapes and poses, in one place (rapier and parry
//! speak glam `f32`; the scenario speaks `f64`).

use crate::scenario::{PlacedShape, Shape};
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::shape::SharedShape;

/// The parry shape of a scenario shape.
pub fn shared_shape(shape: &Shape) -> SharedShape {
    match shape {
        Shape::Circle { radius } => SharedShape::ball(*radius as f32),
        Shape::Box { half } => SharedShape::cuboid(half[0] as f32, half[1] as f32),
        Shape::Polygon { points } => {
            let pts: Vec<Vector> = points.iter().map(|p| Vector::new(p[0] as f32, p[1] as f32)).collect();
            SharedShape::convex_polyline(pts).expect("scenario polygons are validated convex")
        }
    }
}

/// A pose from a position and angle.
pub fn pose(position: [f64; 2], angle: f64) -> Pose {
    Pose::new(Vector::new(position[0] as f32, position[1] as f32), angle as f32)
}

/// True when a disc of radius `r` centred at `p` reaches past the border
/// of a world of `size` (origin at the lower-left corner).
pub fn past_border(size: [f64; 2], r: f64, p: [f64; 2]) -> bool {
    p[0] - r < 0.0 || p[1] - r < 0.0 || p[0] + r > size[0] || p[1] + r > size[1]
}

/// The pose of a placed shape.
pub fn placed_pose(s: &PlacedShape) -> Pose {
    pose(s.position, s.angle)
}
