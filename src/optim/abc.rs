//! Artificial bee colony (Karaboga 2005; Karaboga and Basturk 2007) on the
//! weighted sum F. Half the colony are employed bees, one per food source;
//! each tries a neighbour `v_j = x_j + phi (x_j - x_kj)` of its source in one
//! random component `j` with another source `k`, `phi` uniform in [-1, 1],
//! and keeps it if it is strictly better (greedy selection, Deb's way as
//! in Karaboga and Akay's constrained ABC: [`super::baseline::Score`],
//! feasible by F, infeasible by degree of violation). Onlookers then
//! pick sources by roulette over the fitness `1 / (1 + F)` (0 for an
//! infeasible path) and do the same; a source not improved for `limit`
//! trials is abandoned for a random one by a scout (at most one a cycle).
//! Each phase's candidates are drawn from the colony as it was at the start
//! of the phase and evaluated together, in parallel.

use super::algorithm::{Spec, to_settings};
use super::baseline::best_path_accessors;
use super::baseline::{
    Best, SHARED_STREAM, Score, evaluate_scored, initial_population, random_position, scores,
    violations,
};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::params::Params;
use crate::pareto::{cumulative, roulette};
use crate::problem::Objectives;
use rand::Rng;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct AbcParams {
    /// Colony size: employed bees plus onlookers; food sources are half of it.
    pub colony: usize,
    /// Trials without improvement before a source is abandoned.
    pub limit: usize,
    pub init_attempts: usize,
}

impl Default for AbcParams {
    fn default() -> Self {
        AbcParams {
            colony: 100,
            limit: 100,
            init_attempts: 100,
        }
    }
}

/// Karaboga's fitness of a cost `F >= 0`: `1 / (1 + F)`, 0 when infinite.
#[inline]
pub fn fitness(f: f64) -> f64 {
    if f.is_finite() { 1.0 / (1.0 + f) } else { 0.0 }
}

/// A neighbour of `x` that differs from it in one random component `j`:
/// `x_j + phi (x_j - other_j)`, `phi` uniform in [-1, 1], clamped.
pub fn neighbour(
    x: &[f64],
    other: &[f64],
    lower: &[f64],
    upper: &[f64],
    rng: &mut impl Rng,
) -> Vec<f64> {
    let mut v = x.to_vec();
    let j = rng.random_range(0..x.len());
    let phi = rng.random_range(-1.0..=1.0);
    v[j] = (x[j] + phi * (x[j] - other[j])).clamp(lower[j], upper[j]);
    v
}

pub struct Abc<'a> {
    eval: Evaluator<'a>,
    params: AbcParams,
    seed: u64,
    x: Vec<Vec<f64>>,
    f: Vec<Score>,
    trials: Vec<usize>,
    best: Best,
    evaluations: u64,
}

impl<'a> Abc<'a> {
    pub fn new(eval: Evaluator<'a>, params: AbcParams, seed: u64) -> Self {
        Abc {
            eval,
            params,
            seed,
            x: Vec::new(),
            f: Vec::new(),
            trials: Vec::new(),
            best: Best::new(),
            evaluations: 0,
        }
    }

    /// Neighbours of the sources `which` (one each), evaluated, greedily applied.
    fn visit(&mut self, which: &[usize], rng: &mut impl Rng) {
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let n = self.x.len();
        let candidates: Vec<Vec<f64>> = which
            .iter()
            .map(|&i| {
                let mut k = rng.random_range(0..n - 1);
                if k >= i {
                    k += 1;
                }
                neighbour(&self.x[i], &self.x[k], lower, upper, rng)
            })
            .collect();
        let (cost, violation): (Vec<Objectives>, Vec<f64>) =
            evaluate_scored(&self.eval, &candidates);
        self.evaluations += candidates.len() as u64;
        self.best.offer_all(&candidates, &cost);
        for ((&i, v), f) in which.iter().zip(candidates).zip(scores(&cost, &violation)) {
            if f.better(&self.f[i]) {
                self.x[i] = v;
                self.f[i] = f;
                self.trials[i] = 0;
            } else {
                self.trials[i] += 1;
            }
        }
    }
}

