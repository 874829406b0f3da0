//! Subcommands: parse arguments, call the library, print.

/// `println!` to stdout that returns the write error instead of
/// panicking: a reader that closes the pipe early ends the program
/// quietly ([`is_broken_pipe`]), any other failure is reported.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*).map_err($crate::cli::stdout_error)
    }};
}

/// `eprintln!` that never panics: with standard error closed (`2>&1 |
/// head -1`) progress and messages are dropped, and the work goes on.
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// `print!` as [`outln!`] does `println!`.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout(), $($arg)*).map_err($crate::cli::stdout_error)
    }};
}

mod compare;
mod eval;
mod merge;
mod observe;
mod plan;
mod replay;
mod reproduce;
mod robot;
mod run;
mod scen;
mod train;
mod tune_escape;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "gundamq",
    version,
    about = "Navigation simulator and planner suite for mobile robots",
    after_help = "Examples:
  gundamq compare                                    every planner and GundamQ, both modes, the default suite
  gundamq compare worlds/crossing.toml --algos astar,sipp --seeds 10 --record --out out/crossing
  gundamq replay out/crossing/episodes/crossing-astar-continuous-s0.timeline --html crossing.html
  gundamq plan --map maze --algo dstar-lite --svg maze.svg
  gundamq eval --map random --density 0.15 --seeds 0..100 --baselines
  gundamq robot turtlebot3_burger

Every command's options: docs/cli.md (or `gundamq help COMMAND`). The guide: docs/ (mdBook)."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Every planner in grid and continuous mode on the same scenarios (the main job).
    Compare(compare::CompareArgs),
    /// Plan one path on a grid map and print its metrics and a drawing.
    Plan(plan::PlanArgs),
    /// Run a MovingAI `.scen` benchmark file and compare with its optimal lengths.
    Scen(scen::ScenArgs),
    /// Print the differential-drive spec gundamq derives from a URDF.
    Robot(robot::RobotArgs),
    /// Run one episode in a physics world (no planner): goal-seek or constant wheels.
    Run(run::RunArgs),
    /// Watch recorded timelines (`--record`): an offline HTML player, an animated GIF, or MCAP for Foxglove.
    Replay(replay::ReplayArgs),
    /// The paper's Tables I–IV and figures, ours beside the paper's, into report/.
    Reproduce(reproduce::ReproduceArgs),
    /// Evaluate a trained GundamQ model with the metrics of `compare`.
    Eval(eval::EvalArgs),
    /// Train GundamQ (or an ablation or baseline) on generated maps.
    Train(Box<train::TrainArgs>),
    /// Tune a model's loop-escape constant on tuning maps and write it into its card.
    TuneEscape(tune_escape::TuneEscapeArgs),
    /// Merge the shard folders of a sharded `compare` or `eval` into what one run would have written.
    Merge(merge::MergeArgs),
    /// Print the RL environment's observation after each of a list of actions (JSON lines).
    Observe(observe::ObserveArgs),
}

use gundamq::experiment::compare::{Recording, SeedRange};

/// `--record`, `--record-seeds` and `--mcap`, shared by `compare` and `eval`.
#[derive(clap::Args, Debug, Clone)]
pub struct RecordArgs {
    /// Record the timelines of the first seed's episodes (every scenario, method and mode) under
    /// OUT/episodes/, and write OUT/replay-SCENARIO.html to watch them (`gundamq replay` plays
    /// timeline files).
    #[arg(long)]
    pub record: bool,
    /// Record these seeds' episodes instead of the first seed's (A..B or a count N meaning 0..N;
    /// implies --record).
    #[arg(long, value_name = "A..B")]
    pub record_seeds: Option<SeedRange>,
    /// Also write each recorded episode as MCAP beside its timeline (Foxglove's schemas; implies
    /// --record).
    #[arg(long)]
    pub mcap: bool,
}

impl RecordArgs {
    /// What a run of `seeds` records, if anything.
    pub fn recording(&self, seeds: SeedRange) -> Option<Recording> {
        let first = SeedRange {
            first: seeds.first,
            count: 1,
        };
        let seeds = self.record_seeds.or((self.record || self.mcap).then_some(first))?;
        Some(Recording { seeds, mcap: self.mcap })
    }
}

/// A library error about a setting, with the flag that sets it named
/// instead of the library's field (`flags`: field → flag).
pub fn with_flag(e: gundamq::Error, flags: &[(&str, &str)]) -> anyhow::Error {
    if let gundamq::Error::Invalid { field, reason } = &e {
        if let Some((_, flag)) = flags.iter().find(|(f, _)| f == field) {
            return anyhow::anyhow!("{flag}: {reason}");
        }
    }
    e.into()
}

