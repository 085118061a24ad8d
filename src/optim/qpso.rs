//! QPSO, quantum-behaved PSO (Sun, Feng and Xu, CEC 2004), on the weighted
//! sum F. No velocities: each component jumps around a local attractor
//! `p = phi pbest + (1 - phi) gbest` by `beta |mbest - x| ln(1/u)` either
//! way, `mbest` being the mean of the personal bests and the
//! contraction-expansion coefficient `beta` falling linearly from 1 to 0.5
//! over the run; positions are clamped into the bounds. Personal bests are
//! kept Deb's way ([`super::baseline::Score`]: feasible by F, infeasible by
//! degree of constraint violation, feasible first).

use super::algorithm::{Spec, to_settings};
use super::baseline::{
    Best, SHARED_STREAM, Score, evaluate_scored, initial_population, scores, violations,
};
use super::baseline::{best_path_accessors, update_personal_bests};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::params::Params;
use rand::Rng;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct QpsoParams {
    pub particles: usize,
    /// Contraction-expansion coefficient at the first iteration.
    pub beta_start: f64,
    /// ... and at the last.
    pub beta_end: f64,
    pub init_attempts: usize,
}

impl Default for QpsoParams {
    fn default() -> Self {
        QpsoParams {
            particles: 100,
            beta_start: 1.0,
            beta_end: 0.5,
            init_attempts: 100,
        }
    }
}

/// The bests one component moves by: the particle's own (`pbest`), the
/// global one (`gbest`), and the mean of all particles' bests (`mbest`).
#[derive(Debug, Clone, Copy)]
pub struct Bests {
    pub pbest: f64,
    pub gbest: f64,
    pub mbest: f64,
}

/// One QPSO component update, clamped into `[lo, hi]`.
#[inline]
pub fn quantum_move(x: f64, bests: Bests, beta: f64, lo: f64, hi: f64, rng: &mut impl Rng) -> f64 {
    let Bests {
        pbest,
        gbest,
        mbest,
    } = bests;
    let phi: f64 = rng.random();
    let attractor = phi * pbest + (1.0 - phi) * gbest;
    // u in (0, 1]: ln(1/u) finite.
    let u = 1.0 - rng.random::<f64>();
    let jump = beta * (mbest - x).abs() * (1.0 / u).ln();
    let y = if rng.random_bool(0.5) {
        attractor + jump
    } else {
        attractor - jump
    };
    y.clamp(lo, hi)
}

pub struct Qpso<'a> {
    eval: Evaluator<'a>,
    params: QpsoParams,
    seed: u64,
    x: Vec<Vec<f64>>,
    best_x: Vec<Vec<f64>>,
    best_f: Vec<Score>,
    best: Best,
    evaluations: u64,
}

impl<'a> Qpso<'a> {
    pub fn new(eval: Evaluator<'a>, params: QpsoParams, seed: u64) -> Self {
        Qpso {
            eval,
            params,
            seed,
            x: Vec::new(),
            best_x: Vec::new(),
            best_f: Vec::new(),
            best: Best::new(),
            evaluations: 0,
        }
    }
}

impl Optimizer for Qpso<'_> {
    fn name(&self) -> &'static str {
        "qpso"
    }

    fn init(&mut self) -> Result<()> {
        let (x, cost) = initial_population(
            &self.eval,
            self.params.particles,
            self.params.init_attempts,
            self.seed,
            &mut self.evaluations,
        )?;
        self.best.offer_all(&x, &cost);
        self.best_f = scores(&cost, &violations(&self.eval, &x, &cost));
        self.best_x = x.clone();
        self.x = x;
        Ok(())
    }

    fn step(&mut self, t: usize, iterations: usize) {
        let mut rng = stream(self.seed, t as u64 + 1, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        let progress = if iterations > 1 {
            t as f64 / (iterations - 1) as f64
        } else {
            1.0
        };
        let beta = p.beta_start + (p.beta_end - p.beta_start) * progress.min(1.0);
        let n = self.best_x.len() as f64;
        let mbest: Vec<f64> = (0..lower.len())
            .map(|k| self.best_x.iter().map(|b| b[k]).sum::<f64>() / n)
            .collect();
        for i in 0..self.x.len() {
            let gbest = self.best.position().unwrap_or(&self.best_x[i]);
            for k in 0..self.x[i].len() {
                let bests = Bests {
                    pbest: self.best_x[i][k],
                    gbest: gbest[k],
                    mbest: mbest[k],
                };
                self.x[i][k] =
                    quantum_move(self.x[i][k], bests, beta, lower[k], upper[k], &mut rng);
            }
        }
        let (cost, violation) = evaluate_scored(&self.eval, &self.x);
        self.evaluations += cost.len() as u64;
        let score = scores(&cost, &violation);
        update_personal_bests(&mut self.best_x, &mut self.best_f, &self.x, &score);
        self.best.offer_all(&self.x, &cost);
    }

    best_path_accessors!();
}

/// QPSO in the registry ([`super::Algorithm`]).
pub struct QpsoSpec;

impl QpsoSpec {
    /// Its settings at the shared `p`.
    fn params(&self, p: &Params) -> QpsoParams {
        QpsoParams {
            particles: self.population(p),
            init_attempts: p.init_attempts,
            ..QpsoParams::default()
        }
    }
}

impl Spec for QpsoSpec {
    fn name(&self) -> &'static str {
        "qpso"
    }

    fn label(&self) -> &'static str {
        "QPSO"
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

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&self.params(p))
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Qpso::new(eval, self.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bests(pbest: f64, gbest: f64, mbest: f64) -> Bests {
        Bests {
            pbest,
            gbest,
            mbest,
        }
    }

    #[test]
    fn quantum_move_jumps_an_exponential_distance_from_the_attractor() {
        // pbest = gbest = 0 makes the attractor 0; |y| = beta |mbest - x| E
        // with E = ln(1/u) exponential of mean 1: mean |y| = 0.75 * 2 = 1.5,
        // and P(|y| > 1.5) = e^-1.
        let mut rng = stream(2, 0, 0);
        let n = 200_000;
        let (mut sum, mut far) = (0.0, 0usize);
        for _ in 0..n {
            let y = quantum_move(1.0, bests(0.0, 0.0, 3.0), 0.75, -1e9, 1e9, &mut rng);
            sum += y.abs();
            far += usize::from(y.abs() > 1.5);
        }
        assert!((sum / n as f64 - 1.5).abs() < 0.02);
        assert!((far as f64 / n as f64 - (-1.0_f64).exp()).abs() < 0.004);
    }

    #[test]
    fn quantum_move_stays_in_bounds_and_collapses_when_mbest_is_x() {
        let mut rng = stream(3, 0, 0);
        for _ in 0..10_000 {
            let y = quantum_move(0.5, bests(0.2, 0.9, -40.0), 1.0, 0.0, 1.0, &mut rng);
            assert!((0.0..=1.0).contains(&y));
            // mbest = x: no jump, y on the segment between pbest and gbest.
            let y = quantum_move(0.5, bests(0.2, 0.9, 0.5), 1.0, 0.0, 1.0, &mut rng);
            assert!((0.2..=0.9).contains(&y));
        }
    }
}
