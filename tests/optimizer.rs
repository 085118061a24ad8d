//! Pareto machinery, mutation, determinism across thread counts, and the
//! built-in scenarios against their files. Expected values are worked out by
//! hand (in the comments) or follow from an invariant.

use nmopso::front::FrontFile;
use nmopso::optim::baseline::{initial_population, random_position};
use nmopso::optim::nmopso::{mutate, mutation_gain};
use nmopso::optim::{Algorithm, Evaluator, run_algorithm, stream};
use nmopso::params::Params;
use nmopso::pareto::feasible;
use nmopso::pareto::{
    Grid, Member, Repository, cumulative, dominates, insert_non_dominated, roulette,
};
use nmopso::path::NavEncoding;
use nmopso::problem::{Objectives, Scratch};
use nmopso::run::Budget;
use nmopso::scenario::{BUILTIN_NAMES, Scenario, Source, builtin};
use rand::Rng;

#[test]
fn dominance_needs_better_somewhere_and_finite() {
    let a = o([0.1, 0.2, 0.3, 0.4]);
    assert!(dominates(&a, &o([0.1, 0.2, 0.3, 0.5])));
    assert!(!dominates(&a, &a)); // equal: not better anywhere
    assert!(!dominates(&a, &o([0.0, 0.3, 0.3, 0.4]))); // trade-off
    assert!(dominates(&a, &o([f64::INFINITY, 0.2, 0.3, 0.4])));
    // An infeasible solution never dominates, even a worse one.
    assert!(!dominates(
        &o([f64::INFINITY, 0.0, 0.0, 0.0]),
        &o([f64::INFINITY, 1.0, 1.0, 1.0])
    ));
}

#[test]
fn grid_cells_follow_the_rounding_formula() {
    // M = 7 over F1 in [0, 1]: eps = 1/12, G_L = -1/12, G_U = 13/12, span 7/6.
    // c = round(7 (F + 1/12) / (7/6)) = round(6F + 0.5): 0 -> 1, 0.5 -> 4 (3.5 rounds up), 1 -> 7,
    // 0.3 -> round(2.3) = 2. The other objectives are constant: cell 0.
    let pts: Vec<Objectives> = o([0.0, 0.5, 1.0, 0.3])
        .iter()
        .map(|&f| o([f, 0.2, 0.2, 0.2]))
        .collect();
    let grid = Grid::new(&pts, 7);
    assert_eq!(grid.coordinates(&pts[0]), [1, 0, 0, 0, 0]);
    assert_eq!(grid.coordinates(&pts[1]), [4, 0, 0, 0, 0]);
    assert_eq!(grid.coordinates(&pts[2]), [7, 0, 0, 0, 0]);
    assert_eq!(grid.coordinates(&pts[3]), [2, 0, 0, 0, 0]);
    // Same coordinates, same cell; different, different.
    assert_ne!(grid.cell(&pts[0]), grid.cell(&pts[1]));
    assert_eq!(grid.cell(&o([0.01, 0.2, 0.2, 0.2])), grid.cell(&pts[0]));
}

