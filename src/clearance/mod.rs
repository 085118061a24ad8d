//! The ground under a straight segment of a path in the `grid` frame: which
//! raster cells its horizontal projection crosses, how high above each cell
//! it flies, and the min/max pyramid that decides most of that without
//! reading the cells.
//!
//! The ground model is the planner's own ([`crate::terrain::Dem::height_at`]): the height at
//! `(x, y)` is the cell at `(round(x), round(y))`, so cell `(c, r)` (0-based)
//! is a flat-topped square over `x` in `[c + 0.5, c + 1.5]`, `y` in
//! `[r + 0.5, r + 1.5]`, and the raster's edge cells reach out to infinity
//! (lookups clamp). Squares are taken closed: a segment that runs along a
//! cell boundary, or touches a corner, is checked against every cell that
//! meets it, the higher ground included (a cliff edge counts as the cliff).
//! The altitude above sea level is linear along the segment, so over one
//! cell the height above ground is linear too and its extremes are at the
//! two points where the segment enters and leaves the cell: checking those
//! against the cell's height is exact, not sampled.
//!
//! [`Pyramid`] holds, for levels k = 1, 2, .. , the minimum and maximum
//! height of each block of 2^k x 2^k cells. A walk ([`walk`]) starts at a
//! level whose blocks are a fraction of the segment's size and goes down
//! only into blocks the [`Visitor`] cannot decide from their range: for the
//! band check ([`BandCheck`]), a block is
//! passed when the segment's altitude over it stays within `[max ground +
//! h_min, min ground + h_max]`, and failed when it is entirely below `min
//! ground + h_min` or above `max ground + h_max`. Those tests keep a margin
//! of [`MARGIN`] over the rounding of the interpolated altitude, so a walk
//! decides exactly as the same walk down to every cell would.

/// A raster of ground heights, row by row, as a walk reads it: the
/// cells of a `grid` DEM ([`crate::terrain::Dem::ground`]).
#[derive(Debug, Clone, Copy)]
pub struct Heights<'a> {
    pub values: &'a [f32],
    pub columns: usize,
    pub rows: usize,
}

/// Rounding allowance (metres) in block decisions. The altitude interpolated
/// at a point is off by a few ulps of the altitude, below 1e-9 m for any
/// altitude under 1e6 m, so a block decided with this margin would be
/// decided the same way cell by cell.
pub const MARGIN: f64 = 1e-6;

/// Per-block minimum and maximum heights of a DEM, levels 1 (2 x 2 cells)
/// up to a single block over the whole raster.
#[derive(Debug, Clone, Default)]
pub struct Pyramid {
    /// `levels[k - 1]` is level k.
    levels: Vec<Level>,
    /// `[columns, rows]` of every level, level 0 (the cells) first.
    dims: Vec<[usize; 2]>,
}

#[derive(Debug, Clone)]
struct Level {
    columns: usize,
    rows: usize,
    /// `[min, max]` of each block, row-major.
    range: Vec<[f32; 2]>,
}

/// The `[min, max]` of the 2 x 2 blocks of a `c`-column grid of ranges,
/// row-major (a last odd row or column makes blocks of one or two).
pub(crate) fn merge(cells: &[[f32; 2]], c: usize) -> Vec<[f32; 2]> {
    let nc = c.div_ceil(2);
    let join = |p: [f32; 2], q: [f32; 2]| {
        [
            if q[0] < p[0] { q[0] } else { p[0] },
            if q[1] > p[1] { q[1] } else { p[1] },
        ]
    };
    let mut out = Vec::with_capacity(nc * cells.len().div_ceil(2 * c));
    for pair in cells.chunks(2 * c) {
        let (first, second) = pair.split_at(c.min(pair.len()));
        // Rows first (the second may be missing), then column pairs.
        let rows: Vec<[f32; 2]> = if second.is_empty() {
            first.to_vec()
        } else {
            first
                .iter()
                .zip(second)
                .map(|(&p, &q)| join(p, q))
                .collect()
        };
        let mut columns = rows.chunks_exact(2);
        out.extend(columns.by_ref().map(|w| join(w[0], w[1])));
        out.extend(columns.remainder().iter().copied());
    }
    out
}

