//! `gundamq reproduce`: the paper's tables and figures into a report folder.

use clap::Args;
use gundamq::experiment::reproduce::{reproduce, ReproduceConfig};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Fewer seeds (a smoke test in a few minutes); says so in the report.
    #[arg(long)]
    pub quick: bool,
    /// Report folder.
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// Models folder (gundamq-default.bpk, ablation/).
    #[arg(long, default_value = "models")]
    pub models: PathBuf,
    /// Commit recorded in the report.
    #[arg(long, default_value = "unknown")]
    pub commit: String,
    /// Training steps for missing ablation models (default 25000, quick 2000).
    #[arg(long)]
    pub train_steps: Option<usize>,
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    if !args.models.is_dir() {
        anyhow::bail!(
            "--models {}: no such folder (it holds gundamq-default.bpk and ablation/)",
            args.models.display()
        );
    }
    let cfg = ReproduceConfig {
        quick: args.quick,
        out: args.out.clone(),
        models: args.models.clone(),
        commit: args.commit.clone(),
        train_steps: args.train_steps,
    };
    let t0 = std::time::Instant::now();
    let report = reproduce(&cfg, &mut |line| {
        errln!("[{:>6.1} s] {line}", t0.elapsed().as_secs_f64())
    })?;
    errln!(
        "{} files in {} ({:.0} s); start with {}",
        report.files.len(),
        args.out.display(),
        t0.elapsed().as_secs_f64(),
        args.out.join("README.md").display()
    );
    Ok(())
}
