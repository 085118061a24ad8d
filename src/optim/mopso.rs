//! MOPSO (Coello and Lechuga, CEC 2002; the mutation of Coello, Pulido and
//! Lechuga 2004): PSO with an external repository of non-dominated solutions
//! over an adaptive hypergrid, leaders by roulette over its cells (fewer
//! members, more likely) and a mutation whose rate and range shrink over the
//! run. Runs on any encoding: the paper's baseline is the Cartesian one,
//! and on [`crate::path::NavEncoding`] it shows what NMOPSO's own mutation
//! adds to the navigation variables. Constraints are handled Deb's way
//! ([`keep_constrained`]): a feasible position beats an infeasible one, two
//! infeasible ones compare by degree of violation ([`crate::violation`]);
//! the repository holds feasible members only.

use super::algorithm::{Spec, to_settings};
use super::baseline::{
    ARCHIVE_STREAM, SHARED_STREAM, evaluate_scored, initial_population, violations,
};
use super::nmopso::{keep_new, mutation_rate};
use super::pso::{Coefficients, mirrored_move, velocity, velocity_limits};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::params::Params;
use crate::pareto::{Member, Repository};
use crate::problem::Objectives;
use rand::Rng;
use serde::Serialize;

/// MOPSO settings (those of the reference implementation by Heris, Yarpiz,
/// which follows Coello et al.).
#[derive(Debug, Clone, Serialize)]
pub struct MopsoParams {
    pub particles: usize,
    pub repository: usize,
    pub w: f64,
    pub w_damp: f64,
    pub c1: f64,
    pub c2: f64,
    pub grid_divisions: usize,
    /// Leader selection pressure: cell weight `exp(-beta N)`.
    pub beta: f64,
    /// Deletion pressure: cell weight `exp(gamma N)`.
    pub gamma: f64,
    /// Mutation rate `(1 - t / (T - 1))^(1 / mu)`, also the fraction of the range it spans.
    pub mu: f64,
    /// Velocity limit as a fraction of each variable's range.
    pub velocity_limit: f64,
    pub init_attempts: usize,
}

impl Default for MopsoParams {
    fn default() -> Self {
        MopsoParams {
            particles: 100,
            repository: 50,
            w: 0.5,
            w_damp: 0.99,
            c1: 1.0,
            c2: 2.0,
            grid_divisions: 7,
            beta: 2.0,
            gamma: 2.0,
            mu: 0.1,
            velocity_limit: 0.5,
            init_attempts: 100,
        }
    }
}

/// Expected cost-function calls of one MOPSO iteration over a run of many:
/// one per particle plus the mean mutation rate `mu / (1 + mu)` per particle.
pub fn evaluations_per_iteration(p: &MopsoParams) -> f64 {
    p.particles as f64 * (1.0 + p.mu / (1.0 + p.mu))
}

/// Whether a new position (objectives `new`, violation `new_v`) replaces an
/// old one (`old`, `old_v`), by constrained domination: the feasible one of
/// a feasible and an infeasible; of two infeasible, the one with less
/// violation; of two feasible, the dominating one; otherwise (mutually
/// non-dominated, or equal violations) a fair coin.
pub fn keep_constrained(
    new: &Objectives,
    new_v: f64,
    old: &Objectives,
    old_v: f64,
    rng: &mut impl Rng,
) -> bool {
    // Violation 0 is feasible: this decides feasible against infeasible
    // too, which domination does not when the infeasible path is infinite
    // in one objective and better in another.
    if new_v != old_v {
        new_v < old_v
    } else {
        keep_new(new, old, rng)
    }
}

/// Coello's mutation of one random component: uniform within
/// `+- rate * (upper - lower)` of its value, clamped into the bounds.
pub fn mutate(x: &mut [f64], lower: &[f64], upper: &[f64], rate: f64, rng: &mut impl Rng) {
    let j = rng.random_range(0..x.len());
    let dx = rate * (upper[j] - lower[j]);
    let (lo, hi) = ((x[j] - dx).max(lower[j]), (x[j] + dx).min(upper[j]));
    x[j] = lo + (hi - lo) * rng.random::<f64>();
}

pub struct Mopso<'a> {
    eval: Evaluator<'a>,
    name: &'static str,
    params: MopsoParams,
    seed: u64,
    x: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    cost: Vec<Objectives>,
    violation: Vec<f64>,
    best_x: Vec<Vec<f64>>,
    best_cost: Vec<Objectives>,
    best_violation: Vec<f64>,
    vmax: Vec<f64>,
    w: f64,
    repository: Repository,
    evaluations: u64,
}

