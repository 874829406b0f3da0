//! Recorded timelines: what they hold against the episode that made them
//! (its record's trajectory and length, the scripts replayed on their own),
//! their file format's checks, and their size at the scale of a long crowded
//! episode.

mod common;

use gundamq::env::Mode;
use gundamq::episode::navigate::run_navigation_timeline;
use gundamq::episode::navigate::NavConfig;
use gundamq::plan::Algorithm;
use gundamq::replay::{file, html, EventKind, Timeline};
use gundamq::scenario::Scenario;
use gundamq::sim::GridWorld;
use std::path::{Path, PathBuf};

fn crossing() -> Scenario {
    Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/crossing.toml")).unwrap()
}

fn recorded(s: &Scenario, algo: Algorithm, mode: Mode, seed: u64) -> (gundamq::episode::EpisodeRecord, Timeline) {
    let robot = s.robot.load().unwrap();
    run_navigation_timeline(s, &robot, (algo, mode, seed), &NavConfig::default()).unwrap()
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gundamq-replay-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_continuous_timeline_is_the_episodes_own_trajectory_step_by_step() {
    let s = crossing();
    let (record, t) = recorded(&s, Algorithm::Astar, Mode::Continuous, 0);
    assert!(record.success, "the reference episode succeeds");
    // One frame per measured state: the start and every control step.
    let poses: Vec<[f64; 2]> = t.frames.iter().map(|f| [f.pose[0] as f64, f.pose[1] as f64]).collect();
    assert_eq!(poses.len(), record.trajectory.len());
    for (p, q) in poses.iter().zip(&record.trajectory) {
        assert!(
            (p[0] - q[0]).abs() < 1e-5 && (p[1] - q[1]).abs() < 1e-5,
            "{p:?} vs {q:?}"
        );
    }
    let period = s.timing.control_period as f32;
    for w in t.frames.windows(2) {
        assert!(
            (w[1].t - w[0].t - period).abs() < 1e-4,
            "frames one control period apart"
        );
    }
    assert!(
        t.frames[..t.frames.len() - 1].iter().all(|f| f.wheels.is_some()),
        "each command is kept"
    );
    // Every plan is in the events, and the arrival closes them.
    let replans = t
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Replan { .. }))
        .count();
    assert_eq!(replans, record.plans);
    assert!(!t.plans.is_empty() && t.plans.len() <= record.plans);
    assert!(matches!(t.events.last().unwrap().kind, EventKind::Goal));
    let m = t.metrics.as_ref().unwrap();
    assert_eq!(
        (m.success, m.collisions, m.length),
        (record.success, record.collisions, record.length)
    );
    // Interpolation halfway between two frames lies halfway.
    let (a, b) = (&t.frames[10], &t.frames[11]);
    let mid = t.pose_at(f64::from(a.t + b.t) / 2.0).unwrap();
    assert!((mid[0] - f64::from(a.pose[0] + b.pose[0]) / 2.0).abs() < 1e-5);
}

#[test]
fn grid_timeline_movers_are_the_scripts_replayed_alone() {
    let s = crossing();
    let (record, t) = recorded(&s, Algorithm::Astar, Mode::Grid, 3);
    assert_eq!(t.header.movers.len(), s.moving.len());
    let robot = s.robot.load().unwrap();
    // The crossing's walkers follow their scripts whatever the robot does:
    // a world of the same seed, advanced by the recorded ticks, has them
    // where the timeline does.
    let mut gw = GridWorld::new(&s, robot.footprint_radius, 3).unwrap();
    let mut now = 0.0;
    for f in &t.frames {
        gw.advance(f64::from(f.t) - now);
        now = f64::from(f.t);
        for (i, (got, want)) in f.movers.iter().zip(gw.obstacle_poses()).enumerate() {
            match (got, want) {
                (Some(g), Some(w)) => assert!(
                    (f64::from(g[0]) - w[0]).abs() < 1e-4 && (f64::from(g[1]) - w[1]).abs() < 1e-4,
                    "mover {i} at t = {}: {g:?} vs {w:?}",
                    f.t
                ),
                (None, None) => {}
                other => panic!("mover {i} at t = {}: {other:?}", f.t),
            }
        }
    }
    let walked: f64 = t
        .frames
        .windows(2)
        .map(|w| f64::from(w[1].pose[0] - w[0].pose[0]).hypot(f64::from(w[1].pose[1] - w[0].pose[1])))
        .sum();
    assert!((walked - record.length).abs() < 1e-3, "{walked} vs {}", record.length);
}

