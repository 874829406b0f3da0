//! Physics world → grids: the full [`OccupancyGrid`] at the scenario's
//! resolution, and an egocentric [`Window`] around the robot.
//!
//! A cell is occupied when a shape overlaps the cell's square: an exact
//! parry2d intersection test between the shape and the square (shrunk by
//! 10⁻³ of a cell so that shapes which only touch a cell's edge, like map
//! boxes laid exactly on cell boundaries, do not claim the neighbour). With
//! C-space inflation by a radius `ρ` the test is parry's distance between
//! the square and the shape, `< ρ`: any robot centre in such a cell could
//! collide. The static layer is computed once; moving obstacles are
//! rasterized on every call, each only over its bounding box.
//!
//! The window is **axis-aligned** (world-aligned, north up), `W×W` cells,
//! with the robot's cell at `(W/2, W/2)`. Axis alignment keeps window cells
//! identical to grid cells (no resampling), so a window is an exact slice
//! of the full grid; the robot's heading is given to policies separately.
//! Cells beyond the world's border count as static obstacles.

use super::geometry::{placed_pose, pose, shared_shape};
use super::physics::PhysicsWorld;
use crate::grid::{Cell, OccupancyGrid};
use crate::scenario::Scenario;
use crate::{Error, Result};
use rapier2d::math::{Pose, Vector};
use rapier2d::parry::bounding_volume::Aabb;
use rapier2d::parry::query;
use rapier2d::parry::shape::{Cuboid, Shape};

/// The look-ahead times of a predicted moving layer: now, and with a
/// positive horizon also half-way and at the horizon.
pub fn predicted_times(horizon: f64) -> Vec<f64> {
    if horizon > 0.0 {
        vec![0.0, horizon / 2.0, horizon]
    } else {
        vec![0.0]
    }
}

/// Where the goal, `(dx, dy)` cells from the robot, appears in a `size`
/// window centred on the robot: its own cell when inside, else the border
/// cell where the ray from the centre toward it leaves the window.
pub fn goal_in_window(dx: i64, dy: i64, size: usize) -> (usize, usize) {
    let half = (size / 2) as i64;
    let lim = half.min(size as i64 - 1 - half).max(0) as f64;
    let scale = (dx.abs().max(dy.abs()) as f64 / lim.max(1e-9)).max(1.0);
    let (wx, wy) = (
        (dx as f64 / scale).round() as i64 + half,
        (dy as f64 / scale).round() as i64 + half,
    );
    let clamp = |v: i64| v.clamp(0, size as i64 - 1) as usize;
    (clamp(wx), clamp(wy))
}

/// Share of a cell the test square is shrunk by on each side.
pub const EDGE_MARGIN: f64 = 1e-3;

/// Rasterizes one scenario's world.
pub struct Rasterizer {
    pub resolution: f64,
    pub width: usize,
    pub height: usize,
    /// C-space inflation radius, metres (0: none).
    pub inflation: f64,
    static_grid: OccupancyGrid,
    cell: Cuboid,
}

/// An egocentric window's layers, row-major, row 0 at the bottom.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Window {
    pub size: usize,
    /// World cell of window cell (0, 0); may be negative near the border.
    pub origin: (i64, i64),
    pub static_layer: Vec<bool>,
    pub moving: Vec<bool>,
    /// Velocity (m/s) of the obstacle covering each moving cell.
    pub moving_velocity: Vec<[f32; 2]>,
    pub robot: Vec<bool>,
    /// The goal's cell, or where the ray to it leaves the window.
    pub goal: Vec<bool>,
}

impl Window {
    fn reset(&mut self, size: usize, origin: (i64, i64)) {
        let n = size * size;
        self.size = size;
        self.origin = origin;
        for layer in [
            &mut self.static_layer,
            &mut self.moving,
            &mut self.robot,
            &mut self.goal,
        ] {
            layer.clear();
            layer.resize(n, false);
        }
        self.moving_velocity.clear();
        self.moving_velocity.resize(n, [0.0, 0.0]);
    }
}

impl Rasterizer {
    /// Rasterizes the static layer of `scenario`, inflated by `inflation`
    /// metres (0 for none).
    pub fn new(scenario: &Scenario, inflation: f64) -> Result<Self> {
        if !(inflation.is_finite() && inflation >= 0.0) {
            return Err(Error::invalid(
                "inflation",
                format!("must be a finite non-negative radius, got {inflation}"),
            ));
        }
        let (width, height) = scenario.grid_size();
        let r = scenario.resolution;
        let half = (r / 2.0) * (1.0 - 2.0 * EDGE_MARGIN);
        let mut raster = Rasterizer {
            resolution: r,
            width,
            height,
            inflation,
            static_grid: OccupancyGrid::new(width, height, r)?,
            cell: Cuboid::new(Vector::new(half as f32, half as f32)),
        };
        let mut grid = std::mem::replace(&mut raster.static_grid, OccupancyGrid::new(1, 1, r)?);
        // The border walls matter once inflated: cells within the robot's
        // radius of the world's edge are not safe centres.
        for s in scenario
            .statics
            .iter()
            .chain(super::physics::border_walls(scenario.size).iter())
        {
            let shape = shared_shape(&s.shape);
            raster.for_each_cell(shape.as_ref(), &placed_pose(s), None, inflation, |x, y| {
                grid.set_blocked(Cell::new(x as usize, y as usize), true);
            });
        }
        raster.static_grid = grid;
        Ok(raster)
    }

    /// The static layer (inflated when the rasterizer inflates).
    pub fn static_grid(&self) -> &OccupancyGrid {
        &self.static_grid
    }

