//! The oracle bound (`compare --oracle`): grid-mode SIPP planning on the
//! moving obstacles' scripted future. Its future must be the one the world
//! then lives, and it must cross traffic that tracked prediction cannot.

mod common;

use common::worlds::{repo, scenario};
use gundamq::env::Mode;
use gundamq::episode::navigate::{run_navigation, NavConfig, ORACLE_HORIZON};
use gundamq::grid::Cell;
use gundamq::plan::Algorithm;
use gundamq::robot::DiffDrive;
use gundamq::scenario::Scenario;
use gundamq::sim::GridWorld;
use std::collections::{BTreeMap, BTreeSet};

/// A random walker (whose turns come from its seeded generator), a yoyo
/// walker that reverses and a walker that appears late: the cells the
/// copied scripts mark at each time are exactly the cells the world's own
/// moving layer covers when its clock gets there.
#[test]
fn the_scripted_future_is_what_the_grid_world_then_does() {
    let s = scenario(
        "kobuki.urdf",
        [1.0, 1.0, 0.0],
        "[[moving]]\nname = \"wanderer\"\nshape = { kind = \"circle\", radius = 0.3 }\n\
         script = { kind = \"random-walk\", start = [10.0, 10.0], speed = 0.8, turn_every = 0.7 }\n\
         [[moving]]\nname = \"pacer\"\nshape = { kind = \"box\", size = [0.6, 0.3] }\n\
         script = { kind = \"waypoints\", points = [[4.0, 5.0], [6.0, 5.0]], speed = 1.0, mode = \"yoyo\" }\n\
         [[moving]]\nname = \"late\"\nshape = { kind = \"circle\", radius = 0.25 }\n\
         script = { kind = \"still\", position = [15.0, 3.0] }\nappear = 3.0\n",
    );
    let mut gw = GridWorld::new(&s, 0.2, 7).unwrap();
    gw.advance(1.3);
    let step = 0.25;
    let mut marked: BTreeMap<u64, BTreeSet<Cell>> = BTreeMap::new();
    gw.scripted_future(6.0, step, |c, t| {
        marked.entry((t * 1e6).round() as u64).or_default().insert(c);
    });
    assert_eq!(marked.len(), 25, "now and 24 steps ahead");
    let (w, h) = (gw.static_grid.width(), gw.static_grid.height());
    for k in 0..=24 {
        if k > 0 {
            gw.advance(step);
        }
        let key = (gw.time() * 1e6).round() as u64;
        let lived: BTreeSet<Cell> = (0..h)
            .flat_map(|y| (0..w).map(move |x| Cell::new(x, y)))
            .filter(|&c| gw.moving_at(c))
            .collect();
        let foreseen = marked.get(&key).cloned().unwrap_or_default();
        assert!(!lived.is_empty());
        assert_eq!(foreseen, lived, "t = {:.2} s", gw.time());
    }
}

/// The held-out `park`: a cyclist laps the path at 2 m/s round corners no
/// constant-velocity extrapolation foresees, for a 0.22 m/s robot. SIPP on
/// tracked velocities is struck in grid mode; on the scripts it crosses
/// without a contact. (The bound: what prediction could buy there.)
#[test]
fn the_oracle_crosses_the_held_out_park_where_tracked_sipp_is_struck() {
    let s = Scenario::load(&repo().join("worlds/heldout/park.toml")).unwrap();
    let r = DiffDrive::from_urdf_with(&s.robot.urdf, &s.robot.options).unwrap();
    let tracked = NavConfig::default();
    let oracle = NavConfig {
        sipp_oracle: Some(ORACLE_HORIZON),
        ..tracked
    };
    for seed in 0..2 {
        let e = run_navigation(&s, &r, Algorithm::Sipp, Mode::Grid, seed, &tracked).unwrap();
        assert!(!e.success && e.collisions > 0, "seed {seed}: tracked SIPP {e:?}");
        let e = run_navigation(&s, &r, Algorithm::Sipp, Mode::Grid, seed, &oracle).unwrap();
        assert!(e.success && e.collisions == 0, "seed {seed}: oracle {e:?}");
    }
}