#[test]
fn a_contact_becomes_a_collision_event_where_the_robot_was() {
    // Full speed straight into the border wall.
    let (episode, timeline) = common::timelines::wall_hit();
    assert!(episode.summary.collisions > 0, "the robot hits the wall");
    let hits: Vec<_> = timeline
        .events
        .into_iter()
        .filter_map(|e| match e.kind {
            EventKind::Collision { at, with } => Some((e.t, at, with)),
            _ => None,
        })
        .collect();
    assert_eq!(hits.len(), episode.summary.collisions);
    let (t, at, with) = &hits[0];
    assert_eq!(with, "static");
    // Where the robot was at that moment, per the trace.
    let state = episode.states.iter().find(|st| (st.t as f32 - t).abs() < 1e-4).unwrap();
    assert!((f64::from(at[0]) - state.x).abs() < 0.2 && (f64::from(at[1]) - state.y).abs() < 0.2);
}

#[test]
fn files_round_trip_and_bad_ones_get_errors_naming_them() {
    let (_, t) = recorded(&crossing(), Algorithm::Astar, Mode::Grid, 0);
    let d = dir("files");
    let path = d.join("a.timeline");
    file::write(&path, &t).unwrap();
    assert_eq!(file::read(&path).unwrap(), t);
    let bytes = std::fs::read(&path).unwrap();
    // Truncated.
    let cut = d.join("cut.timeline");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let e = file::read(&cut).unwrap_err().to_string();
    assert!(e.contains("cut.timeline") && e.contains("truncated"), "{e}");
    // Another version.
    let mut other = t.clone();
    other.version = 99;
    let newer = d.join("newer.timeline");
    std::fs::write(&newer, file::to_bytes(&other)).unwrap();
    let e = file::read(&newer).unwrap_err().to_string();
    assert!(
        e.contains("newer.timeline") && e.contains("version 99") && e.contains("version 1"),
        "{e}"
    );
    // Not a timeline at all.
    let json = d.join("results.json");
    std::fs::write(&json, b"{\"a\": 1}").unwrap();
    let e = file::read(&json).unwrap_err().to_string();
    assert!(e.contains("results.json"), "{e}");
    // A frame that lost a mover.
    let mut broken = t.clone();
    broken.frames[3].movers.pop();
    let e = file::from_bytes(&file::to_bytes(&broken), Path::new("x.timeline"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("frame 3") && e.contains("moving obstacles"), "{e}");
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn a_long_crowded_episode_stays_a_few_megabytes() {
    let t = common::timelines::crowded();
    let bytes = file::to_bytes(&t);
    let page = html::page("crowd", &[&t]);
    eprintln!(
        "200 s at 10 Hz, 100 movers: timeline {} KB, page {} KB",
        bytes.len() / 1024,
        page.len() / 1024
    );
    assert!(bytes.len() < 4 << 20, "timeline {} bytes", bytes.len());
    assert!(page.len() < 6 << 20, "page {} bytes", page.len());
}

#[test]
fn the_page_is_self_contained_and_carries_every_timeline() {
    let s = crossing();
    let (_, a) = recorded(&s, Algorithm::Astar, Mode::Grid, 0);
    let (_, b) = recorded(&s, Algorithm::Astar, Mode::Continuous, 0);
    let page = html::page("crossing <test>", &[&a, &b]);
    assert!(page.contains("crossing &lt;test&gt;"), "the title is escaped");
    for banned in ["http://", "https://", "<link", "src=", "@import", "url("] {
        assert!(
            !page.contains(banned),
            "the page must not load anything: found `{banned}`"
        );
    }
    let start = page.find("type=\"application/json\">").unwrap() + "type=\"application/json\">".len();
    let end = start + page[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&page[start..end]).unwrap();
    let tls = data["timelines"].as_array().unwrap();
    assert_eq!(tls.len(), 2);
    assert_eq!(tls[1]["t"].as_array().unwrap().len(), b.frames.len());
    assert_eq!(tls[0]["header"]["mode"], "grid");
}

#[test]
fn the_gif_shows_the_frames_the_pictures_draw_and_stays_small() {
    use gundamq::replay::gif::{frame_svg, write_gif, GifOptions};
    let (_, t) = recorded(&crossing(), Algorithm::Astar, Mode::Continuous, 0);
    let opts = GifOptions::default();
    let mut bytes = Vec::new();
    let count = write_gif(&t, opts, &mut bytes).unwrap();
    let step = opts.speed / opts.fps;
    assert_eq!(count, (t.duration() / step).ceil() as usize + 1);
    assert!(bytes.len() < 400 << 10, "{} KB for the crossing", bytes.len() >> 10);
    // Decoded and composed as a viewer composes it, frame k is the
    // picture of k · step within the palette's rounding.
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(&bytes[..]).unwrap();
    let (w, h) = (decoder.width() as usize, decoder.height() as usize);
    let mut canvas = vec![0u8; w * h * 3];
    let mut k = 0;
    while let Some(f) = decoder.read_next_frame().unwrap() {
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let p = &f.buffer[(y * f.width as usize + x) * 4..][..4];
                if p[3] > 0 {
                    let at = ((f.top as usize + y) * w + f.left as usize + x) * 3;
                    canvas[at..at + 3].copy_from_slice(&p[..3]);
                }
            }
        }
        if k == 0 || k == count / 3 || k == count - 1 {
            let now = (k as f64 * step).min(t.duration());
            let (rw, rh, want) = gundamq::render::png::svg_to_rgb(&frame_svg(&t, now, opts).unwrap(), 1.0).unwrap();
            assert_eq!((rw as usize, rh as usize), (w, h));
            let err: f64 = canvas
                .iter()
                .zip(&want)
                .map(|(a, b)| (*a as f64 - *b as f64).abs())
                .sum::<f64>()
                / canvas.len() as f64;
            assert!(err < 2.0, "frame {k}: mean error {err:.2} per channel");
        }
        k += 1;
    }
    assert_eq!(k, count);
}

#[test]
fn with_lidar_perception_the_stacks_scans_are_recorded_from_the_robot() {
    let s = crossing();
    let robot = s.robot.load().unwrap();
    let cfg = NavConfig {
        perception: gundamq::nav::Perception::Lidar,
        ..Default::default()
    };
    let (_, t) = run_navigation_timeline(&s, &robot, (Algorithm::Astar, Mode::Continuous, 0), &cfg).unwrap();
    assert!(t.scans.len() > 10, "{} scans", t.scans.len());
    assert!(t.scans.windows(2).all(|w| w[0].t < w[1].t), "each scan once, in order");
    // Each scan was taken where the robot stood then (the scanner's mount
    // is a few centimetres off its centre).
    for scan in &t.scans {
        let p = t.pose_at(f64::from(scan.t)).unwrap();
        let off = (f64::from(scan.origin[0]) - p[0]).hypot(f64::from(scan.origin[1]) - p[1]);
        assert!(off < 0.2, "scan at {} s taken {off:.3} m from the robot", scan.t);
    }
}
