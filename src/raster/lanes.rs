//! Whole-raster passes in vector lanes: the heights' range, their steepest
//! step and the span pyramid's first level. `f32::min` and `max` carry NaN rules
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
/// (`h * 0` is 0 for a finite h and NaN otherwise, so the lanes' sums stay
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
            zero[k] += c[k] * 0.0;
        }
    }
    for &h in rest {
        lo[0] = lower(lo[0], h);
        hi[0] = upper(hi[0], h);
        zero[0] += h * 0.0;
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

/// Fill `out` with the `[min, max]` of each block of 2 x 2 spans over the
/// sample `rows` (two or three, as long as each other; `out` one entry a
/// block): block i holds the samples 2i ..= min(2i + 2, n - 1) of each
/// row. `lo` and `hi` are scratch (the columns' minima and maxima, apart,
/// so that they vectorise).
pub(super) fn block_row(
    rows: &[&[f32]],
    lo: &mut Vec<f32>,
    hi: &mut Vec<f32>,
    out: &mut [[f32; 2]],
) {
    let Some((first, rest)) = rows.split_first() else {
        return;
    };
    lo.clear();
    lo.extend_from_slice(first);
    hi.clear();
    hi.extend_from_slice(first);
    for row in rest {
        for ((l, u), &h) in lo.iter_mut().zip(hi.iter_mut()).zip(row.iter()) {
            (*l, *u) = (lower(*l, h), upper(*u, h));
        }
    }
    // Blocks of three samples start at every even one up to n - 3; with n
    // even, the last block has the last two.
    let full = lo.windows(3).step_by(2).zip(hi.windows(3).step_by(2));
    for (o, (l, u)) in out.iter_mut().zip(full) {
        *o = [
            lower(lower(l[0], l[1]), l[2]),
            upper(upper(u[0], u[1]), u[2]),
        ];
    }
    let n = lo.len();
    if n >= 2
        && n.is_multiple_of(2)
        && let Some(o) = out.get_mut((n - 2) / 2)
    {
        *o = [lower(lo[n - 2], lo[n - 1]), upper(hi[n - 2], hi[n - 1])];
    }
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
                let (mut lo, mut hi) = (Vec::new(), Vec::new());
                let mut out = vec![[f32::NAN; 2]; (n - 1).div_ceil(2)];
                block_row(&[&v, &w, &v], &mut lo, &mut hi, &mut out);
                let want: Vec<[f32; 2]> = (0..(n - 1).div_ceil(2))
                    .map(|i| {
                        let q: Vec<f32> = (2 * i..=(2 * i + 2).min(n - 1))
                            .flat_map(|k| [v[k], w[k]])
                            .collect();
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
