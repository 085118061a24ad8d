//! What the baselines share: drawing and evaluating the initial population
//! (NMOPSO draws its swarm here too, so every algorithm starts by the same
//! redraw rule), evaluating a batch in parallel, the weighted sum
//! F = F1 + F2 + F3 + F4 of the single-objective algorithms (paper eq. (F))
//! with the best-so-far it drives, and the variation operators of the
//! genetic algorithms (SBX, polynomial mutation, binary tournament). The PSO
//! family's velocity rule is in [`super::pso`].

use super::{Evaluator, stream};
use crate::pareto::{Member, feasible};
use crate::problem::{Objectives, Scratch};
use crate::{Error, Result};
use rand::Rng;
use rayon::prelude::*;

/// Stream index of the draws an algorithm makes once per iteration, in order.
pub const SHARED_STREAM: u64 = u64::MAX - 1;

/// Stream index of an archive's own draws (deletion, PESA-II's crowding).
pub const ARCHIVE_STREAM: u64 = u64::MAX;

/// Evaluate every vector of `xs`, in parallel, in order.
pub fn evaluate_all(eval: &Evaluator, xs: &[Vec<f64>]) -> Vec<Objectives> {
    let nodes = eval.encoding.nodes();
    xs.par_iter()
        .with_min_len(8)
        .map_init(|| Scratch::new(nodes), |s, x| eval.cost(x, s))
        .collect()
}

/// Evaluate every vector of `xs`, in parallel, in order, with the degree of
/// constraint violation of each ([`Evaluator::violation`]: 0 for a feasible
/// one, computed only for the infeasible ones).
pub fn evaluate_scored(eval: &Evaluator, xs: &[Vec<f64>]) -> (Vec<Objectives>, Vec<f64>) {
    let nodes = eval.encoding.nodes();
    xs.par_iter()
        .with_min_len(8)
        .map_init(|| Scratch::new(nodes), |s, x| eval.cost_and_violation(x, s))
        .unzip()
}

/// The degree of constraint violation of every vector of `xs` whose
/// objectives are `costs`, in parallel, in order (0 for the feasible ones).
pub fn violations(eval: &Evaluator, xs: &[Vec<f64>], costs: &[Objectives]) -> Vec<f64> {
    let nodes = eval.encoding.nodes();
    xs.par_iter()
        .zip(costs)
        .with_min_len(8)
        .map_init(|| Scratch::new(nodes), |s, (x, c)| eval.violation(x, c, s))
        .collect()
}

/// A vector uniform within the encoding's bounds, arranged by the encoding.
pub fn random_position(eval: &Evaluator, rng: &mut impl Rng) -> Vec<f64> {
    let (lower, upper) = (eval.encoding.lower(), eval.encoding.upper());
    let mut x: Vec<f64> = lower
        .iter()
        .zip(upper)
        .map(|(&lo, &hi)| lo + (hi - lo) * rng.random::<f64>())
        .collect();
    eval.encoding.arrange(&mut x);
    x
}

/// The initial population of `n` (NMOPSO's swarm, and every baseline's):
/// drawn uniformly by [`random_position`], the draw of member `i` at attempt
/// `a` from stream `(seed, 0, a n + i)`, and redrawn (at most `attempts`
/// times) until one member is feasible. Returns positions and their
/// objectives; adds the calls made to `evaluations`. When no attempt finds
/// a feasible path the error says how often each objective was infinite in
/// the last one.
pub fn initial_population(
    eval: &Evaluator,
    n: usize,
    attempts: usize,
    seed: u64,
    evaluations: &mut u64,
) -> Result<(Vec<Vec<f64>>, Vec<Objectives>)> {
    let mut costs = Vec::new();
    for attempt in 0..attempts.max(1) {
        let xs: Vec<Vec<f64>> = (0..n)
            .map(|i| random_position(eval, &mut stream(seed, 0, (attempt * n + i) as u64)))
            .collect();
        costs = evaluate_all(eval, &xs);
        *evaluations += n as u64;
        if costs.iter().any(feasible) {
            return Ok((xs, costs));
        }
    }
    Err(no_feasible_start(eval, attempts, &costs))
}

