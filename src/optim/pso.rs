//! PSO (Kennedy and Eberhart 1995, with inertia weight) on the weighted sum
//! F = F1 + F2 + F3 + F4, global-best topology, with NMOPSO's swarm
//! settings (the paper chose them the same): inertia 1 damped by 0.98, c1 =
//! c2 = 1.5, velocity limit half the range, mirroring at the bounds. The
//! global best only ever holds a feasible path; a particle's best is kept
//! Deb's way ([`super::baseline::Score`]: feasible by F, infeasible by
//! degree of constraint violation, feasible first).
//! Its velocity rule ([`velocity_limits`], [`velocity`], [`mirrored_move`])
//! is the one NMOPSO, MOPSO and theta-PSO move by.

use super::algorithm::{Spec, to_settings};
use super::baseline::{
    Best, SHARED_STREAM, Score, evaluate_scored, initial_population, scores, violations,
};
use super::baseline::{best_path_accessors, update_personal_bests};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::fastmath::clamp;
use crate::params::Params;
use crate::path::Encoding;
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

/// The velocity limit of every variable: `fraction * (upper - lower)`.
pub fn velocity_limits(encoding: &dyn Encoding, fraction: f64) -> Vec<f64> {
    let (lower, upper) = (encoding.lower(), encoding.upper());
    lower
        .iter()
        .zip(upper)
        .map(|(lo, hi)| fraction * (hi - lo))
        .collect()
}

/// The coefficients of the velocity rule: inertia `w`, and the pulls `c1`
/// towards the particle's best and `c2` towards the global best (or leader).
#[derive(Debug, Clone, Copy)]
pub struct Coefficients {
    pub w: f64,
    pub c1: f64,
    pub c2: f64,
}

/// Velocity of one component, eq. (MOPSO2) of NMOPSO and the rule of the
/// whole PSO family: `w v + c1 r1 (pbest - x) + c2 r2 (gbest - x)` with
/// fresh `r1`, `r2` uniform in [0, 1) (drawn in that order), clamped to
/// `+- vmax`.
#[inline]
pub fn velocity(
    k: Coefficients,
    v: f64,
    x: f64,
    pbest: f64,
    gbest: f64,
    vmax: f64,
    rng: &mut impl Rng,
) -> f64 {
    let (r1, r2): (f64, f64) = (rng.random(), rng.random());
    velocity_from(k, v, x, pbest, gbest, vmax, [r1, r2])
}

/// [`velocity`] with its uniforms `[r1, r2]` already drawn.
#[inline(always)]
pub fn velocity_from(
    k: Coefficients,
    v: f64,
    x: f64,
    pbest: f64,
    gbest: f64,
    vmax: f64,
    [r1, r2]: [f64; 2],
) -> f64 {
    let Coefficients { w, c1, c2 } = k;
    clamp(
        w * v + c1 * r1 * (pbest - x) + c2 * r2 * (gbest - x),
        -vmax,
        vmax,
    )
}

/// One position step from velocity `v`: move, clamp into `[lo, hi]`, and
/// negate the velocity of a component that left its range (mirroring, SPEC
/// section 2). Returns the new velocity.
#[inline(always)]
pub fn mirrored_move(x: &mut f64, v: f64, lo: f64, hi: f64) -> f64 {
    let moved = *x + v;
    *x = clamp(moved, lo, hi);
    if moved < lo || moved > hi { -v } else { v }
}

pub struct Pso<'a> {
    eval: Evaluator<'a>,
    params: PsoParams,
    seed: u64,
    x: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    best_x: Vec<Vec<f64>>,
    best_f: Vec<Score>,
    vmax: Vec<f64>,
    w: f64,
    best: Best,
    evaluations: u64,
}

impl<'a> Pso<'a> {
    pub fn new(eval: Evaluator<'a>, params: PsoParams, seed: u64) -> Self {
        let vmax = velocity_limits(eval.encoding, params.velocity_limit);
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
        self.best_f = scores(&cost, &violations(&self.eval, &x, &cost));
        self.v = x.iter().map(|xi| vec![0.0; xi.len()]).collect();
        self.best_x = x.clone();
        self.x = x;
        Ok(())
    }

