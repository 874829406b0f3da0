//! A planar laser scanner, as Gazebo's and Stage's ray sensors model one:
//! `beams` rays spread over a field of view from the scanner's frame on
//! the robot, each cast against every collider the physics world holds
//! (static shapes, the world's border and the active moving obstacles, at
//! the physics state of the scan; never the robot's own body), its range
//! the first hit within `range_max`, with seeded Gaussian noise and
//! dropout.
//!
//! Ranges follow ROS's `sensor_msgs/LaserScan` and REP 117: `+inf` where
//! a beam hits nothing within `range_max` (or drops out), `-inf` where it
//! hits nearer than `range_min`. Angles are counter-clockwise in the
//! scanner's frame from `angle_min` in steps of `angle_increment`; a full
//! circle starts at −π and does not repeat its first beam.
//!
//! Rays are cast only when something asks ([`Lidar::scan`]); each shape
//! is first culled by its bounding box (out of range, or outside a beam's
//! direction), so a scan costs the beams that can hit something.
//!
//! ```
//! use gundamq::experiment::suite::ScenarioSpec;
//! use gundamq::sim::lidar::{Lidar, LidarConfig};
//! use gundamq::sim::PhysicsWorld;
//! let scenario = ScenarioSpec::parse("empty").unwrap().scenario(0).unwrap();
//! let robot = scenario.robot.load().unwrap();
//! let world = PhysicsWorld::new(&scenario, &robot, 0).unwrap();
//! let mut lidar = Lidar::new(LidarConfig { noise_std: 0.0, range_max: 30.0, ..Default::default() }, 0).unwrap();
//! let scan = lidar.scan(&world);
//! // The robot stands at (2, 2) facing +x in a 20 m room: the wall behind
//! // it (the beam at ±π) is 2 m away, the one ahead 18 m.
//! assert!((scan.ranges[0] - 2.0).abs() < 1e-3);
//! assert!((scan.ranges[scan.ranges.len() / 2] - 18.0).abs() < 1e-3);
//! ```

use super::PhysicsWorld;
pub use crate::robot::lidar::{LidarConfig, MAX_BEAMS};
use crate::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::query::Ray;
use rapier2d::parry::shape::SharedShape;
use std::f64::consts::{PI, TAU};

/// One scan: ranges in the scanner's frame (see the module doc).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Scan {
    /// Simulated time of the scan, s.
    pub time: f64,
    /// The scanner's pose in the world: x, y (m), heading (rad).
    pub origin: [f64; 3],
    pub angle_min: f64,
    pub angle_increment: f64,
    pub ranges: Vec<f32>,
}

impl Scan {
    /// The world points the finite ranges hit.
    pub fn points(&self) -> Vec<[f64; 2]> {
        let [x, y, th] = self.origin;
        self.ranges
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_finite())
            .map(|(i, &r)| {
                let a = th + self.angle_min + i as f64 * self.angle_increment;
                [x + r as f64 * a.cos(), y + r as f64 * a.sin()]
            })
            .collect()
    }
}

/// Scans as CSV, one row per scan: `t,x,y,heading,angle_min,angle_increment`
/// and one column per beam (`r0`, `r1`, …; `inf` and `-inf` as REP 117).
pub fn scans_csv(scans: &[Scan]) -> String {
    use std::fmt::Write;
    let beams = scans.first().map_or(0, |s| s.ranges.len());
    let mut out = String::from("t,x,y,heading,angle_min,angle_increment");
    for j in 0..beams {
        let _ = write!(out, ",r{j}");
    }
    out.push('\n');
    for s in scans {
        let [x, y, th] = s.origin;
        let _ = write!(
            out,
            "{:.4},{x:.6},{y:.6},{th:.6},{:.9},{:.9}",
            s.time, s.angle_min, s.angle_increment
        );
        for r in &s.ranges {
            let _ = write!(out, ",{r}");
        }
        out.push('\n');
    }
    out
}

/// A scanner with its own noise stream and clock.
#[derive(Clone, Debug)]
pub struct Lidar {
    pub config: LidarConfig,
    rng: ChaCha8Rng,
    /// The second normal deviate of the last polar draw, not yet used.
    spare: Option<f64>,
    /// Candidate shapes per beam, reused between scans.
    candidates: Vec<Vec<u32>>,
    /// Each beam's direction in the scanner's frame (cos, sin).
    directions: Vec<[f64; 2]>,
    /// The shapes of the world being scanned, reused between scans.
    shapes: Vec<(SharedShape, Pose)>,
}

