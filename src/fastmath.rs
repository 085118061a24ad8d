//! The two transcendental functions of an evaluation, as polynomials: the
//! `sin_cos` of the chain's 20 angles and the `atan2` of F4's 10 turns. They
//! were about half of an evaluation's time as calls into glibc, whose
//! routines are built to be correctly rounded for any argument; the
//! arguments here are small angles and the objectives need no last bit.
//!
//! Both evaluate the minimax polynomials of Sun's fdlibm (the kernels of its
//! `sin`, `cos` and `atan`; their coefficients, public since 1993, are
//! quoted below), without fdlibm's care for the last half ulp. Error bounds,
//! checked against the standard library's `sin_cos` and `atan2` on a million
//! random arguments and the edges in `tests/fastmath.rs`:
//! - [`sin_cos`]: within 3e-16 absolute, and within 2 ulp wherever the
//!   result is above 1e-8 in size, for `|x| <= 1e5`; beyond that (and for
//!   NaN or an infinity) it is the standard library's.
//! - [`angle`]: within 5e-16 absolute, and 2 ulp above 1e-8, for every
//!   finite `y >= 0` and `x`; elsewhere it is `f64::atan2`.

// The constants are quoted with fdlibm's digits, more than a double holds,
// so they can be checked against its source.
#![allow(clippy::excessive_precision)]

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4, PI};

/// The first 33 bits of pi/2 (so `k * PIO2_HI` is exact for `|k| < 2^20`)
/// and the next 53: Cody and Waite's two-step reduction.
const PIO2_HI: f64 = 1.570_796_326_734_125_614_17;
const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;

/// Largest `|x|` [`sin_cos`] reduces itself: `k = round(x 2 / pi)` stays
/// far below 2^20 and the reduction error far below an ulp of the result.
const REDUCED: f64 = 1e5;

/// fdlibm `__kernel_sin`: sin(r) = r + r^3 (S1 + r^2 S2 + ... + r^12 S6) on
/// `|r| <= pi / 4`.
const S: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-01,
    8.333_333_333_322_489_461_24e-03,
    -1.984_126_982_985_794_931_34e-04,
    2.755_731_370_707_006_767_89e-06,
    -2.505_076_025_340_686_341_95e-08,
    1.589_690_995_211_550_102_21e-10,
];

/// fdlibm `__kernel_cos`: cos(r) = 1 - r^2 / 2 + r^4 (C1 + r^2 C2 + ... +
/// r^10 C6) on `|r| <= pi / 4`.
const C: [f64; 6] = [
    4.166_666_666_666_660_190_37e-02,
    -1.388_888_888_887_410_957_49e-03,
    2.480_158_728_947_672_941_78e-05,
    -2.755_731_435_139_066_330_35e-07,
    2.087_572_321_298_174_827_90e-09,
    -1.135_964_755_778_819_482_65e-11,
];

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // The chain's climb and turn angles (45 degrees by default) need no
    // reduction. Also false for NaN.
    if x.abs() <= FRAC_PI_4 {
        return kernel(x);
    }
    if x.is_nan() || x.abs() > REDUCED {
        return x.sin_cos();
    }
    // Round to nearest by a truncating cast: `round` is a libm call on
    // baseline x86_64.
    let t = x * FRAC_2_PI;
    let k = (t + 0.5f64.copysign(t)) as i64;
    let kf = k as f64;
    let (sin, cos) = kernel((x - kf * PIO2_HI) - kf * PIO2_LO);
    match k & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

/// `(sin r, cos r)` for `|r| <= pi / 4` (and a little beyond, after a
/// reduction's rounding).
#[inline(always)]
fn kernel(r: f64) -> (f64, f64) {
    let z = r * r;
    let sin = r + r * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let tail = z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    (sin, 1.0 - (0.5 * z - tail))
}

/// fdlibm `atan`'s polynomial: atan(t) = t - t (t^2 T0 + t^4 T1 + ... +
/// t^22 T10) on `|t| <= 7 / 16`.
const T: [f64; 11] = [
    3.333_333_333_333_293_180_27e-01,
    -1.999_999_999_987_648_324_76e-01,
    1.428_571_427_250_346_637_11e-01,
    -1.111_111_040_546_235_578_80e-01,
    9.090_887_133_436_506_561_96e-02,
    -7.691_876_205_044_829_994_95e-02,
    6.661_073_137_387_531_206_69e-02,
    -5.833_570_133_790_573_486_45e-02,
    4.976_877_994_615_932_360_17e-02,
    -3.653_157_274_421_691_552_70e-02,
    1.628_582_011_536_578_236_23e-02,
];

/// atan(1/2) and atan(1), each as a head and a tail (fdlibm's `atanhi`,
/// `atanlo`).
const ATAN_HALF: (f64, f64) = (
    4.636_476_090_008_060_935_15e-01,
    2.269_877_745_296_168_709_24e-17,
);
const ATAN_ONE: (f64, f64) = (FRAC_PI_4, 3.061_616_997_868_383_017_93e-17);

/// atan(t) for `0 <= t <= 1`: fdlibm's reduction to `|t'| <= 7 / 16` about
/// 1/2 or 1, then its polynomial.
#[inline]
fn atan_unit(t: f64) -> f64 {
    let (u, (hi, lo)) = if t < 7.0 / 16.0 {
        (t, (0.0, 0.0))
    } else if t < 11.0 / 16.0 {
        ((2.0 * t - 1.0) / (2.0 + t), ATAN_HALF)
    } else {
        ((t - 1.0) / (t + 1.0), ATAN_ONE)
    };
    let z = u * u;
    let w = z * z;
    let odd = z * (T[0] + w * (T[2] + w * (T[4] + w * (T[6] + w * (T[8] + w * T[10])))));
    let even = w * (T[1] + w * (T[3] + w * (T[5] + w * (T[7] + w * T[9]))));
    hi - ((u * (odd + even) - lo) - u)
}

/// `atan2(y, x)` for `y >= 0`: the angle in `[0, pi]` of the vector
/// `(x, y)`, 0 for the zero vector (as `f64::atan2`). What F4 takes of two
/// segments: `atan2(|a x b|, a . b)`.
#[inline]
pub fn angle(y: f64, x: f64) -> f64 {
    if !(y.is_finite() && x.is_finite() && y >= 0.0) {
        return y.atan2(x);
    }
    let ax = x.abs();
    // Octant by octant, atan of a ratio in [0, 1].
    let a = if y <= ax {
        if ax == 0.0 {
            // The zero vector: atan2(0, +-0) is 0 or pi by the sign of x.
            return if x.is_sign_negative() { PI } else { 0.0 };
        }
        atan_unit(y / ax)
    } else {
        FRAC_PI_2 - atan_unit(ax / y)
    };
    if x.is_sign_negative() { PI - a } else { a }
}
