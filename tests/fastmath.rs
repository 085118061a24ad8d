//! `fastmath` against std (glibc): the largest error in ulps over 10^6
//! deterministic arguments per function, across the domains the hot path
//! uses and beyond, within the bound its documentation states; and the
//! special values (zeros, infinities, NaN) exactly as std gives them.

use nmopso::fastmath::{atan2_nonneg_y, atan2_nonneg_y_slice, clamp, sin_cos, sin_cos_slice};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// The bounds documented in `src/fastmath.rs`.
const SIN_COS_ULPS: u64 = 1;
const ATAN2_ULPS: u64 = 1;

/// splitmix64: deterministic, no dependency on rand's stream.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn sign(&mut self) -> f64 {
        if self.next() & 1 == 0 { 1.0 } else { -1.0 }
    }
    /// A positive double with a random mantissa and a binary exponent
    /// uniform in `[lo, hi]` (below -1022: subnormal).
    fn magnitude(&mut self, lo: i32, hi: i32) -> f64 {
        let e = lo + (self.next() % (hi - lo + 1) as u64) as i32;
        let m = 1.0 + self.unit();
        // 2^e as a product of two normal powers, so subnormals come out.
        let half = e / 2;
        m * pow2(half) * pow2(e - half)
    }
}

fn pow2(e: i32) -> f64 {
    assert!((-1022..=1023).contains(&e));
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// Doubles between `a` and `b` (0 for `+0` and `-0`); both finite.
fn ulps(a: f64, b: f64) -> u64 {
    let key = |v: f64| {
        let bits = v.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    (i128::from(key(a)) - i128::from(key(b))).unsigned_abs() as u64
}

/// The largest errors of sine and cosine over `xs`, an argument for each,
/// and how many results differ from std's at all.
fn sin_cos_errors(xs: &[f64]) -> ([u64; 2], [f64; 2], [usize; 2]) {
    let (mut worst, mut at, mut differ) = ([0; 2], [0.0; 2], [0; 2]);
    for &x in xs {
        let (s, c) = sin_cos(x);
        let (es, ec) = x.sin_cos();
        for (k, e) in [ulps(s, es), ulps(c, ec)].into_iter().enumerate() {
            differ[k] += usize::from(e > 0);
            if e > worst[k] {
                worst[k] = e;
                at[k] = x;
            }
        }
    }
    (worst, at, differ)
}

#[test]
fn sin_cos_is_within_its_bound_of_std() {
    let mut rng = Rng(1);
    let mut total = 0;
    let mut check = |name: &str, xs: Vec<f64>| {
        let (worst, at, differ) = sin_cos_errors(&xs);
        println!(
            "{name}: {} arguments; sin, cos at most {worst:?} ulp (at {at:?}), {differ:?} differ",
            xs.len()
        );
        assert!(
            worst[0] <= SIN_COS_ULPS && worst[1] <= SIN_COS_ULPS,
            "{name}: sin {} ulp at {:e}, cos {} ulp at {:e}",
            worst[0],
            at[0],
            worst[1],
            at[1]
        );
        total += xs.len();
    };
    // The hot path's range, uniformly.
    check(
        "|x| <= pi/4",
        (0..400_000)
            .map(|_| rng.uniform(-FRAC_PI_4, FRAC_PI_4))
            .collect(),
    );
    // Near 0, down through the subnormals.
    check(
        "|x| < 1/2, log-uniform",
        (0..100_000)
            .map(|_| rng.sign() * rng.magnitude(-1074, -2))
            .collect(),
    );
    // Either side of the kernels' boundary at pi/4.
    check(
        "near pi/4",
        (0..100_000)
            .map(|_| rng.sign() * (FRAC_PI_4 + rng.uniform(-1e-6, 1e-6)))
            .collect(),
    );
    // The turn angle up to psi_max = pi, and the start frame's yaw.
    check(
        "|x| <= pi",
        (0..200_000).map(|_| rng.uniform(-PI, PI)).collect(),
    );
    // The reduction, to its limit 2^19.
    check(
        "pi/4 < |x| < 2^19",
        (0..100_000)
            .map(|_| rng.sign() * rng.magnitude(0, 18))
            .filter(|x| x.abs() > FRAC_PI_4)
            .collect(),
    );
    // Next to multiples of pi/2, where one of the two is tiny.
    check(
        "near k pi/2",
        (0..100_000)
            .map(|_| {
                let k = (1 + rng.next() % 300_000) as f64 * rng.sign();
                let x = k * FRAC_PI_2;
                // Up to 2^40 doubles away: reduced arguments from an ulp
                // of x up to about 2^-12.
                let step = (rng.next() >> (24 + rng.next() % 40)) as i64 * rng.sign() as i64;
                f64::from_bits((x.to_bits() as i64 + step) as u64)
            })
            .collect(),
    );
    // The doubles below 2^19 nearest to a multiple of pi/2 relative to
    // their size (found with mpmath): the first is 4.4e-17 from
    // 204551 pi/2, which the reduction's third round is there for.
    check(
        "nearest k pi/2",
        [
            321307.9594422229,
            413441.44719405076,
            505574.93494587863,
            229174.47169039503,
            458348.94338079006,
            91553.86390724055,
            183107.7278144811,
            366215.4556289622,
            46066.74387591393,
            92133.48775182787,
            138200.2316277418,
            184266.97550365573,
        ]
        .into_iter()
        .flat_map(|x: f64| [x, -x])
        .collect(),
    );
    assert!(total >= 1_000_000, "{total} arguments");
}

#[test]
fn sin_cos_hands_large_and_special_arguments_to_std() {
    let mut rng = Rng(2);
    let mut xs: Vec<f64> = (0..10_000)
        .map(|_| rng.sign() * rng.magnitude(19, 1023))
        .collect();
    xs.extend([
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        -f64::from_bits(1),
        524_288.0,
        -524_288.0,
        f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ]);
    for x in xs {
        let (s, c) = sin_cos(x);
        let (es, ec) = x.sin_cos();
        if x.is_finite() {
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (es.to_bits(), ec.to_bits()),
                "{x:e}"
            );
        } else {
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
    }
    assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
}

/// The largest error of `atan2_nonneg_y` over `args`, its arguments, and
/// how many results differ from std's at all.
fn atan2_error(args: &[(f64, f64)]) -> (u64, (f64, f64), usize) {
    let (mut worst, mut at, mut differ) = (0, (0.0, 0.0), 0);
    for &(y, x) in args {
        let e = ulps(atan2_nonneg_y(y, x), y.atan2(x));
        differ += usize::from(e > 0);
        if e > worst {
            (worst, at) = (e, (y, x));
        }
    }
    (worst, at, differ)
}

#[test]
fn atan2_is_within_its_bound_of_std() {
    let mut rng = Rng(3);
    let mut total = 0;
    let mut check = |name: &str, args: Vec<(f64, f64)>| {
        let (worst, at, differ) = atan2_error(&args);
        println!(
            "{name}: {} arguments; at most {worst} ulp (at {at:?}), {differ} differ",
            args.len()
        );
        assert!(worst <= ATAN2_ULPS, "{name}: {worst} ulp at {at:?}");
        total += args.len();
    };
    check(
        "unit box",
        (0..300_000)
            .map(|_| (rng.unit(), rng.uniform(-1.0, 1.0)))
            .collect(),
    );
    // As angle_between makes them: the norm of the cross product and the
    // dot product of two random vectors, some nearly parallel or opposite.
    check(
        "angle between",
        (0..200_000)
            .map(|i| {
                let scale = rng.magnitude(-20, 20);
                let a = [0; 3].map(|_| scale * rng.uniform(-1.0, 1.0));
                let near = [1e-9, 1e-3, 0.3, 3.0][i % 4];
                let flip = rng.sign();
                let b = a.map(|c| flip * c + near * scale * rng.uniform(-1.0, 1.0));
                let cross = [
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ];
                let y = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
                (y, a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
            })
            .collect(),
    );
    // Magnitudes and ratios anywhere, subnormals and huge values included.
    check(
        "any magnitudes",
        (0..200_000)
            .map(|_| {
                (
                    rng.magnitude(-1074, 1023),
                    rng.sign() * rng.magnitude(-1074, 1023),
                )
            })
            .collect(),
    );
    check(
        "close magnitudes",
        (0..100_000)
            .map(|_| {
                let e = (rng.next() % 2095) as i32 - 1074;
                let y = rng.magnitude(e, e);
                let x = rng.sign() * y * rng.uniform(0.25, 4.0);
                (y, x)
            })
            .collect(),
    );
    // The ratio next to the interval ends 7/16 and 11/16, and to 1 (the
    // octants' edge), either way round and either sign of x.
    check(
        "interval edges",
        (0..200_000)
            .map(|i| {
                let c = [0.4375, 0.6875, 1.0, 1.0 / 0.4375, 1.0 / 0.6875][i % 5];
                let x = rng.uniform(0.5, 2.0) * rng.sign();
                let y = x.abs() * c * (1.0 + rng.uniform(-1e-6, 1e-6));
                (y, x)
            })
            .collect(),
    );
    check(
        "y or x zero",
        (0..10_000)
            .map(|i| {
                let m = rng.magnitude(-1074, 1023);
                match i % 3 {
                    0 => (0.0, m * rng.sign()),
                    1 => (m, 0.0),
                    _ => (m, -0.0),
                }
            })
            .collect(),
    );
    assert!(total >= 1_000_000, "{total} arguments");
}

#[test]
fn atan2_special_values_are_std_s() {
    let inf = f64::INFINITY;
    let values = [
        0.0,
        -0.0,
        f64::from_bits(1),
        -f64::from_bits(1),
        1.0,
        -1.0,
        f64::MAX,
        -f64::MAX,
        inf,
        -inf,
    ];
    for y in values.into_iter().filter(|y| y.is_sign_positive()) {
        for x in values {
            assert_eq!(
                atan2_nonneg_y(y, x).to_bits(),
                y.atan2(x).to_bits(),
                "atan2({y}, {x})"
            );
        }
        assert!(atan2_nonneg_y(y, f64::NAN).is_nan());
        assert!(atan2_nonneg_y(f64::NAN, y).is_nan());
    }
    assert!(atan2_nonneg_y(f64::NAN, f64::NAN).is_nan());
    assert_eq!(atan2_nonneg_y(0.0, -0.0), PI);
    assert_eq!(atan2_nonneg_y(inf, -inf), 3.0 * FRAC_PI_4);
}

#[test]
fn sin_cos_slice_is_sin_cos_bit_for_bit() {
    // Slices of every length up to 40, within the kernels' range (the
    // batch) and with one argument beyond it (each through sin_cos).
    let mut rng = Rng(7);
    for len in 0..=40 {
        for outlier in [None, Some(len / 2)] {
            let mut xs: Vec<f64> = (0..len)
                .map(|_| rng.uniform(-FRAC_PI_4, FRAC_PI_4))
                .collect();
            if let (Some(k), true) = (outlier, len > 0) {
                xs[k] = rng.uniform(1.0, 3.0) * rng.sign();
            }
            xs.iter_mut()
                .take(2)
                .for_each(|x| *x = if *x > 0.0 { FRAC_PI_4 } else { -0.0 });
            let (mut sin, mut cos) = (vec![f64::NAN; len], vec![f64::NAN; len]);
            sin_cos_slice(&xs, &mut sin, &mut cos);
            for (k, &x) in xs.iter().enumerate() {
                let (s, c) = sin_cos(x);
                assert_eq!(sin[k].to_bits(), s.to_bits(), "sin of {x:e} (length {len})");
                assert_eq!(cos[k].to_bits(), c.to_bits(), "cos of {x:e} (length {len})");
            }
        }
    }
}

#[test]
fn atan2_slice_is_atan2_bit_for_bit() {
    // Pairs of every length up to 40: ordinary ones (the batch), and with
    // one edge case among them (zero, infinite, or beyond 2^1000; each
    // through atan2_nonneg_y).
    let mut rng = Rng(8);
    let edges = [
        (0.0, -0.0),
        (f64::INFINITY, 1.0),
        (pow2(1010), -3.0),
        (pow2(-1020), 0.0),
    ];
    for len in 0..=40 {
        for edge in [None, Some(len % edges.len())] {
            let mut ys: Vec<f64> = (0..len).map(|_| rng.magnitude(-30, 30)).collect();
            let mut xs: Vec<f64> = (0..len)
                .map(|_| rng.magnitude(-30, 30) * rng.sign())
                .collect();
            if let (Some(e), true) = (edge, len > 0) {
                (ys[len / 2], xs[len / 2]) = edges[e];
            }
            let mut out = vec![f64::NAN; len];
            atan2_nonneg_y_slice(&ys, &xs, &mut out);
            for k in 0..len {
                let expected = atan2_nonneg_y(ys[k], xs[k]);
                assert_eq!(
                    out[k].to_bits(),
                    expected.to_bits(),
                    "atan2({:e}, {:e}) (length {len})",
                    ys[k],
                    xs[k]
                );
            }
        }
    }
}

#[test]
fn clamp_is_std_clamp_bit_for_bit() {
    // Signed zeros at and inside the bounds, the bounds themselves, the
    // infinities, NaN, and random values around random bounds.
    let mut rng = Rng(9);
    let mut values = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let mut bounds = vec![
        (0.0, 0.0),
        (-0.0, 0.0),
        (0.0, -0.0),
        (-1.0, 1.0),
        (-0.0, 1.0),
        (f64::NEG_INFINITY, 0.0),
    ];
    for _ in 0..1000 {
        values.push(rng.uniform(-10.0, 10.0));
        let (a, b) = (rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
        bounds.push((a.min(b), a.max(b)));
    }
    for &(lo, hi) in &bounds {
        for &x in values.iter().chain([lo, hi].iter()) {
            let (got, want) = (clamp(x, lo, hi), x.clamp(lo, hi));
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "clamp({x:e}, {lo:e}, {hi:e}) = {got:e}, std {want:e}"
            );
        }
    }
}
