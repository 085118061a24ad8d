//! Regression on the four Christmas Island scenarios at the paper budget
//! (swarm 100, 500 iterations, SPEC defaults), seeds 1..5, against the
//! median hypervolume of the authors' MATLAB code on the same scenario and
//! budget, measured under GNU Octave (SPEC section 3).
//!
//! - `nmopso-paper` (the SPEC's algorithm) must come within [`MARGIN`] of
//!   it. The margin is the seed noise of a 5-seed median, from the Octave
//!   seeds' own spread: their per-seed hypervolumes (0.730 / 0.750 / 0.787,
//!   0.936 / 0.899 / 0.936, 0.860 / 0.866, 0.824 / 0.679 / 0.787) have a
//!   pooled standard deviation of 0.0446 about their scenario means
//!   (sum of squares 0.01395 over 11 - 4 = 7 degrees of freedom); the
//!   median of 5 draws has a standard error of about 1.2533 sigma / sqrt(5)
//!   = 0.025, and two of those make the one-sided bar 0.05.
//! - `nmopso` (the improved default) must reach it with no margin, on all
//!   four scenarios, christmas-2 included.
//!
//! The DEMs are found by the usual lookup: `$NMOPSO_DATA_DIR` if set, else
//! the crate's `data/` (the tests run in the crate root), else the copies
//! built into the binary.

use nmopso::front::FrontFile;
use nmopso::optim::{Algorithm, Evaluator, run_algorithm};
use nmopso::params::{Mutation, Params};
use nmopso::path::NavEncoding;
use nmopso::run::Budget;
use nmopso::scenario::Source;

/// How far below the Octave median `nmopso-paper`'s 5-seed median may be.
const MARGIN: f64 = 0.05;

