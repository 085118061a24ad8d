//! NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002) as pymoo 0.6 runs it
//! (`pymoo.algorithms.moo.nsga2.NSGA2` with its default operators): fast
//! non-dominated sorting, crowding distance, binary tournament by
//! constrained domination then crowding, bounded SBX (eta 15, each variable
//! with probability 1/2, crossover probability 0.9), polynomial mutation
//! (eta 20, a child with probability 0.9, each variable with probability
//! `1 / dimension`), children equal to a member or to another child
//! dropped and bred again, and elitist (mu + lambda) survival. Constraints
//! are Deb's: the degree of violation ([`crate::violation`]) of an
//! infeasible path ranks it; every feasible path survives before any
//! infeasible one, and the infeasible ones fill the population by
//! ascending violation. The front is the feasible first rank, one member
//! per objective vector.

use super::algorithm::{Spec, to_settings};
use super::baseline::{
    SHARED_STREAM, evaluate_scored, initial_population, polynomial_mutation, violations,
};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::params::Params;
use crate::pareto::{Member, dominates, feasible};
use crate::problem::Objectives;
use rand::Rng;
use rand::seq::SliceRandom;
use serde::Serialize;
use std::collections::HashSet;

/// NSGA-II settings: pymoo 0.6's `NSGA2` defaults (SBX with eta 15,
/// polynomial mutation with eta 20, duplicate elimination).
#[derive(Debug, Clone, Serialize)]
pub struct Nsga2Params {
    pub population: usize,
    /// Probability that a pair of parents is crossed (else copied).
    pub crossover_rate: f64,
    /// SBX distribution index.
    pub eta_c: f64,
    /// Probability that SBX crosses one variable of a crossed pair.
    pub crossover_variable_rate: f64,
    /// Probability that a child is mutated at all.
    pub mutation_probability: f64,
    /// Polynomial mutation distribution index.
    pub eta_m: f64,
    /// Per-component mutation probability; `None` is `min(1/2, 1 / dimension)`.
    pub mutation_rate: Option<f64>,
    /// Drop a child equal to a member of the population or to another child.
    pub eliminate_duplicates: bool,
    pub init_attempts: usize,
}

impl Default for Nsga2Params {
    fn default() -> Self {
        Nsga2Params {
            population: 100,
            crossover_rate: 0.9,
            eta_c: 15.0,
            crossover_variable_rate: 0.5,
            mutation_probability: 0.9,
            eta_m: 20.0,
            mutation_rate: None,
            eliminate_duplicates: true,
            init_attempts: 100,
        }
    }
}

/// Most rounds of mating a generation makes to fill its children when
/// duplicates are dropped (pymoo's `n_max_iterations`).
const MAX_MATING_ROUNDS: usize = 100;

