//! The ground of the metric frames, `map` and `geo`: height samples on a
//! regular grid in the planning frame (metres), with bilinear interpolation
//! between them, and the terrain check along a segment.
//!
//! Sample (i, j) (0-based column and row, rows running south) is at frame
//! point `(x0 + i dx, y0 - j dy)`. In `map` the samples are the DEM's cell
//! centres, in the DEM's projected CRS; in `geo` they are the source DEM's
//! window in its own raster indices, which a [`Warp`] maps frame points
//! onto (`src/raster/warp.rs`), and its segments are checked at every point
//! (`src/raster/exact.rs`). Outside the grid the height is that of the
//! nearest edge (lookups clamp), though paths stay inside the planning
//! area, which the grid covers.
//!
//! The check of a segment samples it at most half a spacing apart, both ends
//! included, and holds each sample's height above the bilinear ground to the
//! band. Most segments are decided without reading a sample: the bilinear
//! surface over the span between four samples lies within their minimum and
//! maximum, so a min/max pyramid over those spans bounds the ground under a
//! whole run of samples, and the run is passed (or failed) at once when its
//! altitude clears (or misses) the band over the bound. Those decisions keep
//! a margin of [`clearance::MARGIN`] so the answer is the one sample by
//! sample gives.

use crate::clearance::{self, GroundStep, MARGIN, SegmentClearance};
use rayon::prelude::*;
use std::sync::{Arc, OnceLock};

mod exact;
mod lanes;
mod warp;
pub use warp::{CHORD_TOLERANCE, Warp};

/// Most samples one segment is checked at: a segment this long is not a
/// path in a planning area (whose grid has at most [`crate::terrain::MAX_CELLS`]
/// samples), so the cap only keeps garbage from looping.
const MAX_SAMPLES: f64 = 1e7;

/// Runs of at most this many samples are checked one by one.
const LEAF: usize = 8;

/// Heights on a regular metric grid (see the module's documentation).
///
/// Invariant: `columns >= 2`, `rows >= 2`, `heights.len() == columns *
/// rows`, every height finite.
#[derive(Debug, Clone)]
pub struct Raster {
    origin: [f64; 2],
    spacing: [f64; 2],
    columns: usize,
    rows: usize,
    heights: Vec<f32>,
    min_height: f64,
    max_height: f64,
    /// The last sample's index along x and y, `columns - 1` and `rows - 1`,
    /// and the last span's, `columns - 2` and `rows - 2`.
    last: [f64; 2],
    top: [f64; 2],
    /// The DEM file name the samples came from (what front files record).
    name: String,
    /// Min/max of the spans between samples, built on first use.
    spans: Arc<OnceLock<Spans>>,
    /// `geo`: the samples are the source DEM's (in its raster indices) and
    /// this maps frame points onto them; None: the samples are the frame's.
    warp: Option<Arc<Warp>>,
}

impl Raster {
    /// A raster of `columns` x `rows` `heights` (row-major, first row
    /// northernmost), sample (0, 0) at `origin`, `spacing` apart.
    ///
    /// Errors (as a reason): fewer than 2 x 2 samples, a height count that
    /// does not match, a spacing that is not finite and positive, or a
    /// height that is not finite.
    pub fn new(
        origin: [f64; 2],
        spacing: [f64; 2],
        columns: usize,
        rows: usize,
        heights: Vec<f32>,
    ) -> Result<Raster, String> {
        if columns < 2 || rows < 2 || Some(heights.len()) != columns.checked_mul(rows) {
            return Err(format!(
                "a ground grid needs at least 2 x 2 samples (has {columns} x {rows}, {} heights)",
                heights.len()
            ));
        }
        if !spacing.iter().all(|s| s.is_finite() && *s > 0.0)
            || !origin.iter().all(|o| o.is_finite())
        {
            return Err(format!(
                "the ground grid's origin {origin:?} and spacing {spacing:?} must be finite, the spacing > 0"
            ));
        }
        let Some((min, max)) = lanes::finite_range(&heights) else {
            let h = heights
                .iter()
                .find(|h| !h.is_finite())
                .copied()
                .unwrap_or(f32::NAN);
            return Err(format!("the ground grid holds a height of {h}"));
        };
        Ok(Raster {
            origin,
            spacing,
            columns,
            rows,
            heights,
            min_height: f64::from(min),
            max_height: f64::from(max),
            last: [(columns - 1) as f64, (rows - 1) as f64],
            top: [(columns - 2) as f64, (rows - 2) as f64],
            name: String::new(),
            spans: Arc::default(),
            warp: None,
        })
    }

