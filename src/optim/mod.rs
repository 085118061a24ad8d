//! Optimisers behind one interface. An [`Optimizer`] owns its population and
//! archive and advances one iteration per [`Optimizer::step`]; [`run`] owns
//! the loop, the clock and the convergence log, so a new algorithm is one
//! file and never a copy of the loop. Randomness comes from [`stream`], keyed
//! by (seed, phase, index), so results do not depend on the thread count.

pub mod abc;
pub mod algorithm;
pub mod baseline;
pub mod de;
pub mod ga;
pub mod lattice;
pub mod mopso;
pub mod nmopso;
pub mod nsga2;
pub mod pesa2;
pub mod pso;
pub mod qpso;
pub mod theta_pso;
pub mod xoshiro;

use crate::Result;
use crate::pareto::Member;
use crate::path::Encoding;
use crate::problem::{Objectives, Problem, Scratch};
use crate::run::{IterationStatus, RunResult};
use std::time::Instant;

pub use algorithm::{Algorithm, run_algorithm};
pub use nmopso::Nmopso;

/// One algorithm, advanced an iteration at a time.
pub trait Optimizer {
    /// Name written into front files.
    fn name(&self) -> &'static str;
    /// Draw and evaluate the initial population; fails when nothing feasible is found.
    fn init(&mut self) -> Result<()>;
    /// Run iteration `t` (0-based) of `iterations`.
    fn step(&mut self, t: usize, iterations: usize);
    /// The current non-dominated archive.
    fn archive(&self) -> &[Member];
    /// Occupied hypercubes of the archive's grid.
    fn occupied_cells(&self) -> usize;
    /// Cost-function calls made so far.
    fn evaluations(&self) -> u64;
    /// Lines on the run for its summary ([`RunResult::notes`]); none by
    /// default.
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
    /// Called after the last step: fails when the run found nothing
    /// feasible (an optimiser whose start needs no feasible member).
    fn finish(&self) -> Result<()> {
        Ok(())
    }
}

fn status(opt: &dyn Optimizer, iteration: usize) -> IterationStatus {
    let m = opt
        .archive()
        .first()
        .map_or(crate::objective::PAPER, |m| m.cost.len());
    let mut best = Objectives::filled(m, f64::INFINITY);
    for m in opt.archive() {
        for (b, c) in best.iter_mut().zip(&m.cost) {
            *b = b.min(*c);
        }
    }
    IterationStatus {
        iteration,
        repository_size: opt.archive().len(),
        occupied_cells: opt.occupied_cells(),
        evaluations: opt.evaluations(),
        best,
    }
}

/// Initialise `opt` and run `iterations` steps, calling `observe` after each.
/// The archive is returned sorted by objectives so output order is stable.
pub fn run(
    opt: &mut dyn Optimizer,
    iterations: usize,
    mut observe: impl FnMut(&IterationStatus),
) -> Result<RunResult> {
    run_with(opt, iterations, u64::MAX, |s, _| observe(s))
}