impl Pyramid {
    /// The pyramid of a `columns` x `rows` raster of (sanitised) `heights`.
    pub fn new(heights: &[f32], columns: usize, rows: usize) -> Pyramid {
        let mut levels: Vec<Level> = Vec::new();
        let (mut c, mut r) = (columns, rows);
        while c > 1 || r > 1 {
            let range = match levels.last() {
                None => merge(&heights.iter().map(|&h| [h, h]).collect::<Vec<_>>(), c),
                Some(below) => merge(&below.range, c),
            };
            (c, r) = (c.div_ceil(2), r.div_ceil(2));
            levels.push(Level {
                columns: c,
                rows: r,
                range,
            });
        }
        let dims = std::iter::once([columns, rows])
            .chain(levels.iter().map(|l| [l.columns, l.rows]))
            .collect();
        Pyramid { levels, dims }
    }
}

/// What a [`Visitor`] wants done with a block of the pyramid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Visit {
    /// Nothing under this block can matter: do not look inside.
    Skip,
    /// Look at its four quarters.
    Descend,
    /// Stop the walk: the answer is known.
    Stop,
}

/// Decides, block by block and cell by cell, what a walk along a segment
/// looks at.
pub trait Visitor {
    /// A block over whose part of the segment the height above ground lies
    /// in `[lo, hi]` (to within [`MARGIN`]).
    fn block(&mut self, lo: f64, hi: f64) -> Visit;
    /// A cell of ground height `ground` under the part `ta..tb` of the
    /// segment (parameter 0 at its start, 1 at its end), where the segment's
    /// altitudes above sea level are `za` and `zb`; false stops the walk.
    fn cell(&mut self, ta: f64, tb: f64, za: f64, zb: f64, ground: f64) -> bool;
}

/// A segment from `a` to `b` (`[x, y, z_abs]`, grid frame) in cell
/// coordinates `u = x - 0.5`, `v = y - 0.5`, where cell `(c, r)` covers
/// `[c, c + 1] x [r, r + 1]`.
struct Ray {
    u: Axis,
    v: Axis,
    z0: f64,
    z1: f64,
    dz: f64,
}

/// One horizontal axis of a [`Ray`].
struct Axis {
    start: f64,
    /// `1 / (end - start)`, finite unless the segment does not move along
    /// this axis.
    inv: f64,
    /// The segment moves towards larger coordinates.
    up: bool,
    /// The segment moves along this axis at all.
    moves: bool,
}

/// Parameters where a ray enters and leaves a slab `[lo, hi]` of one axis
/// (infinite for an axis it does not move along; `enter > leave`: never in it).
#[derive(Clone, Copy)]
struct Slab {
    enter: f64,
    leave: f64,
}

impl Axis {
    fn new(start: f64, end: f64) -> Axis {
        let inv = 1.0 / (end - start);
        Axis {
            start,
            inv,
            up: end > start,
            moves: inv.is_finite(),
        }
    }

    /// Parameter where the ray crosses coordinate `c` (the one formula for
    /// every boundary, so neighbours agree to the bit).
    #[inline(always)]
    fn at(&self, c: f64) -> f64 {
        (c - self.start) * self.inv
    }

    /// The slab `[lo, hi]` (bounds may be infinite).
    #[inline(always)]
    fn slab(&self, lo: f64, hi: f64) -> Slab {
        if self.moves {
            let (a, b) = (self.at(lo), self.at(hi));
            if self.up {
                Slab { enter: a, leave: b }
            } else {
                Slab { enter: b, leave: a }
            }
        } else if lo <= self.start && self.start <= hi {
            Slab {
                enter: f64::NEG_INFINITY,
                leave: f64::INFINITY,
            }
        } else {
            EMPTY
        }
    }

    /// Where the ray leaves block `i` (of `n`) of level `k` along this axis:
    /// infinite past the raster's edge or if it does not move along it.
    #[inline(always)]
    fn exit(&self, i: usize, k: usize, n: usize) -> f64 {
        let edge = i + usize::from(self.up);
        if !self.moves || edge == 0 || edge >= n {
            f64::INFINITY
        } else {
            self.at((edge << k) as f64)
        }
    }