impl<'a> Mopso<'a> {
    /// `name` tells the encodings apart in front files ("mopso", "mopso-nav").
    pub fn new(eval: Evaluator<'a>, name: &'static str, params: MopsoParams, seed: u64) -> Self {
        let vmax = velocity_limits(eval.encoding, params.velocity_limit);
        Mopso {
            eval,
            name,
            repository: Repository::new(params.repository, params.grid_divisions, params.beta),
            w: params.w,
            params,
            seed,
            x: Vec::new(),
            v: Vec::new(),
            cost: Vec::new(),
            violation: Vec::new(),
            best_x: Vec::new(),
            best_cost: Vec::new(),
            best_violation: Vec::new(),
            vmax,
            evaluations: 0,
        }
    }

    fn update_repository(&mut self, phase: u64) {
        let mut rng = stream(self.seed, phase, ARCHIVE_STREAM);
        let candidates = self.x.iter().map(Vec::as_slice).zip(&self.cost);
        self.repository
            .update(candidates, self.params.gamma, &mut rng);
    }
}

impl Optimizer for Mopso<'_> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn init(&mut self) -> Result<()> {
        let (x, cost) = initial_population(
            &self.eval,
            self.params.particles,
            self.params.init_attempts,
            self.seed,
            &mut self.evaluations,
        )?;
        self.v = x.iter().map(|xi| vec![0.0; xi.len()]).collect();
        self.best_x = x.clone();
        self.best_cost = cost.clone();
        self.violation = violations(&self.eval, &x, &cost);
        self.best_violation = self.violation.clone();
        self.x = x;
        self.cost = cost;
        self.update_repository(0);
        Ok(())
    }

    fn step(&mut self, t: usize, iterations: usize) {
        let phase = t as u64 + 1;
        let mut rng = stream(self.seed, phase, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        let pulls = Coefficients {
            w: self.w,
            c1: p.c1,
            c2: p.c2,
        };
        for i in 0..self.x.len() {
            let leader = self
                .repository
                .select_leader(&mut rng)
                .map_or(&self.best_x[i], |m| &m.position);
            for k in 0..self.x[i].len() {
                let (x, pbest) = (self.x[i][k], self.best_x[i][k]);
                let v = velocity(
                    pulls,
                    self.v[i][k],
                    x,
                    pbest,
                    leader[k],
                    self.vmax[k],
                    &mut rng,
                );
                self.v[i][k] = mirrored_move(&mut self.x[i][k], v, lower[k], upper[k]);
            }
        }
        (self.cost, self.violation) = evaluate_scored(&self.eval, &self.x);
        self.evaluations += self.x.len() as u64;

        let rate = mutation_rate(t, iterations, p.mu);
        let mutants: Vec<usize> = (0..self.x.len())
            .filter(|_| rng.random::<f64>() < rate)
            .collect();
        let trial: Vec<Vec<f64>> = mutants
            .iter()
            .map(|&i| {
                let mut m = self.x[i].clone();
                mutate(&mut m, lower, upper, rate, &mut rng);
                m
            })
            .collect();
        let (trial_cost, trial_violation) = evaluate_scored(&self.eval, &trial);
        self.evaluations += trial.len() as u64;
        for (((&i, m), c), v) in mutants
            .iter()
            .zip(trial)
            .zip(trial_cost)
            .zip(trial_violation)
        {
            if keep_constrained(&c, v, &self.cost[i], self.violation[i], &mut rng) {
                self.x[i] = m;
                self.cost[i] = c;
                self.violation[i] = v;
            }
        }

        self.update_repository(phase);
        for i in 0..self.x.len() {
            if keep_constrained(
                &self.cost[i],
                self.violation[i],
                &self.best_cost[i],
                self.best_violation[i],
                &mut rng,
            ) {
                self.best_x[i].clone_from(&self.x[i]);
                self.best_cost[i] = self.cost[i];
                self.best_violation[i] = self.violation[i];
            }
        }
        self.w *= self.params.w_damp;
    }

    fn archive(&self) -> &[Member] {
        self.repository.members()
    }

    fn occupied_cells(&self) -> usize {
        self.repository.occupied_cells()
    }

    fn evaluations(&self) -> u64 {
        self.evaluations
    }
}

/// MOPSO in the registry ([`super::Algorithm`]): on Cartesian waypoints
/// (`mopso`), or on the navigation variables (`mopso-nav`), where the
/// chain's limits are its parameters too.
pub struct MopsoSpec {
    navigation: bool,
}

/// `mopso-nav`: MOPSO on the navigation variables.
pub const NAV: MopsoSpec = MopsoSpec { navigation: true };
/// `mopso`: MOPSO on Cartesian waypoints.
pub const CARTESIAN: MopsoSpec = MopsoSpec { navigation: false };

