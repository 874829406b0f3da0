//! Sharded runs for clusters: `--shard K/N` runs the K-th of N disjoint
//! slices of a run's episode list, and [`merge`] puts the slices back
//! together into exactly what one machine would have written.
//!
//! The episode list is every (scenario, method, mode, seed) in canonical
//! order (scenarios, then methods, modes and seeds, as given); slice K
//! holds the episodes whose index is K modulo N, so slices of a list that
//! is heavy in one place still balance. A shard folder holds the usual
//! outputs of its slice plus `shard.json` (the [`Manifest`]: the
//! normalized arguments, N, K, the episode keys it holds, the gundamq
//! version and the model's fingerprint) and `episodes.json` (its full
//! records, trajectories and timings included), which the merge reads.
//! Every episode is deterministic given its key, so the merged
//! deterministic outputs are byte-identical to an unsharded run.

use super::compare::{CompareConfig, Method};
use super::suite::{default_suite, ScenarioSpec};
use crate::env::Mode;
use crate::episode::EpisodeRecord;
use crate::io::OutputSet;
use crate::scenario::Phases;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The format tag of [`Manifest`].
pub const SHARD_FORMAT: &str = "gundamq-shard/1";

/// Slice `index` of `count`: the episodes whose index is `index` mod `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Whether episode `i` of the canonical list is this shard's.
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = Error;
    /// `K/N` with `K` in `0..N`.
    fn from_str(s: &str) -> Result<Shard> {
        let bad = |why: &str| Error::invalid("shard", format!("`{s}`: {why}"));
        let (k, n) = s.split_once('/').ok_or_else(|| bad("expected K/N, e.g. 0/4"))?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad("K must be a whole number"))?,
            n.trim().parse().map_err(|_| bad("N must be a whole number"))?,
        );
        if count == 0 || index >= count {
            return Err(bad("K must be in 0..N and N at least 1"));
        }
        Ok(Shard { index, count })
    }
}

/// The arguments that decide a run's episodes and outputs, normalized
/// (file scenarios as absolute paths, every default written out), so two
/// shards of one run have equal `RunArgs`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunArgs {
    /// `compare` or `eval`.
    pub command: String,
    pub scenarios: Vec<String>,
    pub methods: Vec<Method>,
    pub modes: Vec<Mode>,
    pub first_seed: u64,
    pub seeds: u64,
    pub replanning: bool,
    pub smooth: bool,
    /// The continuous-mode follower's name (shards written before it
    /// existed ran pure pursuit).
    #[serde(default = "pure_pursuit")]
    pub follower: String,
    /// GundamQ's evaluation ε and loop escape (when it runs).
    pub epsilon: f64,
    pub revisit_penalty: f32,
    /// The greedy-escape baseline's constant (shards written before the
    /// field: 1, the constant they ran with).
    #[serde(default = "greedy_before_tuning")]
    pub greedy_revisit_penalty: f32,
    /// The oracle's horizon when SIPP planned on the scripts (`--oracle`).
    #[serde(default)]
    pub sipp_oracle: Option<f64>,
    /// The tracker's forecast's name (shards written before it existed
    /// ran constant velocity).
    #[serde(default = "constant_velocity")]
    pub forecast: String,
    /// The phase rule that replaced the scenarios' own (`--phases`; shards
    /// written before it existed ran each scenario's own).
    #[serde(default)]
    pub phases: Option<Phases>,
}

impl RunArgs {
    /// The normalized arguments of a run of `cfg` over scenario arguments
    /// `scenarios` (empty: the default suite).
    pub fn new(command: &str, scenarios: &[String], cfg: &CompareConfig) -> Result<RunArgs> {
        let names = if scenarios.is_empty() {
            default_suite()?.iter().map(|s| s.name()).collect()
        } else {
            scenarios.iter().map(|s| normalize(s)).collect()
        };
        Ok(RunArgs {
            command: command.into(),
            scenarios: names,
            methods: cfg.algos.clone(),
            modes: cfg.modes.clone(),
            first_seed: cfg.first_seed,
            seeds: cfg.seeds,
            replanning: cfg.nav.replanning,
            smooth: cfg.nav.smooth,
            follower: cfg.nav.local.name().into(),
            epsilon: cfg.policy.as_ref().map_or(0.0, |p| p.epsilon),
            revisit_penalty: cfg.policy.as_ref().map_or(0.0, |p| p.revisit_penalty),
            greedy_revisit_penalty: cfg.greedy_revisit_penalty,
            sipp_oracle: cfg.nav.sipp_oracle,
            forecast: cfg.nav.forecast.name().into(),
            phases: cfg.phases,
        })
    }

    /// The scenarios these arguments name.
    pub fn specs(&self) -> Result<Vec<ScenarioSpec>> {
        self.scenarios.iter().map(|s| ScenarioSpec::parse(s)).collect()
    }

