//! The `geo` frame's ground without resampling: the source DEM's window
//! stays the surface (in its own raster indices) and a [`Warp`] maps each
//! frame point onto it, so every ground height is the source's own
//! bilinear interpolation.
//!
//! The map is the knot lattice of [`crate::frames`]: frame points projected
//! exactly every [`Warp::LATTICE`] samples of the frame's grid, bilinear in
//! between (within 1e-4 cells of the projection, see
//! `frames::tests::lattice_matches_the_projection`). A straight segment of
//! the frame is checked as the straight segment between its ends' images,
//! in pieces short enough ([`Warp::piece`]) that the image of the frame's
//! segment stays within a stated distance of that chord.

use super::Raster;
use super::lanes::max_step;

/// Height error (metres) the chord of a piece may add, at the steepest
/// slope of the surface: what a piece's length is chosen for (half the
/// 0.1 m the `geo` band is held to against the source, tests/geo_source.rs).
pub const CHORD_TOLERANCE: f64 = 0.05;

/// Frame point to surface point: the lattice and the frame's grid.
#[derive(Debug, Clone)]
pub struct Warp {
    /// Frame coordinates of sample (0, 0), its north-west corner.
    pub origin: [f64; 2],
    /// Metres between samples of the frame's grid.
    pub spacing: f64,
    pub columns: usize,
    pub rows: usize,
    /// Knots along x (at [`Warp::lattice`]).
    ni: usize,
    /// Per lattice cell, row by row from the north, the bilinear map from
    /// its local coordinates `(tu, tv)` in [0, 1]^2: `c[0] + tu c[1] + tv
    /// (c[2] + tu c[3])`.
    cells: Vec<[[f64; 2]; 4]>,
    /// 1 / spacing, the last sample's index along x and y, and the last
    /// lattice cell's (`ni - 2`, `nj - 2`).
    inv_spacing: f64,
    last: [f64; 2],
    top: [f64; 2],
    /// Longest frame length checked as one straight surface segment.
    piece: f64,
}

impl Warp {
    /// Samples between the exactly projected knots.
    pub const LATTICE: usize = 16;

    /// The knots' sample indices over `n` samples: every
    /// [`Warp::LATTICE`]-th, up to the first at or past the last sample (so
    /// every lattice cell is as large; a knot past the grid is a frame
    /// point like any other).
    pub fn lattice(n: usize) -> Vec<usize> {
        let cells = (n.max(2) - 1).div_ceil(Self::LATTICE);
        (0..=cells).map(|k| k * Self::LATTICE).collect()
    }

    /// The warp of a frame grid (`origin`, `spacing`, `columns` x `rows`,
    /// at least 2 x 2) whose knots (at [`Warp::lattice`] of the columns and
    /// rows, row by row from the north) land at surface points `knots` of
    /// `surface`.
    ///
    /// Its piece length bounds the chord's departure from the image of a
    /// frame segment: with `m` a bound on the map's second derivative
    /// (surface units per metre squared, from the knots' second
    /// differences, doubled) a piece of length `l` and the lattice's cells
    /// of side `d` keep the image within `m (l^2 + 2 d^2) / 8` of the
    /// chord, and the bilinear surface changes by at most `sqrt(2) g` per
    /// unit of displacement (`g` its largest step between neighbouring
    /// samples): `l` is the longest for which that is [`CHORD_TOLERANCE`].
    pub fn new(
        origin: [f64; 2],
        spacing: f64,
        columns: usize,
        rows: usize,
        knots: Vec<[f64; 2]>,
        surface: &Raster,
    ) -> Result<Warp, String> {
        let (ni, nj) = (Self::lattice(columns).len(), Self::lattice(rows).len());
        if columns < 2 || rows < 2 || knots.len() != ni * nj {
            return Err(format!(
                "a warp of {columns} x {rows} samples needs {ni} x {nj} knots, has {}",
                knots.len()
            ));
        }
        let knot = |a: usize, b: usize| knots[b * ni + a];
        let mut cells = Vec::with_capacity((ni - 1) * (nj - 1));
        for b in 0..nj - 1 {
            for a in 0..ni - 1 {
                let (p00, p10, p01, p11) = (
                    knot(a, b),
                    knot(a + 1, b),
                    knot(a, b + 1),
                    knot(a + 1, b + 1),
                );
                cells.push([
                    p00,
                    std::array::from_fn(|c| p10[c] - p00[c]),
                    std::array::from_fn(|c| p01[c] - p00[c]),
                    std::array::from_fn(|c| p11[c] - p10[c] - p01[c] + p00[c]),
                ]);
            }
        }
        let d = Self::LATTICE as f64 * spacing;
        let m = 2.0 * curvature(&knots, ni, nj) / (d * d);
        let delta = CHORD_TOLERANCE / (std::f64::consts::SQRT_2 * steepest(surface));
        let room = 8.0 * delta / m - 2.0 * d * d;
        let piece = if room.is_nan() || room == f64::INFINITY {
            f64::INFINITY
        } else {
            room.max(d * d).sqrt()
        };
        Ok(Warp {
            origin,
            spacing,
            columns,
            rows,
            ni,
            cells,
            inv_spacing: 1.0 / spacing,
            last: [(columns - 1) as f64, (rows - 1) as f64],
            top: [(ni - 2) as f64, (nj - 2) as f64],
            piece,
        })
    }