#[test]
fn the_exact_grid_puts_min_and_max_in_cells_1_and_m_where_the_spec_form_rounds_down() {
    // F1 over [1/37, 10/37], M = 7. In exact arithmetic both forms give
    // c = round(6 t + 0.5) with t = (F - min) / (max - min): the minimum
    // on 0.5 -> 1, the maximum on 6.5 -> 7, the middle (t = 1/2) 3.5 -> 4.
    // In floating point the SPEC's form (eps = 9/37 / 12, G_L = min - eps,
    // G_U = max + eps, 7 (F - G_L) / (G_U - G_L)) evaluates to
    // 0.49999999999999990 and 6.4999999999999990 (computed separately in
    // IEEE doubles, Python), which round to 0 and 6; the exact form keeps
    // t = 0 and t = 1 exact.
    let (min, max) = (1.0 / 37.0, 10.0 / 37.0);
    let mid = 0.5 * (min + max);
    let pts: Vec<Objectives> = [min, max, mid]
        .iter()
        .map(|&f| o([f, 0.2, 0.2, 0.2]))
        .collect();
    let spec = Grid::new(&pts, 7);
    assert_eq!(spec.coordinates(&pts[0]), [0, 0, 0, 0, 0]);
    assert_eq!(spec.coordinates(&pts[1]), [6, 0, 0, 0, 0]);
    let exact = Grid::new(&pts, 7).exact(true);
    assert_eq!(exact.coordinates(&pts[0]), [1, 0, 0, 0, 0]);
    assert_eq!(exact.coordinates(&pts[1]), [7, 0, 0, 0, 0]);
    assert_eq!(exact.coordinates(&pts[2]), [4, 0, 0, 0, 0]);
    // The exact form is metrics::grid_cells's, point for point.
    let cells = nmopso::metrics::grid_cells(&pts, 7);
    for (p, c) in pts.iter().zip(&cells) {
        let got = exact.coordinates(p);
        assert_eq!(got[0] as i64, c[0]);
    }
}

#[test]
fn roulette_draws_in_proportion_to_weights() {
    // Weights 1, 0, 2, 7, 0 (running sums 1, 1, 3, 10, 10): probabilities
    // 0.1, 0, 0.2, 0.7, 0; the zero weights, the last one included, never.
    let sums = cumulative([1.0, 0.0, 2.0, 7.0, 0.0]);
    assert_eq!(sums, vec![1.0, 1.0, 3.0, 10.0, 10.0]);
    let mut rng = stream(42, 0, 0);
    let mut counts = [0usize; 5];
    let n = 200_000;
    for _ in 0..n {
        counts[roulette(&sums, &mut rng)] += 1;
    }
    assert_eq!((counts[1], counts[4]), (0, 0), "{counts:?}");
    for (c, p) in counts.iter().zip([0.1, 0.0, 0.2, 0.7, 0.0]) {
        assert!((*c as f64 / n as f64 - p).abs() < 0.005, "{counts:?}");
    }
}

/// A repository holding a = (0, 1), d = (1, 0), and b, c sharing a cell.
fn four_member_repository() -> (Repository, [Objectives; 4]) {
    // F1 cells round(6 F1 + 0.5), F2 likewise: a (1, 7), d (7, 1),
    // b = (0.40, 0.60) -> (round 2.9, round 4.1) = (3, 4), c = (0.42, 0.58) -> (3.02, 3.98) = (3, 4).
    let pts = [
        o([0.0, 1.0, 0.5, 0.5]),
        o([0.40, 0.60, 0.5, 0.5]),
        o([0.42, 0.58, 0.5, 0.5]),
        o([1.0, 0.0, 0.5, 0.5]),
    ];
    let positions: Vec<Vec<f64>> = (0..4).map(|i| vec![i as f64]).collect();
    let mut repo = Repository::new(10, 7, 2.0);
    let mut rng = stream(1, 0, 0);
    repo.update(
        positions.iter().map(|p| p.as_slice()).zip(pts.iter()),
        2.0,
        &mut rng,
    );
    (repo, pts)
}

#[test]
fn leader_selection_favours_sparse_cells() {
    // Cells {a}, {d}, {b, c}: weights e^-2, e^-2, e^-4 (kappa = 2).
    // P(a) = e^-2 / (2 e^-2 + e^-4) = 1 / (2 + e^-2) = 0.46975; P(b) = P(c) = 0.5 e^-2 / (2 + e^-2) = 0.03179.
    let (repo, _) = four_member_repository();
    assert_eq!(repo.members().len(), 4);
    assert_eq!(repo.occupied_cells(), 3);
    let mut rng = stream(7, 1, 1);
    let mut counts = [0usize; 4];
    let n = 200_000;
    for _ in 0..n {
        let leader = repo.select_leader(&mut rng).expect("non-empty");
        counts[leader.position[0] as usize] += 1;
    }
    let e = (-2f64).exp();
    let expected = [
        1.0 / (2.0 + e),
        0.5 * e / (2.0 + e),
        0.5 * e / (2.0 + e),
        1.0 / (2.0 + e),
    ];
    for (c, p) in counts.iter().zip(expected) {
        assert!(
            (*c as f64 / n as f64 - p).abs() < 0.005,
            "{counts:?} vs {expected:?}"
        );
    }
}

