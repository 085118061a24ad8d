//! NMOPSO (paper Algorithm 1, SPEC section 2): multi-objective PSO with
//! hypergrid leader selection, a bounded repository and the tanh-gain
//! region-based mutation, over any [`Encoding`] (the
//! paper's is [`crate::path::NavEncoding`]). The swarm moves and is
//! evaluated in parallel with rayon, by fours; each particle draws from its
//! own random stream, the four of a group their move's uniforms together.

use super::baseline::{
    ARCHIVE_STREAM, evaluate_all, initial_population, no_feasible_start, violations,
};
use super::pso::{Coefficients, mirrored_move, velocity_from, velocity_limits};
use super::xoshiro::uniforms_in_lanes;
use super::{Evaluator, Optimizer, Stream, stream};
use crate::corridor;
use crate::params::{Mutation, Params};
use crate::pareto::{Member, Repository, dominates, feasible};
use crate::path::{Encoding, THETA};
use crate::problem::{Objectives, Scratch};
use crate::{Error, Result};
use rand::Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

#[derive(Debug, Clone)]
struct Particle {
    x: Vec<f64>,
    v: Vec<f64>,
    cost: Objectives,
    /// Degree of constraint violation of `cost` ([`crate::violation`]),
    /// worked out only while Deb's rule is in force ([`Variant::deb`];
    /// else 0).
    violation: f64,
    best_x: Vec<f64>,
    best_cost: Objectives,
    best_violation: f64,
    /// Buffer for the mutant, so mutation does not allocate.
    mutant: Vec<f64>,
    scratch: Scratch,
    /// This step's uniforms `(r1, r2)` of each variable, drawn before the
    /// move: by [`Particle::step`], or four particles' at once by
    /// [`step_four`].
    draws: Vec<[f64; 2]>,
    /// Whether the repository the step saw admits the current position
    /// ([`Repository::admits`]), worked out in the parallel step so the
    /// sequential update only looks at these.
    admitted: bool,
}

/// What the improved NMOPSO (`nmopso`) changes in the paper's algorithm
/// (`nmopso-paper`, every field off). Each is measured on its own in
/// docs/RESULTS.md ("Ablation").
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Variant {
    /// The hypergrid in its exact form ([`crate::pareto::Grid::exact`]).
    pub exact_grid: bool,
    /// Draw the initial climb angles `theta` (and those of restarts) from
    /// `level` times their range around 0 (1: the paper's uniform draw):
    /// the chain starts near level, its nodes near the start's height in
    /// the band, off the band's edges.
    pub level: f64,
    /// When a particle is infeasible where it would mutate, it restarts
    /// instead: a fresh draw of the initial distribution, velocity zero,
    /// taken whenever it is feasible (else by the usual keep rule). The
    /// same evaluations as the mutation it replaces.
    pub restart: bool,
    /// Centre the first climb angle's draw on minus the start frame's
    /// pitch (which looks at the goal), so a chain drawn near level holds
    /// the start's height above ground instead of climbing towards the
    /// goal's: the last segment climbs instead.
    pub level_start: bool,
    /// Steer the initial climbs (and those of restarts) at the band's
    /// middle ([`crate::path::NavEncoding::steered`]) whatever the terrain
    /// check, instead of holding the start's height: a start low or high in
    /// the band no longer drags the swarm to the band's edge.
    pub steer: bool,
    /// Deb's rule while the repository is empty (nothing feasible found
    /// yet): a feasible position beats an infeasible one and two infeasible
    /// ones compare by their degree of violation ([`crate::violation`]), in
    /// the personal best and in the keep rule of mutants; the leaders are
    /// the least-violating personal bests; and a swarm that starts with
    /// nothing feasible goes on instead of failing, when the corridor
    /// search found a path.
    pub deb: bool,
    /// When no random path of a draw of the initial swarm is feasible, run
    /// the corridor search ([`crate::corridor::search`], once, its cost
    /// counted in the evaluations) and put its fitted paths into the swarm.
    /// Where some are (the paper's scenarios), the shortest lattice paths
    /// would dominate the repository at once and its leaders crowd round
    /// them: seeded whenever fewer than 10 % were feasible, christmas-2's
    /// median HV fell from 0.941 to 0.921 (seeds 1..10).
    pub corridor: bool,
}