/// SBX as pymoo 0.6 has it (`cross_sbx`, after Deb's NSGA-II code): each
/// variable of the pair with probability `prob_var` (and not when the
/// parents are within 1e-14 or its bounds are equal) gets the bounded
/// spread factor, whose distribution is cut so both children fall inside
/// `[lower, upper]`, one uniform number per variable for both children;
/// then the two children's values of each variable change places with
/// probability 1/2. Writes the children over `a` and `b`.
pub fn sbx_bounded(
    a: &mut [f64],
    b: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    eta: f64,
    prob_var: f64,
    rng: &mut impl Rng,
) {
    for k in 0..a.len() {
        let cross = rng.random::<f64>() < prob_var;
        if !cross || (a[k] - b[k]).abs() <= 1e-14 || lower[k] == upper[k] {
            continue;
        }
        let (y1, y2) = (a[k].min(b[k]), a[k].max(b[k]));
        let delta = y2 - y1;
        let u: f64 = rng.random();
        let betaq = |beta: f64| {
            let alpha = 2.0 - beta.powf(-(eta + 1.0));
            if u <= 1.0 / alpha {
                (u * alpha).powf(1.0 / (eta + 1.0))
            } else {
                (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
            }
        };
        let c1 = 0.5 * ((y1 + y2) - betaq(1.0 + 2.0 * (y1 - lower[k]) / delta) * delta);
        let c2 = 0.5 * ((y1 + y2) + betaq(1.0 + 2.0 * (upper[k] - y2) / delta) * delta);
        let (c1, c2) = (c1.clamp(lower[k], upper[k]), c2.clamp(lower[k], upper[k]));
        // The child nearer each parent, then exchanged with probability 1/2.
        let (near_a, near_b) = if a[k] < b[k] { (c1, c2) } else { (c2, c1) };
        if rng.random::<f64>() < 0.5 {
            a[k] = near_b;
            b[k] = near_a;
        } else {
            a[k] = near_a;
            b[k] = near_b;
        }
    }
}

/// Constrained domination (Deb et al. 2002, section VI): `a` is better than
/// `b` if it is feasible and `b` is not, or both are infeasible and `a`
/// violates less, or both are feasible and `a` dominates `b`.
pub fn constrained_dominates(a: &Objectives, va: f64, b: &Objectives, vb: f64) -> bool {
    match (va > 0.0, vb > 0.0) {
        (false, true) => true,
        (true, false) => false,
        (true, true) => va < vb,
        (false, false) => dominates(a, b),
    }
}

/// Fast non-dominated sort: the rank (0 = first front) of every point.
/// Infeasible points share the rank after the last feasible front.
pub fn non_dominated_ranks(costs: &[Objectives]) -> Vec<usize> {
    let n = costs.len();
    let mut dominated_by = vec![0usize; n];
    let mut dominates_list: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in i + 1..n {
            if dominates(&costs[i], &costs[j]) {
                dominates_list[i].push(j);
                dominated_by[j] += 1;
            } else if dominates(&costs[j], &costs[i]) {
                dominates_list[j].push(i);
                dominated_by[i] += 1;
            }
        }
    }
    let mut rank = vec![usize::MAX; n];
    let mut current: Vec<usize> = (0..n)
        .filter(|&i| dominated_by[i] == 0 && feasible(&costs[i]))
        .collect();
    let mut r = 0;
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            rank[i] = r;
            for &j in &dominates_list[i] {
                dominated_by[j] -= 1;
                if dominated_by[j] == 0 && feasible(&costs[j]) {
                    next.push(j);
                }
            }
        }
        current = next;
        r += 1;
    }
    for v in rank.iter_mut().filter(|v| **v == usize::MAX) {
        *v = r;
    }
    rank
}

/// Crowding distance of each point of one front (given by its indices into
/// `costs`): infinite at each objective's extremes, otherwise the sum over
/// objectives of the normalised gap between the two neighbours. Infeasible
/// points get 0.
#[allow(clippy::needless_range_loop)] // m indexes the objectives of several points
pub fn crowding_distance(costs: &[Objectives], front: &[usize]) -> Vec<f64> {
    let mut d = vec![0.0; front.len()];
    if front.iter().any(|&i| !feasible(&costs[i])) {
        return d;
    }
    let mut order: Vec<usize> = (0..front.len()).collect();
    let objectives = front.first().map_or(0, |&i| costs[i].len());
    for m in 0..objectives {
        order.sort_by(|&a, &b| costs[front[a]][m].total_cmp(&costs[front[b]][m]));
        let (first, last) = (order[0], order[order.len() - 1]);
        let span = costs[front[last]][m] - costs[front[first]][m];
        d[first] = f64::INFINITY;
        d[last] = f64::INFINITY;
        if span <= 0.0 {
            continue;
        }
        for w in order.windows(3) {
            d[w[1]] += (costs[front[w[2]]][m] - costs[front[w[0]]][m]) / span;
        }
    }
    d
}