#[test]
fn repository_keeps_only_feasible_non_dominated_and_no_duplicates() {
    let (mut repo, pts) = four_member_repository();
    let mut rng = stream(1, 2, 0);
    let dominated = o([0.5, 0.7, 0.6, 0.6]); // dominated by b
    let infeasible = o([0.0, 0.0, f64::INFINITY, 0.0]);
    let duplicate = pts[0];
    let extra: Vec<(Vec<f64>, Objectives)> = vec![
        (vec![10.0], dominated),
        (vec![11.0], infeasible),
        (vec![12.0], duplicate),
    ];
    repo.update(extra.iter().map(|(p, c)| (p.as_slice(), c)), 2.0, &mut rng);
    let positions: Vec<f64> = repo.members().iter().map(|m| m.position[0]).collect();
    assert_eq!(positions, vec![0.0, 1.0, 2.0, 3.0]);
    // A newcomer that dominates b and c replaces both.
    let better = o([0.3, 0.5, 0.4, 0.4]);
    repo.update([(&[20.0][..], &better)], 2.0, &mut rng);
    let positions: Vec<f64> = repo.members().iter().map(|m| m.position[0]).collect();
    assert_eq!(positions, vec![0.0, 3.0, 20.0]);
}

#[test]
fn insertion_keeps_the_members_mutually_non_dominated() {
    let mut members: Vec<Member> = Vec::new();
    let ids = |m: &[Member]| m.iter().map(|m| m.position[0]).collect::<Vec<_>>();
    // Two that trade off F1 against F2: both stay.
    assert!(insert_non_dominated(
        &mut members,
        &[1.0],
        &o([0.2, 0.8, 0.5, 0.5])
    ));
    assert!(insert_non_dominated(
        &mut members,
        &[2.0],
        &o([0.8, 0.2, 0.5, 0.5])
    ));
    // Refused: dominated by 1 (worse F3), equal to 2, infeasible.
    assert!(!insert_non_dominated(
        &mut members,
        &[3.0],
        &o([0.2, 0.8, 0.6, 0.5])
    ));
    assert!(!insert_non_dominated(
        &mut members,
        &[4.0],
        &o([0.8, 0.2, 0.5, 0.5])
    ));
    assert!(!insert_non_dominated(
        &mut members,
        &[5.0],
        &o([0.0, 0.0, f64::INFINITY, 0.0])
    ));
    assert_eq!(ids(&members), vec![1.0, 2.0]);
    // (0.2, 0.2, 0.5, 0.5) dominates both: it alone remains.
    assert!(insert_non_dominated(
        &mut members,
        &[6.0],
        &o([0.2, 0.2, 0.5, 0.5])
    ));
    assert_eq!(ids(&members), vec![6.0]);
    assert_eq!(members[0].cost, o([0.2, 0.2, 0.5, 0.5]));
}

#[test]
fn repository_size_is_capped() {
    // 200 mutually non-dominated points on the plane F1 + F2 + F3 + F4 = 1.
    let mut rng = stream(3, 0, 0);
    let pts: Vec<Objectives> = (0..200)
        .map(|_| {
            let mut v = [
                rng.random::<f64>(),
                rng.random(),
                rng.random(),
                rng.random(),
            ];
            let s: f64 = v.iter().sum();
            v.iter_mut().for_each(|x| *x /= s);
            o(v)
        })
        .collect();
    let positions: Vec<Vec<f64>> = (0..200).map(|i| vec![i as f64]).collect();
    let mut repo = Repository::new(50, 7, 2.0);
    repo.update(
        positions.iter().map(|p| p.as_slice()).zip(pts.iter()),
        2.0,
        &mut rng,
    );
    assert_eq!(repo.members().len(), 50);
    for m in repo.members() {
        assert_eq!(pts[m.position[0] as usize], m.cost);
    }
}

