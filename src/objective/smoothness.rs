//! F4, smoothness (eq. F4): the mean turn between consecutive segments.

use super::{Inputs, Objective, is_zero, norm, sub};

/// F4, the smoothness objective.
pub struct Smoothness;

impl Objective for Smoothness {
    fn key(&self) -> &'static str {
        "F4"
    }

    fn name(&self) -> &'static str {
        "smooth"
    }

    fn evaluate(&self, x: &Inputs) -> f64 {
        smoothness_cost(x.abs)
    }
}

/// Angle between two vectors, `atan2(|a x b|, a . b)`, in `[0, pi]`. The
/// norm is `+0` or positive, so [`crate::fastmath::atan2_nonneg_y`] serves
/// (within an ulp of std's atan2); F4's two paths both come here, so they
/// agree to the bit. Always inlined: as a call it takes its arrays through
/// memory, and its 16-byte loads of the caller's 8- and 16-byte stores
/// miss store forwarding (F4 took 2.4x as long on christmas-4's front).
#[inline(always)]
pub fn angle_between(a: [f64; 3], b: [f64; 3]) -> f64 {
    let (y, x) = turn_arguments(a, b);
    crate::fastmath::atan2_nonneg_y(y, x)
}

/// `(|a x b|, a . b)`, the arguments of [`angle_between`]'s atan2.
#[inline(always)]
pub(crate) fn turn_arguments(a: [f64; 3], b: [f64; 3]) -> (f64, f64) {
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    (norm(c), a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
}

/// Turns gathered by [`length_and_smoothness`] for one batch of arctangents.
pub(crate) const TURNS: usize = 16;

/// `sum` plus the angles `atan2(ys[k], xs[k])`, added one by one in
/// order: the same bits as adding [`angle_between`] of each pair in turn.
#[inline(always)]
pub(crate) fn add_turns(sum: f64, ys: &[f64], xs: &[f64]) -> f64 {
    let mut angles = [0.0; TURNS];
    let angles = &mut angles[..ys.len()];
    crate::fastmath::atan2_nonneg_y_slice(ys, xs, angles);
    angles.iter().fold(sum, |sum, a| sum + a)
}

/// F4, eq. (F4): mean of `|eta| / pi` over the interior points. A zero-length
/// segment is skipped in favour of the nearest non-zero one before / after;
/// where there is none, that point does not turn.
pub fn smoothness_cost(abs: &[[f64; 3]]) -> f64 {
    let n = abs.len().saturating_sub(2);
    if n == 0 {
        return 0.0;
    }
    let seg = |k: usize| sub(abs[k + 1], abs[k]);
    let mut sum = 0.0;
    // The last non-zero segment before point j, and the index of the first
    // non-zero one from j on (n + 1: none); both only move forward, so the
    // whole pass is linear in n however many segments are zero.
    let mut incoming = None;
    let mut next = 0;
    for j in 1..=n {
        let before = seg(j - 1);
        if !is_zero(before) {
            incoming = Some(before);
        }
        if next < j {
            next = j;
            while next <= n && is_zero(seg(next)) {
                next += 1;
            }
        }
        if let (Some(a), true) = (incoming, next <= n) {
            sum += angle_between(a, seg(next));
        }
    }
    sum / (n as f64 * std::f64::consts::PI)
}