    /// The longest frame length checked as one straight surface segment.
    pub fn piece(&self) -> f64 {
        self.piece
    }

    /// The surface point of frame point `(x, y)` (clamped into the frame's
    /// grid, as lookups outside it are).
    #[inline]
    pub fn map(&self, x: f64, y: f64) -> [f64; 2] {
        const INV: f64 = 1.0 / Warp::LATTICE as f64;
        let s = ((x - self.origin[0]) * self.inv_spacing)
            .max(0.0)
            .min(self.last[0])
            * INV;
        let t = ((self.origin[1] - y) * self.inv_spacing)
            .max(0.0)
            .min(self.last[1])
            * INV;
        // SAFETY: s and t are clamped to [0, last / LATTICE] above: not
        // NaN, not infinite, whole parts within i64. The whole part of
        // min(s, ni - 2) is min(trunc(s), ni - 2), as `as usize` and an
        // integer minimum would give.
        // (A compare-select: `f64::min`'s NaN rule, which s and t cannot
        // need, costs a blend of several instructions here.)
        let below = |v: f64, top: f64| if v < top { v } else { top };
        let (a, b): (i64, i64) = unsafe {
            (
                below(s, self.top[0]).to_int_unchecked(),
                below(t, self.top[1]).to_int_unchecked(),
            )
        };
        let (a, b) = (a as usize, b as usize);
        let (tu, tv) = (s - a as i64 as f64, t - b as i64 as f64);
        let Some(c) = self.cells.get(b * (self.ni - 1) + a) else {
            return [0.0, 0.0];
        };
        std::array::from_fn(|k| c[0][k] + tu * c[1][k] + tv * (c[2][k] + tu * c[3][k]))
    }
}

/// Largest second difference of `knots` (`ni` x `nj`, row by row) along
/// x, along y and mixed (surface units over one lattice cell), summed.
fn curvature(knots: &[[f64; 2]], ni: usize, nj: usize) -> f64 {
    let norm = |p: [f64; 2]| p[0].hypot(p[1]);
    let knot = |a: usize, b: usize| knots[b * ni + a];
    let (mut xx, mut yy, mut xy) = (0.0f64, 0.0f64, 0.0f64);
    for b in 0..nj {
        for a in 0..ni {
            let k = knot(a, b);
            let second = |p: [f64; 2], q: [f64; 2]| {
                norm([p[0] - 2.0 * k[0] + q[0], p[1] - 2.0 * k[1] + q[1]])
            };
            if a > 0 && a + 1 < ni {
                xx = xx.max(second(knot(a - 1, b), knot(a + 1, b)));
            }
            if b > 0 && b + 1 < nj {
                yy = yy.max(second(knot(a, b - 1), knot(a, b + 1)));
            }
            if a + 1 < ni && b + 1 < nj {
                let (p, q, r) = (knot(a + 1, b), knot(a, b + 1), knot(a + 1, b + 1));
                xy = xy.max(norm([r[0] - p[0] - q[0] + k[0], r[1] - p[1] - q[1] + k[1]]));
            }
        }
    }
    xx + yy + xy
}

/// The largest height step between neighbouring samples of `r` (along a
/// row or a column): the steepest the bilinear surface gets, per unit.
fn steepest(r: &Raster) -> f64 {
    let rows: Vec<&[f32]> = r.heights.chunks_exact(r.columns).collect();
    let along = rows.iter().map(|row| max_step(row, &row[1..]));
    let across = rows.windows(2).map(|w| max_step(w[0], w[1]));
    f64::from(along.chain(across).fold(0.0f32, f32::max))
}
