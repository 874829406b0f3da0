//! Building scenarios from TOML text for tests, with the shipped robots.
#![allow(dead_code)]

use gundamq::robot::DiffDrive;
use gundamq::scenario::Scenario;
use gundamq::sim::PhysicsWorld;
use std::path::{Path, PathBuf};

pub fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

pub fn robot_path(name: &str) -> PathBuf {
    repo().join("robots").join(name)
}

/// A scenario whose `[robot]` urdf is `robots/<robot>`; `body` is the rest.
pub fn scenario(robot: &str, start: [f64; 3], body: &str) -> Scenario {
    let text = format!(
        "[world]\nsize = [20.0, 20.0]\nresolution = 0.1\n[timing]\ntime_limit = 60.0\n\
         [robot]\nurdf = {:?}\nstart = [{}, {}, {}]\n{body}",
        robot_path(robot).display().to_string(),
        start[0],
        start[1],
        start[2]
    );
    let text = if text.contains("[goal]") {
        text
    } else {
        text + "\n[goal]\nposition = [19.0, 19.0]\n"
    };
    Scenario::from_toml(&text, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

pub fn world(robot: &str, start: [f64; 3], body: &str) -> PhysicsWorld {
    let s = scenario(robot, start, body);
    let r = DiffDrive::from_urdf_with(&s.robot.urdf, &s.robot.options).unwrap();
    PhysicsWorld::new(&s, &r, s.seed).unwrap()
}
