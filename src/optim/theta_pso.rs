//! theta-PSO, the phase-angle-encoded PSO (Zhong, Li and Zhong 2007; the
//! paper's reference applies it to UAV paths) on the weighted sum F. Every
//! variable is searched as an angle `theta` in `[-pi/2, pi/2]` and mapped
//! onto its range by `x = (hi - lo) / 2 sin(theta) + (hi + lo) / 2`, so the
//! search is smooth inside the box and slows at its walls. The angles move
//! by the PSO rule with PSO's settings; bests and the front are kept as the
//! mapped positions. Personal bests are kept Deb's way
//! ([`super::baseline::Score`]: feasible by F, infeasible by degree of
//! constraint violation, feasible first).

use super::algorithm::{Spec, to_settings};
use super::baseline::{
    Best, SHARED_STREAM, Score, evaluate_scored, initial_population, scores, violations,
};
use super::baseline::{best_path_accessors, update_personal_bests};
use super::pso::{Coefficients, PsoParams, PsoSpec, mirrored_move, velocity};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::params::Params;
use crate::problem::Objectives;
use std::f64::consts::FRAC_PI_2;

/// The position an angle stands for.
#[inline]
pub fn to_position(theta: f64, lo: f64, hi: f64) -> f64 {
    0.5 * (hi - lo) * theta.sin() + 0.5 * (hi + lo)
}

/// The angle in `[-pi/2, pi/2]` of a position in `[lo, hi]`.
#[inline]
pub fn to_angle(x: f64, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        ((2.0 * x - hi - lo) / (hi - lo)).clamp(-1.0, 1.0).asin()
    } else {
        0.0
    }
}

/// theta-PSO with PSO's settings ([`PsoParams`]); the velocity limit is a
/// fraction of the angle range `pi`.
pub struct ThetaPso<'a> {
    eval: Evaluator<'a>,
    params: PsoParams,
    seed: u64,
    theta: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    x: Vec<Vec<f64>>,
    best_theta: Vec<Vec<f64>>,
    best_f: Vec<Score>,
    /// The angles of the global best.
    global_theta: Option<Vec<f64>>,
    w: f64,
    best: Best,
    evaluations: u64,
}

impl<'a> ThetaPso<'a> {
    pub fn new(eval: Evaluator<'a>, params: PsoParams, seed: u64) -> Self {
        ThetaPso {
            eval,
            w: params.w,
            params,
            seed,
            theta: Vec::new(),
            v: Vec::new(),
            x: Vec::new(),
            best_theta: Vec::new(),
            best_f: Vec::new(),
            global_theta: None,
            best: Best::new(),
            evaluations: 0,
        }
    }

    /// Personal bests keep the angles, the front the positions they map to.
    fn offer(&mut self, cost: &[Objectives], violation: &[f64]) {
        let score = scores(cost, violation);
        update_personal_bests(&mut self.best_theta, &mut self.best_f, &self.theta, &score);
        for (i, c) in cost.iter().enumerate() {
            if self.best.offer(&self.x[i], c) {
                self.global_theta = Some(self.theta[i].clone());
            }
        }
    }
}

impl Optimizer for ThetaPso<'_> {
    fn name(&self) -> &'static str {
        "theta-pso"
    }

    fn init(&mut self) -> Result<()> {
        let (x, cost) = initial_population(
            &self.eval,
            self.params.particles,
            self.params.init_attempts,
            self.seed,
            &mut self.evaluations,
        )?;
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        self.theta = x
            .iter()
            .map(|xi| {
                (0..xi.len())
                    .map(|k| to_angle(xi[k], lower[k], upper[k]))
                    .collect()
            })
            .collect();
        self.v = x.iter().map(|xi| vec![0.0; xi.len()]).collect();
        self.best_theta = self.theta.clone();
        self.best_f = vec![Score::WORST; x.len()];
        let violation = violations(&self.eval, &x, &cost);
        self.x = x;
        self.offer(&cost, &violation);
        Ok(())
    }

    fn step(&mut self, t: usize, _iterations: usize) {
        let mut rng = stream(self.seed, t as u64 + 1, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        let vmax = p.velocity_limit * 2.0 * FRAC_PI_2;
        let pulls = Coefficients {
            w: self.w,
            c1: p.c1,
            c2: p.c2,
        };
        for i in 0..self.theta.len() {
            let global = self.global_theta.as_deref().unwrap_or(&self.best_theta[i]);
            for k in 0..self.theta[i].len() {
                let th = self.theta[i][k];
                let v = velocity(
                    pulls,
                    self.v[i][k],
                    th,
                    self.best_theta[i][k],
                    global[k],
                    vmax,
                    &mut rng,
                );
                self.v[i][k] = mirrored_move(&mut self.theta[i][k], v, -FRAC_PI_2, FRAC_PI_2);
                self.x[i][k] = to_position(self.theta[i][k], lower[k], upper[k]);
            }
        }
        let (cost, violation) = evaluate_scored(&self.eval, &self.x);
        self.evaluations += cost.len() as u64;
        self.offer(&cost, &violation);
        self.w *= self.params.w_damp;
    }

    best_path_accessors!();
}

/// θ-PSO in the registry ([`super::Algorithm`]): PSO's settings on angles.
pub struct ThetaPsoSpec;

impl Spec for ThetaPsoSpec {
    fn name(&self) -> &'static str {
        "theta-pso"
    }

    fn label(&self) -> &'static str {
        "θ-PSO"
    }

    fn multi_objective(&self) -> bool {
        false
    }

    fn navigation(&self) -> bool {
        false
    }

    fn parameters(&self) -> &'static [&'static str] {
        PsoSpec.parameters()
    }

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&PsoSpec.params(p))
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(ThetaPso::new(eval, PsoSpec.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_map_onto_the_range_and_back() {
        let (lo, hi) = (100.0, 200.0);
        assert!((to_position(-FRAC_PI_2, lo, hi) - 100.0).abs() < 1e-12);
        assert!((to_position(0.0, lo, hi) - 150.0).abs() < 1e-12);
        assert!((to_position(FRAC_PI_2, lo, hi) - 200.0).abs() < 1e-12);
        // sin(pi/6) = 1/2: three quarters of the way, 175.
        assert!((to_position(std::f64::consts::FRAC_PI_6, lo, hi) - 175.0).abs() < 1e-12);
        assert!((to_angle(175.0, lo, hi) - std::f64::consts::FRAC_PI_6).abs() < 1e-12);
        // Any angle at all lands inside the range.
        for k in -100..=100 {
            let x = to_position(k as f64 * 0.1, lo, hi);
            assert!((lo..=hi).contains(&x));
        }
        assert_eq!(to_angle(5.0, 5.0, 5.0), 0.0);
    }
}