/// This program's command line as a card records it (`gundamq …`).
pub fn command_line() -> String {
    std::env::args()
        .enumerate()
        .map(|(i, a)| if i == 0 { "gundamq".to_string() } else { a })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Parses a finite number above 0 (clap's value parser).
pub fn positive_f64(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{s}` is not a number above 0")),
    }
}

/// A failed write to standard output, saying so.
pub fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::Error::new(e).context("writing to standard output")
}

/// Whether an error is a write to a pipe whose reader has gone
/// (`gundamq compare | head -1`): then the program ends quietly, with
/// status 0, like the other tools of a shell pipeline.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Compare(args) => compare::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Scen(args) => scen::run(args),
        Command::Robot(args) => robot::run(args),
        Command::Run(args) => run::run(args),
        Command::Replay(args) => replay::run(args),
        Command::Train(args) => train::run(*args),
        Command::TuneEscape(args) => tune_escape::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Observe(args) => observe::run(args),
    }
}

/// Progress over `total` `unit`: a bar on a terminal; without one (a
/// cluster job's log) a line every 30 s on stderr.
pub struct Progress {
    bar: indicatif::ProgressBar,
    total: usize,
    unit: &'static str,
    done: std::sync::atomic::AtomicUsize,
    started: std::time::Instant,
    last_line: std::sync::Mutex<std::time::Instant>,
}

impl Progress {
    pub fn new(total: usize, unit: &'static str) -> Self {
        use std::io::IsTerminal;
        let bar = if std::io::stderr().is_terminal() {
            indicatif::ProgressBar::new(total as u64)
        } else {
            indicatif::ProgressBar::hidden()
        };
        let template = format!("{{bar:40}} {{pos}}/{{len}} {unit} {{elapsed}} (eta {{eta}}) {{msg}}");
        bar.set_style(indicatif::ProgressStyle::with_template(&template).expect("valid template"));
        let now = std::time::Instant::now();
        Progress {
            bar,
            total,
            unit,
            done: Default::default(),
            started: now,
            last_line: std::sync::Mutex::new(now),
        }
    }

    /// One more done (from any thread).
    pub fn inc(&self) {
        self.bar.inc(1);
        let done = self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        self.line(done, "");
    }

    /// `done` so far, with a message (training's figures).
    pub fn set(&self, done: usize, message: &str) {
        self.bar.set_position(done as u64);
        self.bar.set_message(message.to_string());
        self.done.store(done, std::sync::atomic::Ordering::Relaxed);
        self.line(done, message);
    }

    /// Without a terminal: a line every 30 s, and one at the end.
    fn line(&self, done: usize, message: &str) {
        if !self.bar.is_hidden() {
            return;
        }
        let mut last = self.last_line.lock().unwrap_or_else(|e| e.into_inner());
        if last.elapsed().as_secs() >= 30 || done == self.total {
            let sep = if message.is_empty() { "" } else { " · " };
            errln!(
                "{done}/{} {} after {:.0} s{sep}{message}",
                self.total,
                self.unit,
                self.started.elapsed().as_secs_f64()
            );
            *last = std::time::Instant::now();
        }
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// The model `--model` names, or the shipped default compiled into the binary;
/// `revisit_penalty` overrides its card's loop-escape constant.
/// `--jobs` as the thread count: every core when not given, at most
/// [`gundamq::experiment::compare::MAX_JOBS_PER_CORE`] per core (capping says so).
pub fn worker_threads(jobs: Option<usize>) -> anyhow::Result<usize> {
    use gundamq::experiment::compare::MAX_JOBS_PER_CORE;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match jobs {
        None => Ok(cores),
        Some(0) => anyhow::bail!("--jobs must be at least 1 (leave it out to use every core)"),
        Some(n) if n > MAX_JOBS_PER_CORE * cores => {
            let cap = MAX_JOBS_PER_CORE * cores;
            errln!("--jobs {n}: capped at {cap} ({MAX_JOBS_PER_CORE} per core on this machine's {cores})");
            Ok(cap)
        }
        Some(n) => Ok(n),
    }
}

/// The files a comparison run reads its episodes from: the scenarios' own
/// and the model's, which its output folder must keep apart from.
pub fn run_inputs(
    specs: &[gundamq::experiment::suite::ScenarioSpec],
    model: Option<&std::path::Path>,
) -> Vec<std::path::PathBuf> {
    let mut inputs: Vec<std::path::PathBuf> = specs.iter().flat_map(|s| s.input_files()).collect();
    if let Some(model) = model {
        inputs.push(model.to_path_buf());
        inputs.push(gundamq::agent::model::card_path(model));
    }
    inputs
}

pub fn load_policy(
    model: Option<&std::path::Path>,
    epsilon: f64,
    revisit_penalty: Option<f32>,
) -> anyhow::Result<gundamq::agent::model::Policy> {
    if !(0.0..=1.0).contains(&epsilon) {
        anyhow::bail!("--epsilon must be in [0, 1], got {epsilon}");
    }
    if let Some(c) = revisit_penalty.filter(|c| !(*c >= 0.0 && c.is_finite())) {
        anyhow::bail!("--revisit-penalty must be a finite number ≥ 0, got {c}");
    }
    let mut policy = match model {
        Some(path) => gundamq::agent::model::Policy::load(path)?,
        None => gundamq::agent::model::Policy::shipped()?,
    };
    policy.epsilon = epsilon;
    if let Some(c) = revisit_penalty {
        policy.revisit_penalty = c;
    }
    Ok(policy)
}
