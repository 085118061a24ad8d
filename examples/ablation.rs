//! The ablation of docs/RESULTS.md: NMOPSO variants, each against the
//! paper's (`nmopso-paper`), at the paper budget (swarm 100, 500
//! iterations, the SPEC's parameters: equal evaluations), on named
//! scenarios or generated ones, over seeds. Prints per scenario the median
//! hypervolume of every variant, the two-sided rank-sum p-value against
//! the paper's, and the CPU time per run.
//!
//! ```sh
//! cargo run --release --example ablation -- --seeds 30 \
//!     --scenarios christmas-1,christmas-2,christmas-3,christmas-4 \
//!     --variant exact_grid=1 --variant level=0.25 --variant restart=1 --variant improved
//! cargo run --release --example ablation -- --seeds 30 --generated 10 --variant improved
//! ```
//!
//! A variant is `improved`, `paper`, or a comma-separated list of
//! `field=value` over the paper's variant (fields of `nmopso::optim::nmopso::Variant`).

use nmopso::compare::generate::generate;
use nmopso::compare::ranksum::rank_sum;
use nmopso::metrics::{HV_REFERENCE, hypervolume};
use nmopso::optim::nmopso::{Nmopso, Variant};
use nmopso::optim::{Evaluator, run};
use nmopso::params::Params;
use nmopso::path::NavEncoding;
use nmopso::problem::Problem;
use nmopso::scenario::Source;
use rayon::prelude::*;

fn parse_variant(spec: &str) -> Variant {
    match spec {
        "paper" => return Variant::PAPER,
        "improved" => return Variant::IMPROVED,
        _ => {}
    }
    let mut v = Variant::PAPER;
    for kv in spec.split(',') {
        let (k, val) = kv.split_once('=').expect("field=value");
        let flag = val == "1" || val == "true";
        match k {
            "exact_grid" => v.exact_grid = flag,
            "level" => v.level = val.parse().expect("a number"),
            "restart" => v.restart = flag,
            "level_start" => v.level_start = flag,
            _ => panic!("unknown field {k}"),
        }
    }
    v
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Hypervolume and CPU seconds of one run (0 when nothing was feasible).
fn one(problem: &Problem, variant: Variant, seed: u64, params: &Params) -> (f64, f64) {
    let encoding = NavEncoding::for_problem(problem, params);
    let eval = Evaluator {
        problem,
        encoding: &encoding,
    };
    let mut opt = Nmopso::with_variant(eval, params, variant, seed);
    let clock = std::time::Instant::now();
    match run(&mut opt, params.iterations, |_| {}) {
        Ok(r) => {
            let pts: Vec<Vec<f64>> = r.members.iter().map(|m| m.cost.to_vec()).collect();
            (
                hypervolume(&pts, &HV_REFERENCE),
                clock.elapsed().as_secs_f64(),
            )
        }
        Err(_) => (0.0, clock.elapsed().as_secs_f64()),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut seeds = 30u64;
    let mut scenarios: Vec<(String, Problem)> = Vec::new();
    let mut variants = vec![("paper".to_string(), Variant::PAPER)];
    let mut i = 0;
    while i < args.len() {
        let val = args.get(i + 1).cloned().unwrap_or_default();
        match args[i].as_str() {
            "--seeds" => seeds = val.parse().expect("a count"),
            "--scenarios" => {
                for name in val.split(',') {
                    let p = Source::load(name)
                        .and_then(|s| s.problem(None, None))
                        .unwrap_or_else(|e| panic!("{e}"));
                    scenarios.push((name.to_string(), p));
                }
            }
            "--generated" => {
                let n: u64 = val.parse().expect("a count");
                for k in 1..=n {
                    let source = Source {
                        scenario: generate(k),
                        origin: format!("generated {k}"),
                        dir: None,
                    };
                    let p = source.problem(None, None).unwrap_or_else(|e| panic!("{e}"));
                    scenarios.push((format!("generated-{k}"), p));
                }
            }
            "--variant" => variants.push((val.clone(), parse_variant(&val))),
            other => panic!("unknown argument {other}"),
        }
        i += 2;
    }
    let params = Params::default();
    let jobs: Vec<(usize, usize, u64)> = (0..scenarios.len())
        .flat_map(|s| (0..variants.len()).flat_map(move |v| (1..=seeds).map(move |k| (s, v, k))))
        .collect();
    let results: Vec<(f64, f64)> = jobs
        .par_iter()
        .map(|&(s, v, k)| one(&scenarios[s].1, variants[v].1, k, &params))
        .collect();
    let pick = |s: usize, v: usize, field: usize| -> Vec<f64> {
        jobs.iter()
            .zip(&results)
            .filter(|((js, jv, _), _)| *js == s && *jv == v)
            .map(|(_, r)| if field == 0 { r.0 } else { r.1 })
            .collect()
    };
    print!("| variant |");
    for (name, _) in &scenarios {
        print!(" {name} |");
    }
    println!(" CPU s/run |");
    print!("| --- |");
    for _ in &scenarios {
        print!(" --- |");
    }
    println!(" --- |");
    let mut wins = vec![0usize; variants.len()];
    for (v, (name, _)) in variants.iter().enumerate() {
        print!("| {name} |");
        let mut time = 0.0;
        for s in 0..scenarios.len() {
            let hv = pick(s, v, 0);
            let base = pick(s, 0, 0);
            let m = median(hv.clone());
            time += pick(s, v, 1).iter().sum::<f64>();
            if v == 0 {
                print!(" {m:.3} |");
            } else {
                let p = rank_sum(&hv, &base).p;
                if m > median(base) {
                    wins[v] += 1;
                }
                print!(" {m:.3} (p {p:.2e}) |");
            }
        }
        println!(" {:.3} |", time / (scenarios.len() as f64 * seeds as f64));
    }
    for (v, (name, _)) in variants.iter().enumerate().skip(1) {
        println!(
            "{name}: median above nmopso-paper's on {} of {} scenarios",
            wins[v],
            scenarios.len()
        );
    }
}