    /// The same raster, recorded as coming from DEM file `name`.
    pub fn with_name(mut self, name: impl Into<String>) -> Raster {
        self.name = name.into();
        self
    }

    /// The ground of a frame whose points `warp` maps onto this raster's
    /// samples (the `geo` frame's: the source DEM's window in raster
    /// indices, column as x and minus the row as y). Its grid accessors then
    /// describe the frame's grid, its lookups the source's interpolation.
    ///
    /// Errors (as a reason): a spacing other than 1 (the samples are raster
    /// indices, which the exact check relies on).
    pub fn warped(mut self, warp: Warp) -> Result<Raster, String> {
        if self.spacing != [1.0, 1.0] {
            return Err(format!(
                "a warped ground's samples are raster indices, 1 apart, not {:?}",
                self.spacing
            ));
        }
        self.warp = Some(Arc::new(warp));
        Ok(self)
    }

    /// The map from frame points to the samples, if they are not the
    /// frame's own.
    pub fn warp(&self) -> Option<&Warp> {
        self.warp.as_deref()
    }

    /// The DEM file name the samples came from; empty if none.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Frame coordinates of sample (0, 0), the north-west corner sample.
    pub fn origin(&self) -> [f64; 2] {
        self.warp.as_ref().map_or(self.origin, |w| w.origin)
    }

    /// Distance between neighbouring samples `(dx, dy)`, metres.
    pub fn spacing(&self) -> [f64; 2] {
        self.warp
            .as_ref()
            .map_or(self.spacing, |w| [w.spacing, w.spacing])
    }

    /// Samples of the frame's grid along x.
    pub fn columns(&self) -> usize {
        self.warp.as_ref().map_or(self.columns, |w| w.columns)
    }

    /// Samples of the frame's grid along y.
    pub fn rows(&self) -> usize {
        self.warp.as_ref().map_or(self.rows, |w| w.rows)
    }

    /// All heights the lookups interpolate, row-major, first row
    /// northernmost: the frame's samples, or (warped) the source window's.
    pub fn heights(&self) -> &[f32] {
        &self.heights
    }

    /// The area the samples cover, `([x_min, x_max], [y_min, y_max])`.
    pub fn extent(&self) -> ([f64; 2], [f64; 2]) {
        let [x0, y0] = self.origin();
        let [dx, dy] = self.spacing();
        (
            [x0, x0 + (self.columns() - 1) as f64 * dx],
            [y0 - (self.rows() - 1) as f64 * dy, y0],
        )
    }

    pub fn min_height(&self) -> f64 {
        self.min_height
    }

    pub fn max_height(&self) -> f64 {
        self.max_height
    }

    /// Point `p` (`[x, y, z_abs]`, the samples' own coordinates) and the
    /// span holding it.
    #[inline(always)]
    fn spot<const UNIT: bool>(&self, p: [f64; 3]) -> Spot {
        let (i, j) = self.span_of::<UNIT>(p[0], p[1]);
        Spot { p, span: [i, j] }
    }

    /// Fractional sample coordinates of frame point `(x, y)`, clamped into
    /// the grid (NaN clamps to 0). `UNIT`: the spacing is 1 (a warped
    /// raster's, in raster indices), so the division, exact by 1, is left
    /// out: the same value without its latency, three or four of them in
    /// every step of the exact walk.
    #[inline(always)]
    fn grid<const UNIT: bool>(&self, x: f64, y: f64) -> (f64, f64) {
        let (mut u, mut v) = (x - self.origin[0], self.origin[1] - y);
        if !UNIT {
            u /= self.spacing[0];
            v /= self.spacing[1];
        }
        (u.max(0.0).min(self.last[0]), v.max(0.0).min(self.last[1]))
    }

