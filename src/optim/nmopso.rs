//! NMOPSO (paper Algorithm 1, SPEC section 2): multi-objective PSO with
//! hypergrid leader selection, a bounded repository and the tanh-gain
//! region-based mutation, over any [`Encoding`] (the
//! paper's is [`crate::path::NavEncoding`]). The swarm moves and is
//! evaluated in parallel with rayon, by fours; each particle draws from its
//! own random stream, the four of a group their move's uniforms together.

use super::baseline::{ARCHIVE_STREAM, evaluate_all, initial_population, violations};
use super::pso::{mirrored_move, velocity_from, velocity_limits};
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
        if let (true, true, Some(last)) = (self.variant.deb, lattice_path, last) {
            return Ok(last);
        }
        // The paper's draw says why nothing was feasible.
        let mut spent = 0;
        let result = initial_population(&self.eval, n, attempts, self.seed, &mut spent);
        self.evaluations += spent;
        result.map_err(|e| match (e, &self.lattice) {
            (Error::Infeasible(why), Some(lattice)) => {
                Error::Infeasible(format!("{why}; corridor search: {}", lattice.describe()))
            }
            (e, _) => e,
        })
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
        let step = velocity_from(w, *v, *x, best, lead, c1, c2, vmax, r);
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;

    /// Replays a script of uniform draws: `random::<f64>()` takes the top 53
    /// bits of `next_u64`, so `u = k / 2^53` comes back exactly. Panics if
    /// asked for more than the script holds.
    struct Script(std::vec::IntoIter<u64>);

    impl Script {
        fn uniform(draws: &[f64]) -> Script {
            let bits = draws
                .iter()
                .map(|&u| ((u * (1u64 << 53) as f64) as u64) << 11);
            Script(bits.collect::<Vec<_>>().into_iter())
        }
    }

    impl RngCore for Script {
        fn next_u64(&mut self) -> u64 {
            self.0.next().expect("the script ran out of draws")
        }
        fn next_u32(&mut self) -> u32 {
            (self.next_u64() >> 32) as u32
        }
        fn fill_bytes(&mut self, dst: &mut [u8]) {
            for chunk in dst.chunks_mut(8) {
                let bytes = self.next_u64().to_le_bytes();
                chunk.copy_from_slice(&bytes[..chunk.len()]);
            }
        }
    }

    #[test]
    fn the_script_gives_back_its_uniform_draws() {
        let mut rng = Script::uniform(&[0.5, 0.25, 0.0]);
        assert_eq!(rng.random::<f64>(), 0.5);
        assert_eq!(rng.random::<f64>(), 0.25);
        assert_eq!(rng.random::<f64>(), 0.0);
    }

    #[test]
    fn fly_follows_eq_mopso2_then_mirrors_at_the_bounds() {
        // v' = w v + c1 r1 (pbest - x) + c2 r2 (leader - x), clamped to
        // +- vmax; x' = x + v' clamped to [lo, hi]; v' negated where x + v'
        // left [lo, hi]. w = 0.5, c1 = c2 = 1.5, r1 = 1/2 and r2 = 1/4 for
        // every component (drawn r1 first), vmax = 0.5 (hi - lo):
        //  0: [0, 1], x 0.75, v 0.25, pbest 1, leader 1:
        //     v' = 0.125 + 0.75 * 0.25 + 0.375 * 0.25 = 0.40625 (below vmax 0.5);
        //     0.75 + 0.40625 = 1.15625 > 1: x' = 1, v' = -0.40625.
        //  1: [0, 1], x 0.25, v 0, pbest 0.5, leader 0.25:
        //     v' = 0.75 * 0.25 = 0.1875 (with r1, r2 swapped it would be
        //     0.09375); x' = 0.4375 inside, v' kept.
        //  2: [-1, 1], x -0.75, v -1, pbest -0.75, leader -1:
        //     v' = -0.5 + 0.375 * -0.25 = -0.59375 (vmax 1);
        //     -1.34375 < -1: x' = -1, v' = +0.59375.
        //  3: [-1, 1], x 0, v -4, pbest 0, leader 0: v' = -2, clamped to -1;
        //     0 - 1 lands on the bound, inside: x' = -1, v' = -1 kept.
        let repository = Repository::new(1, 7, 2.0);
        let (lower, upper) = ([0.0, 0.0, -1.0, -1.0], [1.0, 1.0, 1.0, 1.0]);
        let vmax = [0.5, 0.5, 1.0, 1.0];
        let shared = Shared {
            repository: &repository,
            lower: &lower,
            upper: &upper,
            vmax: &vmax,
            w: 0.5,
            c1: 1.5,
            c2: 1.5,
            mutation: Mutation::Paper,
            mutation_rate: 0.0,
            gain: 0.0,
            variant: Variant::PAPER,
            theta_scale: &[1.0; 4],
            centre: &[0.5, 0.5, 0.0, 0.0],
            fallback: &[],
        };
        let mut x = [0.75, 0.25, -0.75, 0.0];
        let mut v = [0.25, 0.0, -1.0, -4.0];
        let best = [1.0, 0.5, -0.75, 0.0];
        let leader = [1.0, 0.25, -1.0, 0.0];
        fly(&mut x, &mut v, &best, &leader, &shared, &[[0.5, 0.25]; 4]);
        assert_eq!(x, [1.0, 0.4375, -1.0, -1.0]);
        assert_eq!(v, [-0.40625, 0.1875, 0.59375, -1.0]);
    }

    #[test]
    fn fly_is_velocity_and_mirrored_move_component_by_component() {
        // 70 components, some pushed past their bounds, moved with the
        // uniforms Particle::step draws (r1 then r2 of each in turn): the
        // same bits as the baselines' move, velocity (drawing r1, r2) then
        // mirrored_move, one component at a time from a copy of the same
        // stream, and the same draws used.
        use crate::optim::pso::velocity;
        let n = 70;
        let mut setup = stream(3, 0, 0);
        let mut uniform = |lo: f64, hi: f64| lo + (hi - lo) * setup.random::<f64>();
        let lower: Vec<f64> = (0..n).map(|_| uniform(-2.0, 0.0)).collect();
        let upper: Vec<f64> = lower.iter().map(|&lo| lo + uniform(0.5, 2.0)).collect();
        let vmax: Vec<f64> = lower
            .iter()
            .zip(&upper)
            .map(|(lo, hi)| 0.5 * (hi - lo))
            .collect();
        let mut x: Vec<f64> = (0..n).map(|_| uniform(-2.5, 2.5)).collect();
        let mut v: Vec<f64> = (0..n).map(|_| uniform(-1.0, 1.0)).collect();
        let best: Vec<f64> = (0..n).map(|_| uniform(-3.0, 3.0)).collect();
        let leader: Vec<f64> = (0..n).map(|_| uniform(-3.0, 3.0)).collect();
        let repository = Repository::new(1, 7, 2.0);
        let shared = Shared {
            repository: &repository,
            lower: &lower,
            upper: &upper,
            vmax: &vmax,
            w: 0.7,
            c1: 1.5,
            c2: 1.5,
            mutation: Mutation::Paper,
            mutation_rate: 0.0,
            gain: 0.0,
            variant: Variant::PAPER,
            theta_scale: &[],
            centre: &[],
            fallback: &[],
        };
        let (mut x2, mut v2) = (x.clone(), v.clone());
        let mut rng = stream(4, 0, 0);
        let mut reference = rng.clone();
        let draws: Vec<[f64; 2]> = (0..n).map(|_| [rng.random(), rng.random()]).collect();
        fly(&mut x, &mut v, &best, &leader, &shared, &draws);
        for k in 0..n {
            let (w, c1, c2) = (shared.w, shared.c1, shared.c2);
            let step = velocity(
                w,
                v2[k],
                x2[k],
                best[k],
                leader[k],
                c1,
                c2,
                vmax[k],
                &mut reference,
            );
            v2[k] = mirrored_move(&mut x2[k], step, lower[k], upper[k]);
        }
        assert_eq!(
            x.iter().map(|a| a.to_bits()).collect::<Vec<_>>(),
            x2.iter().map(|a| a.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(
            v.iter().map(|a| a.to_bits()).collect::<Vec<_>>(),
            v2.iter().map(|a| a.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(
            rng.random::<u64>(),
            reference.random::<u64>(),
            "the same number of draws"
        );
    }

    #[test]
    fn draw_is_uniform_on_centre_plus_minus_scale_half_range_clamped() {
        // Variable 0: [0, 4], centre 1, scale 0.5: 1 + 0.5 * 4 * (u - 1/2),
        //   u = 3/4 -> 1.5.
        // Variable 1: [0, 4], centre 1, scale 1: 1 + 4 (u - 1/2), u = 1/8
        //   -> -0.5, clamped to 0.
        // Variable 2: [-1, 1], centre 0.25, scale 0: 0.25 whatever u (1/2).
        // Variable 3: [-1, 1], centre 0, scale 1 (the paper's draw): 2u - 1,
        //   u = 1/4 -> -0.5.
        let lower = [0.0, 0.0, -1.0, -1.0];
        let upper = [4.0, 4.0, 1.0, 1.0];
        let mut x = [9.0; 4];
        let mut rng = Script::uniform(&[0.75, 0.125, 0.5, 0.25]);
        let (centre, scale) = ([1.0, 1.0, 0.25, 0.0], [0.5, 1.0, 0.0, 1.0]);
        draw(&mut x, (&lower, &upper), &centre, &scale, &mut rng);
        assert_eq!(x, [1.5, 0.0, 0.25, -0.5]);
        assert_eq!(rng.0.len(), 0);
    }

    #[test]
    fn keep_rule_takes_the_dominating_keeps_the_dominated_else_a_fair_coin() {
        let old = [0.2, 0.2, 0.2, 0.2];
        // Dominance decides without a draw: the empty script would panic.
        let mut none = Script::uniform(&[]);
        assert!(keep_new(&[0.1, 0.2, 0.2, 0.2], &old, &mut none));
        assert!(!keep_new(&[0.3, 0.2, 0.2, 0.2], &old, &mut none));
        // An infeasible new one that is worse where the old one is finite
        // is dominated: kept out.
        assert!(!keep_new(&[f64::INFINITY, 0.3, 0.2, 0.2], &old, &mut none));
        // Neither dominates (a trade-off, an equal vector, or an infeasible
        // one better elsewhere, which dominates nothing): a fair coin.
        let undecided = [[0.1, 0.3, 0.2, 0.2], old, [f64::INFINITY, 0.1, 0.1, 0.1]];
        let mut rng = stream(3, 0, 0);
        let n = 100_000;
        for new in undecided {
            let taken = (0..n).filter(|_| keep_new(&new, &old, &mut rng)).count();
            assert!(
                (taken as f64 / n as f64 - 0.5).abs() < 0.005,
                "{new:?}: {taken}"
            );
        }
    }

    #[test]
    fn mutation_rate_falls_from_one_to_zero_by_the_power_one_over_mu() {
        // T = 5, mu = 1/2: (1 - t / 4)^2 = 1, 9/16, 1/4, 1/16, 0.
        let rates: Vec<f64> = (0..5).map(|t| mutation_rate(t, 5, 0.5)).collect();
        for (r, e) in rates.iter().zip([1.0, 0.5625, 0.25, 0.0625, 0.0]) {
            assert!((r - e).abs() < 1e-15, "{rates:?}");
        }
        // MOPSO's mu = 0.1: halfway, (1/2)^10 = 1/1024.
        assert!((mutation_rate(2, 5, 0.1) - 1.0 / 1024.0).abs() < 1e-15);
        // A run of one iteration mutates at rate 1.
        assert_eq!(mutation_rate(0, 1, 0.5), 1.0);
    }

    /// Four particles stepped together (their move's uniforms in lanes)
    /// end as each stepped alone from its own stream: positions,
    /// velocities, objectives, personal bests and admissions, to the bit,
    /// early in a run, where mutations and restarts draw after the move.
    #[test]
    fn four_particles_step_together_as_each_alone() {
        let source = crate::scenario::Source::load("christmas-3").unwrap();
        let problem = source.problem(None, None).unwrap();
        let params = Params::default();
        let encoding = crate::path::NavEncoding::for_problem(&problem, &params);
        let eval = Evaluator {
            problem: &problem,
            encoding: &encoding,
        };
        let mut opt = Nmopso::with_variant(eval, &params, Variant::IMPROVED, 5);
        opt.init().unwrap();
        for t in 0..3 {
            opt.step(t, 20);
        }
        let shared = Shared {
            repository: &opt.repository,
            lower: eval.encoding.lower(),
            upper: eval.encoding.upper(),
            vmax: &opt.vmax,
            w: opt.w,
            c1: params.c1,
            c2: params.c2,
            mutation: params.mutation,
            mutation_rate: mutation_rate(3, 20, params.mu),
            gain: mutation_gain(params.delta, opt.repository.occupied_cells()),
            variant: opt.variant,
            theta_scale: &opt.scale,
            centre: &opt.centre,
            fallback: &opt.fallback,
        };
        let (seed, phase) = (5, 4);
        let mut alone = opt.particles.clone();
        let evaluations: u64 = (alone.iter_mut().zip(0..))
            .map(|(p, i)| p.step(&shared, &eval, &mut stream(seed, phase, i)))
            .sum();
        let mut together = opt.particles.clone();
        let mut grouped = 0;
        for (g, group) in together.chunks_mut(4).enumerate() {
            if let [a, b, c, d] = group {
                let first = 4 * g as u64;
                grouped += step_four([a, b, c, d], first, (seed, phase), &shared, &eval);
            }
        }
        assert_eq!(grouped, evaluations);
        assert!(evaluations > 100, "some particles mutated: {evaluations}");
        let bits = |v: &[f64]| v.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
        for (i, (a, b)) in alone.iter().zip(&together).enumerate() {
            assert_eq!(bits(&a.x), bits(&b.x), "particle {i}");
            assert_eq!(bits(&a.v), bits(&b.v), "particle {i}");
            assert_eq!(bits(&a.cost), bits(&b.cost), "particle {i}");
            assert_eq!(bits(&a.best_x), bits(&b.best_x), "particle {i}");
            assert_eq!(a.admitted, b.admitted, "particle {i}");
        }
    }
}