impl Variant {
    /// The paper's algorithm as the SPEC gives it.
    pub const PAPER: Variant = Variant {
        exact_grid: false,
        level: 1.0,
        restart: false,
        level_start: false,
        steer: false,
        deb: false,
        corridor: false,
    };
    /// The improved default.
    pub const IMPROVED: Variant = Variant {
        exact_grid: true,
        level: 0.0,
        restart: true,
        level_start: false,
        steer: true,
        deb: true,
        corridor: true,
    };

    fn is_paper(&self) -> bool {
        *self == Variant::PAPER
    }
}

/// The NMOPSO optimiser over one evaluator.
#[derive(Clone)]
pub struct Nmopso<'a> {
    eval: Evaluator<'a>,
    params: Params,
    variant: Variant,
    seed: u64,
    particles: Vec<Particle>,
    repository: Repository,
    vmax: Vec<f64>,
    /// Per variable, the fraction of its range the initial draw covers,
    /// and the centre of that draw.
    scale: Vec<f64>,
    centre: Vec<f64>,
    w: f64,
    evaluations: u64,
    /// While the repository is empty ([`Variant::deb`]): the least-violating
    /// personal bests, the leaders of the swarm.
    fallback: Vec<Member>,
    /// The corridor search, once run ([`Nmopso::seeds`]): for the seeds
    /// and for the message of a run that ends with nothing feasible.
    lattice: Option<corridor::Report>,
}

/// Most members of [`Nmopso`]'s fallback leaders.
const FALLBACK: usize = 10;

/// What one step of one particle needs to know of the swarm.
struct Shared<'r> {
    repository: &'r Repository,
    lower: &'r [f64],
    upper: &'r [f64],
    vmax: &'r [f64],
    w: f64,
    c1: f64,
    c2: f64,
    mutation: Mutation,
    mutation_rate: f64,
    gain: f64,
    variant: Variant,
    /// Per variable, the fraction of its range a restart draws from, and
    /// the centre of that draw.
    theta_scale: &'r [f64],
    centre: &'r [f64],
    /// Leaders while the repository is empty (empty but for
    /// [`Variant::deb`]).
    fallback: &'r [Member],
}

impl Shared<'_> {
    /// A leader from the repository ([`Repository::select_leader`]), else
    /// a uniform one of the fallback leaders, else none (no draw made).
    fn leader(&self, rng: &mut Stream) -> Option<&Member> {
        self.repository.select_leader(rng).or_else(|| {
            (!self.fallback.is_empty())
                .then(|| &self.fallback[rng.random_range(0..self.fallback.len())])
        })
    }

    /// Whether Deb's rule is in force: [`Variant::deb`], and nothing
    /// feasible found yet.
    fn deb(&self) -> bool {
        self.variant.deb && self.repository.members().is_empty()
    }

    /// The keep rule: [`keep_new`], or while [`Shared::deb`] Deb's.
    fn keep(&self, new: (&Objectives, f64), old: (&Objectives, f64), rng: &mut Stream) -> bool {
        if !self.deb() {
            return keep_new(new.0, old.0, rng);
        }
        match (feasible(new.0), feasible(old.0)) {
            (true, true) => keep_new(new.0, old.0, rng),
            (true, false) => true,
            (false, true) => false,
            (false, false) if new.1 != old.1 => new.1 < old.1,
            (false, false) => rng.random_bool(0.5),
        }
    }

    /// The violation of the path `scratch` holds, evaluated to `cost`
    /// ([`Evaluator::cost_decoded`] left its nodes and absolute points
    /// there), while [`Shared::deb`]; else 0.
    fn violation(&self, eval: &Evaluator, scratch: &Scratch, cost: &Objectives) -> f64 {
        if self.deb() {
            crate::violation::violation(eval.problem, &scratch.nodes, &scratch.abs, cost)
        } else {
            0.0
        }
    }
}

impl<'a> Nmopso<'a> {
    /// The paper's NMOPSO (`nmopso-paper`).
    pub fn new(eval: Evaluator<'a>, params: &Params, seed: u64) -> Self {
        Nmopso::with_variant(eval, params, Variant::PAPER, seed)
    }