    /// The half of block `i` (of level `k + 1`) the ray is in just after
    /// `t` along this axis, among the `n` blocks of level `k`, and where the
    /// ray leaves that half (given `leave`, where it leaves the block). None
    /// if the ray is on the middle line at `t` (a tie).
    #[inline(always)]
    fn quarter(&self, i: usize, k: usize, n: usize, t: f64, leave: f64) -> Option<(usize, f64)> {
        let first = 2 * i;
        if first + 1 >= n {
            return Some((first, leave));
        }
        let mid = ((first + 1) << k) as f64;
        if !self.moves {
            return Some((first + usize::from(self.start > mid), leave));
        }
        let tm = self.at(mid);
        if tm == t {
            return None;
        }
        // Moving up, the ray is past the middle (in the second half) once
        // tm < t, and leaves the first half at tm; moving down, mirrored.
        Some(match (self.up, tm < t) {
            (true, true) | (false, false) => (first + 1, if self.up { leave } else { tm }),
            (true, false) | (false, true) => (first, if self.up { tm } else { leave }),
        })
    }

    /// The two halves `[lo, mid]` and `[mid, hi]` of a slab.
    #[inline(always)]
    fn split(&self, s: Slab, mid: f64) -> [Slab; 2] {
        if self.moves {
            let t = self.at(mid);
            let (first, second) = (
                Slab {
                    enter: s.enter,
                    leave: t,
                },
                Slab {
                    enter: t,
                    leave: s.leave,
                },
            );
            if self.up {
                [first, second]
            } else {
                [second, first]
            }
        } else {
            [
                if self.start <= mid { s } else { EMPTY },
                if self.start >= mid { s } else { EMPTY },
            ]
        }
    }
}

const EMPTY: Slab = Slab {
    enter: f64::INFINITY,
    leave: f64::NEG_INFINITY,
};

/// `max` and `min` without NaN handling: no NaN reaches them.
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

#[inline(always)]
fn smaller(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

impl Ray {
    fn new(a: [f64; 3], b: [f64; 3]) -> Ray {
        Ray {
            u: Axis::new(a[0] - 0.5, b[0] - 0.5),
            v: Axis::new(a[1] - 0.5, b[1] - 0.5),
            z0: a[2],
            z1: b[2],
            dz: b[2] - a[2],
        }
    }

    /// Altitude at parameter `t`: monotone in `t`, exactly `z0` at 0 and
    /// within an ulp of `z1` at 1 (a cell takes `z1` there, so a node is
    /// checked at the altitude the planner gave it).
    #[inline(always)]
    fn z(&self, t: f64) -> f64 {
        self.z0 + t * self.dz
    }
}

/// `[lo, hi]` of block `i` of `n` at a level of blocks `size` cells wide,
/// the first and last reaching out to infinity as the edge cells do.
#[inline(always)]
fn span(i: usize, n: usize, size: usize) -> (f64, f64) {
    let lo = if i == 0 {
        f64::NEG_INFINITY
    } else {
        (i * size) as f64
    };
    let hi = if i + 1 == n {
        f64::INFINITY
    } else {
        ((i + 1) * size) as f64
    };
    (lo, hi)
}

/// Walk the segment `a`-`b` (`[x, y, z_abs]`, grid frame) over the cells of
/// `dem`, asking `visitor` at each block and cell; false if it stopped.
///
/// A block's part of the segment is the intersection of its column slab and
/// row slab with `[0, 1]`, each slab's ends computed with one formula
/// (`Axis::at`) from the block's edges. Two walks reach the same cells
/// over the same parts, to the bit, and decide the same:
/// - the march (the fast one): from the start, one block after the other
///   along the segment, stepping down a level where the visitor cannot decide
///   a block and back up where the segment crosses into a new larger block;
/// - the quadtree walk, which splits each block it cannot decide into its
///   quarters. It also gets every block the segment only touches at a
///   point (an end on a cell boundary, a pass through a cell corner) or runs
///   along the edge of, which the march cannot step into; so the march
///   hands those rare segments (exact ties) to it, from the start again.
///
/// Without a `pyramid` both walks go from cell to cell, which is what a
/// visitor that wants every cell does anyway (and builds no pyramid).
pub fn walk<V: Visitor + Clone>(
    dem: Heights,
    pyramid: Option<&Pyramid>,
    a: [f64; 3],
    b: [f64; 3],
    visitor: &mut V,
) -> bool {
    let ray = Ray::new(a, b);
    let cells = [[dem.columns, dem.rows]];
    let (levels, dims): (&[Level], &[[usize; 2]]) = match pyramid {
        Some(p) => (&p.levels, &p.dims),
        None => (&[], &cells),
    };
    // The march starts where blocks are a quarter to a half of the
    // segment's extent: larger blocks are rarely decided whole (on the
    // Christmas Island runs this takes 15 % fewer steps than starting at
    // blocks as large as the segment, and starting at an eighth 28 % more
    // than this). The quadtree walk starts where they are at least the
    // extent, so it meets at most three per axis.
    let extent = (b[0] - a[0]).abs().max((b[1] - a[1]).abs());
    let top = levels.len();
    // 2^bits > extent (the cast saturates; NaN gives 0).
    let bits = (u64::BITS - (extent as u64).leading_zeros()) as usize;
    let k = bits.min(top);
    let walker = Walker {
        dem,
        levels,
        dims,
        ray: &ray,
    };
    let on_edge = |axis: &Axis| {
        // The start on a cell boundary, or a segment along one: blocks
        // touched there are not stepped into. (Boundaries are integers; the
        // test is exact for any coordinate a DEM can have.)
        axis.start.abs() < 1e15 && axis.start == (axis.start as i64) as f64
    };
    if !on_edge(&ray.u) && !on_edge(&ray.v) {
        let saved = visitor.clone();
        match walker.march(bits.saturating_sub(2).min(top), visitor) {
            Some(done) => return done,
            None => *visitor = saved,
        }
    }
    walker.quadtree(k, a, b, visitor)
}

/// Index of the block of level `k` (one of `n`) holding coordinate `c`
/// strictly inside it; the first and last reach out to infinity. (The cast
/// truncates, which is the floor for `c >= 0`, and saturates below 0.)
#[inline(always)]
fn block_of(c: f64, k: usize, n: usize) -> usize {
    // Scaling by 2^-k is exact: the same as dividing by 2^k.
    ((c * (1.0 / (1usize << k) as f64)) as usize).min(n - 1)
}

struct Walker<'a> {
    dem: Heights<'a>,
    /// Levels 1 and up of the pyramid (none: cells only).
    levels: &'a [Level],
    /// `[columns, rows]` of level 0 (the cells) and of each of `levels`.
    dims: &'a [[usize; 2]],
    ray: &'a Ray,
}

