//! Table IV: success against obstacle density in the dynamic protocol,
//! GundamQ against A* and RRT. The runs at Table III's density also
//! carry Table III's other methods, so that table reads its episodes here.

use super::paper::{self, TABLE3_DENSITY, TABLE4_METHODS};
use super::{holds, pct, Run, Seeds, BASELINES};
use crate::agent::model::Policy;
use crate::env::Mode;
use crate::episode::{EpisodeRecord, Method};
use crate::experiment::records::Records;
use crate::experiment::suite::ScenarioSpec;
use crate::Result;
use std::fmt::Write;
use std::sync::Arc;

/// The dynamic runs at every density of the paper's Table IV.
pub struct Table4 {
    /// (density, its episodes), in the paper's order.
    pub runs: Vec<(f64, Vec<EpisodeRecord>)>,
    pub seeds: Seeds,
    /// The protocol's time limit, s.
    pub time_limit: f64,
}

impl Table4 {
    pub fn run(run: &mut Run, policy: &Arc<Policy>) -> Result<Table4> {
        let mut runs = Vec::new();
        for (density, _) in paper::TABLE4 {
            let methods: Vec<Method> = if density == TABLE3_DENSITY {
                paper::TABLE3_METHODS.to_vec()
            } else {
                TABLE4_METHODS.iter().chain(&BASELINES).copied().collect()
            };
            let spec = ScenarioSpec::Dynamic { density };
            let name = format!("dynamic {:.0} %", density * 100.0);
            let records = run.stage(&name, &[spec], &methods, run.seeds.dynamic, policy)?;
            runs.push((density, records));
        }
        let time_limit = crate::experiment::suite::dynamic_protocol(0.0, 0)?.timing.time_limit;
        Ok(Table4 {
            runs,
            seeds: run.seeds,
            time_limit,
        })
    }

    /// The episodes at `density`.
    pub fn at(&self, density: f64) -> Option<&[EpisodeRecord]> {
        self.runs.iter().find(|(d, _)| *d == density).map(|(_, r)| r.as_slice())
    }

    /// Success of `method` in `mode` at each density.
    pub fn series(&self, method: Method, mode: Mode) -> Vec<f64> {
        self.runs
            .iter()
            .map(|(_, r)| Records::new(r).success(method, mode))
            .collect()
    }

    pub fn markdown(&self) -> String {
        let mut md = String::from(
            "## Table IV — success vs obstacle density (dynamic protocol)\n\n\
             | density % | mode | GundamQ % | (paper) | A* % | (paper) | RRT % | (paper) | greedy % | greedy + escape % |\n\
             |---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        );
        let mut episodes = 0;
        for ((d, recs), (_, p)) in self.runs.iter().zip(paper::TABLE4) {
            let r = Records::new(recs);
            episodes += TABLE4_METHODS
                .iter()
                .chain(&BASELINES)
                .flat_map(|&m| Mode::ALL.map(|mode| r.episodes(m, mode)))
                .sum::<usize>();
            for mode in Mode::ALL {
                let _ = write!(md, "| {:.0} | {mode} |", d * 100.0);
                for (m, published) in TABLE4_METHODS.iter().zip(p) {
                    let _ = write!(md, " {} | {published} |", pct(r.success(*m, mode)));
                }
                for m in BASELINES {
                    let _ = write!(md, " {} |", pct(r.success(m, mode)));
                }
                md.push('\n');
            }
        }
        let _ = write!(
            md,
            "\n{episodes} episodes: each density × {} methods × 2 modes × seeds 0–{} (honest success: goal reached \
             without collision within {} s). The paper's \"Ours\" column is GundamQ.\n",
            TABLE4_METHODS.len() + BASELINES.len(),
            self.seeds.dynamic - 1,
            self.time_limit
        );
        md
    }

    pub fn csv(&self) -> String {
        let names: Vec<&str> = TABLE4_METHODS.iter().chain(&BASELINES).map(|m| m.name()).collect();
        let mut csv = format!("density,mode,{}\n", names.join(","));
        for (d, recs) in &self.runs {
            let r = Records::new(recs);
            for mode in Mode::ALL {
                let _ = write!(csv, "{d},{mode}");
                for &m in TABLE4_METHODS.iter().chain(&BASELINES) {
                    let _ = write!(csv, ",{:.4}", r.success(m, mode));
                }
                csv.push('\n');
            }
        }
        csv
    }

    /// The paper's claims that success falls with density and that
    /// GundamQ beats A* and RRT at every density.
    pub fn claims(&self) -> Vec<String> {
        let percents = |v: &[f64]| v.iter().map(|x| (100.0 * x).round()).collect::<Vec<_>>();
        let densities: Vec<String> = self.runs.iter().map(|(d, _)| format!("{:.0}", d * 100.0)).collect();
        Mode::ALL
            .into_iter()
            .flat_map(|mode| {
                let [g, a, r] = TABLE4_METHODS.map(|m| self.series(m, mode));
                let [greedy, escape] = BASELINES.map(|m| self.series(m, mode));
                let falls = |v: &[f64]| v.first() > v.last();
                let beats = g.iter().zip(&a).zip(&r).all(|((g, a), r)| g >= a && g >= r);
                let claim = format!(
                    "Table IV, {mode} mode: \"success falls with density for every method\" — {}; \"GundamQ beats A* and \
                     RRT at every density\" — {} (GundamQ {:?} %, A* {:?} %, RRT {:?} % at {} %).",
                    holds(falls(&g) && falls(&a) && falls(&r)),
                    holds(beats),
                    percents(&g),
                    percents(&a),
                    percents(&r),
                    densities.join("/")
                );
                let over = format!(
                    "Table IV, {mode} mode: what the network adds over the greedy rule — GundamQ {:?} %, greedy + escape \
                     {:?} %, greedy {:?} % at {} %.",
                    percents(&g),
                    percents(&escape),
                    percents(&greedy),
                    densities.join("/")
                );
                [claim, over]
            })
            .collect()
    }
}
