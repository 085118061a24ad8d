//! Whole-raster passes in vector lanes: the heights' range, their steepest
//! step and the span pyramid's base. `f32::min` and `max` carry NaN rules
//! that keep a loop scalar; over finite heights a compare-select picks the
//! same value, and eight independent lanes let the compiler use vector
//! instructions (the range of a 1.4 M-sample window took 13 instructions a
//! sample).

/// Lanes per pass.
const LANES: usize = 8;

/// The smaller of two finite values, as `f32::min` gives it.
#[inline(always)]
pub(super) fn lower(a: f32, b: f32) -> f32 {
    if b < a { b } else { a }
}

/// The larger of two finite values, as `f32::max` gives it.
#[inline(always)]
pub(super) fn upper(a: f32, b: f32) -> f32 {
    if b > a { b } else { a }
}

/// The lowest and highest of `v`, or None if one of them is not finite
/// (`h - h` is 0 for a finite h and NaN otherwise, so the lanes' sums stay
/// 0 exactly when every height is finite). Empty: None.
pub(super) fn finite_range(v: &[f32]) -> Option<(f32, f32)> {
    let (mut lo, mut hi, mut zero) = (
        [f32::INFINITY; LANES],
        [f32::NEG_INFINITY; LANES],
        [0.0f32; LANES],
    );
    let chunks = v.chunks_exact(LANES);
    let rest = chunks.remainder();
    for c in chunks {
        for k in 0..LANES {
            lo[k] = lower(lo[k], c[k]);
            hi[k] = upper(hi[k], c[k]);
            zero[k] += c[k] - c[k];
        }
    }
    for &h in rest {
        lo[0] = lower(lo[0], h);
        hi[0] = upper(hi[0], h);
        zero[0] += h - h;
    }
    let finite = zero.iter().all(|&z| z == 0.0) && !v.is_empty();
    finite.then(|| {
        (
            lo.into_iter().fold(f32::INFINITY, lower),
            hi.into_iter().fold(f32::NEG_INFINITY, upper),
        )
    })
}

/// The largest `|b[k] - a[k]|` (0 for none), over finite values.
pub(super) fn max_step(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut m = [0.0f32; LANES];
    for (p, q) in a.chunks_exact(LANES).zip(b.chunks_exact(LANES)) {
        for k in 0..LANES {
            m[k] = upper(m[k], (q[k] - p[k]).abs());
        }
    }
    let tail = n - n % LANES;
    let rest = a[tail..]
        .iter()
        .zip(&b[tail..])
        .fold(0.0f32, |g, (p, q)| upper(g, (q - p).abs()));
    m.into_iter().fold(rest, upper)
}

/// Append to `out` the `[min, max]` of each span between the sample rows
/// `top` and `bottom` (as long as each other): `top.len() - 1` spans, each
/// of the four samples at its corners. `column` is scratch.
pub(super) fn span_row(
    top: &[f32],
    bottom: &[f32],
    column: &mut Vec<[f32; 2]>,
    out: &mut Vec<[f32; 2]>,
) {
    column.clear();
    column.extend(
        top.iter()
            .zip(bottom)
            .map(|(&a, &b)| [lower(a, b), upper(a, b)]),
    );
    out.extend(
        column
            .iter()
            .zip(&column[1..])
            .map(|(p, q)| [lower(p[0], q[0]), upper(p[1], q[1])]),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each pass against a plain scalar fold, over lengths around the lanes.
    #[test]
    fn lanes_give_the_scalar_answers() {
        for n in [1usize, 2, 7, 8, 9, 17, 100] {
            let v: Vec<f32> = (0..n).map(|k| ((k * 7919) % 97) as f32 - 40.5).collect();
            let w: Vec<f32> = (0..n).map(|k| ((k * 104729) % 89) as f32 * 0.25).collect();
            let lo = v.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = v.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            assert_eq!(finite_range(&v), Some((lo, hi)), "{n}");
            let step = v
                .iter()
                .zip(&w)
                .fold(0.0f32, |g, (a, b)| g.max((b - a).abs()));
            assert_eq!(max_step(&v, &w), step, "{n}");
            if n > 1 {
                let (mut col, mut out) = (Vec::new(), Vec::new());
                span_row(&v, &w, &mut col, &mut out);
                let want: Vec<[f32; 2]> = (0..n - 1)
                    .map(|i| {
                        let q = [v[i], v[i + 1], w[i], w[i + 1]];
                        [
                            q.iter().copied().fold(f32::INFINITY, f32::min),
                            q.iter().copied().fold(f32::NEG_INFINITY, f32::max),
                        ]
                    })
                    .collect();
                assert_eq!(out, want, "{n}");
            }
        }
        let mut v = vec![1.0f32; 20];
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            for at in [0, 9, 19] {
                v[at] = bad;
                assert_eq!(finite_range(&v), None, "{bad} at {at}");
                v[at] = 1.0;
            }
        }
        assert_eq!(finite_range(&[]), None);
    }
}