    /// The span (i, j) holding frame point `(x, y)`: between samples i, i + 1
    /// and rows j, j + 1.
    #[inline(always)]
    fn span_of<const UNIT: bool>(&self, x: f64, y: f64) -> (usize, usize) {
        let (u, v) = self.grid::<UNIT>(x, y);
        (span_index(u, self.top[0]), span_index(v, self.top[1]))
    }

    /// The bilinear ground height at frame point `(x, y)`.
    #[inline]
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        match &self.warp {
            None => self.surface_at::<false>(x, y),
            Some(w) => {
                let [u, v] = w.map(x, y);
                self.surface_at::<true>(u, v)
            }
        }
    }

    /// The bilinear height at `(x, y)` in the samples' own coordinates.
    #[inline(always)]
    fn surface_at<const UNIT: bool>(&self, x: f64, y: f64) -> f64 {
        let (u, v) = self.grid::<UNIT>(x, y);
        let (i, j) = (span_index(u, self.top[0]), span_index(v, self.top[1]));
        let (fu, fv) = (u - i as i64 as f64, v - j as i64 as f64);
        // The span's two rows, one bounds check (within the invariant's
        // heights always: i <= columns - 2, j <= rows - 2).
        let k = j * self.columns + i;
        let Some(h) = self.heights.get(k..k + self.columns + 2) else {
            return 0.0;
        };
        let c = self.columns;
        let at = |k: usize| f64::from(h[k]);
        let north = at(0) + fu * (at(1) - at(0));
        let south = at(c) + fu * (at(c + 1) - at(c));
        north + fv * (south - north)
    }

    /// Start loading the samples of [`Raster::height_at`] `(x, y)` into
    /// cache (the two rows; each pair of columns shares a line but at a
    /// line's end).
    #[inline]
    /// Warped: nothing (mapping the point costs more than the wait it
    /// saves over a DEM window the size of a planning area).
    pub fn prefetch(&self, x: f64, y: f64) {
        if self.warp.is_some() {
            return;
        }
        let (i, j) = self.span_of::<false>(x, y);
        for row in [j, j + 1] {
            crate::fastmath::prefetch(self.heights.get(row * self.columns + i));
        }
    }

    /// Build the span pyramid the segment check reads now, on all cores
    /// (it is otherwise built on first use, by one thread, while the
    /// others wait for it). Call it outside the rayon pool's workers.
    pub fn prepare_segment_check(&self) {
        self.spans();
    }

    fn spans(&self) -> &Spans {
        self.spans.get_or_init(|| Spans::new(self))
    }

    /// Number of sample intervals on the segment `a`-`b`: its horizontal
    /// length over half the smaller spacing (the frame's), rounded up, at
    /// least 1.
    fn intervals(&self, a: [f64; 3], b: [f64; 3]) -> usize {
        let [dx, dy] = self.spacing();
        let step = 0.5 * dx.min(dy);
        let n = ((b[0] - a[0]).hypot(b[1] - a[1]) / step).ceil();
        if n.is_nan() {
            1
        } else {
            n.clamp(1.0, MAX_SAMPLES) as usize
        }
    }

    /// Whether every sample of the segment `a`-`b` (`[x, y, z_abs]`,
    /// altitude linear along it) is between `h_min` and `h_max` above the
    /// bilinear ground.
    /// Warped (`geo`), every point of the segment, exactly, against the
    /// source's interpolation (`src/raster/exact.rs`).
    pub fn segment_in_band(&self, a: [f64; 3], b: [f64; 3], h_min: f64, h_max: f64) -> bool {
        if let Some(w) = &self.warp {
            return self.warped_in_band(w, a, b, h_min, h_max);
        }
        let run = Run::new(a, b, self.intervals(a, b));
        let ends = (
            self.spot::<false>(run.at(0)),
            self.spot::<false>(run.at(run.n)),
        );
        self.run_in_band(
            self.spans(),
            &run,
            (0, ends.0),
            (run.n, ends.1),
            [h_min, h_max],
        )
    }

    /// What the span pyramid `spans` says of the straight piece from `p` to
    /// `q` (absolute heights) against the band `h_min..h_max` above the
    /// ground: `Some(true)` when the piece's lowest point over the highest
    /// ground of its box (the spans from `p`'s to `q`'s), and its highest
    /// over the lowest, stay in the band by [`MARGIN`]; `Some(false)` when
    /// the whole piece is out of it by `MARGIN`; `None` when the ground has
    /// to be looked at closer.
    ///
    /// A span index is monotone in its coordinate, so the box's corner spans
    /// are the ends' spans' smaller and larger indices: each end's span is
    /// found once, by whoever made the end, for every box it bounds.
    #[inline(always)]
    fn span_verdict(
        &self,
        spans: &Spans,
        p: &Spot,
        q: &Spot,
        h_min: f64,
        h_max: f64,
    ) -> Option<bool> {
        let order = |a: usize, b: usize| if a <= b { (a, b) } else { (b, a) };
        let ((i0, i1), (j0, j1)) = (order(p.span[0], q.span[0]), order(p.span[1], q.span[1]));
        let (lo, hi) = spans.range(self, i0, i1, j0, j1);
        // One compare (`f64::min` and `max` carry NaN rules, several
        // instructions each; the same for finite values).
        let (z_lo, z_hi) = if p.p[2] <= q.p[2] {
            (p.p[2], q.p[2])
        } else {
            (q.p[2], p.p[2])
        };
        if z_lo - hi - MARGIN >= h_min && z_hi - lo + MARGIN <= h_max {
            return Some(true);
        }
        if z_hi - lo + MARGIN < h_min || z_lo - hi - MARGIN > h_max {
            return Some(false);
        }
        None
    }

    /// Whether samples `k0..=k1` of `run` (`p`, `q`: samples `k0` and `k1`)
    /// are in `band`.
    fn run_in_band(
        &self,
        spans: &Spans,
        run: &Run,
        (k0, p): (usize, Spot),
        (k1, q): (usize, Spot),
        band @ [h_min, h_max]: [f64; 2],
    ) -> bool {
        if k1 - k0 <= LEAF {
            return (k0..=k1).all(|k| {
                let [x, y, z] = run.at(k);
                let agl = z - self.surface_at::<false>(x, y);
                agl >= h_min && agl <= h_max
            });
        }
        if let Some(verdict) = self.span_verdict(spans, &p, &q, h_min, h_max) {
            return verdict;
        }
        let k = k0 + (k1 - k0) / 2;
        let mid = (k, self.spot::<false>(run.at(k)));
        self.run_in_band(spans, run, (k0, p), mid, band)
            && self.run_in_band(spans, run, mid, (k1, q), band)
    }

    /// The lowest and highest height above ground over the samples of the
    /// segment `a`-`b`, and where they are.
    /// Warped (`geo`): over every point of it, as the check sees them.
    pub fn segment_clearance(&self, a: [f64; 3], b: [f64; 3]) -> SegmentClearance {
        if let Some(w) = &self.warp {
            return self.warped_clearance(w, a, b);
        }
        let run = Run::new(a, b, self.intervals(a, b));
        let mut c = SegmentClearance::default();
        for k in 0..=run.n {
            let [x, y, z] = run.at(k);
            c.add(run.t(k), z - self.surface_at::<false>(x, y));
        }
        c
    }

    /// The ground under the segment `a`-`b` as one step per sample, ordered
    /// along it.
    pub fn ground_under(&self, a: [f64; 3], b: [f64; 3]) -> Vec<GroundStep> {
        let run = Run::new(a, b, self.intervals(a, b));
        let half = 0.5 / run.n as f64;
        (0..=run.n)
            .map(|k| {
                let [x, y, _] = run.at(k);
                let t = run.t(k);
                GroundStep {
                    ta: (t - half).max(0.0),
                    tb: (t + half).min(1.0),
                    ground: self.height_at(x, y),
                }
            })
            .collect()
    }
}