impl Lidar {
    /// A scanner whose noise draws from `seed`.
    pub fn new(config: LidarConfig, seed: u64) -> Result<Lidar> {
        config.validate()?;
        let (angle_min, inc) = config.angles();
        let directions = (0..config.beams)
            .map(|j| {
                let (sin, cos) = (angle_min + j as f64 * inc).sin_cos();
                [cos, sin]
            })
            .collect();
        Ok(Lidar {
            config,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x4c49_4441_5200_0000),
            spare: None,
            candidates: vec![Vec::new(); config.beams],
            directions,
            shapes: Vec::new(),
        })
    }

    /// The scanner `robot`'s description (or scenario) gives it, if any.
    pub fn of_robot(robot: &crate::robot::DiffDrive, seed: u64) -> Result<Option<Lidar>> {
        robot.lidar.as_ref().map(|l| Lidar::new(l.config, seed)).transpose()
    }

    /// The time between scans, s.
    pub fn period(&self) -> f64 {
        1.0 / self.config.rate
    }

    /// A scan of `world` as it is now, from the robot's pose.
    pub fn scan(&mut self, world: &PhysicsWorld) -> Scan {
        let s = world.state();
        let origin = self.config.origin([s.x, s.y, s.theta]);
        let mut shapes = std::mem::take(&mut self.shapes);
        shapes.clear();
        world.visible_shapes(|shape, pose| shapes.push((shape.clone(), *pose)));
        let scan = self.scan_shapes(origin, &shapes, world.time());
        self.shapes = shapes;
        scan
    }

    /// A scan from `origin` (x, y, heading) of `shapes` at their poses.
    pub fn scan_shapes(&mut self, origin: [f64; 3], shapes: &[(SharedShape, Pose)], time: f64) -> Scan {
        let c = self.config;
        let (angle_min, inc) = c.angles();
        self.cull(origin, shapes, angle_min, inc);
        let from = Vector::new(origin[0] as f32, origin[1] as f32);
        let (sin, cos) = origin[2].sin_cos();
        let mut ranges = Vec::with_capacity(c.beams);
        for j in 0..c.beams {
            let [dx, dy] = self.directions[j];
            let dir = Vector::new((cos * dx - sin * dy) as f32, (sin * dx + cos * dy) as f32);
            let ray = Ray::new(from, dir);
            let hit = self.candidates[j]
                .iter()
                .filter_map(|&k| {
                    let (shape, pose) = &shapes[k as usize];
                    shape.cast_ray(pose, &ray, c.range_max as f32, true)
                })
                .fold(f32::INFINITY, f32::min);
            ranges.push(self.reading(hit as f64));
        }
        Scan {
            time,
            origin,
            angle_min,
            angle_increment: inc,
            ranges,
        }
    }

    /// A true range as the scanner reports it: noise, dropout, the
    /// REP 117 infinities.
    fn reading(&mut self, hit: f64) -> f32 {
        let c = self.config;
        if !hit.is_finite() || (c.dropout > 0.0 && self.rng.random::<f64>() < c.dropout) {
            return f32::INFINITY;
        }
        let r = if c.noise_std > 0.0 {
            hit + c.noise_std * self.gaussian()
        } else {
            hit
        };
        if r < c.range_min {
            f32::NEG_INFINITY
        } else if r > c.range_max {
            f32::INFINITY
        } else {
            r as f32
        }
    }

    /// A standard normal deviate: Marsaglia's polar method, two per draw
    /// (no trigonometry; a scan draws one per beam).
    fn gaussian(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.rng.random::<f64>() - 1.0;
            let v = 2.0 * self.rng.random::<f64>() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(v * f);
                return u * f;
            }
        }
    }

    /// Lists, per beam, the shapes within range whose bounding box spans
    /// the beam's direction (every beam for a box the scanner is in).
    fn cull(&mut self, origin: [f64; 3], shapes: &[(SharedShape, Pose)], angle_min: f64, inc: f64) {
        let c = self.config;
        for list in &mut self.candidates {
            list.clear();
        }
        let n = c.beams as i64;
        let full = c.fov >= TAU - 1e-9;
        for (k, (shape, pose)) in shapes.iter().enumerate() {
            let aabb = shape.compute_aabb(pose);
            let (lo, hi) = (aabb.mins, aabb.maxs);
            let (lo, hi) = (
                [lo.x as f64 - 1e-3, lo.y as f64 - 1e-3],
                [hi.x as f64 + 1e-3, hi.y as f64 + 1e-3],
            );
            let near = [origin[0].clamp(lo[0], hi[0]), origin[1].clamp(lo[1], hi[1])];
            if (near[0] - origin[0]).hypot(near[1] - origin[1]) > c.range_max {
                continue;
            }
            if near == [origin[0], origin[1]] || inc == 0.0 {
                self.candidates.iter_mut().for_each(|l| l.push(k as u32));
                continue;
            }
            // The box's corners as seen from outside it span less than a
            // half turn round the bearing of its centre.
            let centre = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
            let b0 = (centre[1] - origin[1]).atan2(centre[0] - origin[0]);
            let (mut from, mut to) = (0.0f64, 0.0f64);
            for corner in [[lo[0], lo[1]], [hi[0], lo[1]], [lo[0], hi[1]], [hi[0], hi[1]]] {
                let d = wrap((corner[1] - origin[1]).atan2(corner[0] - origin[0]) - b0);
                (from, to) = (from.min(d), to.max(d));
            }
            let bearing = wrap(b0 - origin[2]) - angle_min;
            // One stretch round a full circle, else the stretches a turn
            // either side may put inside the field of view.
            let turns: &[f64] = if full { &[0.0] } else { &[-TAU, 0.0, TAU] };
            for turn in turns {
                let first = ((bearing + turn + from) / inc).ceil() as i64;
                let last = ((bearing + turn + to) / inc).floor() as i64;
                let (lo, hi) = if full {
                    (first, last.min(first + n - 1))
                } else {
                    (first.max(0), last.min(n - 1))
                };
                for j in lo..=hi {
                    let list = &mut self.candidates[j.rem_euclid(n) as usize];
                    if list.last() != Some(&(k as u32)) {
                        list.push(k as u32);
                    }
                }
            }
        }
    }
}

