//! Training sweeps: `train --sweep FILE --index I` runs entry I into its
//! own named output, `--resume-or-start` serves a requeued cluster task,
//! and `reproduce --models DIR` reads a sweep's models into Table II as
//! mean ± std over the training seeds.

use gundamq::env::ProgressDistance;
use gundamq::experiment::sweep::Sweep;
use std::path::Path;
use std::process::{Command, Output};

fn gundamq(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gundamq")).args(args).output().unwrap()
}

fn ok(args: &[&str]) -> Output {
    let o = gundamq(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    o
}

const SWEEP: &str = "[defaults]\nsteps = 100\nvalidate_every = 0\ncheckpoint_every = 50\n\n\
                     [[run]]\nvariant = \"full\"\nseed = 1\n\n[[run]]\nvariant = \"full\"\nseed = 2\n\n\
                     [[run]]\nvariant = \"a1\"\nseed = 7\nname = \"custom\"\nsteps = 120\nmin_density = 0.0\n\
                     progress = \"geodesic\"\npolyak = 0.001\nadvantage_alpha = 0.9\n\
                     lr_anneal = \"60:1e-4\"\nlayout_share = 0.6\n";

#[test]
fn sweep_entries_take_the_defaults_and_their_own_names() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, SWEEP).unwrap();
    let sweep = Sweep::load(&file).unwrap();
    assert_eq!(sweep.runs.len(), 3);
    let e = sweep.entry(0, &file).unwrap();
    assert_eq!(
        (e.name(), e.steps, e.seed),
        ("gundamq-full-s1".to_string(), Some(100), Some(1))
    );
    let cfg = e.config();
    assert_eq!(
        (cfg.total_steps, cfg.seed, cfg.validation.every, cfg.checkpoint_every),
        (100, 1, 0, 50)
    );
    assert_eq!(cfg.curriculum.min_density, 0.05, "the default curriculum");
    assert_eq!(
        cfg.reward.distance,
        ProgressDistance::Manhattan,
        "the paper's progress term"
    );
    let e = sweep.entry(2, &file).unwrap();
    assert_eq!((e.name(), e.steps), ("custom".to_string(), Some(120)));
    assert_eq!(e.config().curriculum.min_density, 0.0);
    assert_eq!(e.config().reward.distance, ProgressDistance::Geodesic);
    assert_eq!(e.config().dqn.polyak_tau, 0.001);
    assert_eq!(e.config().dqn.advantage_alpha, 0.9);
    let a = e.config().dqn.lr_anneal.expect("the entry's anneal");
    assert_eq!(
        (a.start, a.end, a.final_rate),
        (60, 120, 1e-4),
        "ends at the entry's steps"
    );
    assert_eq!(
        sweep.entry(0, &file).unwrap().config().dqn.lr_anneal,
        None,
        "the paper's constant rate"
    );
    assert_eq!(
        sweep.entry(0, &file).unwrap().config().dqn.polyak_tau,
        0.0,
        "the paper's online weights"
    );
    assert_eq!(
        sweep.entry(0, &file).unwrap().config().dqn.advantage_alpha,
        0.0,
        "the paper's Bellman target"
    );
    let err = sweep.entry(3, &file).unwrap_err().to_string();
    assert!(err.contains("s.toml") && err.contains("no entry 3"), "{err}");
    std::fs::write(&file, "[[run]]\nvariant = \"full\"\nsteps = \"many\"\n").unwrap();
    let err = Sweep::load(&file).unwrap_err().to_string();
    assert!(err.contains("s.toml:3"), "{err}");
    std::fs::write(&file, "[[run]]\nvarient = \"full\"\n").unwrap();
    assert!(Sweep::load(&file).unwrap_err().to_string().contains("varient"));
    std::fs::write(&file, "[[run]]\nlr_anneal = \"1e-4\"\n").unwrap();
    let err = Sweep::load(&file).unwrap_err().to_string();
    assert!(err.contains("s.toml:2") && err.contains("START:FINAL"), "{err}");
}

#[test]
fn a_sweep_trains_named_models_that_table_ii_reads_as_mean_and_std() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("s.toml");
    std::fs::write(&sweep, SWEEP).unwrap();
    let models = dir.path().join("models");
    let ablation = models.join("ablation");
    let (s, a) = (sweep.to_str().unwrap(), ablation.to_str().unwrap());
    for index in ["0", "1"] {
        ok(&["train", "--sweep", s, "--index", index, "--out", a, "--resume-or-start"]);
    }
    for seed in [1, 2] {
        let card = std::fs::read_to_string(ablation.join(format!("gundamq-full-s{seed}.json"))).unwrap();
        assert!(card.contains(&format!("\"seed\": {seed}")), "{card}");
    }
    // A requeued task: its checkpoint exists and it resumes, to the same end.
    let o = ok(&["train", "--sweep", s, "--index", "1", "--out", a, "--resume-or-start"]);
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("100 steps"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let e = gundamq(&["train", "--sweep", s, "--index", "9", "--out", a]);
    assert!(!e.status.success() && String::from_utf8_lossy(&e.stderr).contains("no entry 9"));
    let e = gundamq(&["train", "--name", "../escape", "--steps", "10", "--out", a]);
    assert!(!e.status.success() && String::from_utf8_lossy(&e.stderr).contains("plain file name"));

    // The shipped models beside the sweep's: Table II has three full models.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    for f in ["gundamq-default.bpk", "gundamq-default.json"] {
        std::fs::copy(repo.join(f), models.join(f)).unwrap();
    }
    for v in ["full", "a1", "a2", "a3", "dqn", "d3qn"] {
        for ext in ["bpk", "json"] {
            let f = format!("gundamq-{v}.{ext}");
            std::fs::copy(repo.join("ablation").join(&f), ablation.join(&f)).unwrap();
        }
    }
    let out = dir.path().join("report");
    let (m, r) = (models.to_str().unwrap(), out.to_str().unwrap());
    ok(&["reproduce", "--quick", "--commit", "test", "--models", m, "--out", r]);
    let csv = std::fs::read_to_string(out.join("table2.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with(",success_std"), "{csv}");
    let full = csv.lines().find(|l| l.starts_with("full,grid,")).unwrap();
    assert!(full.rsplit(',').next().unwrap().parse::<f64>().is_ok(), "{full}");
    let a1 = csv.lines().find(|l| l.starts_with("a1,grid,")).unwrap();
    assert!(a1.ends_with(",–"), "one a1 model, no std: {a1}");
    let md = std::fs::read_to_string(out.join("table2.md")).unwrap();
    assert!(
        md.lines()
            .any(|l| l.starts_with("| full | grid |") && l.contains(" ± ")),
        "{md}"
    );
    assert_eq!(md.matches("full (").count(), 3, "three full models listed: {md}");
}
