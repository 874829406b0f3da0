//! Many [`GymEnv`]s stepped together, their observations written into
//! one stacked buffer per field: the native vector environment of the
//! Python package.
//!
//! Autoreset is Gymnasium's next-step mode, driven by the caller: an
//! environment whose episode ended is reset on the following call, with
//! the seed the caller passes for it (its own seed stream), and that call
//! ignores its action. So N environments stepped here equal the same N
//! stepped one after another.
//!
//! Threads: the environments are split into one chunk per core; the
//! calling thread steps the first chunk itself while a pool of `cores − 1`
//! workers steps the others, so a call never waits on a sleeping worker
//! for work it could have done.

use super::fields::{FieldSizes, Fields, FieldsMut};
use super::{Action, GymConfig, GymEnv, GymInfo};
use crate::{Error, Result};
use std::sync::OnceLock;

pub struct VectorEnv {
    pub envs: Vec<GymEnv>,
    /// Step on several cores (default); else one after another on the
    /// calling thread.
    pub parallel: bool,
    sizes: FieldSizes,
}

/// Stacked fields of N observations, environment-major
/// ([`Fields::new`] with `n`).
pub type Stacked = Fields;

/// What to do with one environment in a call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    Reset(u64),
    Step(Action),
}

/// One environment's share of a call.
struct Job<'a> {
    env: &'a mut GymEnv,
    command: Command,
    out: FieldsMut<'a>,
    result: &'a mut Option<Result<GymInfo>>,
}

impl Job<'_> {
    fn run(self) {
        let info = match self.command {
            Command::Reset(seed) => self.env.reset(seed),
            Command::Step(a) => self.env.step(a),
        };
        if info.is_ok() {
            self.env.write_fields(self.out);
        }
        *self.result = Some(info);
    }
}

/// The workers beside the calling thread: one per further core (none on one core).
fn workers() -> Option<&'static rayon::ThreadPool> {
    static POOL: OnceLock<Option<rayon::ThreadPool>> = OnceLock::new();
    POOL.get_or_init(|| {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        (cores > 1)
            .then(|| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(cores - 1)
                    .thread_name(|i| format!("gundamq-vector-{i}"))
                    .build()
                    .ok()
            })
            .flatten()
    })
    .as_ref()
}

impl VectorEnv {
    /// `n` environments of the same configuration.
    pub fn new(config: &GymConfig, n: usize) -> Result<Self> {
        if n == 0 {
            return Err(Error::invalid("num_envs", "must be at least 1"));
        }
        let envs = (0..n)
            .map(|_| GymEnv::new(config.clone()))
            .collect::<Result<Vec<_>>>()?;
        let sizes = envs[0].field_sizes();
        Ok(VectorEnv {
            envs,
            parallel: true,
            sizes,
        })
    }

    pub fn sizes(&self) -> FieldSizes {
        self.sizes
    }

    /// Applies `commands[i]` to environment `i` and writes its observation
    /// into slot `i` of `out` (each field `n ×` one observation's length).
    /// The first error, in environment order, is returned.
    pub fn run(&mut self, commands: &[Command], out: FieldsMut) -> Result<Vec<GymInfo>> {
        let n = self.envs.len();
        if commands.len() != n {
            return Err(Error::invalid(
                "actions",
                format!("{} given for {n} environments", commands.len()),
            ));
        }
        let lens = self.sizes.lens();
        let given = out.lens();
        if given != lens.map(|l| l * n) {
            return Err(Error::invalid(
                "out",
                format!("buffers of {given:?} floats for {n} observations of {lens:?}"),
            ));
        }
        let mut results: Vec<Option<Result<GymInfo>>> = (0..n).map(|_| None).collect();
        let mut jobs: Vec<Job> = self
            .envs
            .iter_mut()
            .zip(commands)
            .zip(slots(out.window, lens[0], n))
            .zip(slots(out.coarse, lens[1], n))
            .zip(slots(out.velocity, lens[2], n))
            .zip(slots(out.goal, lens[3], n))
            .zip(slots(out.scan, lens[4], n))
            .zip(results.iter_mut())
            .map(
                |(((((((env, &command), window), coarse), velocity), goal), scan), result)| Job {
                    env,
                    command,
                    out: FieldsMut {
                        window,
                        coarse,
                        velocity,
                        goal,
                        scan,
                    },
                    result,
                },
            )
            .collect();
        match workers().filter(|_| self.parallel && n > 1) {
            Some(pool) => {
                let threads = pool.current_num_threads() + 1;
                let per = n.div_ceil(threads);
                let mut chunks: Vec<Vec<Job>> = Vec::new();
                while !jobs.is_empty() {
                    let rest = jobs.split_off(per.min(jobs.len()));
                    chunks.push(std::mem::replace(&mut jobs, rest));
                }
                let mine = chunks.remove(0);
                pool.in_place_scope(|scope| {
                    for chunk in chunks {
                        scope.spawn(move |_| chunk.into_iter().for_each(Job::run));
                    }
                    mine.into_iter().for_each(Job::run);
                });
            }
            None => jobs.into_iter().for_each(Job::run),
        }
        results.into_iter().map(|r| r.expect("every job ran")).collect()
    }
}

/// `n` slots of `len` floats each of `buf` (empty ones where `len` is 0:
/// `chunks_mut` takes no zero length).
fn slots(buf: &mut [f32], len: usize, n: usize) -> Vec<&mut [f32]> {
    if len == 0 {
        (0..n).map(|_| <&mut [f32]>::default()).collect()
    } else {
        buf.chunks_mut(len).collect()
    }
}