    fn step(&mut self, t: usize, _iterations: usize) {
        let mut rng = stream(self.seed, t as u64 + 1, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        let pulls = Coefficients {
            w: self.w,
            c1: p.c1,
            c2: p.c2,
        };
        for i in 0..self.x.len() {
            let gbest = self.best.position().unwrap_or(&self.best_x[i]);
            for k in 0..self.x[i].len() {
                let x = self.x[i][k];
                let v = velocity(
                    pulls,
                    self.v[i][k],
                    x,
                    self.best_x[i][k],
                    gbest[k],
                    self.vmax[k],
                    &mut rng,
                );
                self.v[i][k] = mirrored_move(&mut self.x[i][k], v, lower[k], upper[k]);
            }
        }
        let (cost, violation) = evaluate_scored(&self.eval, &self.x);
        self.evaluations += cost.len() as u64;
        let score = scores(&cost, &violation);
        update_personal_bests(&mut self.best_x, &mut self.best_f, &self.x, &score);
        self.best.offer_all(&self.x, &cost);
        self.w *= self.params.w_damp;
    }

    best_path_accessors!();
}

/// PSO in the registry ([`super::Algorithm`]).
pub struct PsoSpec;

impl PsoSpec {
    /// Its settings at the shared `p`.
    pub(super) fn params(&self, p: &Params) -> PsoParams {
        PsoParams {
            particles: self.population(p),
            w: p.w,
            w_damp: p.w_damp,
            c1: p.c1,
            c2: p.c2,
            velocity_limit: p.velocity_limit,
            init_attempts: p.init_attempts,
        }
    }
}

impl Spec for PsoSpec {
    fn name(&self) -> &'static str {
        "pso"
    }

    fn label(&self) -> &'static str {
        "PSO"
    }

    fn multi_objective(&self) -> bool {
        false
    }

    fn navigation(&self) -> bool {
        false
    }

    fn parameters(&self) -> &'static [&'static str] {
        &["w", "w_damp", "c1", "c2", "velocity_limit"]
    }

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&self.params(p))
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Pso::new(eval, self.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cartesian::CartesianEncoding;
    use crate::path::Bounds;

    #[test]
    fn velocity_limits_are_the_fraction_of_each_range() {
        // Ranges 9 (x), 18 (y) and 100 (h) per node: half of them.
        let bounds = Bounds {
            x: [1.0, 10.0],
            y: [2.0, 20.0],
            h: [100.0, 200.0],
        };
        let enc = CartesianEncoding::new([1.0, 2.0, 150.0], [10.0, 20.0, 150.0], 2, bounds);
        assert_eq!(
            velocity_limits(&enc, 0.5),
            vec![4.5, 9.0, 50.0, 4.5, 9.0, 50.0]
        );
    }

    #[test]
    fn mirrored_move_clamps_and_turns_back() {
        // 0.75 + 0.5 = 1.25 > 1: clamped to 1, velocity negated.
        let mut x = 0.75;
        assert_eq!(mirrored_move(&mut x, 0.5, 0.0, 1.0), -0.5);
        assert_eq!(x, 1.0);
        // -0.5 - 0.75 = -1.25 < -1: clamped to -1, velocity turned up.
        let mut x = -0.5;
        assert_eq!(mirrored_move(&mut x, -0.75, -1.0, 1.0), 0.75);
        assert_eq!(x, -1.0);
        // Landing exactly on a bound is not leaving the range.
        let mut x = 0.5;
        assert_eq!(mirrored_move(&mut x, 0.5, 0.0, 1.0), 0.5);
        assert_eq!(x, 1.0);
        // Inside: a plain move.
        let mut x = 0.5;
        assert_eq!(mirrored_move(&mut x, 0.25, 0.0, 1.0), 0.25);
        assert_eq!(x, 0.75);
    }

    #[test]
    fn velocity_is_inertia_plus_both_pulls_and_is_limited() {
        // With r1, r2 in [0, 1): w v + c1 r1 (pbest - x) + c2 r2 (gbest - x)
        // lies in [w v, w v + c1 (pbest - x) + c2 (gbest - x)) when both
        // pulls are positive: here [0.5, 0.5 + 1.5 + 3) = [0.5, 5).
        let mut rng = stream(1, 1, 1);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..10_000 {
            let k = Coefficients {
                w: 0.5,
                c1: 1.5,
                c2: 1.5,
            };
            let v = velocity(k, 1.0, 0.0, 1.0, 2.0, 10.0, &mut rng);
            assert!((0.5..5.0).contains(&v));
            lo = lo.min(v);
            hi = hi.max(v);
            // The same with vmax 1 is clamped.
            assert!(velocity(k, 1.0, 0.0, 1.0, 2.0, 1.0, &mut rng) <= 1.0);
        }
        assert!(lo < 0.6 && hi > 4.5);
    }
}
