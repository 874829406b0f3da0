//! `gundamq merge`: the shard folders of a sharded run into one output
//! folder, byte-identical to an unsharded run's deterministic files.

use anyhow::Context;
use clap::Args;
use gundamq::experiment::outputs::write_outputs;
use gundamq::experiment::shard::merge;
use gundamq::io::OutputSet;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The shard folders (each written by `compare --shard K/N` or `eval --shard K/N --out DIR`).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: MergeArgs) -> anyhow::Result<()> {
    let (run, records) = merge(&args.shards)?;
    let specs = run.specs()?;
    let cfg = run.config()?;
    let mut inputs = args.shards.clone();
    inputs.extend(specs.iter().flat_map(|s| s.input_files()));
    let mut set = OutputSet::create(&args.out, &inputs)?;
    write_outputs(&mut set, &specs, &records, &cfg).with_context(|| format!("writing {}", args.out.display()))?;
    if run.command == gundamq::experiment::shard::RunCommand::Eval {
        let summary = gundamq::experiment::outputs::eval_summary(&specs, &records, &cfg);
        set.write("eval.json", serde_json::to_string_pretty(&summary)?.as_bytes())?;
    }
    set.commit()?;
    errln!(
        "{} episodes from {} shards merged into {}",
        records.len(),
        args.shards.len(),
        args.out.display()
    );
    Ok(())
}