impl Optimizer for Abc<'_> {
    fn name(&self) -> &'static str {
        "abc"
    }

    fn init(&mut self) -> Result<()> {
        let sources = (self.params.colony / 2).max(2);
        let (x, cost) = initial_population(
            &self.eval,
            sources,
            self.params.init_attempts,
            self.seed,
            &mut self.evaluations,
        )?;
        self.best.offer_all(&x, &cost);
        self.f = scores(&cost, &violations(&self.eval, &x, &cost));
        self.trials = vec![0; x.len()];
        self.x = x;
        Ok(())
    }

    fn step(&mut self, t: usize, _iterations: usize) {
        let mut rng = stream(self.seed, t as u64 + 1, SHARED_STREAM);
        let n = self.x.len();
        let employed: Vec<usize> = (0..n).collect();
        self.visit(&employed, &mut rng);
        let weights = cumulative(self.f.iter().map(|s| fitness(s.f)));
        let onlookers: Vec<usize> = (0..n).map(|_| roulette(&weights, &mut rng)).collect();
        self.visit(&onlookers, &mut rng);
        // Scout: the most tried source past the limit (the first on a tie).
        let (worst, &tries) = self
            .trials
            .iter()
            .enumerate()
            .fold((0, &0), |acc, (i, t)| if t > acc.1 { (i, t) } else { acc });
        if tries > self.params.limit {
            let x = random_position(&self.eval, &mut rng);
            let (cost, violation) = evaluate_scored(&self.eval, std::slice::from_ref(&x));
            self.evaluations += 1;
            self.best.offer(&x, &cost[0]);
            self.x[worst] = x;
            self.f[worst] = Score::new(&cost[0], violation[0]);
            self.trials[worst] = 0;
        }
    }

    best_path_accessors!();
}

/// ABC in the registry ([`super::Algorithm`]).
pub struct AbcSpec;

impl AbcSpec {
    /// Its settings at the shared `p`.
    fn params(&self, p: &Params) -> AbcParams {
        AbcParams {
            colony: self.population(p),
            init_attempts: p.init_attempts,
            ..AbcParams::default()
        }
    }
}

impl Spec for AbcSpec {
    fn name(&self) -> &'static str {
        "abc"
    }

    fn label(&self) -> &'static str {
        "ABC"
    }

    fn multi_objective(&self) -> bool {
        false
    }

    fn navigation(&self) -> bool {
        false
    }

    fn parameters(&self) -> &'static [&'static str] {
        &[]
    }

    /// Its colony (employed and onlooker bees), at least 4.
    fn population(&self, p: &Params) -> usize {
        p.population.unwrap_or(p.particles).max(4)
    }

    /// A cycle calls the cost of every bee; the start, of the food sources
    /// (half the colony).
    fn calls(&self, p: &Params) -> (f64, f64) {
        let colony = self.params(p).colony;
        (colony as f64, (colony / 2) as f64)
    }

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&self.params(p))
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Abc::new(eval, self.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitness_is_one_over_one_plus_cost() {
        assert_eq!(fitness(0.0), 1.0);
        assert_eq!(fitness(1.0), 0.5);
        assert_eq!(fitness(3.0), 0.25);
        assert_eq!(fitness(f64::INFINITY), 0.0);
    }

    #[test]
    fn neighbour_moves_one_component_towards_or_away_from_the_other() {
        let (lower, upper) = ([0.0; 3], [100.0; 3]);
        let x = [50.0, 50.0, 50.0];
        let other = [40.0, 40.0, 40.0];
        let mut rng = stream(1, 0, 0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..20_000 {
            let v = neighbour(&x, &other, &lower, &upper, &mut rng);
            let changed: Vec<usize> = (0..3).filter(|&k| v[k] != x[k]).collect();
            assert!(changed.len() <= 1);
            for &k in &changed {
                // 50 + phi * 10, phi in [-1, 1]: [40, 60].
                assert!((40.0..=60.0).contains(&v[k]));
                lo = lo.min(v[k]);
                hi = hi.max(v[k]);
            }
        }
        assert!(lo < 40.1 && hi > 59.9);
    }

    #[test]
    fn onlooker_roulette_follows_fitness_and_skips_infeasible_sources() {
        // Fitness 1, 0.5, 0 (infeasible), 0.5: probabilities 1/2, 1/4, 0, 1/4.
        let weights = cumulative([
            fitness(0.0),
            fitness(1.0),
            fitness(f64::INFINITY),
            fitness(1.0),
        ]);
        let mut rng = stream(2, 0, 0);
        let n = 100_000;
        let mut counts = [0usize; 4];
        for _ in 0..n {
            counts[roulette(&weights, &mut rng)] += 1;
        }
        assert_eq!(counts[2], 0);
        for (c, p) in counts.iter().zip([0.5, 0.25, 0.0, 0.25]) {
            assert!((*c as f64 / n as f64 - p).abs() < 0.005, "{counts:?}");
        }
        // All infeasible: uniform, 1/3 each.
        let mut counts = [0usize; 3];
        for _ in 0..n {
            counts[roulette(&cumulative([0.0; 3]), &mut rng)] += 1;
        }
        for c in counts {
            assert!(
                (c as f64 / n as f64 - 1.0 / 3.0).abs() < 0.005,
                "{counts:?}"
            );
        }
    }
}
