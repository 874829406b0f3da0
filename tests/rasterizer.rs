//! Rasterized shapes against analytic areas and point containment, and the
//! window as an exact slice of the full grid.

mod common;

use common::worlds::{scenario, world};
use gundamq::grid::Cell;
use gundamq::scenario::Scenario;
use gundamq::sim::{Rasterizer, Window};
use rand::{Rng, SeedableRng};

fn check_shape(body: &str, resolution: f64) {
    let text = body.replace("RES", &resolution.to_string());
    let s: Scenario = scenario("kobuki.urdf", [0.5, 0.5, 0.0], &text);
    let s = Scenario { resolution, ..s };
    let raster = Rasterizer::new(&s, 0.0).unwrap();
    let grid = raster.static_grid();
    let shape = &s.statics[0];
    let area = shape.shape.area();
    let cells = grid.blocked_count() as f64 * resolution * resolution;
    let slack = shape.shape.perimeter() * resolution;
    assert!(
        cells >= area - 1e-9 && cells - area <= slack,
        "{body}: raster {cells} m² vs analytic {area} m² (slack {slack})"
    );
    // No cell the shape covers is free: sample points inside the shape.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let (lo, hi) = shape.aabb();
    for _ in 0..20_000 {
        let p = [rng.random_range(lo[0]..hi[0]), rng.random_range(lo[1]..hi[1])];
        if shape.contains(p) {
            let c = Cell::new((p[0] / resolution) as usize, (p[1] / resolution) as usize);
            assert!(
                grid.is_blocked(c),
                "{body}: point {p:?} inside the shape, cell {c} free"
            );
        }
    }
}

#[test]
fn circles_boxes_rotated_boxes_and_polygons_rasterize_to_their_area() {
    for res in [0.05, 0.1, 0.25] {
        check_shape(
            "[[obstacles]]\nkind = \"circle\"\ncenter = [7.3, 8.1]\nradius = 1.7\n",
            res,
        );
        check_shape(
            "[[obstacles]]\nkind = \"box\"\ncenter = [10.0, 10.0]\nsize = [3.0, 1.2]\n",
            res,
        );
        check_shape(
            "[[obstacles]]\nkind = \"box\"\ncenter = [10.0, 10.0]\nsize = [3.0, 1.2]\nangle = 0.6\n",
            res,
        );
        check_shape(
            "[[obstacles]]\nkind = \"polygon\"\npoints = [[4.0, 4.0], [8.0, 4.5], [6.5, 9.0], [3.5, 7.0]]\n",
            res,
        );
    }
}

#[test]
fn cell_aligned_boxes_claim_exactly_their_cells() {
    // A map box laid on cell boundaries must not leak into neighbours.
    let s = scenario(
        "kobuki.urdf",
        [0.5, 0.5, 0.0],
        "[[obstacles]]\nkind = \"box\"\ncenter = [5.0, 5.0]\nsize = [2.0, 1.0]\n",
    );
    let g = Rasterizer::new(&s, 0.0).unwrap();
    assert_eq!(g.static_grid().blocked_count(), 200);
}

#[test]
fn inflation_grows_by_the_radius() {
    let s = scenario(
        "kobuki.urdf",
        [0.5, 0.5, 0.0],
        "[[obstacles]]\nkind = \"circle\"\ncenter = [10.0, 10.0]\nradius = 1.0\n",
    );
    let g = Rasterizer::new(&s, 0.5).unwrap();
    let grid = g.static_grid();
    // Cells whose square comes within 0.5 m of the disc: all cells with
    // centre distance < 1.5 are in; none with centre distance > 1.5 + √2·0.05.
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let d = ((x as f64 + 0.5) * 0.1 - 10.0).hypot((y as f64 + 0.5) * 0.1 - 10.0);
            let c = Cell::new(x, y);
            if d < 1.5 {
                assert!(grid.is_blocked(c), "{c} at {d}");
            }
            // Cells within the radius of the world's edge are blocked by
            // the inflated border walls.
            let (cx, cy) = ((x as f64 + 0.5) * 0.1, (y as f64 + 0.5) * 0.1);
            let edge = cx.min(cy).min(20.0 - cx).min(20.0 - cy);
            if edge < 0.54 {
                assert!(grid.is_blocked(c), "{c} near the border");
            }
            if d > 1.5 + 0.0708 && edge > 0.56 {
                assert!(grid.is_free(c), "{c} at {d}");
            }
        }
    }
    assert!(Rasterizer::new(&s, f64::NAN).is_err());
}

#[test]
fn the_window_is_a_slice_of_the_full_grid_with_layers() {
    let body = "[[obstacles]]\nkind = \"box\"\ncenter = [3.0, 3.0]\nsize = [2.0, 0.5]\n\
                [[moving]]\nshape = { kind = \"circle\", radius = 0.4 }\n\
                script = { kind = \"bounce\", start = [2.5, 1.5], velocity = [0.5, 0.2] }\n\
                [goal]\nposition = [18.0, 1.2]\n";
    let mut w = world("kobuki.urdf", [1.2, 1.0, 0.0], body);
    for _ in 0..5 {
        w.control_step();
    }
    let raster = Rasterizer::new(&w.scenario, 0.0).unwrap();
    let full = raster.full_grid(&w);
    let mut win = Window::default();
    raster.window(&w, 64, &mut win);
    let mut moving_cells = 0;
    for j in 0..64i64 {
        for i in 0..64i64 {
            let (x, y) = (win.origin.0 + i, win.origin.1 + j);
            let k = (j * 64 + i) as usize;
            let inside = x >= 0 && y >= 0 && x < 200 && y < 200;
            let blocked_full = !inside || full.is_blocked(Cell::new(x as usize, y as usize));
            assert_eq!(win.static_layer[k] || win.moving[k], blocked_full, "cell ({x}, {y})");
            moving_cells += win.moving[k] as usize;
            if win.moving[k] {
                assert!((win.moving_velocity[k][0] - 0.5).abs() < 1e-6);
            }
        }
    }
    // A 0.4 m disc at 0.1 m cells: about π·0.16/0.01 ≈ 50 cells.
    assert!((50..=80).contains(&moving_cells), "{moving_cells}");
    // The robot sits at the window's centre; the far goal is projected onto
    // the east border, at the robot's row give or take the rounding.
    let centre = 32 * 64 + 32;
    assert!(win.robot[centre]);
    let goal: Vec<usize> = (0..64 * 64).filter(|&k| win.goal[k]).collect();
    assert_eq!(goal.len(), 1);
    assert_eq!(goal[0] % 64, 63, "goal at window cell {}", goal[0]);
    assert!(((goal[0] / 64) as i64 - 32).abs() <= 1);
}
