//! `sin_cos` and `atan2` for the hot path, without a call into libm.
//!
//! A planning run spends about a quarter of its time in glibc's `sincos`
//! ([`crate::path`]'s `turn_then_climb`, 20 calls per evaluation) and
//! `atan2` ([`crate::problem::angle_between`], 10 per evaluation for F4). Those
//! are general: they dispatch on the argument's size, keep a slow exact path
//! and are reached through a PLT call. The arguments here are narrow (climb
//! and turn angles within `[-pi/2, pi/2]` and `[-pi, pi]`, and the angle
//! between two segments, with `y = |a x b| >= 0`), so a straight-line
//! polynomial serves, inlined into its caller.
//!
//! The polynomials and reductions are fdlibm's, as kept in FreeBSD's msun
//! (`k_sin.c`, `k_cos.c`, `e_rem_pio2.c`, `s_atan.c`, `e_atan2.c`), whose
//! notice reads: "Copyright (C) 1993 by Sun Microsystems, Inc. All rights
//! reserved. Developed at SunSoft, a Sun Microsystems, Inc. business.
//! Permission to use, copy, modify, and distribute this software is freely
//! granted, provided that this notice is preserved." fdlibm documents the
//! sine and cosine polynomials' own error on `[-pi/4, pi/4]` as below
//! 2^-58; the arctangent's, on `[0, 7/16]`, is 2^-57.6 relative
//! (measured with mpmath).
//!
//! [`sin_cos_slice`] and [`atan2_nonneg_y_slice`] take a path's angles in
//! one batch, in vector lanes (SSE2's two, or AVX2's four where the CPU
//! has it), with the same bits as one call per angle.
//!
//! Everything is plain `*`, `+`, `-` and `/` in a fixed order (no
//! `mul_add`, which is a libm call on baseline x86_64), so the result is the
//! same on every target and with or without FMA hardware. The errors stated
//! are the largest distance, in units in the last place (the number of
//! doubles between the two results), from glibc 2.36's `sin_cos` / `atan2`
//! (themselves within 0.52 ulp of the exact value on a sample checked with
//! mpmath) over the arguments of `tests/fastmath.rs`; that test asserts
//! them.

// fdlibm's coefficients as it prints them (20 or 21 digits, more than a
// double holds), so they can be compared with its sources digit by digit.
#![allow(clippy::excessive_precision)]

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

// fdlibm k_sin.c: sin(x) ~ x + S1 x^3 + ... + S6 x^13 on [-pi/4, pi/4].
const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

// fdlibm k_cos.c: cos(x) ~ 1 - x^2/2 + C1 x^4 + ... + C6 x^14 on [-pi/4, pi/4].
const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

// fdlibm e_rem_pio2.c: pi/2 in three 33-bit parts (PIO2_k) and the rest
// after each (PIO2_kT). n PIO2_k is exact for |n| < 2^20.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;

/// `x.clamp(lo, hi)` without its check that `lo <= hi`, for bounds checked
/// once where they are made: the same value for any `x` when `lo <= hi`
/// (NaN stays NaN), without a panic branch per call (the chain clamps
/// three coordinates per node, a move three values per variable).
#[inline(always)]
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let mut x = x;
    if x < lo {
        x = lo;
    }
    if x > hi {
        x = hi;
    }
    x
}

/// From here on, [`sin_cos`] hands over to std; below it `|n| < 2^19`, so
/// the reduction's `n PIO2_k` are exact.
const REDUCTION_LIMIT: f64 = pow2(19);

/// `(sin x, cos x)`.
///
/// For `|x| <= pi/4`, fdlibm's kernels; up to `|x| < 2^19`, fdlibm's
/// Cody-Waite reduction by `pi/2` (in three parts, so the remainder keeps
/// about 150 bits of `x` even next to a multiple of `pi/2`) into the same
/// kernels; beyond, and for NaN and infinities, `f64::sin_cos` (NaN out).
///
/// Measured against glibc 2.36 over 1.1 million arguments: at most 1 ulp
/// for sine and for cosine on `|x| <= pi/4` (with `x` uniform, 2.6% of the
/// sines and 3.6% of the cosines differ at all; near 0 and through the
/// subnormals, almost none), and at most 1 ulp on `pi/4 < |x| < 2^19`
/// (about 3%, and 0.5% next to multiples of `pi/2`, including the dozen
/// doubles nearest one); std's own values from `2^19` on. Signs of zero
/// as std (`sin(-0) = -0`).
///
/// The hot path may use it because the chain's angles (climb within
/// `theta_max < pi/2`, turn within `psi_max <= pi`) are all in the first
/// two ranges, and an ulp in a rotation entry moves a node by about
/// `1e-16` of a segment, far below anything the objectives resolve.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= FRAC_PI_4 {
        return kernel_sin_cos(x);
    }
    if ax < REDUCTION_LIMIT {
        return reduced_sin_cos(x);
    }
    x.sin_cos()
}