    /// NMOPSO with the changes of `variant`.
    pub fn with_variant(eval: Evaluator<'a>, params: &Params, variant: Variant, seed: u64) -> Self {
        let vmax = velocity_limits(eval.encoding, params.velocity_limit);
        let nav = eval.encoding.name() == "nav";
        let (lower, upper) = (eval.encoding.lower(), eval.encoding.upper());
        let scale = (0..eval.encoding.dim())
            .map(|j| {
                if nav && j % 3 == THETA {
                    variant.level
                } else {
                    1.0
                }
            })
            .collect();
        let mut centre: Vec<f64> = lower
            .iter()
            .zip(upper)
            .map(|(a, b)| 0.5 * (a + b))
            .collect();
        if nav && variant.level_start && centre.len() > THETA {
            // The start frame's pitch, as NavEncoding::new computes it.
            let (s, g) = (eval.problem.start, eval.problem.goal);
            let pitch = (g[2] - s[2]).atan2((g[0] - s[0]).hypot(g[1] - s[1]));
            centre[THETA] = (-pitch).clamp(lower[THETA], upper[THETA]);
        }
        Nmopso {
            eval,
            scale,
            centre,
            params: params.clone(),
            variant,
            seed,
            particles: Vec::new(),
            repository: Repository::new(params.repository, params.grid_divisions, params.kappa)
                .with_exact_grid(variant.exact_grid),
            vmax,
            w: params.w,
            evaluations: 0,
            fallback: Vec::new(),
            lattice: None,
        }
    }

    /// [`initial_population`]'s redraw rule (the draw of particle `i` at
    /// attempt `a` from stream `(seed, 0, a n + i)`) over [`draw`]'s
    /// distribution; in a draw with no feasible particle, the first
    /// particles are replaced by the corridor's seeds ([`Nmopso::seeds`],
    /// with [`Variant::corridor`]). With [`Variant::deb`], a swarm with
    /// nothing feasible after every attempt is kept when the corridor
    /// search found a lattice path: Deb's rule guides it.
    fn level_population(&mut self) -> Result<(Vec<Vec<f64>>, Vec<Objectives>)> {
        let n = self.params.particles;
        let attempts = self.params.init_attempts.max(1);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let mut last = None;
        for attempt in 0..attempts {
            let mut xs: Vec<Vec<f64>> = (0..n)
                .map(|i| {
                    let mut rng = stream(self.seed, 0, (attempt * n + i) as u64);
                    let mut x = vec![0.0; lower.len()];
                    draw(&mut x, (lower, upper), &self.centre, &self.scale, &mut rng);
                    arrange(self.variant, self.eval.encoding, &mut x);
                    x
                })
                .collect();
            let mut costs = evaluate_all(&self.eval, &xs);
            self.evaluations += n as u64;
            if !costs.iter().any(feasible) && self.variant.corridor {
                for ((x, cost), seed) in xs.iter_mut().zip(&mut costs).zip(self.seeds()) {
                    x.clone_from(&seed.nav);
                    *cost = seed.cost;
                }
            }
            if costs.iter().any(feasible) {
                return Ok((xs, costs));
            }
            last = Some((xs, costs));
        }
        let lattice_path = self.lattice.as_ref().is_some_and(corridor::Report::found);
        // Every attempt drew (there is at least one).
        let (xs, costs) = last.unwrap_or_default();
        if self.variant.deb && lattice_path {
            return Ok((xs, costs));
        }
        // The last draw says why nothing was feasible.
        Err(
            match (
                no_feasible_start(&self.eval, attempts, &costs),
                &self.lattice,
            ) {
                (Error::Infeasible(why), Some(lattice)) => {
                    Error::Infeasible(format!("{why}; corridor search: {}", lattice.describe()))
                }
                (e, _) => e,
            },
        )
    }

    /// The corridor search's fitted paths, the search run (and its cost
    /// counted) the first time they are asked for.
    fn seeds(&mut self) -> &[corridor::Seed] {
        if self.lattice.is_none() {
            let report = corridor::search(self.eval.problem, &self.params);
            self.evaluations += report.evaluations(self.eval.problem.nodes);
            self.lattice = Some(report);
        }
        self.lattice.as_ref().map_or(&[], |r| &r.seeds)
    }