fn run(algorithm: Algorithm, name: &str, seed: u64, params: &Params) -> FrontFile {
    let problem = Source::load(name)
        .expect("built-in")
        .problem(None, None)
        .unwrap_or_else(|e| panic!("{e}"));
    let encoding = NavEncoding::for_problem(&problem, params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    let done = run_algorithm(
        algorithm,
        eval,
        params,
        seed,
        Budget::Evaluations,
        |_, _| {},
    )
    .expect("feasible");
    FrontFile::new(&problem, &encoding, seed, Budget::Evaluations, &done)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs seeds 1..5, checks feasibility and front size, prints the figures and
/// returns the median hypervolume.
fn measure(algorithm: Algorithm, name: &str, octave_median: f64, mutation: Mutation) -> f64 {
    let params = Params {
        mutation,
        ..Params::default()
    };
    assert_eq!((params.particles, params.iterations), (100, 500));
    let fronts: Vec<FrontFile> = (1..=5)
        .map(|seed| run(algorithm, name, seed, &params))
        .collect();
    // The front file says which ran.
    let expected = match (algorithm, mutation) {
        (Algorithm::NmopsoPaper, Mutation::Authors) => "nmopso-authors-mutation",
        (a, _) => a.name(),
    };
    for f in &fronts {
        assert_eq!(f.algorithm, expected);
    }
    for f in &fronts {
        assert!(
            f.solutions.len() >= 10,
            "{name} seed {}: front of {}",
            f.seed,
            f.solutions.len()
        );
        for s in &f.solutions {
            assert!(
                s.objectives.iter().all(|v| v.is_finite()),
                "{name} seed {}: {:?}",
                f.seed,
                s.objectives
            );
        }
    }
    let hv: Vec<f64> = fronts.iter().map(|f| f.metrics.hypervolume).collect();
    let mean = |k: usize| {
        fronts
            .iter()
            .map(|f| f.metrics.objectives[k].mean)
            .sum::<f64>()
            / 5.0
    };
    let size = fronts.iter().map(|f| f.solutions.len()).sum::<usize>() as f64 / 5.0;
    let m = median(hv.clone());
    eprintln!(
        "{name} {} ({mutation:?} mutation): median HV {m:.3} (Octave {octave_median:.3}) \
         per seed {hv:.3?}; mean F1 {:.4}, mean F4 {:.4}, front size {size:.1}",
        algorithm.name(),
        mean(0),
        mean(3)
    );
    m
}

fn check(algorithm: Algorithm, name: &str, octave_median: f64, mutation: Mutation) {
    let margin = if algorithm == Algorithm::Nmopso {
        0.0
    } else {
        MARGIN
    };
    let m = measure(algorithm, name, octave_median, mutation);
    assert!(
        m >= octave_median - margin,
        "{name} {}: median hypervolume {m:.3} below {octave_median} - {margin}",
        algorithm.name()
    );
}

#[test]
fn christmas_1_matches_the_authors_code() {
    check(
        Algorithm::NmopsoPaper,
        "christmas-1",
        0.750,
        Mutation::Paper,
    );
    check(Algorithm::Nmopso, "christmas-1", 0.750, Mutation::Paper);
}

/// On christmas-2 the paper's mutation does not reach the authors' 0.936
/// (seeds 1..20 give a median near 0.85, in two clusters by route). The gap
/// is the authors' mutation defect (SPEC section 2), which is not switched
/// off as the SPEC assumed: every mutant is the lower corner of the bounds,
/// infeasible, so it replaces infeasible particles by the fair coin, a
/// restart that finds the short route. With that behaviour (`--mutation
/// authors`) the rest of `nmopso-paper`'s pipeline reproduces the authors'
/// number; the improved default reaches it without (its restarts are
/// deliberate); the paper's own mutation is reported for the record.
#[test]
fn christmas_2_matches_the_authors_code() {
    check(
        Algorithm::NmopsoPaper,
        "christmas-2",
        0.936,
        Mutation::Authors,
    );
    check(Algorithm::Nmopso, "christmas-2", 0.936, Mutation::Paper);
    measure(
        Algorithm::NmopsoPaper,
        "christmas-2",
        0.936,
        Mutation::Paper,
    );
}

#[test]
fn christmas_3_matches_the_authors_code() {
    check(
        Algorithm::NmopsoPaper,
        "christmas-3",
        0.863,
        Mutation::Paper,
    );
    check(Algorithm::Nmopso, "christmas-3", 0.863, Mutation::Paper);
}

#[test]
fn christmas_4_matches_the_authors_code() {
    check(
        Algorithm::NmopsoPaper,
        "christmas-4",
        0.787,
        Mutation::Paper,
    );
    check(Algorithm::Nmopso, "christmas-4", 0.787, Mutation::Paper);
}

/// Out of sample: on the ten generated scenarios (`compare::generate`,
/// seeded random threats on both DEMs, start and goal at opposite corners),
/// seeds 1..5 at the paper budget, `nmopso`'s median hypervolume is above
/// `nmopso-paper`'s on at least nine. (30 seeds in docs/RESULTS.md.)
#[test]
fn nmopso_beats_nmopso_paper_on_nine_of_ten_generated_scenarios() {
    use nmopso::compare::generate::generate;
    let params = Params::default();
    let mut wins = Vec::new();
    for k in 1..=10 {
        let source = Source {
            scenario: generate(k),
            origin: format!("generated {k}"),
            dir: None,
        };
        let problem = source.problem(None, None).unwrap_or_else(|e| panic!("{e}"));
        let encoding = NavEncoding::for_problem(&problem, &params);
        let eval = Evaluator {
            problem: &problem,
            encoding: &encoding,
        };
        let median_hv = |algorithm: Algorithm| {
            let hv = (1..=5)
                .map(|seed| {
                    let done = run_algorithm(
                        algorithm,
                        eval,
                        &params,
                        seed,
                        Budget::Evaluations,
                        |_, _| {},
                    )
                    .expect("runs");
                    FrontFile::new(&problem, &encoding, seed, Budget::Evaluations, &done)
                        .metrics
                        .hypervolume
                })
                .collect();
            median(hv)
        };
        let (ours, paper) = (
            median_hv(Algorithm::Nmopso),
            median_hv(Algorithm::NmopsoPaper),
        );
        eprintln!("generated-{k}: nmopso {ours:.3}, nmopso-paper {paper:.3}");
        wins.push(ours > paper);
    }
    let count = wins.iter().filter(|&&w| w).count();
    assert!(
        count >= 9,
        "nmopso above nmopso-paper on {count} of 10: {wins:?}"
    );
}