/// `a` wrapped into [−π, π).
fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// A standard normal draw (Box–Muller).
#[cfg(test)]
mod tests {
    use super::*;
    use rapier2d::parry::shape::{Ball, Cuboid};

    fn exact(beams: usize, fov: f64) -> LidarConfig {
        LidarConfig {
            beams,
            fov,
            range_min: 0.0,
            range_max: 50.0,
            noise_std: 0.0,
            ..Default::default()
        }
    }

    fn ball(r: f32, at: [f32; 2]) -> (SharedShape, Pose) {
        (
            SharedShape::new(Ball::new(r)),
            Pose::new(Vector::new(at[0], at[1]), 0.0),
        )
    }

    #[test]
    fn a_disc_reads_its_analytic_ranges_and_the_rest_nothing() {
        // A disc of radius ρ at distance D ahead: r(θ) = D cos θ − √(ρ² − D² sin² θ).
        let (rho, dist) = (1.0, 4.0);
        let mut lidar = Lidar::new(exact(720, TAU), 0).unwrap();
        let scan = lidar.scan_shapes([0.0, 0.0, 0.0], &[ball(rho as f32, [dist as f32, 0.0])], 0.0);
        let mut hits = 0;
        for (j, &r) in scan.ranges.iter().enumerate() {
            let a = scan.angle_min + j as f64 * scan.angle_increment;
            let disc = rho * rho - dist * dist * a.sin().powi(2);
            if a.cos() > 0.0 && disc > 1e-6 {
                let want = dist * a.cos() - disc.sqrt();
                assert!((r as f64 - want).abs() < 1e-5, "beam {j}: {r} against {want}");
                hits += 1;
            } else if disc < -1e-6 || a.cos() <= 0.0 {
                assert_eq!(r, f32::INFINITY, "beam {j} at {a} misses");
            }
        }
        // The disc spans 2·asin(ρ/D) of the circle.
        let span = 2.0 * (rho / dist).asin() / scan.angle_increment;
        assert!(
            (hits as f64 - span).abs() <= 2.0,
            "{hits} beams hit, {span:.1} expected"
        );
    }

    #[test]
    fn a_turned_box_reads_the_distance_to_its_face() {
        // A 2 × 6 m box centred 5 m ahead of a scanner turned by 0.3 rad:
        // its near face is the plane x = 4 in the world.
        let (shape, pose) = (
            SharedShape::new(Cuboid::new(Vector::new(1.0, 3.0))),
            Pose::new(Vector::new(5.0, 0.0), 0.0),
        );
        let mut lidar = Lidar::new(exact(181, PI / 2.0), 0).unwrap();
        let heading = 0.3;
        let scan = lidar.scan_shapes([0.0, 0.0, heading], &[(shape, pose)], 0.0);
        for (j, &r) in scan.ranges.iter().enumerate() {
            let a = heading + scan.angle_min + j as f64 * scan.angle_increment;
            let want = 4.0 / a.cos();
            if (want * a.sin()).abs() < 2.99 {
                assert!((r as f64 - want).abs() < 1e-5, "beam {j}: {r} against {want}");
            }
        }
    }

