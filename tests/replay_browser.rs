//! The replay page in a real browser: Debian's Chromium, headless, from
//! `file://` with no network. At `#t=12.5` the views place the robot and
//! the moving obstacles at the timeline's poses of 12.5 s within a pixel;
//! screenshots at two times differ; a collision is listed. `.ci/run`
//! installs Chromium; elsewhere a missing one skips with a message.

mod common;

use gundamq::env::Mode;
use gundamq::episode::navigate::{run_navigation_timeline, NavConfig};
use gundamq::plan::Algorithm;
use gundamq::replay::{html, Timeline};
use gundamq::scenario::Scenario;
use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium(test: &str) -> Option<PathBuf> {
    let named = std::env::var_os("GUNDAMQ_CHROMIUM").map(PathBuf::from);
    let found = named.or_else(|| {
        std::env::split_paths(&std::env::var_os("PATH")?)
            .flat_map(|d| [d.join("chromium"), d.join("chromium-browser")])
            .find(|p| p.is_file())
    });
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "{test}: CI must have Chromium (.ci/run installs Debian's chromium)"
        );
        eprintln!("skipped {test}: Chromium is not installed (apt-get install chromium)");
    }
    found
}

/// Chromium headless on `page#fragment`, with the flags a closed network
/// needs; `extra`: `--dump-dom` or `--screenshot=…`. Returns stdout.
fn browse(chromium: &Path, page: &Path, fragment: &str, extra: &[&str]) -> String {
    let profile = page.with_extension(format!("profile-{}", fragment.replace(['=', '.'], "_")));
    let url = format!("file://{}#{fragment}", page.display());
    let out = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--window-size=1000,800",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(&url)
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&profile).ok();
    String::from_utf8(out.stdout).unwrap()
}

fn recorded(world: &str, algo: Algorithm, mode: Mode) -> Timeline {
    let s = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(world)).unwrap();
    let robot = s.robot.load().unwrap();
    run_navigation_timeline(&s, &robot, (algo, mode, 0), &NavConfig::default())
        .unwrap()
        .1
}

fn page_file(name: &str, timelines: &[&Timeline]) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gundamq-browser-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let path = d.join("replay.html");
    std::fs::write(&path, html::page(name, timelines)).unwrap();
    path
}

/// Attribute `name` of every `<div class="view" …>` in `dom`.
fn view_attr(dom: &str, name: &str) -> Vec<String> {
    dom.split("<div class=\"view\"")
        .skip(1)
        .map(|tag| {
            let tag = &tag[..tag.find('>').unwrap()];
            let key = format!(" {name}=\"");
            let at = tag.find(&key).unwrap_or_else(|| panic!("no {name} in {tag}")) + key.len();
            tag[at..at + tag[at..].find('"').unwrap()].to_string()
        })
        .collect()
}

fn numbers(s: &str) -> Vec<f64> {
    s.split(',').map(|v| v.parse().unwrap()).collect()
}

