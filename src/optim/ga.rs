//! A real-coded genetic algorithm on the weighted sum F: binary tournament
//! selection, whole arithmetic crossover (`c1 = a p1 + (1 - a) p2`,
//! `c2 = (1 - a) p1 + a p2`, a fresh `a` uniform in [0, 1] per component),
//! Gaussian mutation of each component with probability `1 / dimension`
//! (standard deviation a fraction of its range, clamped), generational
//! replacement with the best of the previous generation kept (elitism).
//! Solutions are ranked Deb's way ([`Score`]): feasible by F, infeasible by
//! their degree of constraint violation, every feasible before every
//! infeasible.

use super::algorithm::{Spec, to_settings};
use super::baseline::best_path_accessors;
use super::baseline::{
    Best, SHARED_STREAM, Score, evaluate_scored, initial_population, scores, tournament, violations,
};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::params::Params;
use rand::Rng;
use rand_distr::StandardNormal;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct GaParams {
    pub population: usize,
    pub crossover_rate: f64,
    /// Per-component mutation probability; `None` is `1 / dimension`.
    pub mutation_rate: Option<f64>,
    /// Mutation standard deviation as a fraction of the variable's range.
    pub mutation_scale: f64,
    pub init_attempts: usize,
}

impl Default for GaParams {
    fn default() -> Self {
        GaParams {
            population: 100,
            crossover_rate: 0.8,
            mutation_rate: None,
            mutation_scale: 0.1,
            init_attempts: 100,
        }
    }
}

/// Whole arithmetic crossover of `a` and `b`, in place.
pub fn arithmetic_crossover(a: &mut [f64], b: &mut [f64], rng: &mut impl Rng) {
    for (x, y) in a.iter_mut().zip(b.iter_mut()) {
        let alpha: f64 = rng.random();
        let (p, q) = (*x, *y);
        *x = alpha * p + (1.0 - alpha) * q;
        *y = (1.0 - alpha) * p + alpha * q;
    }
}

/// Gaussian mutation: each component with probability `rate` moves by
/// `N(0, (scale (hi - lo))^2)`, clamped into its bounds.
pub fn gaussian_mutation(
    x: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    rate: f64,
    scale: f64,
    rng: &mut impl Rng,
) {
    for k in 0..x.len() {
        if rng.random::<f64>() < rate {
            let z: f64 = rng.sample(StandardNormal);
            x[k] = (x[k] + z * scale * (upper[k] - lower[k])).clamp(lower[k], upper[k]);
        }
    }
}

pub struct Ga<'a> {
    eval: Evaluator<'a>,
    params: GaParams,
    seed: u64,
    x: Vec<Vec<f64>>,
    f: Vec<Score>,
    best: Best,
    evaluations: u64,
}

impl<'a> Ga<'a> {
    pub fn new(eval: Evaluator<'a>, params: GaParams, seed: u64) -> Self {
        Ga {
            eval,
            params,
            seed,
            x: Vec::new(),
            f: Vec::new(),
            best: Best::new(),
            evaluations: 0,
        }
    }
}

