//! `gundamq observe`: what the RL environment returns after each action,
//! one JSON line per step (the observation a network would be fed).

use clap::Args;
use gundamq::env::{AnyEnv, Env, Mode, ObservationConfig, RewardConfig};
use gundamq::experiment::suite::ScenarioSpec;
use serde::Serialize;

#[derive(Args, Debug)]
pub struct ObserveArgs {
    /// A shipped world name, a scenario file, random:DENSITY or dynamic:DENSITY.
    pub scenario: String,
    /// grid or continuous.
    #[arg(long, default_value = "grid")]
    pub mode: Mode,
    /// The episode's seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Comma-separated compass actions 0..8 (E, NE, N, NW, W, SW, S, SE).
    #[arg(long, value_delimiter = ',')]
    pub actions: Vec<usize>,
}

/// One line: the state after reset (step 0) or after action `steps`.
#[derive(Serialize)]
struct Line<'a> {
    steps: usize,
    reward: f64,
    terminated: bool,
    truncated: bool,
    reached: bool,
    collision: bool,
    time: f64,
    /// `[history][channels][window][window]`, oldest frame first, row 0 at the bottom.
    shape: [usize; 4],
    frames: &'a [f32],
    /// `[history][6]`: v_x, v_y, ω, goal direction x, y, goal distance.
    vector: &'a [f32],
}

pub fn run(args: ObserveArgs) -> anyhow::Result<()> {
    if let Some(a) = args.actions.iter().find(|&&a| a >= 8) {
        anyhow::bail!("--actions: {a} is not a compass action 0..8");
    }
    let scenario = ScenarioSpec::parse(&args.scenario)?.scenario(args.seed)?;
    let robot = scenario.robot.load()?;
    let mut env = AnyEnv::new(
        args.mode,
        &scenario,
        &robot,
        ObservationConfig::default(),
        RewardConfig::default(),
    )?;
    let (obs, info) = env.reset(args.seed);
    let print = |obs: &gundamq::env::Observation, info: gundamq::env::StepInfo| {
        let line = Line {
            steps: info.steps,
            reward: info.reward,
            terminated: info.terminated,
            truncated: info.truncated,
            reached: info.reached,
            collision: info.collision,
            time: info.time,
            shape: [obs.history, obs.channels, obs.window, obs.window],
            frames: &obs.frames,
            vector: &obs.vector,
        };
        outln!("{}", serde_json::to_string(&line)?)
    };
    print(obs, info)?;
    for &a in &args.actions {
        let (obs, info) = env.step(a);
        print(obs, info)?;
        if info.terminated || info.truncated {
            break;
        }
    }
    Ok(())
}
