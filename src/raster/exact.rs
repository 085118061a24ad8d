//! The terrain check of a warped raster (the `geo` frame's ground): every
//! point of a segment, not samples, against the source's bilinear surface.
//!
//! A frame segment is cut into pieces no longer than [`Warp::piece`]; each
//! piece is the straight segment (a chord) between its ends' surface
//! points, altitude linear along it. Along a chord inside one span the
//! bilinear ground is a quadratic in the parameter, so the height above
//! ground between two crossings of the sample lines is decided by its ends
//! and its one extremum. Runs of a chord are first bounded by the span
//! pyramid, as the sampled check does.
//!
//! A warped raster's samples are 1 apart (raster indices, which
//! [`Raster::warped`] holds to), so lengths in samples are the chord's own
//! and nothing here divides by the spacing: the same values, without the
//! divisions' latency.

use super::{LEAF, Raster, Spans, Spot, Warp};
use crate::clearance::SegmentClearance;

/// Most pieces one segment is cut into (garbage only: see `MAX_SAMPLES`).
const MAX_PIECES: f64 = 1e6;

/// Chords of at most this many spans that the span pyramid does not
/// settle are walked span by span (and [`Raster::walk_all`] walks runs
/// this long).
const LEAF_SPANS: f64 = (LEAF / 2) as f64;

/// Most crossings of the sample lines a walked run can have (a run of
/// [`LEAF_SPANS`] spans crosses at most `2 LEAF_SPANS + 2`).
const CROSSINGS: usize = 4 * LEAF / 2 + 4;

/// A chord: `a` + t `d`, t in [0, 1], in the samples' coordinates.
#[derive(Clone, Copy)]
struct Chord {
    a: [f64; 3],
    d: [f64; 3],
}

impl Chord {
    fn new(a: [f64; 3], b: [f64; 3]) -> Chord {
        Chord {
            a,
            d: [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
        }
    }

    #[inline(always)]
    fn at(&self, t: f64) -> [f64; 3] {
        std::array::from_fn(|c| self.a[c] + t * self.d[c])
    }
}

impl Raster {
    /// How many pieces the frame segment `a`-`b` is cut into.
    fn pieces(w: &Warp, a: [f64; 3], b: [f64; 3]) -> usize {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let square = dx * dx + dy * dy;
        // Most segments are one piece: no square root for them.
        if square <= w.piece() * w.piece() {
            return 1;
        }
        let n = (square.sqrt() / w.piece()).ceil();
        if n.is_nan() || n < 1.0 {
            1
        } else {
            n.min(MAX_PIECES) as usize
        }
    }

    /// The chords of the `n` pieces of the frame segment `a`-`b`, in order:
    /// each between its ends' surface points (the first piece starts at `a`,
    /// the last ends at `b`, exactly). Each end is mapped once, for both
    /// pieces it joins.
    fn chords(w: &Warp, a: [f64; 3], b: [f64; 3], n: usize) -> impl Iterator<Item = Chord> {
        let lift = move |k: usize| {
            let t = k as f64 / n as f64;
            let p: [f64; 3] = if k == 0 {
                a
            } else if k == n {
                b
            } else {
                std::array::from_fn(|c| a[c] + t * (b[c] - a[c]))
            };
            let [u, v] = w.map(p[0], p[1]);
            [u, v, p[2]]
        };
        let mut end = lift(0);
        (1..=n).map(move |k| {
            let start = end;
            end = lift(k);
            Chord::new(start, end)
        })
    }

    /// Whether every point of the frame segment `a`-`b` is between `h_min`
    /// and `h_max` above the source's bilinear ground, along the chords of
    /// its pieces.
    pub(super) fn warped_in_band(
        &self,
        w: &Warp,
        a: [f64; 3],
        b: [f64; 3],
        h_min: f64,
        h_max: f64,
    ) -> bool {
        let n = Self::pieces(w, a, b);
        let spans = self.spans();
        Self::chords(w, a, b, n).all(|c| self.whole_chord_in_band(spans, &c, [h_min, h_max]))
    }

    /// The lowest and highest height above ground over every point of the
    /// frame segment `a`-`b` (its pieces' chords), and where they are.
    pub(super) fn warped_clearance(&self, w: &Warp, a: [f64; 3], b: [f64; 3]) -> SegmentClearance {
        let n = Self::pieces(w, a, b);
        let mut out = SegmentClearance::default();
        for (k, c) in Self::chords(w, a, b, n).enumerate() {
            self.walk_all(&c, |t, agl| {
                out.add((k as f64 + t) / n as f64, agl);
                true
            });
        }
        out
    }