#[test]
fn mutation_gain_is_tanh_of_delta_over_occupied_cells() {
    assert!((mutation_gain(5.0, 1) - 5f64.tanh()).abs() < 1e-15);
    assert!((mutation_gain(5.0, 10) - 0.5f64.tanh()).abs() < 1e-15);
    assert!((mutation_gain(5.0, 40) - 0.125f64.tanh()).abs() < 1e-15);
}

#[test]
fn mutation_changes_one_component_and_stays_in_bounds() {
    let lower = o([0.0, -1.0, -1.0, 0.0]);
    let upper = o([10.0, 1.0, 1.0, 10.0]);
    let best = o([9.0, 0.9, -0.9, 5.0]);
    let mut rng = stream(5, 0, 0);
    for _ in 0..10_000 {
        let start = o([5.0, 0.0, 0.5, 9.9]);
        let mut x = start;
        mutate(&mut x, &best, &lower, &upper, 1.0, &mut rng);
        let changed = x.iter().zip(&start).filter(|(a, b)| a != b).count();
        assert!(changed <= 1);
        for k in 0..4 {
            assert!(x[k] >= lower[k] && x[k] <= upper[k], "{x:?}");
        }
    }
}

#[test]
fn mutation_step_has_spread_gain_times_pbest() {
    // One component, far from its bounds: the step is N(0, 1) G pbest, so its
    // standard deviation is G |pbest| = tanh(5 / 20) * 2.
    let (lower, upper, best) = ([-1e9], [1e9], [2.0]);
    let gain = mutation_gain(5.0, 20);
    let mut rng = stream(9, 0, 0);
    let n = 100_000;
    let steps: Vec<f64> = (0..n)
        .map(|_| {
            let mut x = [0.0];
            mutate(&mut x, &best, &lower, &upper, gain, &mut rng);
            x[0]
        })
        .collect();
    let mean = steps.iter().sum::<f64>() / n as f64;
    let sd = (steps.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    assert!(mean.abs() < 0.01, "{mean}");
    assert!((sd / (gain * 2.0) - 1.0).abs() < 0.01, "{sd}");
}

#[test]
fn the_initial_population_is_redrawn_until_one_member_is_feasible() {
    let params = Params::default();
    let problem = Source::load("field")
        .and_then(|s| s.problem(None, None))
        .expect("built-in field");
    let encoding = NavEncoding::for_problem(&problem, &params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    // Attempt a draws member i from stream (seed, 0, a n + i); the first
    // attempt with a feasible member is the population. Three paths a draw
    // on the field with seed 1 need a few redraws.
    let (n, seed) = (3, 1);
    let draw = |a: usize| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| random_position(&eval, &mut stream(seed, 0, (a * n + i) as u64)))
            .collect()
    };
    let first = (0..100)
        .find(|&a| {
            draw(a)
                .iter()
                .any(|x| feasible(&eval.cost(x, &mut Scratch::new(10))))
        })
        .expect("field has feasible random paths");
    assert!(first > 0, "the case must exercise a redraw");
    let mut evaluations = 0;
    let (xs, costs) = initial_population(&eval, n, 100, seed, &mut evaluations).expect("feasible");
    assert_eq!(xs, draw(first));
    assert_eq!(evaluations, (n * (first + 1)) as u64);
    for (x, c) in xs.iter().zip(&costs) {
        assert_eq!(*c, eval.cost(x, &mut Scratch::new(10)));
    }

    // A corridor 20 wide across which a threat of radius 15 stands: every
    // path meets it, so every attempt fails and the error says F2 is
    // infinite in all of the last swarm; all n x attempts calls are counted.
    let wall: Scenario = serde_json::from_value(serde_json::json!({
        "name": "wall", "frame": "local",
        "terrain": { "flat": { "height": 0, "width": 100, "length": 20 } },
        "start": [5, 10, 10], "goal": [95, 10, 10],
        "altitude": { "min": 5, "max": 30 },
        "uav": { "size": 0.5, "danger_distance": 5 },
        "threats": [ { "x": 50, "y": 10, "radius": 15 } ],
        "nodes": 10
    }))
    .expect("scenario");
    let source = Source {
        scenario: wall,
        origin: "test".into(),
        dir: None,
    };
    let problem = source.problem(None, None).expect("valid input");
    let encoding = NavEncoding::for_problem(&problem, &params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    let mut evaluations = 0;
    let err = initial_population(&eval, 8, 3, 1, &mut evaluations)
        .expect_err("infeasible")
        .to_string();
    assert!(
        err.contains("scenario `wall` is probably infeasible"),
        "{err}"
    );
    assert!(
        err.contains("F2 (inside a threat's collision zone) in 100% of them"),
        "{err}"
    );
    assert_eq!(evaluations, 24);
}

fn run_field(threads: usize, params: &Params, seed: u64) -> FrontFile {
    run_field_with(Algorithm::Nmopso, threads, params, seed)
}

fn run_field_with(algorithm: Algorithm, threads: usize, params: &Params, seed: u64) -> FrontFile {
    let source = Source::load("field").expect("built-in");
    let problem = source.problem(None, None).expect("valid");
    let encoding = NavEncoding::for_problem(&problem, params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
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
    })
}