/// The error of an initial population with nothing feasible after
/// `attempts` draws, the last of which evaluated to `costs`: how often each
/// objective was infinite in it.
pub fn no_feasible_start(eval: &Evaluator, attempts: usize, costs: &[Objectives]) -> Error {
    Error::Infeasible(format!(
        "scenario `{}` is probably infeasible: none of {} random paths ({} encoding) \
         in {attempts} attempts was feasible; in the last swarm: {}",
        eval.problem.name,
        costs.len(),
        eval.encoding.name(),
        diagnose(costs, !eval.problem.zones.is_empty())
    ))
}

/// Why no random path was feasible: how often each objective was infinite
/// (F2 names no-fly zones too when the problem has some).
fn diagnose(costs: &[Objectives], zones: bool) -> String {
    let f2 = if zones {
        "F2 (inside a threat's or a no-fly zone's collision zone)"
    } else {
        "F2 (inside a threat's collision zone)"
    };
    let names = [
        "F1 (a segment shorter than r_min)",
        f2,
        "F3 (outside the altitude band)",
        "F4",
        "F5 (a segment shorter than r_min)",
    ];
    let n = costs.len().max(1) as f64;
    let m = costs.first().map_or(0, |c| c.len());
    let reasons: Vec<String> = (0..m)
        .filter_map(|k| {
            let bad = costs.iter().filter(|c| !c[k].is_finite()).count();
            (bad > 0).then(|| format!("{} in {:.0}% of them", names[k], 100.0 * bad as f64 / n))
        })
        .collect();
    reasons.join(", ")
}

pub use crate::pareto::weighted_sum;

/// What a single-objective search ranks a solution by, Deb's way (Deb
/// 2000, "An efficient constraint handling method for genetic
/// algorithms"): a feasible solution (violation 0) beats every infeasible
/// one, two feasible ones compare by F = F1 + F2 + F3 + F4, two infeasible
/// ones by their degree of violation ([`crate::violation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// Degree of constraint violation, 0 exactly when feasible.
    pub violation: f64,
    /// The weighted sum, inf when infeasible.
    pub f: f64,
}

impl Score {
    /// Worse than every solution.
    pub const WORST: Score = Score {
        violation: f64::INFINITY,
        f: f64::INFINITY,
    };

    /// The score of a solution with objectives `cost` and violation `violation`.
    pub fn new(cost: &Objectives, violation: f64) -> Score {
        Score {
            violation,
            f: weighted_sum(cost),
        }
    }

    /// Strictly better than `other`: less violation, or as little and a lower F.
    #[inline]
    pub fn better(&self, other: &Score) -> bool {
        match self.violation.total_cmp(&other.violation) {
            std::cmp::Ordering::Less => true,
            std::cmp::Ordering::Greater => false,
            std::cmp::Ordering::Equal => self.f < other.f,
        }
    }

    /// Total order, best first (for sorting and extremes).
    pub fn order(&self, other: &Score) -> std::cmp::Ordering {
        self.violation
            .total_cmp(&other.violation)
            .then(self.f.total_cmp(&other.f))
    }
}

/// The scores of solutions with objectives `costs` and violations `violations`.
pub fn scores(costs: &[Objectives], violations: &[f64]) -> Vec<Score> {
    costs
        .iter()
        .zip(violations)
        .map(|(c, &v)| Score::new(c, v))
        .collect()
}

/// Where position `i`'s score beats its personal best's, take it:
/// `best_x[i]` and `best_s[i]` follow `x[i]` and `score[i]`.
pub fn update_personal_bests(
    best_x: &mut [Vec<f64>],
    best_s: &mut [Score],
    x: &[Vec<f64>],
    score: &[Score],
) {
    for (i, s) in score.iter().enumerate() {
        if s.better(&best_s[i]) {
            best_s[i] = *s;
            best_x[i].clone_from(&x[i]);
        }
    }
}

/// The `Optimizer` accessors of a single-objective baseline whose archive is
/// its best path (`self.best: Best`) and whose call count is `self.evaluations`.
macro_rules! best_path_accessors {
    () => {
        fn archive(&self) -> &[crate::pareto::Member] {
            self.best.archive()
        }

        fn occupied_cells(&self) -> usize {
            self.best.archive().len()
        }

        fn evaluations(&self) -> u64 {
            self.evaluations
        }
    };
}
pub(crate) use best_path_accessors;

