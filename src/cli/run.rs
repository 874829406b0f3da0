//! `gundamq run`: one episode in the physics world, without a planner.

use anyhow::Context;
use clap::Args;
use gundamq::control::parse_controller;
use gundamq::env::Mode;
use gundamq::episode::{check_finite, run_episode_observed, trace_csv, Episode};
use gundamq::io::write_file_atomic;
use gundamq::render::world_svg::{draw_world_svg, Trail, WorldPicture};
use gundamq::replay::timeline::Metrics;
use gundamq::replay::{file, Recorder};
use gundamq::scenario::{PlacedShape, Scenario};
use gundamq::sim::lidar::{scans_csv, Lidar, Scan};
use gundamq::sim::PhysicsWorld;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct RunArgs {
    /// The scenario, e.g. worlds/simple.toml.
    pub world: PathBuf,
    /// Use this URDF instead of the scenario's robot.
    #[arg(long, value_name = "FILE.urdf")]
    pub robot: Option<PathBuf>,
    /// Seed of the random-walk scripts, and of the phases with --phases seeded (default: the
    /// scenario's seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Where the moving obstacles' scripts start, as compare's --phases: as-written or seeded
    /// [default: the scenario's `phases`].
    #[arg(long)]
    pub phases: Option<gundamq::scenario::Phases>,
    /// `goal-seek` or `wheels:LEFT,RIGHT` (constant wheel speeds, rad/s).
    #[arg(long, default_value = "goal-seek")]
    pub controller: String,
    /// Write the measured trace, one CSV row per control step; with a robot that has a lidar, its
    /// scans go beside it into FILE.scans.csv (one row per scan, a column per beam).
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Write an SVG picture of the world and the driven path (and the last scan's hits, with a
    /// lidar).
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Record the episode's timeline (`gundamq replay` plays it).
    #[arg(long, value_name = "FILE.timeline")]
    pub record: Option<PathBuf>,
    /// Write the episode's timeline as MCAP (Foxglove's schemas) here.
    #[arg(long, value_name = "FILE.mcap")]
    pub mcap: Option<PathBuf>,
    /// Print exactly one JSON object with the summary.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let mut scenario = Scenario::load(&args.world)?;
    if let Some(p) = args.phases {
        scenario.phases = p;
    }
    let urdf = args.robot.clone().unwrap_or_else(|| scenario.robot.urdf.clone());
    let robot = gundamq::robot::shipped::load(&urdf, &scenario.robot.options)?;
    let mut controller = parse_controller(&args.controller).context("--controller")?;
    let seed = args.seed.unwrap_or(scenario.seed);
    let mut world = PhysicsWorld::new(&scenario, &robot, seed)?;
    // Scans are cast only when something records them.
    let lidar = match args.trace.is_some() || args.svg.is_some() || args.record.is_some() || args.mcap.is_some() {
        true => Lidar::of_robot(&robot, seed)?,
        false => None,
    };
    let mut recorder = (args.record.is_some() || args.mcap.is_some())
        .then(|| Recorder::new(&scenario, &robot, (&controller.name(), Mode::Continuous, seed)));
    let (episode, scans) = run_scanned(&mut world, controller.as_mut(), lidar, recorder.as_mut());
    check_finite(&episode)?;
    if let Some(rec) = recorder {
        write_recording(&args, rec, &episode)?;
    }
    if let Some(path) = &args.trace {
        write_file_atomic(path, trace_csv(&episode.states).as_bytes()).context("writing the trace")?;
        if !scans.is_empty() {
            let file = path.with_extension("scans.csv");
            write_file_atomic(&file, scans_csv(&scans).as_bytes()).context("writing the scans")?;
        }
    }
    let s = &episode.summary;
    if let Some(path) = &args.svg {
        let hits = scans.last().map(Scan::points).unwrap_or_default();
        let picture = picture(&scenario, &world, (&episode, &hits), &robot.name, &controller.name());
        write_file_atomic(path, picture.as_bytes())?;
    }
    if args.json {
        let mut v = serde_json::to_value(s)?;
        v["world"] = scenario.name.clone().into();
        v["robot"] = robot.name.clone().into();
        v["controller"] = controller.name().into();
        v["seed"] = seed.into();
        outln!("{v}")?;
        return Ok(());
    }
    outln!(
        "world       {} ({} m × {} m, {} moving obstacles)",
        scenario.name,
        scenario.size[0],
        scenario.size[1],
        scenario.moving.len()
    )?;
    outln!("robot       {} ({})", robot.name, urdf.display())?;
    outln!("controller  {} (seed {seed})", controller.name())?;
    outln!(
        "outcome     {} after {:.1} s, {} control steps; {:.2} m from the goal",
        if s.success {
            "success"
        } else if s.reached {
            "reached with collisions"
        } else {
            "not reached"
        },
        s.sim_time,
        s.steps,
        s.final_distance
    )?;
    outln!("path        {:.2} m", s.path_length)?;
    outln!(
        "collisions  {} contact starts, {} steps in contact",
        s.collisions,
        s.collision_steps
    )?;
    outln!("smoothness  mean |Δ²a| = {:.4} m/s² (measured)", s.mean_jerk)?;
    outln!(
        "speed       {:.1} ms wall, {:.0}× real time",
        s.wall_ms,
        s.real_time_factor
    )?;
    Ok(())
}

/// The recorded timeline, closed with the episode's summary, where
/// `--record` and `--mcap` ask.
fn write_recording(args: &RunArgs, rec: Recorder, episode: &Episode) -> anyhow::Result<()> {
    let timeline = rec.close(Metrics::of_summary(&episode.summary));
    if let Some(path) = &args.record {
        file::write(path, &timeline).context("writing the timeline")?;
    }
    if let Some(path) = &args.mcap {
        let bytes = gundamq::replay::mcap::to_mcap(&timeline)?;
        write_file_atomic(path, &bytes).context("writing the MCAP file")?;
    }
    Ok(())
}

/// The world, the obstacles where they ended and the driven path with its
/// contacts, as SVG.
fn picture(
    scenario: &Scenario,
    world: &PhysicsWorld,
    (episode, hits): (&Episode, &[[f64; 2]]),
    robot: &str,
    controller: &str,
) -> String {
    let trail: Vec<[f64; 2]> = episode.states.iter().map(|st| [st.x, st.y]).collect();
    let moving: Vec<PlacedShape> = world
        .obstacles()
        .filter(|o| o.active)
        .map(|o| PlacedShape {
            shape: o.shape.clone(),
            position: o.position,
            angle: o.angle,
        })
        .collect();
    let reached = if episode.summary.reached {
        "reached"
    } else {
        "not reached"
    };
    let title = format!("{} · {robot} · {controller} · {reached}", scenario.name);
    let trails = [Trail {
        points: &trail,
        colour: "#d62728",
        dashed: false,
        label: controller.to_string(),
        contacts: world.contacts(),
    }];
    draw_world_svg(&WorldPicture {
        scenario,
        trails: &trails,
        moving: &moving,
        appeared: &[],
        tracks: &[],
        robot: None,
        scan_hits: hits,
        title: &title,
        extent: gundamq::render::world_svg::WORLD_PX,
    })
}

/// The episode, and the scans `lidar` (if any) took at its rate.
fn run_scanned(
    world: &mut PhysicsWorld,
    controller: &mut dyn gundamq::control::Controller,
    mut lidar: Option<Lidar>,
    mut recorder: Option<&mut Recorder>,
) -> (Episode, Vec<Scan>) {
    let mut scans = Vec::new();
    let mut next_scan = 0.0;
    let episode = run_episode_observed(world, controller, &mut |w| {
        if let Some(rec) = recorder.as_deref_mut() {
            rec.physics(w, &w.state(), None);
        }
        if let Some(lidar) = lidar.as_mut().filter(|_| w.time() >= next_scan - 1e-9) {
            let scan = lidar.scan(w);
            if let Some(rec) = recorder.as_deref_mut() {
                rec.scan(&scan, &lidar.config);
            }
            scans.push(scan);
            next_scan += lidar.period();
        }
    });
    (episode, scans)
}