    /// Merge the swarm's current positions into the repository.
    fn update_repository(&mut self, phase: u64) {
        let mut rng = stream(self.seed, phase, ARCHIVE_STREAM);
        let candidates = self
            .particles
            .iter()
            .filter(|p| p.admitted)
            .map(|p| (p.x.as_slice(), &p.cost));
        self.repository
            .update(candidates, self.params.gamma, &mut rng);
        self.fallback.clear();
        if self.variant.deb && self.repository.members().is_empty() {
            // The least-violating personal bests, ties by particle order.
            let mut order: Vec<usize> = (0..self.particles.len()).collect();
            order.sort_by(|&a, &b| {
                let (pa, pb) = (&self.particles[a], &self.particles[b]);
                pa.best_violation.total_cmp(&pb.best_violation)
            });
            self.fallback
                .extend(order.iter().take(FALLBACK).map(|&i| Member {
                    position: self.particles[i].best_x.clone(),
                    cost: self.particles[i].best_cost,
                }));
        }
    }
}

impl Particle {
    /// Choose a leader, move by eq. (MOPSO2), evaluate, mutate, update the
    /// personal best, and note whether the repository admits the new
    /// position, all from stream `rng`. Returns the number of evaluations
    /// made.
    fn step(&mut self, shared: &Shared, eval: &Evaluator, rng: &mut Stream) -> u64 {
        let leader = shared.leader(rng);
        // r1 then r2 of each variable in turn, the order of pso::velocity.
        for r in &mut self.draws {
            *r = [rng.random(), rng.random()];
        }
        self.move_and_decode(leader, shared, eval);
        let proposal = self.evaluate_and_propose(shared, eval, rng);
        self.settle(proposal, shared, eval, rng)
    }

    /// Move by eq. (MOPSO2) towards `leader` (the personal best if none)
    /// and decode the new position ([`Evaluator::decode`]: its ground is
    /// on its way into cache).
    fn move_and_decode(&mut self, leader: Option<&Member>, shared: &Shared, eval: &Evaluator) {
        let leader = leader.map_or(self.best_x.as_slice(), |m| m.position.as_slice());
        fly(
            &mut self.x,
            &mut self.v,
            &self.best_x,
            leader,
            shared,
            &self.draws,
        );
        eval.decode(&self.x, &mut self.scratch);
    }

    /// Evaluate the decoded position, then draw whether to mutate and, if
    /// so, the mutant (eq. (Mutation), or a restart's draw for an
    /// infeasible particle of the improved variant), decoded in turn
    /// ([`Evaluator::decode`]) for [`Particle::settle`] to evaluate.
    fn evaluate_and_propose(
        &mut self,
        shared: &Shared,
        eval: &Evaluator,
        rng: &mut Stream,
    ) -> Proposal {
        self.cost = eval.cost_decoded(&mut self.scratch);
        self.violation = shared.violation(eval, &self.scratch, &self.cost);
        if rng.random::<f64>() >= shared.mutation_rate {
            return Proposal::Keep;
        }
        let proposal = if shared.variant.restart && !feasible(&self.cost) {
            let bounds = (shared.lower, shared.upper);
            draw(
                &mut self.mutant,
                bounds,
                shared.centre,
                shared.theta_scale,
                rng,
            );
            arrange(shared.variant, eval.encoding, &mut self.mutant);
            Proposal::Restart
        } else {
            match shared.mutation {
                Mutation::Authors => self.mutant.copy_from_slice(shared.lower),
                _ => {
                    self.mutant.copy_from_slice(&self.x);
                    let (lo, hi) = (shared.lower, shared.upper);
                    mutate(&mut self.mutant, &self.best_x, lo, hi, shared.gain, rng);
                }
            }
            Proposal::Mutant
        };
        eval.decode(&self.mutant, &mut self.scratch);
        proposal
    }