    /// [`Raster::walk`] over the whole chord `c`, in runs of at most
    /// [`LEAF_SPANS`] spans.
    fn walk_all(&self, c: &Chord, mut visit: impl FnMut(f64, f64) -> bool) -> bool {
        let spans = c.d[0].hypot(c.d[1]);
        let m = (spans / LEAF_SPANS).ceil();
        let m = if m.is_nan() || m < 1.0 {
            1
        } else {
            m.min(MAX_PIECES) as usize
        };
        (0..m).all(|i| {
            let t1 = if i + 1 == m {
                1.0
            } else {
                (i + 1) as f64 / m as f64
            };
            self.walk(c, i as f64 / m as f64, t1, &mut visit)
        })
    }

    /// [`Raster::warped_in_band`] of one whole chord.
    fn whole_chord_in_band(&self, spans: &Spans, c: &Chord, band: [f64; 2]) -> bool {
        let end = |t: f64| (t, self.spot::<true>(c.at(t)));
        self.chord_in_band(spans, c, end(0.0), end(1.0), band)
    }

    /// [`Raster::warped_in_band`] of the run from `(t0, p)` to `(t1, q)` of
    /// one chord (`p`, `q` its points at `t0`, `t1`) against `band`, the
    /// lowest and highest height above ground.
    fn chord_in_band(
        &self,
        spans: &Spans,
        c: &Chord,
        (t0, p): (f64, Spot),
        (t1, q): (f64, Spot),
        band: [f64; 2],
    ) -> bool {
        if let Some(verdict) = self.span_verdict(spans, &p, &q, band[0], band[1]) {
            return verdict;
        }
        let (du, dv) = (q.p[0] - p.p[0], q.p[1] - p.p[1]);
        let square = du * du + dv * dv;
        if square.is_nan() || square <= LEAF_SPANS * LEAF_SPANS {
            return self.walk_in_band(c, t0, t1, band);
        }
        let t = 0.5 * (t0 + t1);
        let mid = (t, self.spot::<true>(c.at(t)));
        self.chord_in_band(spans, c, (t0, p), mid, band)
            && self.chord_in_band(spans, c, mid, (t1, q), band)
    }

    /// [`Raster::walk`] of the run `t0..t1` of `c` against `band`: out of
    /// line, so the recursion above, which the pyramid mostly settles,
    /// keeps a small frame.
    #[inline(never)]
    fn walk_in_band(&self, c: &Chord, t0: f64, t1: f64, [h_min, h_max]: [f64; 2]) -> bool {
        self.walk(c, t0, t1, |_, agl| agl >= h_min && agl <= h_max)
    }

