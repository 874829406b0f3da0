//! How close a model's two best moves are: along its greedy episodes on
//! held-out random maps (20 m, 15 %, the network alone under its action
//! mask), the gap between the best and the second-best free move's
//! Q-value, relative to the best. Where that gap is a percent or two, a
//! small weight change flips the move, which is how a policy can churn
//! between snapshots of one run (Schaul et al., "The Phenomenon of Policy
//! Churn", NeurIPS 2022).
//!
//! ```text
//! cargo run --release --example action_gap -- models/gundamq-default.bpk 30
//! ```

use gundamq::agent::explore::argmax;
use gundamq::agent::model::Policy;
use gundamq::env::{Env, GridEnv, RewardConfig};
use gundamq::experiment::suite::SHIPPED_ROBOT;
use gundamq::scenario::builder::generated;
use gundamq::scenario::MapFamily;
use std::path::Path;

/// Decisions per episode at most (the maps' 200 s at 0.25 m cells are far fewer moves).
const MAX_DECISIONS: usize = 2_000;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(model), episodes) = (args.next(), args.next()) else {
        return Err("usage: action_gap MODEL.bpk [EPISODES (default 30; test seeds 0..EPISODES)]".into());
    };
    let episodes: u64 = match episodes {
        Some(n) => n
            .parse()
            .map_err(|_| format!("EPISODES: `{n}` is not a whole number"))?,
        None => 30,
    };
    let policy = Policy::load(Path::new(&model))?;
    let (mut reached, mut failed) = ((0, Vec::new()), (0, Vec::new()));
    for seed in 0..episodes {
        let s = generated(MapFamily::Random, 20, 0.15, seed, SHIPPED_ROBOT)?;
        let robot = gundamq::robot::shipped::load(&s.robot.urdf, &Default::default())?;
        let mut env = GridEnv::new(&s, &robot, policy.card.observation, RewardConfig::default())?;
        let mut obs = env.reset(seed).0.clone();
        let (mut gaps, mut success) = (Vec::new(), false);
        for _ in 0..MAX_DECISIONS {
            // One forward pass: the gap and the move come from the same values.
            let q = policy.greedy_q_values(&obs)?;
            let mut free: Vec<f32> = q.iter().copied().filter(|v| v.is_finite()).collect();
            free.sort_by(|a, b| b.total_cmp(a));
            if free.len() >= 2 {
                gaps.push(((free[0] - free[1]) / free[0].abs().max(1e-6)) as f64);
            }
            let (next, info) = env.step(argmax(&q));
            obs = next.clone();
            if info.terminated || info.truncated {
                success = info.reached;
                break;
            }
        }
        let kind = if success { &mut reached } else { &mut failed };
        kind.0 += 1;
        kind.1.extend(gaps);
    }
    println!("{model}, seeds 0..{episodes}: relative gap between the two best free moves");
    for (name, (n, mut g)) in [("reach the goal", reached), ("do not", failed)] {
        if g.is_empty() {
            println!("  {n} episodes {name}");
            continue;
        }
        g.sort_by(f64::total_cmp);
        let at = |f: f64| g[((g.len() - 1) as f64 * f) as usize];
        let under = g.iter().filter(|&&x| x < 0.01).count() as f64 / g.len() as f64;
        println!(
            "  {n} episodes {name}: {} decisions; p10 {:.2} %, median {:.2} %, p90 {:.2} %; under 1 %: {:.0} % of decisions",
            g.len(),
            100.0 * at(0.1),
            100.0 * at(0.5),
            100.0 * at(0.9),
            100.0 * under
        );
    }
    Ok(())
}
