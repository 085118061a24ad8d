//! Tests of NMOPSO's step: the move against eq. (MOPSO2) by hand, the
//! draws, the keep rule, the mutation rate, and four particles stepped
//! together against each alone.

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
    use crate::optim::pso::{Coefficients, velocity};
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
            Coefficients { w, c1, c2 },
            v2[k],
            x2[k],
            best[k],
            leader[k],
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
    let old = Objectives::from([0.2, 0.2, 0.2, 0.2]);
    // Dominance decides without a draw: the empty script would panic.
    let mut none = Script::uniform(&[]);
    assert!(keep_new(&[0.1, 0.2, 0.2, 0.2].into(), &old, &mut none));
    assert!(!keep_new(&[0.3, 0.2, 0.2, 0.2].into(), &old, &mut none));
    // An infeasible new one that is worse where the old one is finite
    // is dominated: kept out.
    assert!(!keep_new(
        &[f64::INFINITY, 0.3, 0.2, 0.2].into(),
        &old,
        &mut none
    ));
    // Neither dominates (a trade-off, an equal vector, or an infeasible
    // one better elsewhere, which dominates nothing): a fair coin.
    let undecided = [
        [0.1, 0.3, 0.2, 0.2].into(),
        old,
        [f64::INFINITY, 0.1, 0.1, 0.1].into(),
    ];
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
