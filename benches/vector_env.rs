//! Eight grid-mode `empty` environments stepped by the vector environment
//! (the calling thread and a worker per further core) beside the same eight stepped one after another on the
//! calling thread (the reference measured in the same run).

use criterion::{criterion_group, criterion_main, Criterion};
use gundamq::env::Mode;
use gundamq::gym::vector::{Command, Stacked, VectorEnv};
use gundamq::gym::{Action, GymConfig};

fn vector_env(c: &mut Criterion) {
    let mut group = c.benchmark_group("vector env");
    for mode in [Mode::Grid, Mode::Continuous] {
        let cfg = GymConfig {
            scenario: "empty".into(),
            mode,
            ..Default::default()
        };
        for parallel in [false, true] {
            let mut venv = VectorEnv::new(&cfg, 8).unwrap();
            venv.parallel = parallel;
            let mut out = Stacked::new(venv.sizes(), 8);
            let reset: Vec<Command> = (0..8).map(Command::Reset).collect();
            venv.run(&reset, out.as_mut()).unwrap();
            let mut k = 0usize;
            let mut ended = [false; 8];
            let name = format!("8 × {mode} step, {}", if parallel { "parallel" } else { "serial" });
            group.bench_function(name, |b| {
                b.iter(|| {
                    // Alternate N and S so the robots never reach a wall.
                    k += 1;
                    let a = if k.is_multiple_of(2) { 2 } else { 6 };
                    let cmds: Vec<Command> = (0..8)
                        .map(|i| {
                            if ended[i] {
                                Command::Reset(k as u64)
                            } else {
                                Command::Step(Action::Compass(a))
                            }
                        })
                        .collect();
                    let infos = venv.run(&cmds, out.as_mut()).unwrap();
                    for (e, i) in ended.iter_mut().zip(&infos) {
                        *e = i.step.terminated || i.step.truncated;
                    }
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, vector_env);
criterion_main!(benches);