/// The best solution so far of a single-objective search. An infeasible
/// solution (F = inf) is never accepted, so the front is empty or one
/// feasible path.
#[derive(Debug, Clone, Default)]
pub struct Best {
    member: Vec<Member>,
    value: f64,
}

impl Best {
    pub fn new() -> Self {
        Best {
            member: Vec::new(),
            value: f64::INFINITY,
        }
    }

    /// Take `x` if its F is finite and strictly below the best so far.
    pub fn offer(&mut self, x: &[f64], cost: &Objectives) -> bool {
        let f = weighted_sum(cost);
        if f < self.value {
            self.value = f;
            self.member = vec![Member {
                position: x.to_vec(),
                cost: *cost,
            }];
            true
        } else {
            false
        }
    }

    /// Offer every member of a population.
    pub fn offer_all(&mut self, xs: &[Vec<f64>], costs: &[Objectives]) {
        for (x, c) in xs.iter().zip(costs) {
            self.offer(x, c);
        }
    }

    /// The best position, if any feasible one was seen.
    pub fn position(&self) -> Option<&[f64]> {
        self.member.first().map(|m| m.position.as_slice())
    }

    /// F of the best, inf before the first feasible one.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// The front: the best solution, or nothing.
    pub fn archive(&self) -> &[Member] {
        &self.member
    }
}

/// Simulated binary crossover (Deb and Agrawal 1995) of `a` and `b` with
/// distribution index `eta`, each component crossed with probability 1/2,
/// children clamped into `[lower, upper]`. Writes the children over `a`, `b`.
pub fn sbx(
    a: &mut [f64],
    b: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    eta: f64,
    rng: &mut impl Rng,
) {
    for k in 0..a.len() {
        if rng.random::<f64>() >= 0.5 {
            continue;
        }
        let u: f64 = rng.random();
        let beta = if u <= 0.5 {
            (2.0 * u).powf(1.0 / (eta + 1.0))
        } else {
            (1.0 / (2.0 * (1.0 - u))).powf(1.0 / (eta + 1.0))
        };
        let (x1, x2) = (a[k], b[k]);
        let c1 = 0.5 * ((1.0 + beta) * x1 + (1.0 - beta) * x2);
        let c2 = 0.5 * ((1.0 - beta) * x1 + (1.0 + beta) * x2);
        a[k] = c1.clamp(lower[k], upper[k]);
        b[k] = c2.clamp(lower[k], upper[k]);
    }
}

/// Polynomial mutation (Deb and Goyal 1996) with distribution index `eta`,
/// each component mutated with probability `rate`; the bounded form, so a
/// mutant never leaves `[lower, upper]`.
pub fn polynomial_mutation(
    x: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    eta: f64,
    rate: f64,
    rng: &mut impl Rng,
) {
    for k in 0..x.len() {
        if rng.random::<f64>() >= rate {
            continue;
        }
        let (lo, hi) = (lower[k], upper[k]);
        let span = hi - lo;
        if span <= 0.0 {
            continue;
        }
        let (d1, d2) = ((x[k] - lo) / span, (hi - x[k]) / span);
        let u: f64 = rng.random();
        let power = 1.0 / (eta + 1.0);
        let dq = if u < 0.5 {
            let v = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0);
            v.powf(power) - 1.0
        } else {
            let v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0);
            1.0 - v.powf(power)
        };
        x[k] = (x[k] + dq * span).clamp(lo, hi);
    }
}

