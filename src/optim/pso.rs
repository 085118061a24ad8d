//! PSO (Kennedy and Eberhart 1995, with inertia weight) on the weighted sum
//! F = F1 + F2 + F3 + F4, global-best topology, with NMOPSO's swarm
//! settings (the paper chose them the same): inertia 1 damped by 0.98, c1 =
//! c2 = 1.5, velocity limit half the range, mirroring at the bounds. A
//! particle's best and the global best only ever hold a feasible path.

use super::baseline::{
    Best, SHARED_STREAM, evaluate_all, initial_population, mirrored_move, weighted_sum,
};
use super::baseline::{best_path_accessors, update_personal_bests};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use rand::Rng;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct PsoParams {
    pub particles: usize,
    pub w: f64,
    pub w_damp: f64,
    pub c1: f64,
    pub c2: f64,
    pub velocity_limit: f64,
    pub init_attempts: usize,
}

impl Default for PsoParams {
    fn default() -> Self {
        PsoParams {
            particles: 100,
            w: 1.0,
            w_damp: 0.98,
            c1: 1.5,
            c2: 1.5,
            velocity_limit: 0.5,
            init_attempts: 100,
        }
    }
}

/// Velocity of one component: `w v + c1 r1 (pbest - x) + c2 r2 (gbest - x)`,
/// clamped to `+- vmax`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn velocity(
    w: f64,
    v: f64,
    x: f64,
    pbest: f64,
    gbest: f64,
    c1: f64,
    c2: f64,
    vmax: f64,
    rng: &mut impl Rng,
) -> f64 {
    let (r1, r2): (f64, f64) = (rng.random(), rng.random());
    (w * v + c1 * r1 * (pbest - x) + c2 * r2 * (gbest - x)).clamp(-vmax, vmax)
}

pub struct Pso<'a> {
    eval: Evaluator<'a>,
    params: PsoParams,
    seed: u64,
    x: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    best_x: Vec<Vec<f64>>,
    best_f: Vec<f64>,
    vmax: Vec<f64>,
    w: f64,
    best: Best,
    evaluations: u64,
}

impl<'a> Pso<'a> {
    pub fn new(eval: Evaluator<'a>, params: PsoParams, seed: u64) -> Self {
        let vmax = eval
            .encoding
            .lower()
            .iter()
            .zip(eval.encoding.upper())
            .map(|(lo, hi)| params.velocity_limit * (hi - lo))
            .collect();
        Pso {
            eval,
            w: params.w,
            params,
            seed,
            x: Vec::new(),
            v: Vec::new(),
            best_x: Vec::new(),
            best_f: Vec::new(),
            vmax,
            best: Best::new(),
            evaluations: 0,
        }
    }
}

impl Optimizer for Pso<'_> {
    fn name(&self) -> &'static str {
        "pso"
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
        self.best_f = cost.iter().map(weighted_sum).collect();
        self.v = x.iter().map(|xi| vec![0.0; xi.len()]).collect();
        self.best_x = x.clone();
        self.x = x;
        Ok(())
    }

    fn step(&mut self, t: usize, _iterations: usize) {
        let mut rng = stream(self.seed, t as u64 + 1, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        for i in 0..self.x.len() {
            let gbest = self.best.position().unwrap_or(&self.best_x[i]);
            for k in 0..self.x[i].len() {
                let x = self.x[i][k];
                let v = velocity(
                    self.w,
                    self.v[i][k],
                    x,
                    self.best_x[i][k],
                    gbest[k],
                    p.c1,
                    p.c2,
                    self.vmax[k],
                    &mut rng,
                );
                self.v[i][k] = mirrored_move(&mut self.x[i][k], v, lower[k], upper[k]);
            }
        }
        let cost = evaluate_all(&self.eval, &self.x);
        self.evaluations += cost.len() as u64;
        update_personal_bests(&mut self.best_x, &mut self.best_f, &self.x, &cost);
        self.best.offer_all(&self.x, &cost);
        self.w *= self.params.w_damp;
    }

    best_path_accessors!();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocity_is_inertia_plus_both_pulls_and_is_limited() {
        // With r1, r2 in [0, 1): w v + c1 r1 (pbest - x) + c2 r2 (gbest - x)
        // lies in [w v, w v + c1 (pbest - x) + c2 (gbest - x)) when both
        // pulls are positive: here [0.5, 0.5 + 1.5 + 3) = [0.5, 5).
        let mut rng = stream(1, 1, 1);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..10_000 {
            let v = velocity(0.5, 1.0, 0.0, 1.0, 2.0, 1.5, 1.5, 10.0, &mut rng);
            assert!((0.5..5.0).contains(&v));
            lo = lo.min(v);
            hi = hi.max(v);
            // The same with vmax 1 is clamped.
            assert!(velocity(0.5, 1.0, 0.0, 1.0, 2.0, 1.5, 1.5, 1.0, &mut rng) <= 1.0);
        }
        assert!(lo < 0.6 && hi > 4.5);
    }
}
