//! The continuous stack's geometry tests against moving obstacles: a disc
//! swept along a segment, the next metres of a followed path, and the
//! emergency stop's look-ahead. They read the obstacles as the stack sees
//! them ([`ObstacleView`]s: the physics world's now, or what the lidar
//! perceives, [`crate::nav::perception`]).

use super::pure_pursuit::PurePursuit;
use crate::robot::DiffDrive;
use crate::sim::physics::ObstacleView;
use crate::sim::{PhysicsWorld, RobotState};
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::query;
use rapier2d::parry::shape::Capsule;

/// The rapier pose of a planar position and angle.
pub fn pose(p: [f64; 2], angle: f64) -> Pose {
    Pose::new(Vector::new(p[0] as f32, p[1] as f32), angle as f32)
}

/// A capsule from `a` to `b` of radius `r` touches an active moving obstacle.
pub fn sweep_hits_moving(world: &PhysicsWorld, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
    sweep_hits(world.obstacles().filter(|o| o.active), a, b, r)
}

/// A capsule from `a` to `b` of radius `r` touches one of `obstacles`.
pub fn sweep_hits<'a>(mut obstacles: impl Iterator<Item = ObstacleView<'a>>, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
    let capsule = Capsule::new(
        Vector::new(a[0] as f32, a[1] as f32),
        Vector::new(b[0] as f32, b[1] as f32),
        r as f32,
    );
    obstacles.any(|o| {
        let reach = r + o.shape.bounding_radius() + (a[0] - b[0]).hypot(a[1] - b[1]);
        let near = (o.position[0] - a[0]).hypot(o.position[1] - a[1]) <= reach;
        near && query::intersection_test(
            &Pose::IDENTITY,
            &capsule,
            &pose(o.position, o.angle),
            o.collider_shape.as_ref(),
        )
        .is_ok_and(|i| i.intersecting)
    })
}

/// The follower's path from `here` over the next `horizon` metres, swept
/// by a disc of radius `r`, touches an active moving obstacle.
pub fn path_blocked(seen: &[ObstacleView], f: &PurePursuit, here: [f64; 2], r: f64, horizon: f64) -> bool {
    let path = f.path();
    let mut from = here;
    let mut left = horizon;
    for &to in path.iter().skip(f.progress() + 1) {
        let len = (to[0] - from[0]).hypot(to[1] - from[1]);
        let end = if len > left {
            [
                from[0] + (to[0] - from[0]) * left / len,
                from[1] + (to[1] - from[1]) * left / len,
            ]
        } else {
            to
        };
        if sweep_hits(seen.iter().cloned(), from, end, r) {
            return true;
        }
        left -= len;
        if left <= 0.0 {
            break;
        }
        from = to;
    }
    false
}

/// The robot's disc, swept forward by its stopping distance (plus
/// `margin` and one control period), would touch a moving obstacle.
pub fn imminent_collision(world: &PhysicsWorld, s: &RobotState, robot: &DiffDrive, margin: f64) -> bool {
    let seen: Vec<ObstacleView> = world.obstacles().filter(|o| o.active).collect();
    imminent_collision_with(&seen, world.scenario.timing.control_period, s, robot, margin)
}

/// The same against the obstacles the stack sees, one control period
/// lasting `period` s.
pub fn imminent_collision_with(
    seen: &[ObstacleView],
    period: f64,
    s: &RobotState,
    robot: &DiffDrive,
    margin: f64,
) -> bool {
    let v = s.v.max(0.0);
    let stop = margin + v * v / (2.0 * robot.limits.max_linear_acceleration) + v * period;
    let ahead = [s.x + stop * s.theta.cos(), s.y + stop * s.theta.sin()];
    sweep_hits(seen.iter().cloned(), [s.x, s.y], ahead, robot.footprint_radius)
}