/// [`run`], but stop before any step once `max_evaluations` cost-function
/// calls have been made, and hand `observe` the archive too (for metrics at
/// checkpoints).
pub fn run_with(
    opt: &mut dyn Optimizer,
    iterations: usize,
    max_evaluations: u64,
    mut observe: impl FnMut(&IterationStatus, &[Member]),
) -> Result<RunResult> {
    let clock = Instant::now();
    opt.init()?;
    let mut history = Vec::with_capacity(iterations.min(crate::run::MAX_HISTORY));
    // Kept: every `stride`-th iteration, and the last one made.
    let mut stride = 1;
    for t in 0..iterations {
        if opt.evaluations() >= max_evaluations {
            break;
        }
        opt.step(t, iterations);
        let s = status(opt, t);
        observe(&s, opt.archive());
        if history
            .last()
            .is_some_and(|l: &IterationStatus| !l.iteration.is_multiple_of(stride))
        {
            history.pop();
        }
        if history.len() == crate::run::MAX_HISTORY {
            stride *= 2;
            history.retain(|l| l.iteration.is_multiple_of(stride));
        }
        history.push(s);
    }
    opt.finish()?;
    let mut members = opt.archive().to_vec();
    members.sort_by(|a, b| {
        a.cost
            .iter()
            .zip(&b.cost)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(RunResult {
        algorithm: opt.name(),
        members,
        evaluations: opt.evaluations(),
        elapsed_seconds: clock.elapsed().as_secs_f64(),
        history,
        notes: opt.notes(),
    })
}

/// An encoding and a problem together: decision vector in, objectives out.
#[derive(Clone, Copy)]
pub struct Evaluator<'a> {
    pub problem: &'a Problem,
    pub encoding: &'a dyn Encoding,
}

impl Evaluator<'_> {
    /// Decode `x` into `scratch` and evaluate it.
    #[inline]
    pub fn cost(&self, x: &[f64], scratch: &mut Scratch) -> Objectives {
        self.encoding.decode(x, &mut scratch.nodes);
        self.problem.evaluate(&scratch.nodes, &mut scratch.abs)
    }

    /// [`Evaluator::cost`] in two halves, for evaluating several positions
    /// in turn: decode `x` into `scratch` and start loading the ground under
    /// its nodes ([`Problem::prefetch_ground`]); [`Evaluator::cost_decoded`]
    /// later gives its objectives, the same as [`Evaluator::cost`]'s.
    #[inline]
    pub fn decode(&self, x: &[f64], scratch: &mut Scratch) {
        self.encoding.decode(x, &mut scratch.nodes);
        self.problem.prefetch_ground(&scratch.nodes);
    }

    /// The objectives of the path [`Evaluator::decode`] left in `scratch`.
    #[inline]
    pub fn cost_decoded(&self, scratch: &mut Scratch) -> Objectives {
        self.problem.evaluate(&scratch.nodes, &mut scratch.abs)
    }

    /// [`Evaluator::cost`] of `x` and its degree of constraint violation
    /// ([`crate::violation::violation`], from the path `cost` left in
    /// `scratch`: nothing decoded twice, nothing computed for a feasible one).
    pub fn cost_and_violation(&self, x: &[f64], scratch: &mut Scratch) -> (Objectives, f64) {
        let cost = self.cost(x, scratch);
        let v = crate::violation::violation(self.problem, &scratch.nodes, &scratch.abs, &cost);
        (cost, v)
    }

    /// The degree of constraint violation of `x`, whose objectives are
    /// `cost` ([`crate::violation::violation`]): 0, with nothing computed,
    /// when `cost` is feasible.
    pub fn violation(&self, x: &[f64], cost: &Objectives, scratch: &mut Scratch) -> f64 {
        if crate::pareto::feasible(cost) {
            return 0.0;
        }
        self.encoding.decode(x, &mut scratch.nodes);
        self.problem.absolute_path(&scratch.nodes, &mut scratch.abs);
        crate::violation::violation(self.problem, &scratch.nodes, &scratch.abs, cost)
    }
}

/// SplitMix64's increment, the golden ratio's 64-bit fraction.
const PHI: u64 = 0x9E37_79B9_7F4A_7C15;

/// One step of SplitMix64 from state `z`: its output.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(PHI);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The key of the random stream of one (seed, phase, index): phase 0 is
/// initialisation, phase `t + 1` iteration `t`; the index names a particle or
/// a shared step.
pub fn stream_key(seed: u64, phase: u64, index: u64) -> u64 {
    splitmix64(splitmix64(splitmix64(seed) ^ phase) ^ index.rotate_left(32))
}

/// The generator of every stream of a run: xoshiro256++ (Blackman and
/// Vigna), whose state is filled from the key by SplitMix64
/// ([`xoshiro::Xoshiro256`], the streams of the `rand_xoshiro` crate). A
/// particle takes a fresh stream every iteration, so seeding and the first
/// draws must be cheap: ChaCha8 spent about 2,000 instructions per particle
/// step in its seeding and block refills, xoshiro256++ about 300.
pub type Stream = xoshiro::Xoshiro256;

/// The random stream of one (seed, phase, index) ([`stream_key`]).
pub fn stream(seed: u64, phase: u64, index: u64) -> Stream {
    Stream::from_key(stream_key(seed, phase, index))
}