    /// Evaluate the mutant [`Particle::evaluate_and_propose`] decoded, if
    /// any, and keep it or not; update the personal best; note whether the
    /// repository admits the position. Returns the number of evaluations
    /// made in the step.
    fn settle(
        &mut self,
        proposal: Proposal,
        shared: &Shared,
        eval: &Evaluator,
        rng: &mut Stream,
    ) -> u64 {
        let mutated = proposal != Proposal::Keep;
        if mutated {
            let cost = eval.cost_decoded(&mut self.scratch);
            let violation = shared.violation(eval, &self.scratch, &cost);
            let restart = proposal == Proposal::Restart;
            let current = (&self.cost, self.violation);
            if (restart && feasible(&cost)) || shared.keep((&cost, violation), current, rng) {
                std::mem::swap(&mut self.x, &mut self.mutant);
                if restart {
                    self.v.fill(0.0);
                }
                self.cost = cost;
                self.violation = violation;
            }
        }
        let best = (&self.best_cost, self.best_violation);
        if shared.keep((&self.cost, self.violation), best, rng) {
            self.best_x.copy_from_slice(&self.x);
            self.best_cost = self.cost;
            self.best_violation = self.violation;
        }
        self.admitted = shared.repository.admits(&self.cost);
        1 + u64::from(mutated)
    }
}

/// What a particle's step does after its first evaluation
/// ([`Particle::evaluate_and_propose`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Proposal {
    /// No mutation this step.
    Keep,
    /// A mutant by eq. (Mutation), kept by the fair-coin rule.
    Mutant,
    /// A restart's draw, kept if feasible (else by the fair-coin rule),
    /// velocity zero.
    Restart,
}

/// [`Particle::step`] of four particles at once, of streams `first` to
/// `first + 3` of `phase`: each chooses its leader from its own stream,
/// then the four streams draw the move's uniforms together in vector lanes
/// ([`uniforms_in_lanes`]), then all four move and decode, then each is
/// evaluated and goes on alone. Each stream gives the same draws as in
/// [`Particle::step`] (moving and decoding draw nothing), so the particles
/// move the same.
fn step_four(
    mut four: [&mut Particle; 4],
    first: u64,
    (seed, phase): (u64, u64),
    shared: &Shared,
    eval: &Evaluator,
) -> u64 {
    let mut rngs: [Stream; 4] = std::array::from_fn(|k| stream(seed, phase, first + k as u64));
    let leaders: [Option<&Member>; 4] = std::array::from_fn(|k| shared.leader(&mut rngs[k]));
    let draws = four.each_mut().map(|p| p.draws.as_flattened_mut());
    uniforms_in_lanes(&mut rngs, draws);
    // All four move and decode first, so that each one's ground loads
    // while those before it are evaluated.
    for (p, leader) in four.iter_mut().zip(leaders) {
        p.move_and_decode(leader, shared, eval);
    }
    // Then each is evaluated and proposes its mutant, decoded; then the
    // mutants are evaluated: each one's ground, again, loads meanwhile.
    // Each stream's draws are in the order of Particle::step.
    let proposals: [Proposal; 4] =
        std::array::from_fn(|k| four[k].evaluate_and_propose(shared, eval, &mut rngs[k]));
    let mut evaluations = 0;
    for ((p, proposal), rng) in four.into_iter().zip(proposals).zip(&mut rngs) {
        evaluations += p.settle(proposal, shared, eval, rng);
    }
    evaluations
}

/// Eq. (MOPSO2) for every component of a particle at `x` with velocity `v`,
/// pulled towards its personal best and its leader with uniforms `draws`
/// (`(r1, r2)` of each component): the velocity is clamped to `+- vmax`,
/// the position moves and is clamped into its bounds, and a component that
/// left its range has its velocity negated (mirroring). One straight loop,
/// in vector lanes ([`fly_lanes`]).
fn fly(
    x: &mut [f64],
    v: &mut [f64],
    best: &[f64],
    leader: &[f64],
    shared: &Shared,
    draws: &[[f64; 2]],
) {
    let block = Block {
        x,
        v,
        best,
        leader,
        vmax: shared.vmax,
        lower: shared.lower,
        upper: shared.upper,
        r: draws,
    };
    fly_block(block, shared.w, shared.c1, shared.c2);
}