/// What one block or cell asks of the walk.
enum Next {
    /// Done with it (not crossed, decided, or a cell the visitor took).
    Done,
    /// Stop the walk.
    Stop,
    /// Look at its quarters.
    Descend,
}

impl Walker<'_> {
    /// The quadtree walk from the blocks of level `k` that may meet the
    /// segment `a`-`b`'s bounding box (one more where a bound lies on a
    /// block boundary: squares are closed).
    fn quadtree<V: Visitor>(&self, k: usize, a: [f64; 3], b: [f64; 3], visitor: &mut V) -> bool {
        let ray = self.ray;
        let (nc, nr) = self.dims(k);
        let size = 1usize << k;
        let range = |p: f64, q: f64, n: usize| {
            let s = size as f64;
            let (lo, hi) = (p.min(q) - 0.5, p.max(q) - 0.5);
            let first = ((lo / s).ceil() - 1.0).clamp(0.0, (n - 1) as f64) as usize;
            let last = (hi / s).floor().clamp(0.0, (n - 1) as f64) as usize;
            first..=last
        };
        for j in range(a[1], b[1], nr) {
            let (lo, hi) = span(j, nr, size);
            let sv = ray.v.slab(lo, hi);
            for i in range(a[0], b[0], nc) {
                let (lo, hi) = span(i, nc, size);
                let su = ray.u.slab(lo, hi);
                if !self.visit(k, i, j, su, sv, visitor) {
                    return false;
                }
            }
        }
        true
    }

    /// The march from the block of level `top` holding the start (which is
    /// on no cell boundary). None if it meets an exact tie (the segment
    /// through a corner, or its end on a boundary), where the quadtree walk
    /// has to take over.
    fn march<V: Visitor>(&self, top: usize, visitor: &mut V) -> Option<bool> {
        let ray = self.ray;
        let (u, v) = (&ray.u, &ray.v);
        let mut k = top;
        let [nc, nr] = self.dims[k];
        let (mut i, mut j) = (block_of(u.start, k, nc), block_of(v.start, k, nr));
        // The part of the segment over block (i, j) starts at t (altitude
        // z); it leaves the block's column at tu and its row at tv.
        let (mut t, mut z) = (0.0, ray.z0);
        let (mut tu, mut tv) = (u.exit(i, k, nc), v.exit(j, k, nr));
        loop {
            let leave = smaller(1.0, smaller(tu, tv));
            let z_leave = ray.z(leave);
            match self.decide(k, i, j, (t, leave), (z, z_leave), visitor) {
                Next::Stop => return Some(false),
                Next::Descend => {
                    // Into the quarter the segment is in just after t; it
                    // leaves that quarter at the middle line or where it
                    // leaves the block.
                    let [nc, nr] = self.dims[k - 1];
                    let half = k - 1;
                    (i, tu) = u.quarter(i, half, nc, t, tu)?;
                    (j, tv) = v.quarter(j, half, nr, t, tv)?;
                    k -= 1;
                    continue;
                }
                Next::Done => {}
            }
            // Ties (checked only now: a quarter inherits its block's exits, so
            // a tie there shows up again where the march steps on).
            if leave >= 1.0 {
                // The end on the block's edge touches the block beyond.
                return if tu == 1.0 || tv == 1.0 {
                    None
                } else {
                    Some(true)
                };
            }
            if tu == tv {
                // Through a corner: the two blocks beside it are touched.
                return None;
            }
            (t, z) = (leave, z_leave);
            // Into the next block; up while that crossing is also the edge of
            // a larger block (not yet looked at).
            let mut up = false;
            let along_u = tu < tv;
            if along_u {
                i = if u.up { i + 1 } else { i - 1 };
                while k < top && (i % 2 == 0) == u.up {
                    (i, j, k, up) = (i / 2, j / 2, k + 1, true);
                }
            } else {
                j = if v.up { j + 1 } else { j - 1 };
                while k < top && (j % 2 == 0) == v.up {
                    (i, j, k, up) = (i / 2, j / 2, k + 1, true);
                }
            }
            let [nc, nr] = self.dims[k];
            if up || along_u {
                tu = u.exit(i, k, nc);
            }
            if up || !along_u {
                tv = v.exit(j, k, nr);
            }
        }
    }

    /// Ask `visitor` about block `(i, j)` of level `k` (a cell at level 0)
    /// over the part `ta..tb` of the segment, at altitudes `za` and `zb` at its ends.
    #[inline(always)]
    fn decide<V: Visitor>(
        &self,
        k: usize,
        i: usize,
        j: usize,
        (ta, tb): (f64, f64),
        (za, zb): (f64, f64),
        visitor: &mut V,
    ) -> Next {
        let ray = self.ray;
        if k == 0 {
            let columns = self.dem.columns;
            let ground = self.dem.values.get(j * columns + i).copied().unwrap_or(0.0);
            let zb = if tb >= 1.0 { ray.z1 } else { zb };
            return if visitor.cell(ta, tb, za, zb, f64::from(ground)) {
                Next::Done
            } else {
                Next::Stop
            };
        }
        let level = &self.levels[k - 1];
        let Some(&[lo, hi]) = level.range.get(j * level.columns + i) else {
            return Next::Descend;
        };
        match visitor.block(
            smaller(za, zb) - f64::from(hi),
            larger(za, zb) - f64::from(lo),
        ) {
            Visit::Skip => Next::Done,
            Visit::Stop => Next::Stop,
            Visit::Descend => Next::Descend,
        }
    }

    /// Blocks per row and column at level `k`.
    #[inline(always)]
    fn dims(&self, k: usize) -> (usize, usize) {
        let [c, r] = self.dims[k];
        (c, r)
    }

    /// Block `(i, j)` of level `k` (a cell at level 0), which the ray
    /// crosses over the slabs `su` and `sv`: decided here, or to descend.
    #[inline(always)]
    fn look<V: Visitor>(
        &self,
        k: usize,
        i: usize,
        j: usize,
        su: Slab,
        sv: Slab,
        visitor: &mut V,
    ) -> Next {
        let ta = larger(0.0, larger(su.enter, sv.enter));
        let tb = smaller(1.0, smaller(su.leave, sv.leave));
        if ta > tb {
            return Next::Done;
        }
        let ray = self.ray;
        self.decide(k, i, j, (ta, tb), (ray.z(ta), ray.z(tb)), visitor)
    }

    /// [`Walker::look`] at a block, then at its quarters as far as needed.
    fn visit<V: Visitor>(
        &self,
        k: usize,
        i: usize,
        j: usize,
        su: Slab,
        sv: Slab,
        visitor: &mut V,
    ) -> bool {
        match self.look(k, i, j, su, sv, visitor) {
            Next::Done => true,
            Next::Stop => false,
            Next::Descend => self.quarters(k, i, j, su, sv, visitor),
        }
    }

    /// The quarters of block `(i, j)` of level `k >= 1`: each is looked at
    /// here, and only one that needs its own quarters costs a call.
    fn quarters<V: Visitor>(
        &self,
        k: usize,
        i: usize,
        j: usize,
        su: Slab,
        sv: Slab,
        visitor: &mut V,
    ) -> bool {
        let ray = self.ray;
        let (nc, nr) = self.dims(k - 1);
        let half = 1usize << (k - 1);
        // A split only where the second half exists.
        let (ci, cj) = (2 * i, 2 * j);
        let us = if ci + 1 < nc {
            ray.u.split(su, ((ci + 1) * half) as f64)
        } else {
            [su, EMPTY]
        };
        let vs = if cj + 1 < nr {
            ray.v.split(sv, ((cj + 1) * half) as f64)
        } else {
            [sv, EMPTY]
        };
        for (dj, &sv) in vs.iter().enumerate() {
            if sv.enter > sv.leave {
                continue;
            }
            for (di, &su) in us.iter().enumerate() {
                if su.enter > su.leave {
                    continue;
                }
                let (qi, qj) = (ci + di, cj + dj);
                match self.look(k - 1, qi, qj, su, sv, visitor) {
                    Next::Done => {}
                    Next::Stop => return false,
                    Next::Descend => {
                        if !self.quarters(k - 1, qi, qj, su, sv, visitor) {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }
}

/// The band check: every point at least `h_min` and at most `h_max` above
/// the ground.
#[derive(Debug, Clone, Copy)]
pub struct BandCheck {
    pub h_min: f64,
    pub h_max: f64,
}

impl Visitor for BandCheck {
    #[inline(always)]
    fn block(&mut self, lo: f64, hi: f64) -> Visit {
        if hi + MARGIN < self.h_min || lo - MARGIN > self.h_max {
            Visit::Stop
        } else if lo - MARGIN >= self.h_min && hi + MARGIN <= self.h_max {
            Visit::Skip
        } else {
            Visit::Descend
        }
    }

    #[inline(always)]
    fn cell(&mut self, _: f64, _: f64, za: f64, zb: f64, ground: f64) -> bool {
        smaller(za, zb) >= ground + self.h_min && larger(za, zb) <= ground + self.h_max
    }
}

/// The lowest and highest height above ground along a segment and the
/// parameters `t` (0 at its start, 1 at its end) where they are first met.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentClearance {
    pub min: f64,
    pub min_t: f64,
    pub max: f64,
    pub max_t: f64,
}

impl Default for SegmentClearance {
    fn default() -> Self {
        SegmentClearance {
            min: f64::INFINITY,
            min_t: 0.0,
            max: f64::NEG_INFINITY,
            max_t: 0.0,
        }
    }
}

impl SegmentClearance {
    /// Take in the height above ground `h` at parameter `t`.
    #[inline]
    pub fn add(&mut self, t: f64, h: f64) {
        if h < self.min {
            (self.min, self.min_t) = (h, t);
        }
        if h > self.max {
            (self.max, self.max_t) = (h, t);
        }
    }
}

impl Visitor for SegmentClearance {
    /// A block that can hold neither a lower nor a higher point is skipped
    /// (branch and bound; exact with the margin).
    fn block(&mut self, lo: f64, hi: f64) -> Visit {
        if lo - MARGIN >= self.min && hi + MARGIN <= self.max {
            Visit::Skip
        } else {
            Visit::Descend
        }
    }

    fn cell(&mut self, ta: f64, tb: f64, za: f64, zb: f64, ground: f64) -> bool {
        self.add(ta, za - ground);
        self.add(tb, zb - ground);
        true
    }
}

/// One cell under a segment: the parameters where the segment enters and
/// leaves it, and its ground height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundStep {
    pub ta: f64,
    pub tb: f64,
    pub ground: f64,
}

/// Collects every cell under a segment (along it, except after a tie).
#[derive(Debug, Clone, Default)]
pub struct Cells(pub Vec<GroundStep>);

impl Visitor for Cells {
    fn block(&mut self, _: f64, _: f64) -> Visit {
        Visit::Descend
    }

    fn cell(&mut self, ta: f64, tb: f64, _: f64, _: f64, ground: f64) -> bool {
        self.0.push(GroundStep { ta, tb, ground });
        true
    }
}

#[cfg(test)]
mod tests;