    /// Visit the run `t0..t1` of chord `c` span by span: `visit(t, agl)` at
    /// its ends, at every crossing of a sample line (where the bilinear
    /// pieces meet) and at each piece's extremum, which together hold its
    /// lowest and highest height above ground. Stops at the first `false`.
    fn walk(&self, c: &Chord, t0: f64, t1: f64, mut visit: impl FnMut(f64, f64) -> bool) -> bool {
        let agl = |t: f64| {
            let [x, y, z] = c.at(t);
            z - self.surface_at::<true>(x, y)
        };
        // Crossings of the sample lines x = origin + k dx (axis 0) and
        // y = origin - k dy (axis 1), in grid units: each axis's in
        // ascending t (they run the other way when the chord's coordinate
        // falls), then the two merged.
        let mut axes = [[0.0f64; CROSSINGS]; 2];
        let mut counts = [0usize; 2];
        for axis in 0..2 {
            let unit = |t: f64| {
                let p = c.at(t);
                if axis == 0 {
                    p[0] - self.origin[0]
                } else {
                    self.origin[1] - p[1]
                }
            };
            let (g0, g1) = (unit(t0), unit(t1));
            let (lo, hi) = (g0.min(g1), g0.max(g1));
            let mut k = lo.floor() + 1.0;
            let mut m = 0;
            while k < hi && counts[0] + m < CROSSINGS {
                axes[axis][m] = t0 + (k - g0) / (g1 - g0) * (t1 - t0);
                m += 1;
                k += 1.0;
            }
            if g1 < g0 {
                axes[axis][..m].reverse();
            }
            counts[axis] = m;
        }
        let mut ts = [0.0f64; CROSSINGS + 2];
        ts[0] = t0;
        let (xs, ys) = (&axes[0][..counts[0]], &axes[1][..counts[1]]);
        let (mut i, mut j, mut n) = (0, 0, 1);
        while i < xs.len() || j < ys.len() {
            let take_x = j == ys.len() || (i < xs.len() && xs[i] <= ys[j]);
            ts[n] = if take_x { xs[i] } else { ys[j] };
            (i, j) = if take_x { (i + 1, j) } else { (i, j + 1) };
            n += 1;
        }
        ts[n] = t1;
        n += 1;
        let ts = &ts[..n];
        let mut fa = agl(ts[0]);
        if !visit(ts[0], fa) {
            return false;
        }
        for w in ts.windows(2) {
            let (ta, tb) = (w[0], w[1]);
            let (fm, fb) = (agl(0.5 * (ta + tb)), agl(tb));
            // f(s) = fa + b s + q s^2 over s in [0, 1].
            let q = 2.0 * (fa - 2.0 * fm + fb);
            let b = fb - fa - q;
            // The extremum s = -b / 2q is inside (0, 1) when -b lies
            // strictly between 0 and 2q: no division for the many that
            // are not.
            let (nb, q2) = (-b, 2.0 * q);
            let inside = if q > 0.0 {
                nb > 0.0 && nb < q2
            } else {
                q < 0.0 && nb < 0.0 && nb > q2
            };
            if inside {
                let s = nb / q2;
                if s > 0.0 && s < 1.0 {
                    let t = ta + s * (tb - ta);
                    if !visit(t, agl(t)) {
                        return false;
                    }
                }
            }
            if !visit(tb, fb) {
                return false;
            }
            fa = fb;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rough 30 x 20 surface in unit cells, origin (0, 0).
    fn rough() -> Raster {
        let (c, r) = (30, 20);
        let heights: Vec<f32> = (0..c * r)
            .map(|k| {
                let (i, j) = ((k % c) as f32, (k / c) as f32);
                40.0 + 25.0 * (i * 0.9).sin() * (j * 0.5).cos() + ((k * 7919) % 11) as f32
            })
            .collect();
        Raster::new([0.0, 0.0], [1.0, 1.0], c, r, heights).unwrap()
    }

    /// The walk's lowest and highest height above ground along a chord are
    /// those of a dense sampling (1e-4 of a span apart), to the quadratic's
    /// change over one such step.
    #[test]
    fn the_walk_finds_the_extremes_of_dense_sampling() {
        let r = rough();
        let mut state = 99u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            let a = [
                1.0 + next() * 27.0,
                -(1.0 + next() * 17.0),
                80.0 + next() * 20.0,
            ];
            let ang = next() * std::f64::consts::TAU;
            let len = next() * LEAF_SPANS;
            let b = [
                a[0] + len * ang.cos(),
                a[1] + len * ang.sin(),
                80.0 + next() * 20.0,
            ];
            let c = Chord::new(a, b);
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            r.walk(&c, 0.0, 1.0, |_, h| {
                lo = lo.min(h);
                hi = hi.max(h);
                true
            });
            let n = 40_000;
            let (mut dlo, mut dhi) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..=n {
                let [x, y, z] = c.at(k as f64 / n as f64);
                let h = z - r.surface_at::<true>(x, y);
                dlo = dlo.min(h);
                dhi = dhi.max(h);
            }
            // Dense samples are never beyond the walk's extremes, and come
            // within a step's change of them.
            assert!(dlo >= lo - 1e-9 && dhi <= hi + 1e-9, "{a:?} {b:?}");
            assert!(
                dlo - lo < 1e-2 && hi - dhi < 1e-2,
                "{a:?} {b:?}: {lo} {dlo} {hi} {dhi}"
            );
        }
    }

    /// The pruned check decides as the walk of the whole chord does.
    #[test]
    fn the_pruned_chord_check_is_the_walk() {
        let r = rough();
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut passes, mut fails) = (0, 0);
        for _ in 0..3000 {
            let a = [next() * 29.0, -next() * 19.0, 70.0 + next() * 60.0];
            let b = [next() * 29.0, -next() * 19.0, 70.0 + next() * 60.0];
            let (lo, hi) = (next() * 30.0, 50.0 + next() * 60.0);
            let c = Chord::new(a, b);
            let every = r.walk_all(&c, |_, h| h >= lo && h <= hi);
            assert_eq!(
                r.whole_chord_in_band(r.spans(), &c, [lo, hi]),
                every,
                "{a:?} {b:?} {lo} {hi}"
            );
            if every { passes += 1 } else { fails += 1 }
        }
        assert!(
            passes > 200 && fails > 200,
            "{passes} passes, {fails} fails"
        );
    }
}