    /// The run's config without a policy (what merging needs).
    pub fn config(&self) -> Result<CompareConfig> {
        let mut cfg = CompareConfig {
            algos: self.methods.clone(),
            modes: self.modes.clone(),
            seeds: self.seeds,
            first_seed: self.first_seed,
            ..Default::default()
        };
        cfg.nav.replanning = self.replanning;
        cfg.nav.smooth = self.smooth;
        cfg.nav.local = self.follower.parse()?;
        cfg.nav.sipp_oracle = self.sipp_oracle;
        cfg.nav.forecast = self.forecast.parse()?;
        cfg.phases = self.phases;
        cfg.greedy_revisit_penalty = self.greedy_revisit_penalty;
        Ok(cfg)
    }
}

fn constant_velocity() -> String {
    "constant-velocity".into()
}

fn greedy_before_tuning() -> f32 {
    1.0
}

fn pure_pursuit() -> String {
    crate::control::Follower::PurePursuit.name().into()
}

/// A scenario argument with a file path made absolute (`dynamic:PATH` too).
fn normalize(arg: &str) -> String {
    let (prefix, rest) = match arg.strip_prefix("dynamic:") {
        Some(rest) => ("dynamic:", rest),
        None => ("", arg),
    };
    match std::fs::canonicalize(rest) {
        Ok(p) if Path::new(rest).is_file() => format!("{prefix}{}", p.display()),
        _ => arg.to_string(),
    }
}

/// One episode's key: its place in the canonical list and what it is.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct EpisodeKey {
    pub index: usize,
    pub scenario: String,
    pub method: Method,
    pub mode: Mode,
    pub seed: u64,
}

/// Every episode of a run, in canonical order.
pub fn episode_keys(specs: &[ScenarioSpec], cfg: &CompareConfig) -> Vec<EpisodeKey> {
    let names: Vec<String> = specs.iter().map(|s| s.name()).collect();
    super::compare::episode_list(specs, cfg)
        .into_iter()
        .enumerate()
        .map(|(index, (si, method, mode, seed))| EpisodeKey {
            index,
            scenario: names[si].clone(),
            method,
            mode,
            seed,
        })
        .collect()
}

/// The episodes of a run of `cfg` (its shard's only, when sharded),
/// after [`check_run`](super::compare::check_run)'s refusals.
pub fn run_keys(specs: &[ScenarioSpec], cfg: &CompareConfig) -> Result<Vec<EpisodeKey>> {
    super::compare::check_run(specs, cfg)?;
    let mut keys = episode_keys(specs, cfg);
    if let Some(s) = cfg.shard {
        keys.retain(|k| s.owns(k.index));
    }
    Ok(keys)
}

/// Writes the shard files of a sharded run of `command` (no-op unsharded):
/// `scenarios` are the scenario arguments as given, `keys` the shard's
/// episodes and `records` their records in the same order.
pub fn write_shard_files(
    set: &mut OutputSet,
    (command, scenarios): (&str, &[String]),
    cfg: &CompareConfig,
    keys: Vec<EpisodeKey>,
    records: &[EpisodeRecord],
) -> Result<()> {
    let Some(shard) = cfg.shard else { return Ok(()) };
    let args = RunArgs::new(command, scenarios, cfg)?;
    let model = cfg.policy.as_ref().map(|p| p.fingerprint.clone());
    write_shard(set, &Manifest::new(args, shard, model, keys), records)
}

/// What a shard folder holds, in `shard.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    pub version: String,
    pub args: RunArgs,
    pub shard: Shard,
    /// The model's fingerprint ([`crate::agent::model::Policy::fingerprint`]),
    /// when the run has GundamQ episodes.
    pub model: Option<String>,
    /// The episodes of this shard, in the order of `episodes.json`.
    pub episodes: Vec<EpisodeKey>,
}

impl Manifest {
    pub fn new(args: RunArgs, shard: Shard, model: Option<String>, episodes: Vec<EpisodeKey>) -> Self {
        Manifest {
            format: SHARD_FORMAT.into(),
            version: env!("CARGO_PKG_VERSION").into(),
            args,
            shard,
            model,
            episodes,
        }
    }

    /// Whether two shards are slices of the same run.
    fn same_run(&self, other: &Manifest) -> bool {
        (&self.format, &self.version, &self.args, self.shard.count, &self.model)
            == (
                &other.format,
                &other.version,
                &other.args,
                other.shard.count,
                &other.model,
            )
    }
}

/// Writes a shard's `episodes.json` and, last, its `shard.json` (a folder
/// without the manifest is not a complete shard).
pub fn write_shard(set: &mut OutputSet, manifest: &Manifest, records: &[EpisodeRecord]) -> Result<()> {
    set.write("episodes.json", pretty(&records).as_bytes())?;
    set.write("shard.json", pretty(manifest).as_bytes())
}