#[test]
fn same_seed_same_front_on_one_or_two_threads() {
    let params = Params {
        particles: 40,
        iterations: 60,
        ..Params::default()
    };
    for algorithm in [Algorithm::Nmopso, Algorithm::NmopsoPaper] {
        let one = run_field_with(algorithm, 1, &params, 11);
        let two = run_field_with(algorithm, 2, &params, 11);
        assert_eq!(one.algorithm, algorithm.name());
        assert!(!one.solutions.is_empty());
        assert_eq!(one.solutions, two.solutions);
        assert_eq!(one.evaluations, two.evaluations);
        // A different seed gives a different front.
        let other = run_field_with(algorithm, 2, &params, 12);
        assert_ne!(other.solutions, one.solutions);
    }
}

#[test]
fn a_front_is_feasible_non_dominated_and_within_the_cap() {
    let params = Params {
        particles: 50,
        iterations: 100,
        repository: 20,
        ..Params::default()
    };
    let front = run_field(2, &params, 3);
    assert!(!front.solutions.is_empty() && front.solutions.len() <= 20);
    for a in &front.solutions {
        assert!(a.objectives.iter().all(|v| v.is_finite()));
        assert_eq!(a.waypoints.len(), 12);
        assert_eq!(a.nav.as_ref().map(Vec::len), Some(10));
        for b in &front.solutions {
            assert!(!dominates(&b.objectives, &a.objectives));
        }
    }
    // Every evaluation is counted: the initial swarm, one per particle and
    // iteration, plus one per mutation.
    assert!(front.evaluations >= (50 + 50 * 100) as u64);
    assert!(front.evaluations <= (50 + 2 * 50 * 100) as u64);
}

#[test]
fn scenario_files_equal_the_built_ins() {
    for name in BUILTIN_NAMES {
        let path = format!("{}/scenarios/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("scenario file");
        let file: Scenario = serde_json::from_str(&text).expect("parses");
        assert_eq!(Some(file), builtin(name), "{path}");
    }
}

/// Four objective values.
fn o(v: [f64; 4]) -> nmopso::types::Objectives {
    v.into()
}