/// A function (or, with `&self` first, a method) `$name` that calls
/// `$body` with its arguments, compiled twice: as built, and for AVX2 as
/// `$twin`, which `$name` calls where the CPU has AVX2 (checked at run
/// time: once, then a load and a branch). For straight-line arithmetic
/// LLVM can put in wider lanes. AVX2 brings no fused multiply-add and Rust
/// contracts nothing, so both copies do the same operations in the same
/// order: the same bits.
///
/// Only what is inlined into the twin is compiled for AVX2, so `$body`
/// must be `#[inline(always)]` (a closure would not do: it is not inlined
/// across the two copies). [`avx2`] says which copy runs.
macro_rules! avx2_twin {
    ($(#[$doc:meta])* $vis:vis fn $name:ident / $twin:ident
        (&self $(, $arg:ident: $ty:ty)* $(,)?) $(-> $ret:ty)? = $body:ident) => {
        $(#[$doc])*
        #[inline]
        $vis fn $name(&self $(, $arg: $ty)*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if $crate::fastmath::avx2() {
                // SAFETY: the CPU has AVX2, checked just above.
                return unsafe { self.$twin($($arg),*) };
            }
            self.$body($($arg),*)
        }

        #[doc = concat!("`", stringify!($body), "` compiled for AVX2.")]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn $twin(&self $(, $arg: $ty)*) $(-> $ret)? {
            self.$body($($arg),*)
        }
    };
    ($(#[$doc:meta])* $vis:vis fn $name:ident / $twin:ident
        ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $body:ident) => {
        $(#[$doc])*
        #[inline]
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if $crate::fastmath::avx2() {
                // SAFETY: the CPU has AVX2, checked just above.
                return unsafe { $twin($($arg),*) };
            }
            $body($($arg),*)
        }

        #[doc = concat!("[`", stringify!($body), "`] compiled for AVX2.")]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn $twin($($arg: $ty),*) $(-> $ret)? {
            $body($($arg),*)
        }
    };
}
pub(crate) use avx2_twin;

/// Whether `avx2_twin!`'s AVX2 copies run: the CPU has AVX2 (x86_64 only)
/// and the environment variable `NMOPSO_NO_AVX2` is not set, both read
/// once. Setting it runs the copies as built, which give the same bits:
/// `tests/avx2.rs` plans both ways and compares the fronts.
#[inline]
pub fn avx2() -> bool {
    static AVX2: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *AVX2.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        let has = std::arch::is_x86_feature_detected!("avx2");
        #[cfg(not(target_arch = "x86_64"))]
        let has = false;
        has && std::env::var_os("NMOPSO_NO_AVX2").is_none()
    })
}

/// A value that proves the AVX2 copies may run: only [`Avx2::detect`] makes
/// one, and only where [`avx2`] holds (the CPU has AVX2, `NMOPSO_NO_AVX2` is
/// not set). Code that holds one may call AVX2 intrinsics and
/// `#[target_feature(enable = "avx2")]` functions, so its `unsafe` rests on
/// the type, not on where it is called from. Zero-sized: it costs nothing
/// to carry.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy)]
pub(crate) struct Avx2(());

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// The token where [`avx2`] holds, None elsewhere.
    #[inline]
    pub(crate) fn detect() -> Option<Self> {
        avx2().then_some(Avx2(()))
    }
}