    #[test]
    fn culling_agrees_with_casting_every_beam_at_every_shape() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for fov in [TAU, PI, 1.0] {
            let shapes: Vec<_> = (0..25)
                .map(|_| {
                    let at = [rng.random_range(-8.0..8.0f32), rng.random_range(-8.0..8.0f32)];
                    if rng.random::<bool>() {
                        ball(rng.random_range(0.1..1.5), at)
                    } else {
                        let half = Vector::new(rng.random_range(0.1..2.0), rng.random_range(0.1..2.0));
                        (
                            SharedShape::new(Cuboid::new(half)),
                            Pose::new(Vector::new(at[0], at[1]), rng.random_range(0.0..3.0)),
                        )
                    }
                })
                .collect();
            let cfg = LidarConfig {
                range_max: 6.0,
                ..exact(360, fov)
            };
            let origin = [0.3, -0.2, 1.1];
            let scan = Lidar::new(cfg, 0).unwrap().scan_shapes(origin, &shapes, 0.0);
            for (j, &r) in scan.ranges.iter().enumerate() {
                let a = origin[2] + scan.angle_min + j as f64 * scan.angle_increment;
                let ray = Ray::new(Vector::new(0.3, -0.2), Vector::new(a.cos() as f32, a.sin() as f32));
                let brute = shapes
                    .iter()
                    .filter_map(|(s, p)| s.cast_ray(p, &ray, 6.0, true))
                    .fold(f32::INFINITY, f32::min);
                assert_eq!(r, brute, "fov {fov}, beam {j}");
            }
        }
    }

    #[test]
    fn noise_is_seeded_and_the_infinities_follow_rep_117() {
        let shapes = [ball(1.0, [3.0, 0.0])];
        let noisy = LidarConfig {
            noise_std: 0.05,
            ..exact(3600, TAU)
        };
        let scan = |seed| {
            Lidar::new(noisy, seed)
                .unwrap()
                .scan_shapes([0.0, 0.0, 0.0], &shapes, 0.0)
        };
        assert_eq!(scan(4), scan(4), "the same seed, the same noise");
        assert_ne!(scan(4).ranges, scan(5).ranges);
        let clean = Lidar::new(exact(3600, TAU), 0)
            .unwrap()
            .scan_shapes([0.0, 0.0, 0.0], &shapes, 0.0);
        let errors: Vec<f64> = scan(4)
            .ranges
            .iter()
            .zip(&clean.ranges)
            .filter(|(_, c)| c.is_finite())
            .map(|(n, c)| (*n - *c) as f64)
            .collect();
        let std = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
        assert!((std - 0.05).abs() < 0.01, "noise std {std} over {} beams", errors.len());
        // Nearer than range_min: −inf; past range_max or dropped: +inf.
        let near = LidarConfig {
            range_min: 2.5,
            ..exact(8, TAU)
        };
        let r = Lidar::new(near, 0).unwrap().scan_shapes([0.0, 0.0, 0.0], &shapes, 0.0);
        assert_eq!(r.ranges[4], f32::NEG_INFINITY);
        let short = LidarConfig {
            range_max: 1.5,
            ..exact(8, TAU)
        };
        let r = Lidar::new(short, 0).unwrap().scan_shapes([0.0, 0.0, 0.0], &shapes, 0.0);
        assert_eq!(r.ranges[4], f32::INFINITY);
        let dropped = LidarConfig {
            dropout: 1.0,
            ..exact(8, TAU)
        };
        let r = Lidar::new(dropped, 0)
            .unwrap()
            .scan_shapes([0.0, 0.0, 0.0], &shapes, 0.0);
        assert!(r.ranges.iter().all(|&x| x == f32::INFINITY));
    }

    #[test]
    fn bad_settings_name_their_field() {
        for (cfg, field) in [
            (
                LidarConfig {
                    beams: 0,
                    ..Default::default()
                },
                "lidar.beams",
            ),
            (
                LidarConfig {
                    fov: 7.0,
                    ..Default::default()
                },
                "lidar.fov",
            ),
            (
                LidarConfig {
                    range_min: 5.0,
                    ..Default::default()
                },
                "lidar.range_max",
            ),
            (
                LidarConfig {
                    rate: f64::NAN,
                    ..Default::default()
                },
                "lidar.rate",
            ),
            (
                LidarConfig {
                    dropout: 2.0,
                    ..Default::default()
                },
                "lidar.dropout",
            ),
        ] {
            let e = Lidar::new(cfg, 0).unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
