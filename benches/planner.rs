//! Criterion benches of the hot path (with the band checked at the nodes
//! and along the segments), of one NMOPSO iteration, of a whole run and of
//! a 100-run sweep: `cargo bench --bench planner`. The DEMs come from the
//! usual lookup (`$NMOPSO_DATA_DIR`, `./data`, the built-in copies).

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use nmopso::optim::{self, Algorithm, Evaluator, Nmopso, Optimizer, run_algorithm, stream};
use nmopso::params::Params;
use nmopso::path::{Encoding, NavEncoding};
use nmopso::problem::{Problem, Scratch, TerrainCheck};
use nmopso::run::Budget;
use nmopso::scenario::Source;
use rand::Rng;
use std::hint::black_box;

fn problem(name: &str) -> Problem {
    let source = Source::load(name).expect("built-in");
    source
        .problem(None, None)
        .expect("the built-in scenario and its DEM")
}

fn evaluation(c: &mut Criterion) {
    let params = Params::default();
    let mut group = c.benchmark_group("evaluation");
    for name in ["christmas-3", "christmas-4"] {
        let problem = problem(name);
        let encoding = NavEncoding::for_problem(&problem, &params);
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

/// An encoding that records what it decodes.
struct Recorder<'a> {
    inner: &'a dyn Encoding,
    seen: std::sync::Mutex<Vec<Vec<[f64; 3]>>>,
}

impl Encoding for Recorder<'_> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn lower(&self) -> &[f64] {
        self.inner.lower()
    }
    fn upper(&self) -> &[f64] {
        self.inner.upper()
    }
    fn nodes(&self) -> usize {
        self.inner.nodes()
    }
    fn arrange(&self, x: &mut [f64]) {
        self.inner.arrange(x)
    }
    fn decode(&self, x: &[f64], out: &mut [[f64; 3]]) {
        self.inner.decode(x, out);
        if let Ok(mut seen) = self.seen.lock() {
            seen.push(out.to_vec());
        }
    }
}

/// christmas-3 with the band 30..120 m above ground (start and goal at
/// 60 m), checked as `check` says: low enough over the island's ridges that
/// most paths of the paper's node-only model leave the band between nodes.
fn low_christmas_3(check: TerrainCheck) -> Problem {
    let mut scenario = nmopso::scenario::builtin("christmas-3").expect("built-in");
    scenario.name = format!("christmas-3-low-{check:?}").to_lowercase();
    scenario.altitude.min = 30.0;
    scenario.altitude.max = 120.0;
    scenario.start = scenario.start.with_agl(60.0);
    scenario.goal = scenario.goal.with_agl(60.0);
    scenario.terrain_check = check;
    let source = Source {
        scenario,
        origin: "bench".into(),
        dir: None,
    };
    source.problem(None, None).expect("DEM found")
}

/// christmas-geo (the `geo` frame, bilinear ground) checked as `check` says.
fn christmas_geo(check: TerrainCheck) -> Problem {
    let mut scenario = nmopso::scenario::builtin("christmas-geo").expect("built-in");
    scenario.terrain_check = check;
    let source = Source {
        scenario,
        origin: "bench".into(),
        dir: None,
    };
    source.problem(None, None).expect("DEM found")
}

/// The terrain check in both modes on the `grid` frame's nearest-cell
/// ground and on the `geo` frame's bilinear one.
fn terrain_check(c: &mut Criterion) {
    compare_modes(
        c,
        "christmas-3-low",
        &low_christmas_3(TerrainCheck::Segments),
        &low_christmas_3(TerrainCheck::Nodes),
    );
    compare_modes(
        c,
        "christmas-geo",
        &christmas_geo(TerrainCheck::Segments),
        &christmas_geo(TerrainCheck::Nodes),
    );
}

