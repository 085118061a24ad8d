//! Properties that hold for any input, checked on random cases (proptest):
//! the navigation chain stays in its bounds and never stretches a segment;
//! the objectives are in [0, 1] or inf, never NaN, and do not depend on the
//! order of the threats; the hypervolume never falls when a point is added.

use nmopso::metrics::{HV_REFERENCE, hypervolume};
use nmopso::params::Params;
use nmopso::path::{Encoding, NavEncoding};
use nmopso::problem::{Objectives, Problem};
use nmopso::scenario::Source;
use proptest::prelude::*;

fn field() -> Problem {
    Source::load("field").unwrap().problem(None, None).unwrap()
}

/// A decision vector of `problem`'s chain from unit draws.
fn vector(enc: &NavEncoding, units: &[f64]) -> Vec<f64> {
    enc.lower()
        .iter()
        .zip(enc.upper())
        .zip(units)
        .map(|((lo, hi), u)| lo + (hi - lo) * u)
        .collect()
}

fn units(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(0.0f64..=1.0, n)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_chain_stays_in_bounds_and_never_stretches_a_segment(u in units(30)) {
        let problem = field();
        let enc = NavEncoding::for_problem(&problem, &Params::default());
        let x = vector(&enc, &u);
        let mut nodes = vec![[0.0; 3]; enc.nodes()];
        enc.decode(&x, &mut nodes);
        let b = problem.bounds;
        let mut previous = problem.start;
        for (k, p) in nodes.iter().enumerate() {
            prop_assert!((b.x[0]..=b.x[1]).contains(&p[0]) && (b.y[0]..=b.y[1]).contains(&p[1]));
            prop_assert!((b.h[0]..=b.h[1]).contains(&p[2]));
            // Clamping onto a box moves two points no further apart.
            let d = ((p[0] - previous[0]).powi(2) + (p[1] - previous[1]).powi(2) + (p[2] - previous[2]).powi(2)).sqrt();
            prop_assert!(d <= x[3 * k] * (1.0 + 1e-12) + 1e-12, "segment {k}: {d} > r {}", x[3 * k]);
            previous = *p;
        }
    }

    #[test]
    fn objectives_are_in_the_unit_range_or_infinite_and_ignore_threat_order(
        u in units(30),
        order in Just((0..4).collect::<Vec<usize>>()).prop_shuffle(),
    ) {
        let problem = field();
        let enc = NavEncoding::for_problem(&problem, &Params::default());
        let mut nodes = vec![[0.0; 3]; enc.nodes()];
        enc.decode(&vector(&enc, &u), &mut nodes);
        let mut abs = Vec::new();
        let f = problem.evaluate(&nodes, &mut abs);
        for &v in &f {
            prop_assert!(v == f64::INFINITY || (0.0..=1.0).contains(&v), "{f:?}");
        }
        let shuffled = Problem {
            threats: order.iter().map(|&i| problem.threats[i]).collect(),
            ..problem.clone()
        };
        let g = shuffled.evaluate(&nodes, &mut abs);
        for (a, b) in f.iter().zip(&g) {
            prop_assert!(a == b || (a - b).abs() <= 1e-12, "{f:?} vs {g:?}");
        }
    }

    #[test]
    fn the_hypervolume_never_falls_when_a_point_is_added(
        front in proptest::collection::vec(proptest::array::uniform4(0.0f64..1.2), 0..12),
        extra in proptest::array::uniform4(0.0f64..1.2),
    ) {
        let front: Vec<Objectives> = front.into_iter().map(Objectives::from).collect();
        let reference = &HV_REFERENCE[..4];
        let before = hypervolume(&front, reference);
        let mut more: Vec<Objectives> = front.clone();
        more.push(extra.into());
        let after = hypervolume(&more, reference);
        prop_assert!(after >= before - 1e-12, "{before} -> {after}");
        prop_assert!((0.0..=1.0 + 1e-12).contains(&after));
    }
}
