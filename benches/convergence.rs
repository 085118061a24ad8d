//! How soon `nmopso` (the default algorithm, as `plan` builds it) reaches the authors' median hypervolume on each
//! Christmas scenario (docs/speed.md, "Convergence"): `cargo bench --bench
//! convergence`. First a table, over seeds 1..=11, of the iteration and the
//! milliseconds (initialisation and steps only, one thread, the hypervolume
//! measured outside the clock) at which the repository's hypervolume first
//! reaches the target, and the median hypervolume at a few iterations of the
//! 500; then a criterion bench per scenario of seed 1 run until it gets
//! there, the hypervolume measured after every step inside the clock.

use criterion::{Criterion, criterion_group, criterion_main};
use nmopso::metrics::{hv_reference, hypervolume};
use nmopso::optim::{Algorithm, Evaluator, Optimizer};
use nmopso::params::Params;
use nmopso::path::NavEncoding;
use nmopso::problem::{Objectives, Problem};
use nmopso::scenario::Source;
use std::time::{Duration, Instant};

/// The authors' median hypervolumes (their MATLAB code under GNU Octave,
/// SPEC section 3; docs/RESULTS.md), scenarios 1..4.
const TARGETS: [(&str, f64); 4] = [
    ("christmas-1", 0.750),
    ("christmas-2", 0.936),
    ("christmas-3", 0.863),
    ("christmas-4", 0.787),
];
const SEEDS: u64 = 11;
/// Iterations at which the table shows the median hypervolume.
const MARKS: [usize; 6] = [10, 25, 50, 100, 200, 500];

fn problem(name: &str) -> Problem {
    Source::load(name)
        .expect("built-in")
        .problem(None, None)
        .expect("the built-in scenario and its DEM")
}

fn archive_hv(opt: &dyn Optimizer) -> f64 {
    let costs: Vec<Objectives> = opt.archive().iter().map(|m| m.cost).collect();
    hypervolume(&costs, hv_reference(&costs))
}

/// One run of `seed`: the hypervolume after each iteration and the time
/// spent in initialisation and steps up to it.
fn curve(problem: &Problem, params: &Params, seed: u64) -> Vec<(f64, Duration)> {
    let encoding = NavEncoding::for_problem(problem, params);
    let eval = Evaluator {
        problem,
        encoding: &encoding,
    };
    let clock = Instant::now();
    let mut opt = Algorithm::Nmopso.spec().build(eval, params, seed);
    opt.init().expect("a feasible start");
    let mut spent = clock.elapsed();
    let mut out = Vec::with_capacity(params.iterations);
    for t in 0..params.iterations {
        let clock = Instant::now();
        opt.step(t, params.iterations);
        spent += clock.elapsed();
        out.push((archive_hv(opt.as_ref()), spent));
    }
    out
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn table() {
    let params = Params::default();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    eprintln!(
        "| scenario | target HV | reached (of {SEEDS} seeds) | median iteration | median ms | median HV at iteration {} |",
        MARKS.map(|m| m.to_string()).join(" / ")
    );
    eprintln!("| --- | --- | --- | --- | --- | --- |");
    for (name, target) in TARGETS {
        let problem = problem(name);
        let runs: Vec<Vec<(f64, Duration)>> = (1..=SEEDS)
            .map(|seed| pool.install(|| curve(&problem, &params, seed)))
            .collect();
        let hits: Vec<(usize, f64)> = runs
            .iter()
            .filter_map(|r| {
                let k = r.iter().position(|&(hv, _)| hv >= target)?;
                Some((k + 1, r[k].1.as_secs_f64() * 1e3))
            })
            .collect();
        let at: Vec<String> = MARKS
            .iter()
            .map(|&m| format!("{:.3}", median(runs.iter().map(|r| r[m - 1].0).collect())))
            .collect();
        eprintln!(
            "| {name} | {target} | {} | {} | {:.1} | {} |",
            hits.len(),
            median(hits.iter().map(|h| h.0 as f64).collect()),
            median(hits.iter().map(|h| h.1).collect()),
            at.join(" / ")
        );
    }
}

fn to_target(c: &mut Criterion) {
    table();
    let params = Params::default();
    let mut group = c.benchmark_group("to the authors' median HV");
    group.sample_size(10);
    for (name, target) in TARGETS {
        let problem = problem(name);
        let encoding = NavEncoding::for_problem(&problem, &params);
        let eval = Evaluator {
            problem: &problem,
            encoding: &encoding,
        };
        group.bench_function(format!("{name}/seed 1, HV after every step"), |b| {
            b.iter(|| {
                let mut opt = Algorithm::Nmopso.spec().build(eval, &params, 1);
                opt.init().expect("a feasible start");
                for t in 0..params.iterations {
                    opt.step(t, params.iterations);
                    if archive_hv(opt.as_ref()) >= target {
                        return t + 1;
                    }
                }
                params.iterations
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    targets = to_target
}
criterion_main!(benches);