/// The indices that survive into a population of `size`, as pymoo's
/// `RankAndCrowding` survival with constraints: the feasible points by
/// non-dominated sorting, whole fronts by rank, the last one cut by
/// descending crowding distance; then, if places are left, the infeasible
/// ones by ascending `violation`. Returns the survivors with the rank and
/// crowding of each, in the same order (an infeasible survivor has the
/// rank after the last feasible front and crowding 0; the tournament
/// compares it by violation anyway).
pub fn survivors(
    costs: &[Objectives],
    violation: &[f64],
    size: usize,
) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let feasible_ones: Vec<usize> = (0..costs.len()).filter(|&i| violation[i] == 0.0).collect();
    let sub: Vec<Objectives> = feasible_ones.iter().map(|&i| costs[i]).collect();
    let rank = non_dominated_ranks(&sub);
    let max_rank = rank.iter().copied().max().map_or(0, |r| r + 1);
    let (mut keep, mut keep_rank, mut keep_crowd) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..max_rank {
        if keep.len() >= size {
            break;
        }
        let front: Vec<usize> = (0..sub.len()).filter(|&i| rank[i] == r).collect();
        let crowd = crowding_distance(&sub, &front);
        let mut order: Vec<usize> = (0..front.len()).collect();
        // Stable: ties keep index order, so the result is deterministic.
        order.sort_by(|&a, &b| crowd[b].total_cmp(&crowd[a]));
        for k in order.into_iter().take(size - keep.len()) {
            keep.push(feasible_ones[front[k]]);
            keep_rank.push(r);
            keep_crowd.push(crowd[k]);
        }
    }
    let mut infeasible: Vec<usize> = (0..costs.len()).filter(|&i| violation[i] != 0.0).collect();
    infeasible.sort_by(|&a, &b| violation[a].total_cmp(&violation[b]));
    for i in infeasible.into_iter().take(size.saturating_sub(keep.len())) {
        keep.push(i);
        keep_rank.push(max_rank);
        keep_crowd.push(0.0);
    }
    (keep, keep_rank, keep_crowd)
}

pub struct Nsga2<'a> {
    eval: Evaluator<'a>,
    params: Nsga2Params,
    seed: u64,
    x: Vec<Vec<f64>>,
    cost: Vec<Objectives>,
    violation: Vec<f64>,
    rank: Vec<usize>,
    crowd: Vec<f64>,
    front: Vec<Member>,
    evaluations: u64,
}

/// The bits of a decision vector, for exact duplicate detection.
fn key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

impl<'a> Nsga2<'a> {
    pub fn new(eval: Evaluator<'a>, params: Nsga2Params, seed: u64) -> Self {
        Nsga2 {
            eval,
            params,
            seed,
            x: Vec::new(),
            cost: Vec::new(),
            violation: Vec::new(),
            rank: Vec::new(),
            crowd: Vec::new(),
            front: Vec::new(),
            evaluations: 0,
        }
    }

    /// Keep the best `population` of `x` and refresh the front.
    fn select(&mut self, x: Vec<Vec<f64>>, cost: Vec<Objectives>, violation: Vec<f64>) {
        let (keep, rank, crowd) = survivors(&cost, &violation, self.params.population);
        self.x = keep.iter().map(|&i| x[i].clone()).collect();
        self.cost = keep.iter().map(|&i| cost[i]).collect();
        self.violation = keep.iter().map(|&i| violation[i]).collect();
        self.rank = rank;
        self.crowd = crowd;
        self.front.clear();
        for (i, c) in self.cost.iter().enumerate() {
            if self.rank[i] == 0 && feasible(c) && !self.front.iter().any(|m| m.cost == *c) {
                self.front.push(Member {
                    position: self.x[i].clone(),
                    cost: *c,
                });
            }
        }
    }

    /// pymoo's binary tournament (`comp_by_dom_and_crowding`): if either is
    /// infeasible, the smaller violation; else the dominating one; else the
    /// larger crowding distance; a tie by a fair coin.
    fn tournament(&self, a: usize, b: usize, rng: &mut impl Rng) -> usize {
        let (va, vb) = (self.violation[a], self.violation[b]);
        let coin = |rng: &mut dyn rand::RngCore| if rng.random_bool(0.5) { a } else { b };
        if constrained_dominates(&self.cost[a], va, &self.cost[b], vb) {
            return a;
        }
        if constrained_dominates(&self.cost[b], vb, &self.cost[a], va) {
            return b;
        }
        if va > 0.0 || vb > 0.0 {
            return coin(rng);
        }
        match self.crowd[a].total_cmp(&self.crowd[b]) {
            std::cmp::Ordering::Greater => a,
            std::cmp::Ordering::Less => b,
            std::cmp::Ordering::Equal => coin(rng),
        }
    }

