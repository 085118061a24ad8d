//! The polynomial `sin_cos` and `atan2` of the hot path against the standard
//! library's (glibc's, correctly rounded in practice): the error bounds
//! `src/fastmath.rs` documents, on a million random arguments and the edges.

use nmopso::fastmath::{angle, sin_cos};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4, FRAC_PI_6, PI};

/// The distance from `a` to `b` in units of the spacing of doubles at `b`.
fn ulps(a: f64, b: f64) -> f64 {
    let spacing = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
    (a - b).abs() / spacing
}

/// Largest (ulp error where the result is above 1e-8, absolute error) of
/// `fast` against `exact` over `values`.
fn worst(values: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for (fast, exact) in values {
        assert_eq!(fast.is_nan(), exact.is_nan(), "{fast} against {exact}");
        if exact.abs() > 1e-8 {
            worst.0 = worst.0.max(ulps(fast, exact));
        }
        worst.1 = worst.1.max((fast - exact).abs());
    }
    worst
}

#[test]
fn sin_cos_is_within_two_ulp_of_the_standard_library() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    // The nav angles' range (+-pi and more), then the whole reduced range.
    for (range, n) in [(4.0 * PI, 1_000_000), (1e5, 200_000)] {
        let xs: Vec<f64> = (0..n).map(|_| rng.random_range(-range..range)).collect();
        let sines = worst(xs.iter().map(|&x| (sin_cos(x).0, x.sin())));
        let cosines = worst(xs.iter().map(|&x| (sin_cos(x).1, x.cos())));
        for (what, (u, abs)) in [("sin", sines), ("cos", cosines)] {
            assert!(u <= 2.0, "{what} on +-{range}: {u} ulp");
            assert!(abs <= 3e-16, "{what} on +-{range}: {abs:e} absolute");
        }
    }
}

#[test]
fn sin_cos_edges() {
    // By hand: the quadrant boundaries and the special angles.
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    let close = |(s, c): (f64, f64), (es, ec): (f64, f64)| {
        assert!(
            (s - es).abs() <= 2.3e-16 && (c - ec).abs() <= 2.3e-16,
            "{s} {c} against {es} {ec}"
        );
    };
    close(sin_cos(FRAC_PI_6), (0.5, 3f64.sqrt() / 2.0));
    close(sin_cos(FRAC_PI_4), (0.5f64.sqrt(), 0.5f64.sqrt()));
    close(sin_cos(FRAC_PI_2), (1.0, 0.0));
    close(sin_cos(-FRAC_PI_2), (-1.0, 0.0));
    close(sin_cos(PI), (0.0, -1.0));
    close(sin_cos(-3.0 * FRAC_PI_4), (-0.5f64.sqrt(), -0.5f64.sqrt()));
    // Beyond the reduced range and for NaN and infinities: the library's.
    for x in [1e5 + 1.0, -3e7, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        let (es, ec) = x.sin_cos();
        assert!(
            s.to_bits() == es.to_bits() && c.to_bits() == ec.to_bits(),
            "{x}"
        );
    }
}

#[test]
fn angle_is_within_two_ulp_of_atan2() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut pairs = Vec::new();
    for _ in 0..1_000_000 {
        // Vectors of every direction and a wide spread of lengths: what
        // |a x b| and a . b of two path segments are.
        let scale = 10f64.powi(rng.random_range(-6..7));
        let y = rng.random::<f64>() * scale;
        let x = rng.random_range(-1.0..1.0) * scale * 10f64.powi(rng.random_range(-3..4));
        pairs.push((y, x));
    }
    let (u, abs) = worst(pairs.iter().map(|&(y, x)| (angle(y, x), y.atan2(x))));
    assert!(u <= 2.0, "{u} ulp");
    assert!(abs <= 5e-16, "{abs:e} absolute");
}

#[test]
fn angle_edges() {
    let close = |a: f64, e: f64| assert!((a - e).abs() <= 4.5e-16, "{a} against {e}");
    close(angle(1.0, 1.0), FRAC_PI_4);
    close(angle(3f64.sqrt(), 1.0), FRAC_PI_3);
    close(angle(1.0, 3f64.sqrt()), FRAC_PI_6);
    close(angle(1.0, -1.0), 3.0 * FRAC_PI_4);
    close(angle(1.0, 0.0), FRAC_PI_2);
    close(angle(1.0, -0.0), FRAC_PI_2);
    close(angle(1e-300, 1.0), 1e-300);
    close(angle(1.0, 1e-300), FRAC_PI_2);
    // Exactly as atan2 on the axes, the zero vector, and outside the domain.
    for (y, x) in [
        (0.0, 1.0),
        (0.0, -1.0),
        (0.0, 0.0),
        (0.0, -0.0),
        (-1.0, 1.0),
        (f64::NAN, 1.0),
        (1.0, f64::INFINITY),
        (f64::INFINITY, -1.0),
    ] {
        assert_eq!(
            angle(y, x).to_bits(),
            y.atan2(x).to_bits(),
            "atan2({y}, {x})"
        );
    }
}