/// Binary tournament: two uniform picks from `0..n`, the one `better` prefers.
pub fn tournament(n: usize, better: impl Fn(usize, usize) -> bool, rng: &mut impl Rng) -> usize {
    let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
    if better(b, a) { b } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diagnosis_names_no_fly_zones_only_when_the_problem_has_some() {
        // Half the paths collide (F2 infinite), every one is outside the band.
        let inf = f64::INFINITY;
        let costs = [[0.1, inf, inf, 0.1], [0.1, 0.2, inf, 0.1]].map(Objectives::from);
        let with = diagnose(&costs, true);
        assert!(
            with.contains("a threat's or a no-fly zone's collision zone) in 50%"),
            "{with}"
        );
        assert!(
            with.contains("F3 (outside the altitude band) in 100%"),
            "{with}"
        );
        let without = diagnose(&costs, false);
        assert!(
            without.contains("F2 (inside a threat's collision zone) in 50%"),
            "{without}"
        );
        assert!(!without.contains("no-fly"), "{without}");
    }
    use crate::optim::stream;

    #[test]
    fn weighted_sum_is_inf_when_any_objective_is() {
        assert_eq!(weighted_sum(&Objectives::from([0.1, 0.2, 0.3, 0.4])), 1.0);
        assert_eq!(
            weighted_sum(&Objectives::from([0.0, f64::INFINITY, 0.0, 0.0])),
            f64::INFINITY
        );
    }

    #[test]
    fn scores_rank_feasible_first_then_by_violation_then_by_f() {
        let feasible_bad = Score::new(&Objectives::from([0.5, 0.5, 0.5, 0.5]), 0.0);
        let feasible_good = Score::new(&Objectives::from([0.1, 0.1, 0.1, 0.1]), 0.0);
        let shallow = Score::new(&Objectives::from([f64::INFINITY, 0.0, 0.0, 0.0]), 0.5);
        let deep = Score::new(&Objectives::from([0.0, f64::INFINITY, 0.0, 0.0]), 7.0);
        assert!(feasible_good.better(&feasible_bad));
        assert!(feasible_bad.better(&shallow));
        assert!(shallow.better(&deep));
        assert!(!deep.better(&shallow));
        assert!(!shallow.better(&shallow));
        assert!(deep.better(&Score::WORST));
        let mut all = [deep, feasible_bad, Score::WORST, shallow, feasible_good];
        all.sort_by(Score::order);
        assert_eq!(
            all,
            [feasible_good, feasible_bad, shallow, deep, Score::WORST]
        );
    }

    #[test]
    fn personal_bests_follow_the_better_score() {
        let mut best_x = vec![vec![0.0], vec![1.0]];
        let mut best_s = vec![
            Score::new(&Objectives::from([f64::INFINITY; 4]), 3.0),
            Score::new(&Objectives::from([0.1; 4]), 0.0),
        ];
        let x = vec![vec![5.0], vec![6.0]];
        // Particle 0: a shallower infeasible position is taken. Particle 1:
        // an infeasible one never replaces a feasible best.
        let s = [
            Score::new(&Objectives::from([f64::INFINITY; 4]), 1.0),
            Score::new(&Objectives::from([f64::INFINITY; 4]), 0.1),
        ];
        update_personal_bests(&mut best_x, &mut best_s, &x, &s);
        assert_eq!(best_x, vec![vec![5.0], vec![1.0]]);
        assert_eq!(best_s[0].violation, 1.0);
    }

    #[test]
    fn an_infeasible_path_never_becomes_the_best() {
        let mut best = Best::new();
        assert!(!best.offer(&[1.0], &Objectives::from([f64::INFINITY, 0.0, 0.0, 0.0])));
        assert!(best.archive().is_empty());
        assert!(best.offer(&[2.0], &Objectives::from([0.5, 0.5, 0.5, 0.5])));
        assert!(!best.offer(&[3.0], &Objectives::from([0.5, 0.5, 0.5, 0.5]))); // equal is not better
        assert!(best.offer(&[4.0], &Objectives::from([0.1, 0.5, 0.5, 0.5])));
        assert_eq!(best.position(), Some(&[4.0][..]));
        assert!((best.value() - 1.6).abs() < 1e-12);
    }

    #[test]
    fn sbx_children_stay_in_bounds_and_keep_the_parents_mean() {
        let lower = [0.0, -1.0, 10.0];
        let upper = [1.0, 1.0, 20.0];
        let mut rng = stream(7, 1, 2);
        for _ in 0..10_000 {
            let p1: Vec<f64> = (0..3)
                .map(|k| lower[k] + (upper[k] - lower[k]) * rng.random::<f64>())
                .collect();
            let p2: Vec<f64> = (0..3)
                .map(|k| lower[k] + (upper[k] - lower[k]) * rng.random::<f64>())
                .collect();
            let (mut a, mut b) = (p1.clone(), p2.clone());
            sbx(&mut a, &mut b, &lower, &upper, 20.0, &mut rng);
            for k in 0..3 {
                assert!(a[k] >= lower[k] && a[k] <= upper[k]);
                assert!(b[k] >= lower[k] && b[k] <= upper[k]);
                // Unclamped SBX is symmetric about the parents' midpoint:
                // c1 + c2 = x1 + x2. Clamping can only move a child inwards.
                let inside = |c: f64| c > lower[k] && c < upper[k];
                if inside(a[k]) && inside(b[k]) {
                    assert!((a[k] + b[k] - p1[k] - p2[k]).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn sbx_spread_factor_follows_its_distribution() {
        // Parents 0 and 1 give children 0.5 (1 -+ beta), so |c1 - c2| = beta.
        // With eta = 1, beta = sqrt(2u) for u <= 1/2 (else beta >= 1), so
        // P(beta < 1/2) = P(u < 1/8) = 1/8 for a crossed component; a
        // component is crossed with probability 1/2 (else |c1 - c2| = 1):
        // P(|c1 - c2| < 1/2) = 1/16.
        let mut rng = stream(3, 0, 0);
        let (lower, upper) = ([-100.0], [100.0]);
        let n = 200_000;
        let mut narrow = 0;
        for _ in 0..n {
            let (mut a, mut b) = ([0.0], [1.0]);
            sbx(&mut a, &mut b, &lower, &upper, 1.0, &mut rng);
            if (a[0] - b[0]).abs() < 0.5 {
                narrow += 1;
            }
        }
        assert!(
            (narrow as f64 / n as f64 - 1.0 / 16.0).abs() < 0.003,
            "{narrow}"
        );
    }

    #[test]
    fn polynomial_mutation_stays_in_bounds_and_leaves_unpicked_components() {
        let lower = [0.0, 5.0];
        let upper = [1.0, 6.0];
        let mut rng = stream(9, 0, 0);
        for _ in 0..10_000 {
            let mut x = [rng.random::<f64>(), 5.0 + rng.random::<f64>()];
            polynomial_mutation(&mut x, &lower, &upper, 20.0, 1.0, &mut rng);
            assert!((0.0..=1.0).contains(&x[0]) && (5.0..=6.0).contains(&x[1]));
            // On the bounds themselves it still stays inside.
            let mut y = [0.0, 6.0];
            polynomial_mutation(&mut y, &lower, &upper, 20.0, 1.0, &mut rng);
            assert!((0.0..=1.0).contains(&y[0]) && (5.0..=6.0).contains(&y[1]));
        }
        let mut x = [0.3, 5.3];
        polynomial_mutation(&mut x, &lower, &upper, 20.0, 0.0, &mut rng);
        assert_eq!(x, [0.3, 5.3]);
    }

    #[test]
    fn polynomial_mutation_median_step_matches_its_distribution() {
        // From the middle (d1 = d2 = 1/2) with eta = 1, u < 1/2 gives
        // dq = sqrt(2u + (1 - 2u) / 4) - 1; dq <= -1/4 iff 2u + (1-2u)/4 <= 9/16
        // iff u <= 5/24. So P(x' <= x - span/4) = 5/24.
        let mut rng = stream(4, 0, 0);
        let n = 200_000;
        let mut far_left = 0;
        for _ in 0..n {
            let mut x = [0.5];
            polynomial_mutation(&mut x, &[0.0], &[1.0], 1.0, 1.0, &mut rng);
            if x[0] <= 0.25 {
                far_left += 1;
            }
        }
        assert!(
            (far_left as f64 / n as f64 - 5.0 / 24.0).abs() < 0.004,
            "{far_left}"
        );
    }

    #[test]
    fn tournament_prefers_the_better_of_two() {
        // Smaller index is better: the winner of two uniform picks from 0..4
        // is their minimum; P(min = 0) = 1 - (3/4)^2 = 7/16.
        let mut rng = stream(5, 0, 0);
        let n = 100_000;
        let zeros = (0..n)
            .filter(|_| tournament(4, |a, b| a < b, &mut rng) == 0)
            .count();
        assert!((zeros as f64 / n as f64 - 7.0 / 16.0).abs() < 0.005);
    }
}