/// [`fly`]'s components and their uniforms.
struct Block<'a> {
    x: &'a mut [f64],
    v: &'a mut [f64],
    best: &'a [f64],
    leader: &'a [f64],
    vmax: &'a [f64],
    lower: &'a [f64],
    upper: &'a [f64],
    r: &'a [[f64; 2]],
}

crate::fastmath::avx2_twin! {
    /// [`fly_lanes`], with AVX2 where the CPU has it, as `fastmath`'s
    /// batches (the same operations, so the same bits).
    fn fly_block / fly_avx2(block: Block, w: f64, c1: f64, c2: f64) = fly_lanes
}

/// [`velocity_from`] and [`mirrored_move`] of every component of `block`.
#[inline(always)]
fn fly_lanes(block: Block, w: f64, c1: f64, c2: f64) {
    let Block {
        x,
        v,
        best,
        leader,
        vmax,
        lower,
        upper,
        r,
    } = block;
    // Zipped slices rather than indices: no bounds checks in the loop.
    let bounds = vmax.iter().zip(lower).zip(upper);
    let state = x.iter_mut().zip(v.iter_mut());
    let targets = best.iter().zip(leader).zip(r);
    for (((x, v), ((&best, &lead), &r)), ((&vmax, &lo), &hi)) in state.zip(targets).zip(bounds) {
        let step = velocity_from(Coefficients { w, c1, c2 }, *v, *x, best, lead, vmax, r);
        *v = mirrored_move(x, step, lo, hi);
    }
}

/// A draw of the improved variant's initial distribution into `x`:
/// variable `j` uniform on `centre[j] +- scale[j] (hi - lo) / 2`, clamped
/// into `[lo, hi]` (the whole range for scale 1 and the range's middle).
pub fn draw(
    x: &mut [f64],
    (lower, upper): (&[f64], &[f64]),
    centre: &[f64],
    scale: &[f64],
    rng: &mut impl Rng,
) {
    let bounds = lower.iter().zip(upper);
    for ((x, (&lo, &hi)), (&c, &s)) in x.iter_mut().zip(bounds).zip(centre.iter().zip(scale)) {
        let u: f64 = rng.random();
        *x = crate::fastmath::clamp(c + s * (hi - lo) * (u - 0.5), lo, hi);
    }
}

/// [`Encoding::arrange`] of a drawn `x`, or with [`Variant::steer`]
/// [`Encoding::arrange_in_band`].
fn arrange(variant: Variant, encoding: &dyn Encoding, x: &mut [f64]) {
    if variant.steer {
        encoding.arrange_in_band(x);
    } else {
        encoding.arrange(x);
    }
}

/// The mutation rate `(1 - t / (T - 1))^(1 / mu)` at iteration `t`
/// (0-based) of `T = iterations`, eq. (Mutation) (MOPSO's schedule too): 1
/// at the first iteration, 0 at the last, and 1 throughout a run of one.
pub fn mutation_rate(t: usize, iterations: usize, mu: f64) -> f64 {
    if iterations > 1 {
        (1.0 - t as f64 / (iterations - 1) as f64)
            .max(0.0)
            .powf(1.0 / mu)
    } else {
        1.0
    }
}

/// The mutation gain `G = tanh(delta / N_r)` for `occupied` hypercubes.
pub fn mutation_gain(delta: f64, occupied: usize) -> f64 {
    (delta / occupied.max(1) as f64).tanh()
}

/// Eq. (Mutation): one random component `j` moves by `N(0, 1) G pbest_j`,
/// then is clamped into its bounds.
pub fn mutate(
    x: &mut [f64],
    best: &[f64],
    lower: &[f64],
    upper: &[f64],
    gain: f64,
    rng: &mut impl Rng,
) {
    let j = rng.random_range(0..x.len());
    let noise: f64 = rng.sample(StandardNormal);
    x[j] = (x[j] + noise * gain * best[j]).clamp(lower[j], upper[j]);
}

/// Replace `old` by `new` if it dominates, keep `old` if dominated, else a fair coin.
pub(crate) fn keep_new(new: &Objectives, old: &Objectives, rng: &mut impl Rng) -> bool {
    if dominates(new, old) {
        true
    } else if dominates(old, new) {
        false
    } else {
        rng.random_bool(0.5)
    }
}