/// The span holding a grid coordinate `u` along an axis whose last span
/// is `top` (`n - 2` of `n` samples, as f64): its whole part, at most
/// `top`. `u` is clamped into `[0, n - 1]` already ([`Raster::grid`]), so
/// it is finite and fits in i64, and the whole part of `min(u, top)` is
/// `min(trunc(u), top)` (`top` is whole): the same index as
/// `(u as usize).min(n - 2)`, without `as`'s saturating fix-ups or an
/// integer minimum, which SSE2 has none of for 64 bits.
#[inline(always)]
fn span_index(u: f64, top: f64) -> usize {
    // SAFETY: u is in [0, n - 1] (see above): not NaN, not infinite, and
    // its whole part fits in i64.
    let whole: i64 = unsafe { u.min(top).to_int_unchecked() };
    whole as usize
}

/// A point of a check (`[x, y, z_abs]`, the samples' own coordinates) and
/// the span holding it ([`Raster::span_of`]).
#[derive(Clone, Copy)]
struct Spot {
    p: [f64; 3],
    span: [usize; 2],
}

/// The samples of one segment: `n` intervals, `n + 1` points.
struct Run {
    a: [f64; 3],
    d: [f64; 3],
    b: [f64; 3],
    n: usize,
}

impl Run {
    fn new(a: [f64; 3], b: [f64; 3], n: usize) -> Run {
        Run {
            a,
            d: [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
            b,
            n,
        }
    }

    #[inline(always)]
    fn t(&self, k: usize) -> f64 {
        k as f64 / self.n as f64
    }

    /// Sample k, exact at both ends.
    #[inline(always)]
    fn at(&self, k: usize) -> [f64; 3] {
        if k == self.n {
            return self.b;
        }
        let t = self.t(k);
        [
            self.a[0] + t * self.d[0],
            self.a[1] + t * self.d[1],
            self.a[2] + t * self.d[2],
        ]
    }
}

/// Min/max of the spans between samples, level 0 one span each, every
/// further level 2 x 2 blocks of the one below. Level 0 is not stored: a
/// query that fits it (at most 2 x 2 spans) reads its 3 x 3 samples, and
/// level 1 is made from the samples directly (the walks never ask level 0,
/// which was 8 bytes a sample and most of the pyramid's making).
#[derive(Debug, Clone)]
struct Spans {
    /// `(columns, ranges)` per level from level 1.
    levels: Vec<(usize, Vec<[f32; 2]>)>,
}

impl Spans {
    fn new(r: &Raster) -> Spans {
        let (c, rows) = (r.columns - 1, r.rows - 1);
        let mut levels = Vec::new();
        if c > 1 || rows > 1 {
            let (mut lc, mut lr) = (c.div_ceil(2), rows.div_ceil(2));
            let lines: Vec<&[f32]> = r.heights.chunks_exact(r.columns).collect();
            let mut one = vec![[0.0f32; 2]; lc * lr];
            // Rows of blocks on all cores: each writes its own row, so the
            // pyramid is the same whatever the thread count.
            one.par_chunks_mut(lc).enumerate().for_each_init(
                || (Vec::new(), Vec::new()),
                |(lo, hi), (j, out)| {
                    let end = (2 * j + 2).min(r.rows - 1);
                    lanes::block_row(&lines[2 * j..=end], lo, hi, out);
                },
            );
            levels.push((lc, one));
            while lc > 1 || lr > 1 {
                let next = clearance::merge(&levels[levels.len() - 1].1, lc);
                (lc, lr) = (lc.div_ceil(2), lr.div_ceil(2));
                levels.push((lc, next));
            }
        }
        Spans { levels }
    }

