//! Criterion benches of the hot path and of a whole run on christmas-3:
//! `cargo bench --bench planner` (needs the DEMs: set NMOPSO_DATA_DIR).

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use nmopso::cli::nav_encoding;
use nmopso::optim::{self, Evaluator, Nmopso, stream};
use nmopso::params::Params;
use nmopso::path::Encoding;
use nmopso::problem::{Problem, Scratch};
use nmopso::scenario::Source;
use rand::Rng;
use std::hint::black_box;

fn problem(name: &str) -> Problem {
    let source = Source::load(name).expect("built-in");
    source
        .problem(None, None)
        .expect("DEM found (set NMOPSO_DATA_DIR=../shared/data)")
}

fn evaluation(c: &mut Criterion) {
    let params = Params::default();
    let mut group = c.benchmark_group("evaluation");
    for name in ["christmas-3", "christmas-4"] {
        let problem = problem(name);
        let encoding = nav_encoding(&problem, &params);
        let eval = Evaluator {
            problem: &problem,
            encoding: &encoding,
        };
        // 1024 random particles, evaluated in turn, so no single path is cached.
        let mut rng = stream(1, 0, 0);
        let (lo, hi) = (encoding.lower(), encoding.upper());
        let xs: Vec<Vec<f64>> = (0..1024)
            .map(|_| {
                lo.iter()
                    .zip(hi)
                    .map(|(a, b)| a + (b - a) * rng.random::<f64>())
                    .collect()
            })
            .collect();
        // Feasible paths, the worst case (no early exit on a collision): the
        // front of a short run.
        let mut opt = Nmopso::new(eval, &params, 1);
        let front: Vec<Vec<f64>> = optim::run(&mut opt, 100, |_| {})
            .expect("feasible")
            .members
            .into_iter()
            .map(|m| m.position)
            .collect();
        let mut scratch = Scratch::new(encoding.nodes());
        for (label, set) in [("random", &xs), ("feasible", &front)] {
            group.throughput(Throughput::Elements(set.len() as u64));
            group.bench_function(format!("{name}/10-node {label} paths"), |b| {
                b.iter(|| {
                    for x in set.iter() {
                        black_box(eval.cost(black_box(x), &mut scratch));
                    }
                })
            });
        }
    }
    group.finish();
}

fn whole_run(c: &mut Criterion) {
    let params = Params::default();
    let problem = problem("christmas-3");
    let encoding = nav_encoding(&problem, &params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    let mut group = c.benchmark_group("run");
    group.sample_size(20);
    group.bench_function("christmas-3/paper budget (100 x 500)", |b| {
        b.iter_batched(
            || Nmopso::new(eval, &params, 1),
            |mut opt| optim::run(&mut opt, params.iterations, |_| {}).expect("feasible"),
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

criterion_group!(benches, evaluation, whole_run);
criterion_main!(benches);