impl Optimizer for Ga<'_> {
    fn name(&self) -> &'static str {
        "ga"
    }

    fn init(&mut self) -> Result<()> {
        let (x, cost) = initial_population(
            &self.eval,
            self.params.population.max(2),
            self.params.init_attempts,
            self.seed,
            &mut self.evaluations,
        )?;
        self.best.offer_all(&x, &cost);
        self.f = scores(&cost, &violations(&self.eval, &x, &cost));
        self.x = x;
        Ok(())
    }

    fn step(&mut self, t: usize, _iterations: usize) {
        let mut rng = stream(self.seed, t as u64 + 1, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        let rate = p.mutation_rate.unwrap_or(1.0 / lower.len().max(1) as f64);
        let n = self.x.len();
        let better = |a: usize, b: usize| self.f[a].better(&self.f[b]);
        let mut children: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
        while children.len() < n {
            let mut a = self.x[tournament(n, better, &mut rng)].clone();
            let mut b = self.x[tournament(n, better, &mut rng)].clone();
            if rng.random::<f64>() < p.crossover_rate {
                arithmetic_crossover(&mut a, &mut b, &mut rng);
            }
            gaussian_mutation(&mut a, lower, upper, rate, p.mutation_scale, &mut rng);
            gaussian_mutation(&mut b, lower, upper, rate, p.mutation_scale, &mut rng);
            children.push(a);
            children.push(b);
        }
        children.truncate(n);
        let (cost, violation) = evaluate_scored(&self.eval, &children);
        self.evaluations += n as u64;
        self.best.offer_all(&children, &cost);
        let mut f = scores(&cost, &violation);
        // Elitism: the previous generation's best replaces the worst child
        // unless some child is already as good.
        let elite = (0..n)
            .min_by(|&a, &b| self.f[a].order(&self.f[b]))
            .unwrap_or(0);
        let worst = (0..n).max_by(|&a, &b| f[a].order(&f[b])).unwrap_or(0);
        let child_best = f
            .iter()
            .copied()
            .min_by(Score::order)
            .unwrap_or(Score::WORST);
        if self.f[elite].better(&child_best) {
            children[worst] = self.x[elite].clone();
            f[worst] = self.f[elite];
        }
        self.x = children;
        self.f = f;
    }

    best_path_accessors!();
}

/// GA in the registry ([`super::Algorithm`]).
pub struct GaSpec;

impl GaSpec {
    /// Its settings at the shared `p`.
    fn params(&self, p: &Params) -> GaParams {
        GaParams {
            population: self.population(p),
            init_attempts: p.init_attempts,
            ..GaParams::default()
        }
    }
}

impl Spec for GaSpec {
    fn name(&self) -> &'static str {
        "ga"
    }

    fn label(&self) -> &'static str {
        "GA"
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

    /// At least 2: a crossover needs two parents.
    fn population(&self, p: &Params) -> usize {
        p.population.unwrap_or(p.particles).max(2)
    }

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&self.params(p))
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Ga::new(eval, self.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_crossover_keeps_children_between_parents_with_the_same_sum() {
        let mut rng = stream(1, 0, 0);
        for _ in 0..10_000 {
            let (p1, p2) = ([0.0, 5.0, -3.0], [1.0, 2.0, 7.0]);
            let (mut a, mut b) = (p1, p2);
            arithmetic_crossover(&mut a, &mut b, &mut rng);
            for k in 0..3 {
                let (lo, hi) = (p1[k].min(p2[k]), p1[k].max(p2[k]));
                assert!(a[k] >= lo && a[k] <= hi && b[k] >= lo && b[k] <= hi);
                assert!((a[k] + b[k] - p1[k] - p2[k]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn gaussian_mutation_has_its_spread_and_stays_in_bounds() {
        // Rate 1, scale 0.01 of a range 100: standard deviation 1; from the
        // middle, P(|step| > 1) = 0.3173 for a normal distribution.
        let mut rng = stream(2, 0, 0);
        let n = 100_000;
        let mut wide = 0;
        for _ in 0..n {
            let mut x = [50.0];
            gaussian_mutation(&mut x, &[0.0], &[100.0], 1.0, 0.01, &mut rng);
            wide += usize::from((x[0] - 50.0).abs() > 1.0);
            let mut y = [99.5];
            gaussian_mutation(&mut y, &[0.0], &[100.0], 1.0, 0.5, &mut rng);
            assert!((0.0..=100.0).contains(&y[0]));
        }
        assert!((wide as f64 / n as f64 - 0.3173).abs() < 0.005);
        let mut x = [3.0];
        gaussian_mutation(&mut x, &[0.0], &[100.0], 0.0, 0.5, &mut rng);
        assert_eq!(x, [3.0]);
    }
}