impl Optimizer for Nmopso<'_> {
    fn name(&self) -> &'static str {
        if !self.variant.is_paper() {
            return "nmopso";
        }
        match self.params.mutation {
            Mutation::Paper => "nmopso-paper",
            Mutation::Authors => "nmopso-authors-mutation",
            Mutation::Off => "nmopso-no-mutation",
        }
    }

    fn init(&mut self) -> Result<()> {
        let (xs, costs) = if self.variant.level == 1.0 && !self.variant.corridor {
            initial_population(
                &self.eval,
                self.params.particles,
                self.params.init_attempts,
                self.seed,
                &mut self.evaluations,
            )?
        } else {
            self.level_population()?
        };
        // Deb's rule is in force from the start only when nothing is feasible.
        let violations = if self.variant.deb && !costs.iter().any(feasible) {
            violations(&self.eval, &xs, &costs)
        } else {
            vec![0.0; xs.len()]
        };
        let (nodes, dim) = (self.eval.encoding.nodes(), self.eval.encoding.dim());
        self.particles = xs
            .into_iter()
            .zip(costs)
            .zip(violations)
            .map(|((x, cost), violation)| Particle {
                v: vec![0.0; x.len()],
                best_x: x.clone(),
                mutant: x.clone(),
                x,
                cost,
                violation,
                best_cost: cost,
                best_violation: violation,
                scratch: Scratch::new(nodes),
                draws: vec![[0.0; 2]; dim],
                admitted: true,
            })
            .collect();
        self.update_repository(0);
        Ok(())
    }

    fn step(&mut self, t: usize, iterations: usize) {
        let p = &self.params;
        let rate = match p.mutation {
            Mutation::Off => 0.0,
            _ => mutation_rate(t, iterations, p.mu),
        };
        let shared = Shared {
            repository: &self.repository,
            lower: self.eval.encoding.lower(),
            upper: self.eval.encoding.upper(),
            vmax: &self.vmax,
            w: self.w,
            c1: p.c1,
            c2: p.c2,
            mutation: p.mutation,
            mutation_rate: rate,
            gain: mutation_gain(p.delta, self.repository.occupied_cells()),
            variant: self.variant,
            theta_scale: &self.scale,
            centre: &self.centre,
            fallback: &self.fallback,
        };
        let (eval, seed, phase) = (self.eval, self.seed, t as u64 + 1);
        // By fours, whose move's uniforms are drawn in vector lanes; a
        // remainder steps alone. Particle i draws from stream i either way.
        let evaluations: u64 = self
            .particles
            .par_chunks_mut(4)
            .enumerate()
            .map(|(g, group)| {
                let first = 4 * g as u64;
                match group {
                    [a, b, c, d] => step_four([a, b, c, d], first, (seed, phase), &shared, &eval),
                    rest => (rest.iter_mut().zip(first..))
                        .map(|(p, i)| p.step(&shared, &eval, &mut stream(seed, phase, i)))
                        .sum(),
                }
            })
            .sum();
        self.evaluations += evaluations;
        self.update_repository(phase);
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

    fn notes(&self) -> Vec<String> {
        let Some(lattice) = &self.lattice else {
            return Vec::new();
        };
        vec![format!(
            "corridor search (no random path of the first draw was feasible): {} evaluations' \
             worth; {}",
            lattice.evaluations(self.eval.problem.nodes),
            lattice.describe()
        )]
    }

    fn finish(&self) -> Result<()> {
        if !self.repository.members().is_empty() {
            return Ok(());
        }
        let least = self
            .particles
            .iter()
            .map(|p| p.best_violation)
            .fold(f64::INFINITY, f64::min);
        Err(Error::Infeasible(format!(
            "scenario `{}`: no feasible path after {} evaluations (least violation {least:.4}, \
             frame units); corridor search: {}",
            self.eval.problem.name,
            self.evaluations,
            self.lattice
                .as_ref()
                .map_or("not run".into(), corridor::Report::describe)
        )))
    }
}

pub mod spec;

#[cfg(test)]
mod tests;