    /// Min and max over spans `i0..=i1` x `j0..=j1` of `r`, from the lowest
    /// level at which they fit in 2 x 2 blocks.
    #[inline(always)]
    fn range(&self, r: &Raster, i0: usize, i1: usize, j0: usize, j1: usize) -> (f64, f64) {
        // Spans lo..=hi, d = hi - lo apart, are in one or two blocks of
        // level k when (hi >> k) - (lo >> k) <= 1. With b = floor(log2 d)
        // (0 for d <= 1) that difference is 1 or 2 at k = b, and 0 or 1 at
        // b + 1, and at least 2 below b: the lowest such level is b, or
        // b + 1 when it is 2. The box's is the larger of its two axes'.
        let fits = |lo: usize, hi: usize| {
            let b = (usize::BITS - (hi - lo).leading_zeros()).saturating_sub(1) as usize;
            b + usize::from((hi >> b) - (lo >> b) > 1)
        };
        let k = fits(i0, i1).max(fits(j0, j1)).min(self.levels.len());
        let (lower, upper) = (lanes::lower, lanes::upper);
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        if k == 0 {
            // Level 0: the samples at the spans' corners.
            for j in j0..=j1 + 1 {
                let first = j * r.columns + i0;
                for &h in r.heights.get(first..first + i1 - i0 + 2).unwrap_or(&[]) {
                    (lo, hi) = (lower(lo, h), upper(hi, h));
                }
            }
            return (f64::from(lo), f64::from(hi));
        }
        let (columns, ranges) = &self.levels[k - 1];
        // At most 2 x 2 blocks; a repeated one changes no min or max.
        let (a0, a1, b0, b1) = (i0 >> k, i1 >> k, j0 >> k, j1 >> k);
        let at = |i: usize, j: usize| {
            ranges
                .get(j * columns + i)
                .copied()
                .unwrap_or([f32::INFINITY, f32::NEG_INFINITY])
        };
        let [p, q, r, s] = [at(a0, b0), at(a1, b0), at(a0, b1), at(a1, b1)];
        // Heights are finite: `<` picks as `f32::min` / `max` would.
        lo = lower(lower(p[0], q[0]), lower(r[0], s[0]));
        hi = upper(upper(p[1], q[1]), upper(r[1], s[1]));
        (f64::from(lo), f64::from(hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3 x 3 grid, 10 m apart, heights 0..8 row by row from the north.
    fn ramp() -> Raster {
        Raster::new(
            [100.0, 200.0],
            [10.0, 10.0],
            3,
            3,
            (0..9).map(|h| h as f32).collect(),
        )
        .unwrap()
    }

    /// The pyramid's range over the spans asked holds the min and max of
    /// the samples at their corners (counted one by one), is exactly that
    /// for a box of at most 2 x 2 spans (read from the samples), and is no
    /// looser than the samples of the box grown by its own size on every
    /// side (the blocks it is read from), on grids of odd and even sizes.
    #[test]
    fn span_ranges_bound_the_samples_min_and_max() {
        let mut state = 5u64;
        let mut next = |n: usize| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) as usize) % n
        };
        for (c, r) in [(2, 2), (3, 2), (2, 5), (17, 9), (64, 33), (40, 40)] {
            let heights: Vec<f32> = (0..c * r)
                .map(|k| ((k * 7919) % 101) as f32 - 3.5)
                .collect();
            let raster = Raster::new([0.0, 0.0], [1.0, 1.0], c, r, heights.clone()).unwrap();
            let range = |i: [usize; 2], j: [usize; 2]| {
                let mut m = (f32::INFINITY, f32::NEG_INFINITY);
                for j in j[0]..=j[1] {
                    for i in i[0]..=i[1] {
                        let h = heights[j * c + i];
                        m = (m.0.min(h), m.1.max(h));
                    }
                }
                (f64::from(m.0), f64::from(m.1))
            };
            for _ in 0..500 {
                let (i0, j0) = (next(c - 1), next(r - 1));
                let (i1, j1) = (i0 + next(c - 1 - i0), j0 + next(r - 1 - j0));
                let exact = range([i0, i1 + 1], [j0, j1 + 1]);
                let got = raster.spans().range(&raster, i0, i1, j0, j1);
                let what = format!("{c} x {r}: {i0}..{i1}, {j0}..{j1}");
                assert!(got.0 <= exact.0 && got.1 >= exact.1, "{what}");
                if i1 - i0 <= 1 && j1 - j0 <= 1 {
                    assert_eq!(got, exact, "{what}");
                }
                let g = 2 * (i1 - i0).max(j1 - j0) + 2;
                let grown = range(
                    [i0.saturating_sub(g), (i1 + 1 + g).min(c - 1)],
                    [j0.saturating_sub(g), (j1 + 1 + g).min(r - 1)],
                );
                assert!(got.0 >= grown.0 && got.1 <= grown.1, "{what}");
            }
        }
    }

