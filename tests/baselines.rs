//! The greedy baselines: the rule's choice against a brute-force scan of
//! the grid's own free moves, the loop escape getting it out of the dead
//! ends it loops in, and both baselines as methods of `compare` in both
//! modes.

use gundamq::agent::greedy::Greedy;
use gundamq::env::{Env, GridEnv, Mode, ObservationConfig, RewardConfig};
use gundamq::experiment::compare::{run_compare, CompareConfig, Method};
use gundamq::experiment::suite::ScenarioSpec;
use gundamq::grid::{Connectivity, MOVES_8};

#[test]
fn greedy_takes_the_free_move_nearest_the_goal() {
    let spec = ScenarioSpec::parse("random:0.2").unwrap();
    let mut decisions = 0;
    for seed in 0..8 {
        let scenario = spec.scenario(seed).unwrap();
        let robot = scenario.robot.load().unwrap();
        let mut env = GridEnv::new(&scenario, &robot, ObservationConfig::default(), RewardConfig::default()).unwrap();
        let mut greedy = Greedy::for_env(&env, false);
        let goal = env.goal_cell();
        let (obs, _) = env.reset(seed);
        let mut obs = obs.clone();
        for _ in 0..300 {
            let here = env.cell();
            // Brute force: every move the grid allows, by distance left.
            let g = &env.world().static_grid;
            let best = MOVES_8
                .iter()
                .enumerate()
                .filter_map(|(a, m)| {
                    let t = g.checked_cell(here.x as i64 + m.dx as i64, here.y as i64 + m.dy as i64)?;
                    g.move_cost(here, t, Connectivity::Eight)?;
                    let d = (t.x as f64 - goal.x as f64).hypot(t.y as f64 - goal.y as f64);
                    Some((a, d))
                })
                .fold(None, |acc: Option<(usize, f64)>, (a, d)| match acc {
                    Some((_, bd)) if bd <= d => acc,
                    _ => Some((a, d)),
                });
            let a = greedy.act(&obs, here);
            if let Some((b, _)) = best {
                assert_eq!(a, b, "seed {seed} at {here}");
            }
            decisions += 1;
            let (next, info) = env.step(a);
            obs.clone_from(next);
            if info.terminated || info.truncated {
                assert!(!info.collision, "greedy never drives into what it sees");
                break;
            }
        }
    }
    assert!(decisions > 100);
}

fn success(records: &[gundamq::episode::EpisodeRecord], m: Method) -> f64 {
    let mine: Vec<_> = records.iter().filter(|r| r.method == m).collect();
    mine.iter().filter(|r| r.success).count() as f64 / mine.len() as f64
}

#[test]
fn the_loop_escape_gets_greedy_out_of_dead_ends() {
    let specs = [ScenarioSpec::parse("random:0.15").unwrap()];
    let cfg = CompareConfig {
        algos: vec![Method::Greedy, Method::GreedyEscape],
        modes: vec![Mode::Grid],
        seeds: 30,
        ..Default::default()
    };
    let records = run_compare(&specs, &cfg, &|| {}).unwrap();
    let (plain, escape) = (
        success(&records, Method::Greedy),
        success(&records, Method::GreedyEscape),
    );
    // Greedy alone times out in front of concave obstacles; the escape's
    // visit counts walk it round them.
    assert!(plain < 0.7, "greedy alone {plain}");
    assert!(escape >= 0.9, "greedy with the escape {escape}");
    for r in records.iter().filter(|r| !r.success && r.method == Method::Greedy) {
        assert_eq!(r.collisions, 0, "greedy fails by looping, not by collisions");
    }
}

#[test]
fn both_baselines_run_in_both_modes_and_parse_by_name() {
    for name in ["greedy", "greedy-escape"] {
        let m: Method = name.parse().unwrap();
        assert_eq!(m.name(), name);
        assert!(Method::every().contains(&m) && !Method::all().contains(&m));
    }
    let specs = [ScenarioSpec::parse("empty").unwrap()];
    let cfg = CompareConfig {
        algos: vec![Method::Greedy, Method::GreedyEscape],
        seeds: 1,
        ..Default::default()
    };
    let records = run_compare(&specs, &cfg, &|| {}).unwrap();
    assert_eq!(records.len(), 4);
    for r in &records {
        assert!(r.success, "{} {} in an empty room", r.method, r.mode);
        assert!(r.ratio.unwrap() < 1.05, "straight to the goal: {:?}", r.ratio);
    }
}
