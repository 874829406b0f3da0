//! `gundamq tune-escape`: a model's loop-escape constant, scored on tuning
//! maps and written into its card.

use clap::Args;
use gundamq::agent::curriculum::TRAIN_SEED_BASE;
use gundamq::agent::model::EscapeScore;
use gundamq::agent::model::{save_card, Policy};
use gundamq::experiment::compare::SeedRange;
use gundamq::experiment::escape_tuning::{
    best, score_candidates, tune_escape, Tuned, TuningMaps, CANDIDATES, TUNING_SEED_BASE,
};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct TuneEscapeArgs {
    /// The model (FILE.bpk beside FILE.json); its card is rewritten with the result.
    #[arg(long, required_unless_present = "greedy", conflicts_with = "greedy")]
    pub model: Option<PathBuf>,
    /// Score the greedy-escape baseline instead (prints only: its constant is
    /// `GREEDY_REVISIT_PENALTY` in src/agent/greedy.rs).
    #[arg(long)]
    pub greedy: bool,
    /// Comma-separated candidate constants [default: 0.3,1,2,3,5,7,10,15,20,30].
    #[arg(long, value_delimiter = ',')]
    pub values: Vec<f32>,
    /// Seeds of the maze and of the complex layouts.
    #[arg(long, default_value = "2000..2020")]
    pub layout_seeds: SeedRange,
    /// Seeds of the random 20 m maps.
    #[arg(long, default_value = "2000..2100")]
    pub random_seeds: SeedRange,
    /// Obstacle density of the random maps.
    #[arg(long, default_value_t = 0.15)]
    pub density: f64,
    /// Evaluation ε while tuning (as `eval`'s).
    #[arg(long, default_value_t = gundamq::agent::model::EVAL_EPSILON)]
    pub epsilon: f64,
    /// Print the scores only; leave the card as it is.
    #[arg(long)]
    pub dry_run: bool,
}

pub fn run(args: TuneEscapeArgs) -> anyhow::Result<()> {
    if !(0.0..=1.0).contains(&args.epsilon) {
        anyhow::bail!("--epsilon must be in [0, 1], got {}", args.epsilon);
    }
    if !(0.0..0.5).contains(&args.density) {
        anyhow::bail!("--density must be in [0, 0.5), got {}", args.density);
    }
    for (flag, s) in [
        ("--layout-seeds", &args.layout_seeds),
        ("--random-seeds", &args.random_seeds),
    ] {
        if s.end() > TRAIN_SEED_BASE {
            anyhow::bail!("{flag}: seeds from {TRAIN_SEED_BASE} up are training maps; tune below it");
        }
    }
    let values = if args.values.is_empty() {
        CANDIDATES.to_vec()
    } else {
        args.values.clone()
    };
    if args.layout_seeds.first < TUNING_SEED_BASE || args.random_seeds.first < TUNING_SEED_BASE {
        errln!(
            "warning: seeds below {TUNING_SEED_BASE} are the test (0–999) and validation (1000–1999) seeds; \
             a constant tuned on them is not a held-out result"
        );
    }
    let maps = TuningMaps {
        layout_seeds: args.layout_seeds.first..args.layout_seeds.end(),
        random_seeds: args.random_seeds.first..args.random_seeds.end(),
        density: args.density,
    };
    let bar = super::Progress::new(values.len() * maps.episodes(), "episodes");
    let Some(model) = args.model.as_deref() else {
        let scores = score_candidates(Tuned::Greedy, &values, &maps, &|| bar.inc()).map_err(flag)?;
        bar.finish();
        let chosen = best(&scores).expect("at least one candidate").penalty;
        print_scores(&maps, &scores, chosen)?;
        errln!(
            "best for greedy-escape: {chosen} (in use: {}, GREEDY_REVISIT_PENALTY in src/agent/greedy.rs)",
            gundamq::agent::greedy::GREEDY_REVISIT_PENALTY
        );
        return Ok(());
    };
    let mut policy = Policy::load(model)?;
    policy.epsilon = args.epsilon;
    let mut tuning = tune_escape(&policy, &values, &maps, &|| bar.inc()).map_err(flag)?;
    bar.finish();
    tuning.command = super::command_line();
    print_scores(&maps, &tuning.scores, tuning.penalty)?;
    let was = policy.card.loop_escape.as_ref().map(|t| t.penalty);
    if args.dry_run {
        errln!("best: {} (--dry-run: the card is unchanged)", tuning.penalty);
        return Ok(());
    }
    let mut card = policy.card;
    let chosen = tuning.penalty;
    card.loop_escape = Some(tuning);
    save_card(&card, model)?;
    let before = was.map_or(
        format!("{} (the default)", gundamq::agent::model::REVISIT_PENALTY),
        |c| c.to_string(),
    );
    errln!(
        "wrote loop escape {chosen} into {} (was {before}); eval, compare and reproduce use it unless --revisit-penalty says otherwise",
        gundamq::agent::model::card_path(model).display()
    );
    Ok(())
}

/// A tuning error with the flag of the setting it names.
fn flag(e: gundamq::Error) -> anyhow::Error {
    super::with_flag(e, &[("candidates", "--values")])
}

/// The scores as a Markdown table, the chosen constant marked.
fn print_scores(maps: &TuningMaps, scores: &[EscapeScore], chosen: f32) -> anyhow::Result<()> {
    outln!("{}", maps.describe())?;
    outln!("| constant | successes | success |\n|---:|---:|---:|")?;
    for s in scores {
        let mark = if s.penalty == chosen { " ←" } else { "" };
        outln!(
            "| {} | {} / {} | {:.1} %{mark} |",
            s.penalty,
            s.successes,
            s.episodes,
            100.0 * s.successes as f64 / s.episodes as f64
        )?;
    }
    Ok(())
}
