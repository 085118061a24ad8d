//! Differential evolution, DE/rand/1/bin (Storn and Price 1997), on the
//! weighted sum F: for each target a mutant `x_r1 + F (x_r2 - x_r3)` of three
//! other distinct members, binomial crossover with rate CR (one component
//! always from the mutant), clamped into the bounds; the trial replaces its
//! target when it is no worse, Deb's way ([`Score`]: feasible by F,
//! infeasible by degree of constraint violation, feasible first). The best
//! is tracked apart and only ever holds a feasible path.

use super::algorithm::{Spec, to_settings};
use super::baseline::best_path_accessors;
use super::baseline::{
    Best, SHARED_STREAM, Score, evaluate_scored, initial_population, scores, violations,
};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::params::Params;
use rand::Rng;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct DeParams {
    pub population: usize,
    /// Differential weight F.
    pub weight: f64,
    /// Crossover rate CR.
    pub crossover_rate: f64,
    pub init_attempts: usize,
}

impl Default for DeParams {
    fn default() -> Self {
        DeParams {
            population: 100,
            weight: 0.5,
            crossover_rate: 0.9,
            init_attempts: 100,
        }
    }
}

/// Three distinct indices of `0..n`, all different from `target` (n >= 4).
pub fn three_others(n: usize, target: usize, rng: &mut impl Rng) -> [usize; 3] {
    let mut picked = [usize::MAX; 3];
    for k in 0..3 {
        loop {
            let r = rng.random_range(0..n);
            if r != target && !picked[..k].contains(&r) {
                picked[k] = r;
                break;
            }
        }
    }
    picked
}

/// The DE/rand/1/bin trial of `target` from the members `r`.
pub fn trial(
    target: &[f64],
    r: [&[f64]; 3],
    weight: f64,
    cr: f64,
    lower: &[f64],
    upper: &[f64],
    rng: &mut impl Rng,
) -> Vec<f64> {
    let d = target.len();
    let forced = rng.random_range(0..d);
    (0..d)
        .map(|k| {
            if k == forced || rng.random::<f64>() < cr {
                (r[0][k] + weight * (r[1][k] - r[2][k])).clamp(lower[k], upper[k])
            } else {
                target[k]
            }
        })
        .collect()
}

pub struct De<'a> {
    eval: Evaluator<'a>,
    params: DeParams,
    seed: u64,
    x: Vec<Vec<f64>>,
    f: Vec<Score>,
    best: Best,
    evaluations: u64,
}

impl<'a> De<'a> {
    pub fn new(eval: Evaluator<'a>, params: DeParams, seed: u64) -> Self {
        De {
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

impl Optimizer for De<'_> {
    fn name(&self) -> &'static str {
        "de"
    }

    fn init(&mut self) -> Result<()> {
        let (x, cost) = initial_population(
            &self.eval,
            self.params.population.max(4),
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
        let n = self.x.len();
        let trials: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let [a, b, c] = three_others(n, i, &mut rng);
                let r = [self.x[a].as_slice(), &self.x[b], &self.x[c]];
                trial(
                    &self.x[i],
                    r,
                    self.params.weight,
                    self.params.crossover_rate,
                    lower,
                    upper,
                    &mut rng,
                )
            })
            .collect();
        let (cost, violation) = evaluate_scored(&self.eval, &trials);
        self.evaluations += n as u64;
        self.best.offer_all(&trials, &cost);
        for (i, (u, f)) in trials
            .into_iter()
            .zip(scores(&cost, &violation))
            .enumerate()
        {
            if !self.f[i].better(&f) {
                self.x[i] = u;
                self.f[i] = f;
            }
        }
    }

    best_path_accessors!();
}

/// DE in the registry ([`super::Algorithm`]).
pub struct DeSpec;

impl DeSpec {
    /// Its settings at the shared `p`.
    fn params(&self, p: &Params) -> DeParams {
        DeParams {
            population: self.population(p),
            init_attempts: p.init_attempts,
            ..DeParams::default()
        }
    }
}

impl Spec for DeSpec {
    fn name(&self) -> &'static str {
        "de"
    }

    fn label(&self) -> &'static str {
        "DE"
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

    /// At least 4: a mutant needs three others.
    fn population(&self, p: &Params) -> usize {
        p.population.unwrap_or(p.particles).max(4)
    }

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&self.params(p))
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(De::new(eval, self.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_others_are_distinct_and_never_the_target() {
        let mut rng = stream(1, 0, 0);
        for _ in 0..10_000 {
            let [a, b, c] = three_others(5, 2, &mut rng);
            assert!(a != b && b != c && a != c);
            assert!(![a, b, c].contains(&2) && a < 5 && b < 5 && c < 5);
        }
    }

    #[test]
    fn trial_mixes_target_and_mutant_and_stays_in_bounds() {
        let lower = [0.0; 4];
        let upper = [10.0; 4];
        let target = [1.0, 1.0, 1.0, 1.0];
        // Mutant x_r1 + 0.5 (x_r2 - x_r3) = 5 + 0.5 (4 - 2) = 6 everywhere.
        let r = [&[5.0; 4][..], &[4.0; 4][..], &[2.0; 4][..]];
        let mut rng = stream(2, 0, 0);
        for _ in 0..1000 {
            // CR = 0: exactly one component comes from the mutant.
            let u = trial(&target, r, 0.5, 0.0, &lower, &upper, &mut rng);
            assert_eq!(u.iter().filter(|&&v| v == 6.0).count(), 1);
            assert_eq!(u.iter().filter(|&&v| v == 1.0).count(), 3);
            // CR = 1: all of them.
            assert_eq!(
                trial(&target, r, 0.5, 1.0, &lower, &upper, &mut rng),
                vec![6.0; 4]
            );
        }
        // A mutant beyond the bounds is clamped: 9 + 2 (9 - 0) = 27 -> 10.
        let r = [&[9.0; 4][..], &[9.0; 4][..], &[0.0; 4][..]];
        assert_eq!(
            trial(&target, r, 2.0, 1.0, &lower, &upper, &mut rng),
            vec![10.0; 4]
        );
    }
}