    #[test]
    fn bilinear_heights_worked_by_hand() {
        let r = ramp();
        // Samples themselves.
        assert_eq!(r.height_at(100.0, 200.0), 0.0);
        assert_eq!(r.height_at(120.0, 180.0), 8.0);
        assert_eq!(r.height_at(110.0, 190.0), 4.0);
        // Half way east between 0 and 1, half way south between rows 0 and 1:
        // (0 + 1 + 3 + 4) / 4 = 2.
        assert_eq!(r.height_at(105.0, 195.0), 2.0);
        // A quarter east of sample (1, 1): 4 + 0.25 = 4.25.
        assert_eq!(r.height_at(112.5, 190.0), 4.25);
        // Outside clamps to the edge: far north-west is sample (0, 0).
        assert_eq!(r.height_at(-1e6, 1e6), 0.0);
        assert_eq!(r.height_at(f64::NAN, f64::NAN), 0.0);
        assert_eq!(r.extent(), ([100.0, 120.0], [180.0, 200.0]));
    }

    #[test]
    fn a_segment_dipping_between_samples_fails() {
        // Flat ground at 0 with one 50 m spike at the centre sample of a
        // 5 x 5 grid 10 m apart; a segment at 40 m across it passes over the
        // spike's edges but not its top.
        let mut h = vec![0.0f32; 25];
        h[12] = 50.0;
        let r = Raster::new([0.0, 40.0], [10.0, 10.0], 5, 5, h).unwrap();
        let (a, b) = ([0.0, 20.0, 40.0], [40.0, 20.0, 40.0]);
        assert!(!r.segment_in_band(a, b, 0.0, 100.0));
        let c = r.segment_clearance(a, b);
        assert_eq!(c.min, -10.0);
        assert_eq!(c.min_t, 0.5);
        // Parallel, one row north: ground 0 there, clear.
        assert!(r.segment_in_band([0.0, 30.0, 40.0], [40.0, 30.0, 40.0], 0.0, 100.0));
        // Half a spacing north of the spike's row, the ground at x = 20 is
        // 25 m: 40 m up clears it by 15, not by 20.
        assert!(r.segment_in_band([0.0, 25.0, 40.0], [40.0, 25.0, 40.0], 15.0, 100.0));
        assert!(!r.segment_in_band([0.0, 25.0, 40.0], [40.0, 25.0, 40.0], 15.5, 100.0));
    }

