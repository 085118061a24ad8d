//! NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002): fast non-dominated
//! sorting, crowding distance, binary tournament on (rank, crowding), SBX
//! crossover and polynomial mutation, and elitist (mu + lambda) survival.
//! Infeasible solutions (any objective infinite) dominate nothing and are
//! ranked after every feasible one, so they survive only to fill the
//! population. The front is the feasible first rank, one member per
//! objective vector.

use super::baseline::{
    SHARED_STREAM, evaluate_all, initial_population, polynomial_mutation, sbx, tournament,
};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::pareto::{Member, dominates, feasible};
use crate::problem::Objectives;
use rand::Rng;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct Nsga2Params {
    pub population: usize,
    /// Probability that a pair of parents is crossed.
    pub crossover_rate: f64,
    /// SBX distribution index.
    pub eta_c: f64,
    /// Polynomial mutation distribution index.
    pub eta_m: f64,
    /// Per-component mutation probability; `None` is `1 / dimension`.
    pub mutation_rate: Option<f64>,
    pub init_attempts: usize,
}

impl Default for Nsga2Params {
    fn default() -> Self {
        Nsga2Params {
            population: 100,
            crossover_rate: 0.9,
            eta_c: 20.0,
            eta_m: 20.0,
            mutation_rate: None,
            init_attempts: 100,
        }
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
    for m in 0..4 {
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

/// The indices that survive into a population of `size`: whole fronts by
/// rank, the last one cut by descending crowding distance; plus the rank and
/// crowding of every survivor, in the same order.
pub fn survivors(costs: &[Objectives], size: usize) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let rank = non_dominated_ranks(costs);
    let max_rank = rank.iter().copied().max().unwrap_or(0);
    let (mut keep, mut keep_rank, mut keep_crowd) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..=max_rank {
        if keep.len() >= size {
            break;
        }
        let front: Vec<usize> = (0..costs.len()).filter(|&i| rank[i] == r).collect();
        let crowd = crowding_distance(costs, &front);
        let mut order: Vec<usize> = (0..front.len()).collect();
        // Stable: ties keep index order, so the result is deterministic.
        order.sort_by(|&a, &b| crowd[b].total_cmp(&crowd[a]));
        for k in order.into_iter().take(size - keep.len()) {
            keep.push(front[k]);
            keep_rank.push(r);
            keep_crowd.push(crowd[k]);
        }
    }
    (keep, keep_rank, keep_crowd)
}

pub struct Nsga2<'a> {
    eval: Evaluator<'a>,
    params: Nsga2Params,
    seed: u64,
    x: Vec<Vec<f64>>,
    cost: Vec<Objectives>,
    rank: Vec<usize>,
    crowd: Vec<f64>,
    front: Vec<Member>,
    evaluations: u64,
}

impl<'a> Nsga2<'a> {
    pub fn new(eval: Evaluator<'a>, params: Nsga2Params, seed: u64) -> Self {
        Nsga2 {
            eval,
            params,
            seed,
            x: Vec::new(),
            cost: Vec::new(),
            rank: Vec::new(),
            crowd: Vec::new(),
            front: Vec::new(),
            evaluations: 0,
        }
    }

    /// Keep the best `population` of `x` and refresh the front.
    fn select(&mut self, x: Vec<Vec<f64>>, cost: Vec<Objectives>) {
        let (keep, rank, crowd) = survivors(&cost, self.params.population);
        self.x = keep.iter().map(|&i| x[i].clone()).collect();
        self.cost = keep.iter().map(|&i| cost[i]).collect();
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
        self.select(x, cost);
        Ok(())
    }

    fn step(&mut self, t: usize, _iterations: usize) {
        let mut rng = stream(self.seed, t as u64 + 1, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        let rate = p.mutation_rate.unwrap_or(1.0 / lower.len().max(1) as f64);
        let n = self.x.len();
        let better = |a: usize, b: usize| {
            self.rank[a] < self.rank[b]
                || (self.rank[a] == self.rank[b] && self.crowd[a] > self.crowd[b])
        };
        let mut children: Vec<Vec<f64>> = Vec::with_capacity(p.population + 1);
        while children.len() < p.population {
            let mut a = self.x[tournament(n, better, &mut rng)].clone();
            let mut b = self.x[tournament(n, better, &mut rng)].clone();
            if rng.random::<f64>() < p.crossover_rate {
                sbx(&mut a, &mut b, lower, upper, p.eta_c, &mut rng);
            }
            polynomial_mutation(&mut a, lower, upper, p.eta_m, rate, &mut rng);
            polynomial_mutation(&mut b, lower, upper, p.eta_m, rate, &mut rng);
            children.push(a);
            children.push(b);
        }
        children.truncate(p.population);
        let child_cost = evaluate_all(&self.eval, &children);
        self.evaluations += children.len() as u64;
        let mut x = std::mem::take(&mut self.x);
        let mut cost = std::mem::take(&mut self.cost);
        x.extend(children);
        cost.extend(child_cost);
        self.select(x, cost);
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

#[cfg(test)]
mod tests {
    use super::*;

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
        ];
        assert_eq!(non_dominated_ranks(&costs), vec![0, 0, 1, 2, 3]);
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
        ];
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
        ];
        let (keep, rank, _) = survivors(&costs, 3);
        assert_eq!(keep, vec![1, 2, 0]);
        assert_eq!(rank, vec![0, 0, 0]);
        let (keep, rank, _) = survivors(&costs, 5);
        assert_eq!(keep.len(), 5);
        assert_eq!(keep[4], 4);
        assert_eq!(rank[4], 1);
    }
}