    /// `count` parents, each the winner of a tournament between two
    /// competitors drawn as pymoo draws them: consecutive entries of
    /// concatenated random permutations of the population.
    fn parents(&self, count: usize, rng: &mut impl Rng) -> Vec<usize> {
        let n = self.x.len();
        let mut competitors = Vec::with_capacity(2 * count + n);
        while competitors.len() < 2 * count {
            let mut perm: Vec<usize> = (0..n).collect();
            perm.shuffle(rng);
            competitors.extend(perm);
        }
        competitors
            .chunks_exact(2)
            .take(count)
            .map(|w| self.tournament(w[0], w[1], rng))
            .collect()
    }
}

impl Optimizer for Nsga2<'_> {
    fn name(&self) -> &'static str {
        "nsga2"
    }

    fn init(&mut self) -> Result<()> {
        let (x, cost) = initial_population(
            &self.eval,
            self.params.population,
            self.params.init_attempts,
            self.seed,
            &mut self.evaluations,
        )?;
        let violation = violations(&self.eval, &x, &cost);
        self.select(x, cost, violation);
        Ok(())
    }

    fn step(&mut self, t: usize, _iterations: usize) {
        let mut rng = stream(self.seed, t as u64 + 1, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        let rate = p
            .mutation_rate
            .unwrap_or((1.0 / lower.len().max(1) as f64).min(0.5));
        let wanted = p.population;
        let mut seen: HashSet<Vec<u64>> = if p.eliminate_duplicates {
            self.x.iter().map(|x| key(x)).collect()
        } else {
            HashSet::new()
        };
        let mut children: Vec<Vec<f64>> = Vec::with_capacity(wanted + 1);
        for _ in 0..MAX_MATING_ROUNDS {
            if children.len() >= wanted {
                break;
            }
            let matings = (wanted - children.len()).div_ceil(2);
            let parents = self.parents(2 * matings, &mut rng);
            let mut batch = Vec::with_capacity(2 * matings);
            for pair in parents.chunks_exact(2) {
                let mut a = self.x[pair[0]].clone();
                let mut b = self.x[pair[1]].clone();
                if rng.random::<f64>() < p.crossover_rate {
                    sbx_bounded(
                        &mut a,
                        &mut b,
                        lower,
                        upper,
                        p.eta_c,
                        p.crossover_variable_rate,
                        &mut rng,
                    );
                }
                batch.push(a);
                batch.push(b);
            }
            for c in &mut batch {
                if rng.random::<f64>() < p.mutation_probability {
                    polynomial_mutation(c, lower, upper, p.eta_m, rate, &mut rng);
                }
            }
            for c in batch {
                if children.len() >= wanted {
                    break;
                }
                if !p.eliminate_duplicates || seen.insert(key(&c)) {
                    children.push(c);
                }
            }
        }
        if children.is_empty() {
            return;
        }
        let (child_cost, child_violation) = evaluate_scored(&self.eval, &children);
        self.evaluations += children.len() as u64;
        let mut x = std::mem::take(&mut self.x);
        let mut cost = std::mem::take(&mut self.cost);
        let mut violation = std::mem::take(&mut self.violation);
        x.extend(children);
        cost.extend(child_cost);
        violation.extend(child_violation);
        self.select(x, cost, violation);
    }

    fn archive(&self) -> &[Member] {
        &self.front
    }

    fn occupied_cells(&self) -> usize {
        self.front.len()
    }

    fn evaluations(&self) -> u64 {
        self.evaluations
    }
}