    #[test]
    fn the_pyramid_decides_as_every_sample_does() {
        // A rough 40 x 30 surface; many random segments, checked by the
        // pruned walk and by every sample.
        let (c, r) = (40, 30);
        let heights: Vec<f32> = (0..c * r)
            .map(|k| {
                let (i, j) = ((k % c) as f32, (k / c) as f32);
                50.0 + 30.0 * (i * 0.7).sin() * (j * 0.4).cos() + ((k * 7919) % 13) as f32
            })
            .collect();
        let raster = Raster::new([0.0, 290.0], [10.0, 10.0], c, r, heights).unwrap();
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut passes, mut fails) = (0, 0);
        for _ in 0..4000 {
            let a = [next() * 390.0, next() * 290.0, 60.0 + next() * 100.0];
            let b = [next() * 390.0, next() * 290.0, 60.0 + next() * 100.0];
            let (lo, hi) = (next() * 40.0, 60.0 + next() * 80.0);
            let n = raster.intervals(a, b);
            let run = Run::new(a, b, n);
            let every = (0..=n).all(|k| {
                let [x, y, z] = run.at(k);
                let agl = z - raster.height_at(x, y);
                agl >= lo && agl <= hi
            });
            assert_eq!(
                raster.segment_in_band(a, b, lo, hi),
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

    #[test]
    fn samples_are_at_most_half_a_spacing_apart() {
        let r = ramp();
        // 20 m at 5 m steps: 4 intervals; 21 m: 5.
        assert_eq!(r.intervals([100.0, 200.0, 0.0], [120.0, 200.0, 0.0]), 4);
        assert_eq!(r.intervals([100.0, 200.0, 0.0], [121.0, 200.0, 0.0]), 5);
        assert_eq!(r.intervals([1.0, 1.0, 0.0], [1.0, 1.0, 9.0]), 1);
    }

    #[test]
    fn bad_grids_are_refused() {
        assert!(Raster::new([0.0, 0.0], [1.0, 1.0], 1, 3, vec![0.0; 3]).is_err());
        assert!(Raster::new([0.0, 0.0], [1.0, 1.0], 2, 2, vec![0.0; 3]).is_err());
        assert!(Raster::new([0.0, 0.0], [0.0, 1.0], 2, 2, vec![0.0; 4]).is_err());
        assert!(Raster::new([0.0, 0.0], [1.0, 1.0], 2, 2, vec![0.0, 1.0, f32::NAN, 2.0]).is_err());
    }
}