#[test]
fn at_a_time_from_the_url_the_views_draw_the_recorded_poses() {
    let Some(chromium) = chromium("at_a_time_from_the_url_the_views_draw_the_recorded_poses") else {
        return;
    };
    let grid = recorded("worlds/crossing.toml", Algorithm::Astar, Mode::Grid);
    let cont = recorded("worlds/crossing.toml", Algorithm::Astar, Mode::Continuous);
    let page = page_file("poses", &[&grid, &cont]);
    let t = 12.5;
    let dom = browse(&chromium, &page, "t=12.5", &["--dump-dom"]);
    let (robots, pixels) = (view_attr(&dom, "data-robot"), view_attr(&dom, "data-robot-px"));
    let (scales, pads) = (view_attr(&dom, "data-scale"), view_attr(&dom, "data-pad"));
    let movers = view_attr(&dom, "data-movers-px");
    assert_eq!(robots.len(), 2, "both timelines play side by side");
    for (k, tl) in [&grid, &cont].into_iter().enumerate() {
        let (scale, pad): (f64, f64) = (scales[k].parse().unwrap(), pads[k].parse().unwrap());
        let h = tl.header.size[1];
        let px = |p: [f64; 3]| [pad + p[0] * scale, pad + (h - p[1]) * scale];
        let want = px(tl.pose_at(t).unwrap());
        let got = numbers(&pixels[k]);
        assert!(
            (got[0] - want[0]).abs() <= 1.0 && (got[1] - want[1]).abs() <= 1.0,
            "view {k}: robot drawn at {got:?}, recorded at {want:?}"
        );
        let world = numbers(&robots[k]);
        let pose = tl.pose_at(t).unwrap();
        assert!((world[0] - pose[0]).abs() < 1.0 / scale && (world[1] - pose[1]).abs() < 1.0 / scale);
        for (i, drawn) in movers[k].split(';').enumerate() {
            match (tl.mover_at(i, t), drawn) {
                (None, "-") => {}
                (Some(p), drawn) => {
                    let (got, want) = (numbers(drawn), px(p));
                    assert!(
                        (got[0] - want[0]).abs() <= 1.0 && (got[1] - want[1]).abs() <= 1.0,
                        "view {k}, mover {i}: {got:?} vs {want:?}"
                    );
                }
                (None, drawn) => panic!("view {k}, mover {i} is inactive but drawn at {drawn}"),
            }
        }
    }
    std::fs::remove_dir_all(page.parent().unwrap()).ok();
}

#[test]
fn screenshots_at_two_times_differ_and_collisions_are_listed() {
    let Some(chromium) = chromium("screenshots_at_two_times_differ_and_collisions_are_listed") else {
        return;
    };
    let cont = recorded("worlds/crossing.toml", Algorithm::Astar, Mode::Continuous);
    let page = page_file("shots", &[&cont]);
    let shot = |t: &str| {
        let file = page.with_file_name(format!("shot-{t}.png"));
        browse(
            &chromium,
            &page,
            &format!("t={t}"),
            &[&format!("--screenshot={}", file.display())],
        );
        std::fs::read(&file).unwrap()
    };
    let (early, late) = (shot("2"), shot("12"));
    assert!(early.starts_with(b"\x89PNG") && late.starts_with(b"\x89PNG"));
    assert_ne!(early, late, "the robot and the walkers moved between 2 s and 12 s");

    // A robot driven backwards into the border wall: its contacts are listed.
    let (e, hit) = common::timelines::wall_hit();
    let page2 = page_file("hit", &[&hit]);
    let dom = browse(&chromium, &page2, "t=1", &["--dump-dom"]);
    let listed = dom.matches("<li class=\"collision\"").count();
    assert_eq!(listed, e.summary.collisions, "every contact start is listed");
    assert!(listed > 0 && dom.contains("with static"), "{dom}");
    for p in [page, page2] {
        std::fs::remove_dir_all(p.parent().unwrap()).ok();
    }
}

#[test]
fn a_long_crowded_page_draws_every_mover_and_reports_its_frame_time() {
    let Some(chromium) = chromium("a_long_crowded_page_draws_every_mover_and_reports_its_frame_time") else {
        return;
    };
    let t = common::timelines::crowded();
    let page = page_file("crowd", &[&t]);
    let dom = browse(&chromium, &page, "t=150&bench", &["--dump-dom"]);
    let movers = view_attr(&dom, "data-movers-px");
    assert_eq!(movers[0].split(';').filter(|m| *m != "-").count(), 100);
    let at = dom.find("data-frame-ms=\"").expect("the bench ran") + "data-frame-ms=\"".len();
    let ms: f64 = dom[at..at + dom[at..].find('"').unwrap()].parse().unwrap();
    eprintln!(
        "crowded page ({} KB): {ms:.2} ms per drawn frame in headless Chromium",
        std::fs::metadata(&page).unwrap().len() / 1024
    );
    std::fs::remove_dir_all(page.parent().unwrap()).ok();
}