/// NSGA-II's population when `population` is not given: pymoo's setting
/// in the comparison the issue measured (pymoo 0.6 `NSGA2(pop_size=50)`),
/// which is better than 100 at this budget (docs/results-analysis.md).
pub const NSGA2_POPULATION: usize = 50;

/// NSGA-II in the registry ([`super::Algorithm`]).
pub struct Nsga2Spec;

impl Nsga2Spec {
    /// Its settings at the shared `p`.
    fn params(&self, p: &Params) -> Nsga2Params {
        Nsga2Params {
            population: self.population(p),
            init_attempts: p.init_attempts,
            ..Nsga2Params::default()
        }
    }
}

impl Spec for Nsga2Spec {
    fn name(&self) -> &'static str {
        "nsga2"
    }

    fn label(&self) -> &'static str {
        "NSGA-II"
    }

    fn multi_objective(&self) -> bool {
        true
    }

    fn navigation(&self) -> bool {
        false
    }

    fn parameters(&self) -> &'static [&'static str] {
        &[]
    }

    /// `population` if given, else [`NSGA2_POPULATION`] (or `particles` if fewer).
    fn population(&self, p: &Params) -> usize {
        p.population.unwrap_or(NSGA2_POPULATION.min(p.particles))
    }

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&self.params(p))
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Nsga2::new(eval, self.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::stream;

    const INF: f64 = f64::INFINITY;

    #[test]
    fn ranks_of_a_known_set() {
        // a (0.1, 0.9) and b (0.9, 0.1) trade off: rank 0. c (0.5, 0.95)
        // is dominated by a only: rank 1. d (0.95, 0.96) is dominated by
        // c: rank 2. e is infeasible: after the last feasible rank, 3.
        let costs = [
            [0.1, 0.9, 0.0, 0.0],
            [0.9, 0.1, 0.0, 0.0],
            [0.5, 0.95, 0.0, 0.0],
            [0.95, 0.96, 0.0, 0.0],
            [0.0, 0.0, INF, 0.0],
        ]
        .map(Objectives::from);
        assert_eq!(non_dominated_ranks(&costs), vec![0, 0, 1, 2, 3]);
    }

    #[test]
    fn infeasible_points_survive_after_every_feasible_one_by_violation() {
        // Two feasible points (one dominating the other) and three
        // infeasible ones with violations 5, 0.5 and 2.
        let costs = [
            [0.0, INF, 0.0, 0.0],
            [0.5, 0.5, 0.5, 0.5],
            [INF, 0.0, 0.0, 0.0],
            [0.1, 0.1, 0.1, 0.1],
            [0.0, 0.0, INF, 0.0],
        ]
        .map(Objectives::from);
        let violation = [5.0, 0.0, 0.5, 0.0, 2.0];
        let (keep, rank, crowd) = survivors(&costs, &violation, 4);
        assert_eq!(keep, vec![3, 1, 2, 4]);
        assert_eq!(rank, vec![0, 1, 2, 2]);
        assert_eq!(crowd[2..], [0.0, 0.0]);
        // With fewer places than feasible points, no infeasible one.
        assert_eq!(survivors(&costs, &violation, 1).0, vec![3]);
    }

    #[test]
    fn constrained_domination_is_debs() {
        let (good, worse) = (Objectives::from([0.1; 4]), Objectives::from([0.2; 4]));
        let bad = Objectives::from([INF, 0.0, 0.0, 0.0]);
        assert!(constrained_dominates(&worse, 0.0, &bad, 0.1));
        assert!(!constrained_dominates(&bad, 0.1, &worse, 0.0));
        assert!(constrained_dominates(&bad, 0.1, &bad, 0.2));
        assert!(!constrained_dominates(&bad, 0.2, &bad, 0.2));
        assert!(constrained_dominates(&good, 0.0, &worse, 0.0));
        assert!(!constrained_dominates(&worse, 0.0, &good, 0.0));
        assert!(!constrained_dominates(&good, 0.0, &good, 0.0));
    }

    #[test]
    fn bounded_sbx_stays_in_bounds_and_far_from_them_is_plain_sbx() {
        let mut rng = stream(3, 0, 0);
        let (lower, upper) = ([0.0, 10.0], [1.0, 20.0]);
        for _ in 0..10_000 {
            let mut a = [rng.random::<f64>(), 10.0 + 10.0 * rng.random::<f64>()];
            let mut b = [rng.random::<f64>(), 10.0 + 10.0 * rng.random::<f64>()];
            sbx_bounded(&mut a, &mut b, &lower, &upper, 15.0, 1.0, &mut rng);
            for k in 0..2 {
                assert!((lower[k]..=upper[k]).contains(&a[k]));
                assert!((lower[k]..=upper[k]).contains(&b[k]));
            }
        }
        // No variable crossed: the parents unchanged.
        let (mut a, mut b) = ([0.2, 11.0], [0.7, 19.0]);
        sbx_bounded(&mut a, &mut b, &lower, &upper, 15.0, 0.0, &mut rng);
        assert_eq!((a, b), ([0.2, 11.0], [0.7, 19.0]));
        // Parents 0 and 1 within bounds of +-1e6: alpha = 2 - (1 + 2e6)^-2,
        // 2 to 1e-12, so betaq is plain SBX's spread factor, sqrt(2u) for
        // u <= 1/2 with eta = 1, and |c1 - c2| = betaq: P(< 1/2) = P(u <
        // 1/8) = 1/8. Each child is the one nearer either parent with
        // probability 1/2: P(a's child below b's) = 1/2.
        let (lower, upper) = ([-1e6], [1e6]);
        let n = 200_000;
        let (mut narrow, mut swapped) = (0, 0);
        for _ in 0..n {
            let (mut a, mut b) = ([0.0], [1.0]);
            sbx_bounded(&mut a, &mut b, &lower, &upper, 1.0, 1.0, &mut rng);
            narrow += usize::from((a[0] - b[0]).abs() < 0.5);
            swapped += usize::from(a[0] > b[0]);
        }
        assert!((narrow as f64 / n as f64 - 0.125).abs() < 0.003, "{narrow}");
        assert!((swapped as f64 / n as f64 - 0.5).abs() < 0.004, "{swapped}");
    }

    #[test]
    fn crowding_distance_of_a_known_front() {
        // Front on F1 + F2 = 1 with F3 = F4 = 0 constant:
        // F1 = 0, 0.2, 0.5, 1 (F2 = 1, 0.8, 0.5, 0). Extremes inf.
        // Point 0.2: F1 gap (0.5 - 0) / 1 = 0.5, F2 gap (1 - 0.5) / 1 = 0.5 -> 1.0.
        // Point 0.5: F1 gap (1 - 0.2) = 0.8, F2 gap (0.8 - 0) = 0.8 -> 1.6.
        // Constant F3, F4 add nothing.
        let costs = [
            [0.5, 0.5, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.2, 0.8, 0.0, 0.0],
        ]
        .map(Objectives::from);
        let d = crowding_distance(&costs, &[0, 1, 2, 3]);
        assert!((d[0] - 1.6).abs() < 1e-12);
        assert_eq!(d[1], INF);
        assert_eq!(d[2], INF);
        assert!((d[3] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn survival_keeps_whole_fronts_then_the_least_crowded() {
        // Rank 0: the four points above; rank 1: a dominated point. Keeping
        // 3 takes the two extremes, then 0.5 (1.6) before 0.2 (1.0).
        let costs = [
            [0.5, 0.5, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.2, 0.8, 0.0, 0.0],
            [0.6, 0.6, 0.1, 0.0],
        ]
        .map(Objectives::from);
        let zero = [0.0; 5];
        let (keep, rank, _) = survivors(&costs, &zero, 3);
        assert_eq!(keep, vec![1, 2, 0]);
        assert_eq!(rank, vec![0, 0, 0]);
        let (keep, rank, _) = survivors(&costs, &zero, 5);
        assert_eq!(keep.len(), 5);
        assert_eq!(keep[4], 4);
        assert_eq!(rank[4], 1);
    }
}