    /// Calls `mark(x, y)` for every cell (inside the grid, or inside `clip`
    /// given as inclusive cell bounds) that `shape` at `at`, inflated by
    /// `pad` metres, occupies.
    fn for_each_cell(
        &self,
        shape: &dyn Shape,
        at: &Pose,
        clip: Option<((i64, i64), (i64, i64))>,
        pad: f64,
        mut mark: impl FnMut(i64, i64),
    ) {
        let r = self.resolution;
        let aabb: Aabb = shape.compute_aabb(at);
        let lo = |v: f32| ((v as f64 - pad) / r).floor() as i64;
        let hi = |v: f32| ((v as f64 + pad) / r).floor() as i64;
        let ((cx0, cy0), (cx1, cy1)) = clip.unwrap_or(((0, 0), (self.width as i64 - 1, self.height as i64 - 1)));
        let (x0, x1) = (lo(aabb.mins.x).max(cx0), hi(aabb.maxs.x).min(cx1));
        let (y0, y1) = (lo(aabb.mins.y).max(cy0), hi(aabb.maxs.y).min(cy1));
        for y in y0..=y1 {
            for x in x0..=x1 {
                let centre = pose([(x as f64 + 0.5) * r, (y as f64 + 0.5) * r], 0.0);
                let hit = if pad > 0.0 {
                    query::distance(&centre, &self.cell, at, shape).is_ok_and(|d| (d.distance as f64) < pad)
                } else {
                    query::intersection_test(&centre, &self.cell, at, shape).is_ok_and(|i| i.intersecting)
                };
                if hit {
                    mark(x, y);
                }
            }
        }
    }

    /// Calls `mark(cell)` for every grid cell that `shape` at `at`, inflated
    /// by `pad` metres, occupies.
    pub fn shape_cells(&self, shape: &dyn Shape, at: &Pose, pad: f64, mut mark: impl FnMut(Cell)) {
        self.for_each_cell(shape, at, None, pad, |x, y| mark(Cell::new(x as usize, y as usize)));
    }

    /// The whole world as one grid: static layer plus the moving obstacles
    /// that exist now.
    pub fn full_grid(&self, world: &PhysicsWorld) -> OccupancyGrid {
        self.full_grid_predicted(world, 0.0)
    }

    /// [`Self::full_grid`] with each moving obstacle also marked where its
    /// current velocity takes it within `horizon` seconds (at 0, h/2 and h):
    /// a time-inflated layer that keeps plans out of oncoming traffic.
    pub fn full_grid_predicted(&self, world: &PhysicsWorld, horizon: f64) -> OccupancyGrid {
        self.full_grid_predicted_of(world.obstacles().filter(|o| o.active), horizon)
    }

    /// [`Self::full_grid_predicted`] of the obstacles the stack sees
    /// (the world's, or what the lidar perceives).
    pub fn full_grid_predicted_of<'a>(
        &self,
        obstacles: impl Iterator<Item = super::physics::ObstacleView<'a>>,
        horizon: f64,
    ) -> OccupancyGrid {
        let mut grid = self.static_grid.clone();
        for o in obstacles {
            for tau in predicted_times(horizon) {
                let p = [o.position[0] + o.velocity[0] * tau, o.position[1] + o.velocity[1] * tau];
                self.for_each_cell(
                    o.collider_shape.as_ref(),
                    &pose(p, o.angle),
                    None,
                    self.inflation,
                    |x, y| {
                        grid.set_blocked(Cell::new(x as usize, y as usize), true);
                    },
                );
            }
        }
        grid
    }

    /// Fills `out` with the `size × size` window around the robot, reusing
    /// its buffers.
    pub fn window(&self, world: &PhysicsWorld, size: usize, out: &mut Window) {
        let s = world.state();
        let r = self.resolution;
        self.window_around(world, ((s.x / r).floor() as i64, (s.y / r).floor() as i64), size, out);
    }

    /// [`window`](Self::window) centred on cell `(rx, ry)` instead of the
    /// robot's own cell (a cell move's target, which the robot is about
    /// to reach when its next decision falls due).
    pub fn window_around(&self, world: &PhysicsWorld, (rx, ry): (i64, i64), size: usize, out: &mut Window) {
        let r = self.resolution;
        let half = (size / 2) as i64;
        let origin = (rx - half, ry - half);
        out.reset(size, origin);
        let clip = (origin, (origin.0 + size as i64 - 1, origin.1 + size as i64 - 1));
        let index = |x: i64, y: i64| ((y - origin.1) as usize) * size + (x - origin.0) as usize;
        for j in 0..size as i64 {
            for i in 0..size as i64 {
                let (x, y) = (origin.0 + i, origin.1 + j);
                let outside = x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64;
                out.static_layer[(j as usize) * size + i as usize] =
                    outside || self.static_grid.is_blocked(Cell::new(x as usize, y as usize));
            }
        }
        for o in world.obstacles().filter(|o| o.active) {
            let shape = shared_shape(o.shape);
            let v = [o.velocity[0] as f32, o.velocity[1] as f32];
            self.for_each_cell(
                shape.as_ref(),
                &pose(o.position, o.angle),
                Some(clip),
                self.inflation,
                |x, y| {
                    let k = index(x, y);
                    out.moving[k] = true;
                    out.moving_velocity[k] = v;
                },
            );
        }
        let (robot_shape, robot_pose) = world.robot_shape();
        self.for_each_cell(robot_shape.as_ref(), &robot_pose, Some(clip), 0.0, |x, y| {
            out.robot[index(x, y)] = true
        });
        let g = world.scenario.goal.position;
        let (gx, gy) = ((g[0] / r).floor() as i64 - rx, (g[1] / r).floor() as i64 - ry);
        let (wx, wy) = goal_in_window(gx, gy, size);
        out.goal[wy * size + wx] = true;
    }
}