impl MopsoSpec {
    /// Its settings at the shared `p`.
    fn params(&self, p: &Params) -> MopsoParams {
        MopsoParams {
            particles: self.population(p),
            repository: p.repository,
            grid_divisions: p.grid_divisions,
            init_attempts: p.init_attempts,
            ..MopsoParams::default()
        }
    }
}

impl Spec for MopsoSpec {
    fn name(&self) -> &'static str {
        if self.navigation {
            "mopso-nav"
        } else {
            "mopso"
        }
    }

    fn label(&self) -> &'static str {
        if self.navigation {
            "MOPSO (nav)"
        } else {
            "MOPSO"
        }
    }

    fn multi_objective(&self) -> bool {
        true
    }

    fn navigation(&self) -> bool {
        self.navigation
    }

    fn parameters(&self) -> &'static [&'static str] {
        if self.navigation {
            &["repository", "grid_divisions", "theta_max", "psi_max"]
        } else {
            &["repository", "grid_divisions"]
        }
    }

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&self.params(p))
    }

    /// A swarm's calls and its mutants' ([`evaluations_per_iteration`]).
    fn calls(&self, p: &Params) -> (f64, f64) {
        let params = self.params(p);
        (evaluations_per_iteration(&params), params.particles as f64)
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Mopso::new(eval, self.name(), self.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mutation_moves_one_component_within_its_shrinking_range() {
        let lower = [0.0, 0.0, 0.0];
        let upper = [10.0, 10.0, 10.0];
        let mut rng = stream(1, 2, 3);
        let (mut lo_seen, mut hi_seen) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..20_000 {
            let mut x = [5.0, 5.0, 5.0];
            // rate 0.2: range +- 0.2 * 10 = +-2 around 5.
            mutate(&mut x, &lower, &upper, 0.2, &mut rng);
            let changed: Vec<usize> = (0..3).filter(|&k| x[k] != 5.0).collect();
            assert!(changed.len() <= 1);
            for &k in &changed {
                assert!((3.0..=7.0).contains(&x[k]));
                lo_seen = lo_seen.min(x[k]);
                hi_seen = hi_seen.max(x[k]);
            }
            // Near a bound the range is cut at the bound.
            let mut y = [9.5, 9.5, 9.5];
            mutate(&mut y, &lower, &upper, 0.2, &mut rng);
            assert!(y.iter().all(|&v| (7.5..=10.0).contains(&v)));
        }
        // Uniform over the whole +-2: both ends are reached.
        assert!(lo_seen < 3.01 && hi_seen > 6.99);
    }

    #[test]
    fn constrained_replacement_prefers_feasible_then_less_violation() {
        const INF: f64 = f64::INFINITY;
        let mut rng = stream(4, 0, 0);
        let good = Objectives::from([0.1, 0.1, 0.1, 0.1]);
        let worse = Objectives::from([0.2, 0.2, 0.2, 0.2]);
        let bad = Objectives::from([INF, 0.0, 0.0, 0.0]);
        for _ in 0..100 {
            // Feasible against infeasible, either way round.
            assert!(keep_constrained(&good, 0.0, &bad, 5.0, &mut rng));
            assert!(!keep_constrained(&bad, 0.1, &good, 0.0, &mut rng));
            // Two infeasible: the smaller violation, whatever the objectives.
            assert!(keep_constrained(
                &bad,
                1.0,
                &[0.0, INF, 0.0, 0.0].into(),
                2.0,
                &mut rng
            ));
            assert!(!keep_constrained(&bad, 3.0, &bad, 2.0, &mut rng));
            // Two feasible: domination.
            assert!(keep_constrained(&good, 0.0, &worse, 0.0, &mut rng));
            assert!(!keep_constrained(&worse, 0.0, &good, 0.0, &mut rng));
        }
        // Equal violations: a fair coin.
        let kept = (0..10_000)
            .filter(|_| keep_constrained(&bad, 1.0, &bad, 1.0, &mut rng))
            .count();
        assert!((kept as f64 / 10_000.0 - 0.5).abs() < 0.03, "{kept}");
    }

    #[test]
    fn evaluations_per_iteration_adds_the_mean_mutation_rate() {
        // Mean of (1 - s)^(1/mu) over s in [0, 1] is mu / (1 + mu) = 1/11
        // for mu = 0.1: 100 * (1 + 1/11).
        let p = MopsoParams::default();
        assert!((evaluations_per_iteration(&p) - 100.0 * 12.0 / 11.0).abs() < 1e-9);
    }
}