/// Evaluation with the band checked at the nodes and along the segments,
/// over the same paths: those a whole segments-mode run evaluated (its mix
/// of feasible and infeasible paths, which is what a plan costs) and the
/// final front (every segment walked to its end: the worst case).
fn compare_modes(c: &mut Criterion, name: &str, segments: &Problem, nodes: &Problem) {
    let params = Params::default();
    let mut group = c.benchmark_group("terrain check");
    let encoding = NavEncoding::for_problem(segments, &params);
    // Record every 8th path the run evaluates (a mix of feasible and
    // infeasible ones) and keep its final front.
    let recorder = Recorder {
        inner: &encoding,
        seen: Default::default(),
    };
    let eval = Evaluator {
        problem: segments,
        encoding: &recorder,
    };
    let mut opt = Nmopso::new(eval, &params, 1);
    let result =
        pool(1).install(|| optim::run(&mut opt, params.iterations, |_| {}).expect("feasible"));
    let seen = recorder
        .seen
        .into_inner()
        .expect("no panic while recording");
    let run_paths: Vec<Vec<[f64; 3]>> = seen.into_iter().step_by(8).collect();
    let front: Vec<Vec<[f64; 3]>> = result
        .members
        .iter()
        .map(|m| {
            let mut out = vec![[0.0; 3]; encoding.nodes()];
            encoding.decode(&m.position, &mut out);
            out
        })
        .collect();
    // Build the pyramid outside the timing.
    let mut abs = Vec::new();
    segments.evaluate(&front[0], &mut abs);
    group.sample_size(20);
    for (label, set) in [("paths of a run", &run_paths), ("front paths", &front)] {
        group.throughput(Throughput::Elements(set.len() as u64));
        for (mode, problem) in [("nodes", nodes), ("segments", segments)] {
            group.bench_function(format!("{name}/{label}/{mode}"), |b| {
                b.iter(|| {
                    for x in set.iter() {
                        black_box(problem.evaluate(black_box(x), &mut abs));
                    }
                })
            });
        }
    }
    group.finish();
    let mut group = c.benchmark_group("run");
    group.sample_size(10);
    let pool = pool(1);
    for (mode, problem) in [("nodes", nodes), ("segments", segments)] {
        let encoding = NavEncoding::for_problem(problem, &params);
        let eval = Evaluator {
            problem,
            encoding: &encoding,
        };
        group.bench_function(
            format!("{name}/paper budget (100 x 500), {mode}, 1 thread"),
            |b| {
                b.iter(|| {
                    pool.install(|| {
                        let mut opt = Nmopso::new(eval, &params, 1);
                        optim::run(&mut opt, params.iterations, |_| {}).expect("feasible")
                    })
                })
            },
        );
    }
    group.finish();
}

/// A pool of `threads` workers; work run through `install` starts on a
/// worker, as in `nmopso plan` and `nmopso sweep`.
fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

fn iteration(c: &mut Criterion) {
    let params = Params::default();
    let problem = problem("christmas-4");
    let encoding = NavEncoding::for_problem(&problem, &params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    let mut group = c.benchmark_group("iteration");
    for threads in [1, 2] {
        let pool = pool(threads);
        // Iteration 250 of 500 of a paper-budget run: a full repository and
        // the mid-run mutation rate.
        let mut opt = Nmopso::new(eval, &params, 1);
        pool.install(|| {
            opt.init().expect("feasible");
            for t in 0..250 {
                opt.step(t, params.iterations);
            }
        });
        group.throughput(Throughput::Elements(params.particles as u64));
        group.bench_function(
            format!("christmas-4/one iteration of 100 particles, {threads} threads"),
            |b| {
                b.iter_batched_ref(
                    || opt.clone(),
                    |o| pool.install(|| o.step(250, params.iterations)),
                    BatchSize::SmallInput,
                )
            },
        );
    }
    group.finish();
}

/// A whole run of `nmopso plan`'s default algorithm and budget (the
/// improved NMOPSO, paper evaluations), as `plan` runs it: on a worker of a
/// pool of 1 or 2 threads.
fn whole_run(c: &mut Criterion) {
    let params = Params::default();
    let mut group = c.benchmark_group("run");
    group.sample_size(20);
    for name in ["christmas-3", "christmas-4"] {
        let problem = problem(name);
        let encoding = NavEncoding::for_problem(&problem, &params);
        let eval = Evaluator {
            problem: &problem,
            encoding: &encoding,
        };
        for threads in [1, 2] {
            let pool = pool(threads);
            group.bench_function(
                format!("{name}/plan's default (nmopso, paper budget), {threads} threads"),
                |b| {
                    b.iter(|| {
                        pool.install(|| {
                            run_algorithm(
                                Algorithm::Nmopso,
                                eval,
                                &params,
                                1,
                                Budget::Evaluations,
                                |_, _| {},
                            )
                            .expect("feasible")
                        })
                    })
                },
            );
        }
    }
    group.finish();
}

fn sweep_100(c: &mut Criterion) {
    use nmopso::sweep::{Options, Shard, Sweep, SweepScenario, execute};
    let sweep = Sweep {
        algorithms: vec!["nmopso".to_string()],
        scenarios: vec![SweepScenario {
            label: "christmas-4".to_string(),
            source: Source::load("christmas-4").expect("built-in"),
        }],
        params: Vec::new(),
        seeds: (1..=100).collect(),
    };
    let dir = tempfile::tempdir().expect("temp dir");
    let options = Options {
        out: dir.path().join("results.jsonl"),
        shard: Shard { k: 0, n: 1 },
        keep_fronts: None,
        data_dir: None,
    };
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.throughput(Throughput::Elements(100));
    group.bench_function("christmas-4/100 paper-budget runs, all cores", |b| {
        b.iter(|| {
            let _ = std::fs::remove_file(&options.out);
            execute(&sweep, &options, &nmopso::run::Silent).expect("sweep")
        })
    });
    group.finish();
}

// No plots: with plotters' font support in the build (the render command),
// criterion's plotting backend looks for a system font and panics without one.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = evaluation, terrain_check, iteration, whole_run, sweep_100
}
criterion_main!(benches);