/// Ask the CPU to bring `value`'s cache line in, without waiting for it
/// (no effect but time, and none off x86_64 or for `None`).
#[inline(always)]
pub fn prefetch<T>(value: Option<&T>) {
    #[cfg(target_arch = "x86_64")]
    if let Some(value) = value {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: a prefetch reads nothing architecturally; the address is
        // that of a live reference.
        unsafe { _mm_prefetch::<_MM_HINT_T0>((value as *const T).cast()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}

avx2_twin! {
    /// [`sin_cos`] of each of `x`, bit for bit, into `sin` and `cos` (as
    /// long as `x`).
    ///
    /// When every argument is within `[-pi/4, pi/4]` (every turn and climb
    /// of the chain with the default limits), the kernels run in one straight
    /// loop, which the compiler turns into vector instructions; otherwise each
    /// goes through [`sin_cos`].
    ///
    /// On x86_64 with AVX2 the loop is compiled for it too (four lanes instead
    /// of SSE2's two) and chosen at run time; the operations are the same
    /// (no fused multiply-add), so are the bits.
    pub fn sin_cos_slice / sin_cos_slice_avx2(x: &[f64], sin: &mut [f64], cos: &mut [f64]) = sin_cos_lanes
}

/// [`sin_cos_slice`]'s loop, for whichever instructions it is compiled.
#[inline(always)]
fn sin_cos_lanes(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let lanes = x.iter().zip(sin.iter_mut()).zip(cos.iter_mut());
    if x.iter().all(|a| a.abs() <= FRAC_PI_4) {
        for ((&x, s), c) in lanes {
            (*s, *c) = kernel_sin_cos(x);
        }
    } else {
        for ((&x, s), c) in lanes {
            (*s, *c) = sin_cos(x);
        }
    }
}

/// [`sin_cos`] for `|x| <= pi/4`: the kernels alone.
#[inline(always)]
fn kernel_sin_cos(x: f64) -> (f64, f64) {
    // The odd polynomial turns -0 into +0; sine has the sign of x here.
    (sin_kernel(x).copysign(x), cos_kernel(x, 0.0))
}

/// `|x|` in `(pi/4, 2^19)`: the kernels at [`reduce`]'s remainder, by the
/// quadrant `n mod 4`.
fn reduced_sin_cos(x: f64) -> (f64, f64) {
    let (n, y0, y1) = reduce(x);
    let (s, c) = (sin_kernel_tail(y0, y1), cos_kernel(y0, y0 * y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `x = n pi/2 + (y0 + y1)` with `n` nearest to `x 2/pi`, `|y0 + y1| <~
/// pi/4`, `y1` below half an ulp of `y0`; for `|x| < 2^19`.
///
/// fdlibm's medium case, but always to its third round instead of only
/// when the remainder has cancelled: each round takes the next 33-bit part
/// of `n pi/2` off (`n` times a part is exact) and the rounding error of
/// that subtraction (exact by Fast2Sum, or zero when the subtraction is
/// exact) is carried, so the remainder is good to about 150 bits of `x`.
/// After two rounds it would be off by 2e-16 relative next to
/// 263205 pi/2.
fn reduce(x: f64) -> (i32, f64, f64) {
    // |n| < 2^19, so the cast (which truncates) rounds to nearest here.
    let n = (x * std::f64::consts::FRAC_2_PI + 0.5f64.copysign(x)) as i32;
    let f = f64::from(n);
    let mut r = x - f * PIO2_1; // exact: x and n PIO2_1 are within 2x
    let mut w = f * PIO2_1T; // y0 + y1 = r - w
    let mut carry = 0.0;
    for (part, tail) in [(PIO2_2, PIO2_2T), (PIO2_3, PIO2_3T)] {
        let t = r;
        let p = f * part;
        r = t - p;
        carry += (t - r) - p;
        w = f * tail - carry;
    }
    let y0 = r - w;
    (n, y0, (r - y0) - w)
}

/// fdlibm `__kernel_sin(x, 0, 0)`, `|x| <= pi/4` (takes -0 to +0).
#[inline(always)]
fn sin_kernel(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x + v * (S1 + z * r)
}

/// fdlibm `__kernel_sin(x, y, 1)`: sine of `x + y`, `y` the tail of `x`.
#[inline(always)]
fn sin_kernel_tail(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// fdlibm `__kernel_cos(x, y)` with `xy = x y` (`0.0` for no tail, which
/// the compiler folds away): cosine of `x + y`, `|x| <= pi/4`.
#[inline(always)]
fn cos_kernel(x: f64, xy: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - xy))
}

// fdlibm s_atan.c: atan(u) ~ u - u (AT0 u^2 + ... + AT10 u^22) on
// |u| <= 7/16, the odd and even terms summed apart.
const AT: [f64; 11] = [
    3.333_333_333_333_293_180_27e-1,
    -1.999_999_999_987_648_324_76e-1,
    1.428_571_427_250_346_637_11e-1,
    -1.111_111_040_546_235_578_80e-1,
    9.090_887_133_436_506_561_96e-2,
    -7.691_876_205_044_829_994_95e-2,
    6.661_073_137_387_531_206_69e-2,
    -5.833_570_133_790_573_486_45e-2,
    4.976_877_994_615_932_360_17e-2,
    -3.653_157_274_421_691_552_70e-2,
    1.628_582_011_536_578_236_23e-2,
];

/// `u = (p n - q d) / (p d + q n)` for the ratio `t = n / d` in `[0, 7/16)`,
/// `[7/16, 11/16)`, `[11/16, 1]`: `u = tan(atan t - atan c)` with
/// `c = q / p = 0, 1/2, 1` (fdlibm's first three intervals), `|u| < 7/16`.
/// The subtractions are exact (Sterbenz) in their intervals, and the first
/// row is `n / d` itself.
const REDUCE: [[f64; 2]; 3] = [[1.0, 0.0], [2.0, 1.0], [1.0, 1.0]];

/// `K + sigma atan(u)` is the angle, `K` in two parts (`hi + lo` to about
/// 107 bits), by octant (row: `2 swap + (x < 0)`) and interval (column,
/// `c = 0, 1/2, 1`): `atan c`, `pi - atan c`, `pi/2 - atan c`,
/// `pi/2 + atan c`. Values of `atan(1/2)`, `pi/4`, `pi/2` and `pi` as
/// fdlibm's `atanhi` / `atanlo` / `pi_lo`; the others from mpmath.
const K_HI: [[f64; 3]; 4] = [
    [0.0, 4.636_476_090_008_061e-1, FRAC_PI_4],
    [PI, 2.677_945_044_588_987, FRAC_3PI_4],
    [FRAC_PI_2, 1.107_148_717_794_090_4, FRAC_PI_4],
    [FRAC_PI_2, 2.034_443_935_795_702_7, FRAC_3PI_4],
];
const K_LO: [[f64; 3]; 4] = [
    [0.0, 2.269_877_745_296_168_7e-17, 3.061_616_997_868_383e-17],
    [
        1.224_646_799_147_353_2e-16,
        1.552_770_536_930_314_7e-16,
        9.184_850_993_605_148e-17,
    ],
    [
        6.123_233_995_736_766e-17,
        9.404_471_373_566_38e-17,
        3.061_616_997_868_383e-17,
    ],
    [
        6.123_233_995_736_766e-17,
        2.841_996_617_907_152e-17,
        9.184_850_993_605_148e-17,
    ],
];

/// `3 pi/4` rounded.
const FRAC_3PI_4: f64 = 2.356_194_490_192_345;

/// [`atan2_nonneg_y`] scales its arguments by a power of two first unless
/// the larger is within `(2^-1000, 2^1000)`: so that `2 d + n` cannot
/// overflow, and the interval bounds `7/16 d`, `11/16 d` are not rounded
/// in the subnormal range (where `0 >= 7/16 d` could hold).
const ATAN2_SMALL: f64 = pow2(-1000);
const ATAN2_LARGE: f64 = pow2(1000);

/// `2^e` for a normal power, `-1022 <= e <= 1023`.
const fn pow2(e: i32) -> f64 {
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// `y.atan2(x)` for `y >= 0` (sign bit clear): the angle of `(x, y)`, in
/// `[0, pi]`.
///
/// `n / d = min(y, |x|) / max(y, |x|)` in `[0, 1]`, one division into
/// fdlibm's `atan` polynomial on `|u| <= 7/16`, and the octant's constant
/// added in two parts; branch-free from the arguments' size and sign but
/// for the edge cases (both zero, either infinite or NaN, the larger outside
/// `(2^-1000, 2^1000)`), which give std's values: `atan2(0, +0) = 0`,
/// `atan2(0, -0) = pi`, `atan2(0, x < 0) = pi`, `atan2(inf, inf) = pi/4`,
/// `atan2(inf, -inf) = 3 pi/4`, NaN for a NaN. (A `y` of `-0.0` is outside
/// the domain.)
///
/// Measured against glibc 2.36 over 1 million pairs: at most 1 ulp for
/// any `x` and `y >= 0`, tiny, subnormal or huge, in any ratio (7% of the
/// results differ at all on the unit box, 8% on `angle_between`'s
/// arguments, fewer for far-apart magnitudes); std's own values at the
/// zeros and infinities.
///
/// [`crate::problem::angle_between`] may use it because its `y` is a norm
/// (`+0` or positive) and F4 sums such angles over a path, where an ulp of
/// each is far below anything the front resolves; both F4 paths go
/// through that one function, so they still agree to the bit.
#[inline]
pub fn atan2_nonneg_y(y: f64, x: f64) -> f64 {
    if !atan2_in_range(y, x) {
        return atan2_edge(y, x);
    }
    atan2_kernel(y, x)
}

avx2_twin! {
    /// [`atan2_nonneg_y`] of each pair `(y[k], x[k])`, bit for bit, into `out`
    /// (as long as `y` and `x`).
    ///
    /// When no pair is an edge case, the kernel runs in one straight loop, in
    /// vector lanes (with AVX2 where the CPU has it, chosen at run time, as
    /// [`sin_cos_slice`]); otherwise each goes through [`atan2_nonneg_y`].
    pub fn atan2_nonneg_y_slice / atan2_avx2(y: &[f64], x: &[f64], out: &mut [f64]) = atan2_lanes
}

/// [`atan2_nonneg_y_slice`]'s loop, for whichever instructions it is compiled.
#[inline(always)]
fn atan2_lanes(y: &[f64], x: &[f64], out: &mut [f64]) {
    let pairs = y.iter().zip(x).zip(out.iter_mut());
    if y.iter().zip(x).all(|(&y, &x)| atan2_in_range(y, x)) {
        for ((&y, &x), out) in pairs {
            *out = atan2_kernel(y, x);
        }
    } else {
        for ((&y, &x), out) in pairs {
            *out = atan2_nonneg_y(y, x);
        }
    }
}

/// Whether `max(y, |x|)` is within `(2^-1000, 2^1000)`, where
/// [`atan2_kernel`] serves.
#[inline(always)]
fn atan2_in_range(y: f64, x: f64) -> bool {
    let d = if y > x.abs() { y } else { x.abs() };
    d > ATAN2_SMALL && d < ATAN2_LARGE
}

/// [`atan2_nonneg_y`] where [`atan2_in_range`] holds: branch-free.
#[inline(always)]
fn atan2_kernel(y: f64, x: f64) -> f64 {
    let ax = x.abs();
    let swap = y > ax;
    let (n, d) = if swap { (ax, y) } else { (y, ax) };
    let i = usize::from(n >= 0.4375 * d) + usize::from(n >= 0.6875 * d);
    let [p, q] = REDUCE[i];
    let u = (p * n - q * d) / (p * d + q * n);
    let negative = x < 0.0;
    let octant = 2 * usize::from(swap) + usize::from(negative);
    // The sign flip as a bit operation, not a branch on the data.
    let v = f64::from_bits(u.to_bits() ^ (u64::from(swap != negative) << 63));
    // atan(u) = u - u (s1 + s2), as fdlibm.
    let z = v * v;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    K_HI[octant][i] - ((v * (s1 + s2) - K_LO[octant][i]) - v)
}

/// [`atan2_nonneg_y`] where `max(y, |x|)` is zero, infinite, NaN, or
/// outside `(2^-1000, 2^1000)`.
#[cold]
fn atan2_edge(y: f64, x: f64) -> f64 {
    if x.is_nan() || y.is_nan() {
        return x + y;
    }
    let ax = x.abs();
    if y == 0.0 && ax == 0.0 {
        return if x.is_sign_negative() { PI } else { 0.0 };
    }
    if y.is_infinite() {
        return if ax.is_infinite() {
            if x < 0.0 { FRAC_3PI_4 } else { FRAC_PI_4 }
        } else {
            FRAC_PI_2
        };
    }
    if ax.is_infinite() {
        return if x < 0.0 { PI } else { 0.0 };
    }
    // Both finite, the larger beyond 2^-1000 or 2^1000: scaled by 2^128 or
    // 2^-128 into the range, exactly (going down, but for a value whose
    // share of the ratio is below the subnormals anyway).
    let scale = if ax.max(y) > 1.0 {
        pow2(-128)
    } else {
        pow2(128)
    };
    atan2_nonneg_y(y * scale, x * scale)
}

#[cfg(test)]
mod tests {
    use super::reduce;

    /// The remainder against mpmath's (300 bits, as hi + lo), where
    /// cancellation is worst below 2^19 and at two ordinary arguments.
    #[test]
    fn reduction_keeps_the_remainder_next_to_multiples_of_pi_2() {
        let cases: [(f64, i32, f64, f64); 5] = [
            (
                321307.9594422229,
                204551,
                -4.429600834596129e-17,
                -2.1557056759137945e-33,
            ),
            (
                413441.44719405076,
                263205,
                2.2756539951781544e-16,
                -3.10993594616373e-33,
            ),
            (
                505574.93494587863,
                321859,
                4.994268073815922e-16,
                -1.022714203845282e-32,
            ),
            (1.0, 1, -0.5707963267948967, 4.9789962505147994e-17),
            (-2.5, -2, 0.6415926535897932, 1.1442377452219664e-17),
        ];
        for (x, n, hi, lo) in cases {
            let (m, y0, y1) = reduce(x);
            assert_eq!(m, n, "{x}");
            // y0 - hi is exact (Sterbenz); the two-part error, relative.
            let error = ((y0 - hi) + (y1 - lo)) / hi;
            assert!(error.abs() < 1e-24, "{x}: relative error {error:e}");
        }
    }
}
