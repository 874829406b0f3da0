//! `gundamq train`: train GundamQ (or an ablation / baseline) on the curriculum.

use clap::Args;
use gundamq::agent::network::Variant;
use gundamq::env::Mode;
use gundamq::experiment::training::{train, RunFiles, TrainConfig};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct TrainArgs {
    /// grid or continuous.
    #[arg(long, default_value = "grid")]
    pub mode: Mode,
    /// full, a1 (w/o spatial attention), a2 (w/o multi-scale LSTM), a3 (w/o adaptive exploration), dqn, d3qn.
    #[arg(long, default_value = "full")]
    pub variant: Variant,
    /// Environment steps.
    #[arg(long, default_value_t = 60_000)]
    pub steps: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output folder: NAME.bpk + NAME.json (the model), NAME.episodes.csv, NAME.checkpoint/.
    #[arg(long, default_value = "out/train")]
    pub out: PathBuf,
    /// File name stem (default: gundamq-VARIANT).
    #[arg(long)]
    pub name: Option<String>,
    /// Continue from NAME.checkpoint/ (same mode, variant and seed).
    #[arg(long)]
    pub resume: bool,
    /// One learning step every N environment steps.
    #[arg(long)]
    pub train_every: Option<usize>,
    /// Hard target-network update period, in learning steps.
    #[arg(long)]
    pub target_every: Option<usize>,
    /// The collision penalty R_c (default −5, the paper's; weighted by ω_c = 0.3).
    #[arg(long, allow_hyphen_values = true)]
    pub collision: Option<f64>,
    /// Whether a collision ends a training episode (evaluation episodes always end).
    #[arg(long)]
    pub collision_ends: Option<bool>,
    /// Act only over the moves the observation shows free (default true; false is the paper's unmasked agent).
    #[arg(long)]
    pub action_mask: Option<bool>,
    /// The loop escape in the behaviour policy and validation: per-visit penalty (default 0: off, as in the paper).
    #[arg(long)]
    pub escape: Option<f32>,
    /// Validate with the loop escape at this per-visit penalty (default: --escape's, else 0: the network alone).
    #[arg(long)]
    pub validate_escape: Option<f32>,
    /// Also validate on N maze and N complex layouts (default 0: random maps only).
    #[arg(long)]
    pub validate_structured: Option<usize>,
    /// Add the robot's trail (layers 5 and 6: the cells it entered this episode) to the observation (default false).
    #[arg(long)]
    pub trail: Option<bool>,
    /// Discount γ (default 0.99, the paper's).
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Steps of the return before bootstrapping (default 1: the paper's one-step targets).
    #[arg(long)]
    pub n_step: Option<usize>,
    /// Validate the network on held-out maps every N steps and keep the best snapshot (default 5000; 0: keep the last).
    #[arg(long)]
    pub validate_every: Option<usize>,
    /// Checkpoint every N steps (at the next episode end).
    #[arg(long)]
    pub checkpoint_every: Option<usize>,
}

/// The flag of each setting the library validates.
const FLAGS: [(&str, &str); 7] = [
    ("total_steps", "--steps"),
    ("n_step", "--n-step"),
    ("gamma", "--gamma"),
    ("escape", "--escape"),
    ("validation.escape", "--validate-escape"),
    ("checkpoint_every", "--checkpoint-every"),
    (
        "batch_size / train_every / target_every",
        "--train-every / --target-every",
    ),
];

/// The run's settings: the paper's for the variant, with every option given.
fn config(args: &TrainArgs) -> TrainConfig {
    let mut cfg = TrainConfig::new(args.mode, args.variant, args.steps, args.seed);
    if let Some(k) = args.train_every {
        cfg.dqn.train_every = k;
    }
    if let Some(k) = args.target_every {
        cfg.dqn.target_every = k;
    }
    if let Some(c) = args.collision {
        cfg.reward.collision = c;
    }
    if let Some(b) = args.collision_ends {
        cfg.collision_ends_episode = b;
    }
    if let Some(b) = args.action_mask {
        cfg.dqn.action_mask = b;
    }
    if let Some(c) = args.escape {
        cfg.escape = c;
        cfg.validation.escape = c;
    }
    if let Some(c) = args.validate_escape {
        cfg.validation.escape = c;
    }
    if let Some(n) = args.validate_structured {
        cfg.validation.structured = n;
    }
    if let Some(b) = args.trail {
        cfg.dqn.observation.trail = b;
    }
    if let Some(g) = args.gamma {
        cfg.dqn.gamma = g;
    }
    if let Some(k) = args.n_step {
        cfg.dqn.n_step = k;
    }
    if let Some(k) = args.validate_every {
        cfg.validation.every = k;
    }
    if let Some(k) = args.checkpoint_every {
        cfg.checkpoint_every = k;
    }
    cfg
}

pub fn run(args: TrainArgs) -> anyhow::Result<()> {
    let cfg = config(&args);
    let name = args
        .name
        .clone()
        .unwrap_or_else(|| format!("gundamq-{}", args.variant.name()));
    // Bad settings are reported before anything on disk is looked at.
    cfg.validate().map_err(|e| super::with_flag(e, &FLAGS))?;
    let files = RunFiles::new(&args.out, &name);
    if !args.resume && files.checkpoint.exists() {
        anyhow::bail!(
            "{} exists: pass --resume to continue that run, or remove it to start afresh",
            files.checkpoint.display()
        );
    }
    let command = std::env::args()
        .enumerate()
        .map(|(i, a)| if i == 0 { "gundamq".to_string() } else { a })
        .collect::<Vec<_>>()
        .join(" ");
    let summary = {
        let mut progress = Progress::new(args.steps);
        let summary = train(&cfg, &files, args.resume, &command, &mut |p| progress.show(p));
        progress.bar.finish_and_clear();
        summary?
    };
    let rate = summary.state.recent_success();
    eprintln!(
        "{} steps, {} episodes in {:.0} s; last-100 success {:.0}%; model {} (+ .json), log {}",
        summary.state.step,
        summary.state.episode,
        summary.state.wall_s,
        rate * 100.0,
        files.model.display(),
        files.episodes.display()
    );
    if let Some(b) = &summary.card.selected {
        eprintln!(
            "the model is the snapshot of step {} (validation: {:.0}% success, paper-SR {:.3} on {})",
            b.step,
            b.success_rate * 100.0,
            b.paper_sr,
            b.maps
        );
    }
    Ok(())
}

/// The progress bar on a terminal, else a line every 30 s on stderr.
struct Progress {
    bar: ProgressBar,
    last_line: std::time::Instant,
}

impl Progress {
    fn new(steps: usize) -> Self {
        let bar = if std::io::stderr().is_terminal() {
            ProgressBar::new(steps as u64)
        } else {
            ProgressBar::hidden()
        };
        bar.set_style(
            ProgressStyle::with_template("{bar:30} {pos}/{len} steps {elapsed} (eta {eta}) {msg}")
                .expect("valid template"),
        );
        Progress {
            bar,
            last_line: std::time::Instant::now(),
        }
    }

    fn show(&mut self, p: &gundamq::experiment::training::Progress) {
        let best = p
            .best_validation
            .map_or(String::new(), |v| format!(" · best validation {:.0}%", v * 100.0));
        let msg = format!(
            "ep {} · success {:.0}% · ε {:.2} · loss {:.4} · {:.0} steps/s{best}",
            p.episode,
            p.success_rate * 100.0,
            p.epsilon,
            p.loss,
            p.steps_per_s
        );
        self.bar.set_position(p.step as u64);
        self.bar.set_message(msg.clone());
        if self.bar.is_hidden() && self.last_line.elapsed().as_secs() >= 30 {
            eprintln!("step {}/{} {msg}", p.step, p.total);
            self.last_line = std::time::Instant::now();
        }
    }
}