fn pretty<T: Serialize + ?Sized>(v: &T) -> String {
    serde_json::to_string_pretty(v).expect("shard files serialize")
}

/// A shard folder read back.
struct ShardDir {
    dir: PathBuf,
    manifest: Manifest,
    records: Vec<EpisodeRecord>,
}

fn read_shard(dir: &Path) -> Result<ShardDir> {
    let file = dir.join("shard.json");
    let bad = |f: &Path, e: String| Error::format(f, 0, "shard", e);
    let text = crate::io::read_text(&file)?;
    let manifest: Manifest =
        serde_json::from_str(&text).map_err(|e| bad(&file, format!("not a shard manifest: {e}")))?;
    if manifest.format != SHARD_FORMAT {
        return Err(bad(
            &file,
            format!("format `{}` is not {SHARD_FORMAT}", manifest.format),
        ));
    }
    let file = dir.join("episodes.json");
    let text = crate::io::read_text(&file)?;
    let records: Vec<EpisodeRecord> =
        serde_json::from_str(&text).map_err(|e| bad(&file, format!("not a shard's episodes: {e}")))?;
    if records.len() != manifest.episodes.len() {
        return Err(bad(
            &file,
            format!(
                "{} records for the {} episodes of shard.json",
                records.len(),
                manifest.episodes.len()
            ),
        ));
    }
    Ok(ShardDir {
        dir: dir.to_path_buf(),
        manifest,
        records,
    })
}

/// The run's arguments and all its records in canonical order, from the
/// shard folders of one run; every inconsistency is an error naming the
/// folders: manifests that disagree (another run, N or model), a shard
/// missing or given twice, an episode missing or held twice.
pub fn merge(dirs: &[PathBuf]) -> Result<(RunArgs, Vec<EpisodeRecord>)> {
    let bad = |reason: String| Error::invalid("merge", reason);
    let shards = dirs.iter().map(|d| read_shard(d)).collect::<Result<Vec<_>>>()?;
    let first = shards.first().ok_or_else(|| bad("no shard folders given".into()))?;
    for s in &shards[1..] {
        if !first.manifest.same_run(&s.manifest) {
            return Err(bad(format!(
                "{} and {} are not shards of the same run (arguments, shard count, version or model differ)",
                first.dir.display(),
                s.dir.display()
            )));
        }
    }
    let n = first.manifest.shard.count;
    let mut holder: Vec<Option<&Path>> = vec![None; n];
    for s in &shards {
        let k = s.manifest.shard.index;
        if let Some(other) = holder[k].replace(&s.dir) {
            return Err(bad(format!(
                "shard {k}/{n} is given twice: {} and {}",
                other.display(),
                s.dir.display()
            )));
        }
    }
    if let Some(k) = holder.iter().position(Option::is_none) {
        return Err(bad(format!(
            "shard {k}/{n} is missing (every K in 0..{n} is needed once)"
        )));
    }
    let args = first.manifest.args.clone();
    let keys = episode_keys(&args.specs()?, &args.config()?);
    let mut slots: Vec<Option<(EpisodeRecord, &Path)>> = vec![None; keys.len()];
    for s in &shards {
        for (key, record) in s.manifest.episodes.iter().zip(&s.records) {
            let expected = keys.get(key.index).filter(|k| *k == key).ok_or_else(|| {
                bad(format!(
                    "{} holds an episode this run does not have: {key:?}",
                    s.dir.display()
                ))
            })?;
            if let Some((_, other)) = &slots[expected.index] {
                return Err(bad(format!(
                    "episode {} ({} {} {} seed {}) is in both {} and {}",
                    key.index,
                    key.scenario,
                    key.method,
                    key.mode,
                    key.seed,
                    other.display(),
                    s.dir.display()
                )));
            }
            slots[expected.index] = Some((record.clone(), &s.dir));
        }
    }
    let mut records = Vec::with_capacity(keys.len());
    for (key, slot) in keys.iter().zip(slots) {
        let (record, _) = slot.ok_or_else(|| {
            bad(format!(
                "episode {} ({} {} {} seed {}) is in no shard",
                key.index, key.scenario, key.method, key.mode, key.seed
            ))
        })?;
        records.push(record);
    }
    Ok((args, records))
}

#[cfg(test)]
mod tests {
    use super::Shard;

    #[test]
    fn shards_parse_and_partition() {
        let s: Shard = "2/3".parse().unwrap();
        assert_eq!(s, Shard { index: 2, count: 3 });
        assert_eq!((0..9).filter(|&i| s.owns(i)).collect::<Vec<_>>(), [2, 5, 8]);
        for bad in ["3/3", "1/0", "a/2", "2", "-1/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
