//! Scanline fills of the top view's PNG: threats' danger zones and cores,
//! no-fly zones and their danger bands, as runs of whole pixels.
//!
//! A pixel is filled when its centre lies in the shape (the rule of a
//! polygon fill), row by row, so the work is the rows a shape spans times
//! its edges, never the whole map per shape. Overlapping translucent
//! shapes of one layer are counted per pixel, and a pixel covered `n`
//! times is blended once with `1 - (1 - alpha)^n`: the colour `n`
//! successive blends give, without touching the pixel `n` times.

use plotters::coord::Shift;
use plotters::prelude::*;

/// The plot area's pixels and the plotted coordinates of their centres:
/// column `i` is at `x0 + i * dx`, row `j` at `y0 + j * dy`.
#[derive(Clone, Copy)]
pub(super) struct PixelGrid {
    pub w: usize,
    pub h: usize,
    x0: f64,
    dx: f64,
    y0: f64,
    dy: f64,
}

impl PixelGrid {
    /// The grid of a plot area `w` x `h` pixels showing plotted
    /// `x_range` left to right and `y_range` bottom to top, mapped as a
    /// plotters chart maps them: the range's ends on the first and last
    /// pixels' edges (`w - 1` pixels across), a value on the pixel it falls in.
    pub fn new((w, h): (u32, u32), x_range: (f64, f64), y_range: (f64, f64)) -> PixelGrid {
        let (w, h) = (w.max(2) as usize, h.max(2) as usize);
        let dx = (x_range.1 - x_range.0) / (w - 1) as f64;
        let dy = (y_range.0 - y_range.1) / (h - 1) as f64;
        PixelGrid {
            w,
            h,
            x0: x_range.0 + 0.5 * dx,
            dx,
            y0: y_range.1 - 0.5 * dy,
            dy,
        }
    }

    /// The plotted y of the centre of row `j`.
    pub fn row_y(&self, j: usize) -> f64 {
        self.y0 + j as f64 * self.dy
    }

    /// The indices `0..n` whose centres `origin + k * step` lie in
    /// `[a, b]`, or none.
    fn span(a: f64, b: f64, origin: f64, step: f64, n: usize) -> Option<(usize, usize)> {
        let (lo, hi) = if step > 0.0 {
            ((a - origin) / step, (b - origin) / step)
        } else {
            ((b - origin) / step, (a - origin) / step)
        };
        let first = lo.ceil().max(0.0);
        let last = hi.floor().min(n as f64 - 1.0);
        (first.is_finite() && last.is_finite() && first <= last)
            .then_some((first as usize, last as usize))
    }

    /// The columns whose centres lie in plotted `[a, b]`.
    pub fn cols(&self, a: f64, b: f64) -> Option<(usize, usize)> {
        Self::span(a, b, self.x0, self.dx, self.w)
    }

    /// The rows whose centres lie in plotted `[a, b]` (`a <= b`).
    pub fn rows(&self, a: f64, b: f64) -> Option<(usize, usize)> {
        Self::span(a, b, self.y0, self.dy, self.h)
    }
}

/// How many times each pixel of a [`PixelGrid`] is covered, kept as
/// per-row differences until read.
pub(super) struct Coverage {
    grid: PixelGrid,
    diff: Vec<i32>,
}

/// Coverage past this count blends as fully opaque to within 1/256 for
/// the alphas drawn (0.25 and above, 0.75^24 < 1/256), so counts are
/// capped there and a capped pixel is painted opaque.
const COUNT_CAP: i32 = 24;

impl Coverage {
    pub fn new(grid: PixelGrid) -> Coverage {
        Coverage {
            grid,
            diff: vec![0; grid.h * (grid.w + 1)],
        }
    }

    fn add(&mut self, row: usize, (i0, i1): (usize, usize)) {
        let stride = self.grid.w + 1;
        self.diff[row * stride + i0] += 1;
        self.diff[row * stride + i1 + 1] -= 1;
    }

    /// Cover the disk of plotted radius `r` around plotted `(cx, cy)`.
    pub fn add_disk(&mut self, cx: f64, cy: f64, r: f64) {
        if r.is_nan() || r < 0.0 {
            return;
        }
        let Some((j0, j1)) = self.grid.rows(cy - r, cy + r) else {
            return;
        };
        for j in j0..=j1 {
            let dy = self.grid.row_y(j) - cy;
            let half = (r * r - dy * dy).max(0.0).sqrt();
            if let Some(cols) = self.grid.cols(cx - half, cx + half) {
                self.add(j, cols);
            }
        }
    }

    /// Runs `(row, first, last, count)` of equal count (capped at
    /// [`COUNT_CAP`]) that are covered at least once.
    pub fn runs(&self) -> Vec<(usize, usize, usize, i32)> {
        let stride = self.grid.w + 1;
        let mut out = Vec::new();
        for j in 0..self.grid.h {
            let row = &self.diff[j * stride..(j + 1) * stride];
            let mut n = 0;
            let mut start = (0, 0);
            for (i, d) in row[..self.grid.w].iter().enumerate() {
                n += d;
                let c = n.min(COUNT_CAP);
                if c != start.1 {
                    if start.1 > 0 {
                        out.push((j, start.0, i - 1, start.1));
                    }
                    start = (i, c);
                }
            }
            if start.1 > 0 {
                out.push((j, start.0, self.grid.w - 1, start.1));
            }
        }
        out
    }
}

/// Blend `colour` at `alpha` over each run, once per pixel, as the run's
/// count of successive blends would.
pub(super) fn paint<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    runs: &[(usize, usize, usize, i32)],
    colour: RGBColor,
    alpha: f64,
) -> super::DrawResult<DB> {
    for &(j, i0, i1, n) in runs {
        // At the cap what is left of the colour below is under 1/256.
        let a = if n >= COUNT_CAP {
            1.0
        } else {
            1.0 - (1.0 - alpha).powi(n)
        };
        let (j, i0, i1) = (j as i32, i0 as i32, i1 as i32);
        // A filled rectangle's far corner is exclusive.
        area.draw(&Rectangle::new(
            [(i0, j), (i1 + 1, j + 1)],
            colour.mix(a).filled(),
        ))?;
    }
    Ok(())
}

/// What a pixel of a no-fly zone's picture is.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum ZonePixel {
    Outside,
    /// Within the danger band of the zone, outside it.
    Band,
    /// In the zone's filled area.
    Inside,
}

/// The x interval (plotted) of the row at `y` within `r` of the segment
/// `p`-`q`: the row cut by the segment's capsule (convex, so one interval:
/// the hull of the cuts of its two end disks and its straight strip).
fn capsule_cut(p: [f64; 2], q: [f64; 2], r: f64, y: f64) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in [p, q] {
        let dy = y - c[1];
        if dy.abs() <= r {
            let half = (r * r - dy * dy).sqrt();
            lo = lo.min(c[0] - half);
            hi = hi.max(c[0] + half);
        }
    }
    let (ux, uy) = (q[0] - p[0], q[1] - p[1]);
    let len2 = ux * ux + uy * uy;
    if len2 > 0.0 {
        // 0 <= t <= 1 along the segment, and |distance to its line| <= r,
        // both linear in x.
        let len = len2.sqrt();
        let mut a = f64::NEG_INFINITY;
        let mut b = f64::INFINITY;
        let mut clip = |coef: f64, konst: f64, min: f64, max: f64| {
            // min <= coef * x + konst <= max
            if coef.abs() < 1e-300 {
                if konst < min || konst > max {
                    (a, b) = (1.0, 0.0);
                }
            } else {
                let (x1, x2) = ((min - konst) / coef, (max - konst) / coef);
                a = a.max(x1.min(x2));
                b = b.min(x1.max(x2));
            }
        };
        let dy = y - p[1];
        clip(ux / len2, (-p[0] * ux + dy * uy) / len2, 0.0, 1.0);
        clip(-uy / len, (p[0] * uy + dy * ux) / len, -r, r);
        if a <= b {
            lo = lo.min(a);
            hi = hi.max(b);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// The even-odd crossings of the row at `y` with the rings' edges, sorted:
/// pairs of them bound the filled area.
fn crossings(rings: &[Vec<[f64; 2]>], y: f64) -> Vec<f64> {
    let mut xs: Vec<f64> = rings
        .iter()
        .flat_map(|ring| ring.windows(2))
        .filter(|e| (e[0][1] > y) != (e[1][1] > y))
        .map(|e| e[0][0] + (y - e[0][1]) * (e[1][0] - e[0][0]) / (e[1][1] - e[0][1]))
        .collect();
    xs.sort_by(f64::total_cmp);
    xs
}

/// The pixels of a polygon zone (`rings` in plotted coordinates, the
/// first the outer ring) and of its danger band `band` wide, row by row:
/// `(row, first column, pixels)` for each row the band spans.
pub(super) fn zone_rows(
    grid: &PixelGrid,
    rings: &[Vec<[f64; 2]>],
    band: f64,
) -> Vec<(usize, usize, Vec<ZonePixel>)> {
    let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for v in rings.iter().flatten() {
        (x_lo, x_hi) = (x_lo.min(v[0]), x_hi.max(v[0]));
        (y_lo, y_hi) = (y_lo.min(v[1]), y_hi.max(v[1]));
    }
    let (Some((j0, j1)), Some((i0, i1))) = (
        grid.rows(y_lo - band, y_hi + band),
        grid.cols(x_lo - band, x_hi + band),
    ) else {
        return Vec::new();
    };
    let mut out = Vec::with_capacity(j1 - j0 + 1);
    for j in j0..=j1 {
        let y = grid.row_y(j);
        let mut row = vec![ZonePixel::Outside; i1 - i0 + 1];
        let mut mark = |a: f64, b: f64, what: ZonePixel| {
            if let Some((c0, c1)) = grid.cols(a, b) {
                let (c0, c1) = (c0.max(i0), c1.min(i1));
                if c0 <= c1 {
                    for px in &mut row[c0 - i0..=c1 - i0] {
                        if what == ZonePixel::Inside || *px == ZonePixel::Outside {
                            *px = what;
                        }
                    }
                }
            }
        };
        if band > 0.0 {
            for e in rings.iter().flat_map(|ring| ring.windows(2)) {
                if (e[0][1].min(e[1][1]) - band) <= y
                    && y <= e[0][1].max(e[1][1]) + band
                    && let Some((a, b)) = capsule_cut(e[0], e[1], band, y)
                {
                    mark(a, b, ZonePixel::Band);
                }
            }
        }
        for pair in crossings(rings, y).chunks_exact(2) {
            mark(pair[0], pair[1], ZonePixel::Inside);
        }
        out.push((j, i0, row));
    }
    out
}

/// The pixels of a circle zone of plotted radius `r` around `(cx, cy)`
/// and of its danger band `band` wide, as [`zone_rows`] gives them.
pub(super) fn circle_rows(
    grid: &PixelGrid,
    (cx, cy, r): (f64, f64, f64),
    band: f64,
) -> Vec<(usize, usize, Vec<ZonePixel>)> {
    let outer = r + band.max(0.0);
    let (Some((j0, j1)), Some((i0, i1))) = (
        grid.rows(cy - outer, cy + outer),
        grid.cols(cx - outer, cx + outer),
    ) else {
        return Vec::new();
    };
    (j0..=j1)
        .map(|j| {
            let dy = grid.row_y(j) - cy;
            let row = (i0..=i1)
                .map(|i| {
                    let d = (grid.x0 + i as f64 * grid.dx - cx).hypot(dy);
                    if d <= r {
                        ZonePixel::Inside
                    } else if d <= outer && band > 0.0 {
                        ZonePixel::Band
                    } else {
                        ZonePixel::Outside
                    }
                })
                .collect();
            (j, i0, row)
        })
        .collect()
}

/// Runs `(row, first, last)` of pixels of kind `what` in `rows`.
pub(super) fn zone_runs(
    rows: &[(usize, usize, Vec<ZonePixel>)],
    what: ZonePixel,
) -> Vec<(usize, usize, usize, i32)> {
    let mut out = Vec::new();
    for (j, i0, row) in rows {
        let mut start = None;
        for (k, px) in row.iter().chain([&ZonePixel::Outside]).enumerate() {
            match (*px == what, start) {
                (true, None) => start = Some(k),
                (false, Some(s)) => {
                    out.push((*j, i0 + s, i0 + k - 1, 1));
                    start = None;
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsule_cut_of_a_horizontal_segment() {
        // Segment (0,0)-(10,0), radius 2: at y = 0 the cut is -2..12; at
        // y = 2 exactly 0..10 widened by the end disks' zero half-width.
        assert_eq!(
            capsule_cut([0.0, 0.0], [10.0, 0.0], 2.0, 0.0),
            Some((-2.0, 12.0))
        );
        let (a, b) = capsule_cut([0.0, 0.0], [10.0, 0.0], 2.0, 2.0).unwrap();
        assert!(
            (a - 0.0).abs() < 1e-12 && (b - 10.0).abs() < 1e-12,
            "{a} {b}"
        );
        assert_eq!(capsule_cut([0.0, 0.0], [10.0, 0.0], 2.0, 2.5), None);
    }

    #[test]
    fn capsule_cut_of_a_diagonal_segment() {
        // Segment (0,0)-(10,10), radius 1, row y = 5: the points at
        // distance 1 from the line y = x are x = 5 +- sqrt(2).
        let (a, b) = capsule_cut([0.0, 0.0], [10.0, 10.0], 1.0, 5.0).unwrap();
        let s = 2f64.sqrt();
        assert!(
            (a - (5.0 - s)).abs() < 1e-12 && (b - (5.0 + s)).abs() < 1e-12,
            "{a} {b}"
        );
    }

    #[test]
    fn coverage_counts_overlaps() {
        // 11 x 11 pixels over 0..10 both ways (10 pixels across, as
        // plotters maps them): column centres at 0.5, 1.5, ...; row j's
        // centre at 10.5 - j.
        let grid = PixelGrid::new((11, 11), (0.0, 10.0), (0.0, 10.0));
        let mut c = Coverage::new(grid);
        c.add_disk(5.0, 5.0, 1.0);
        c.add_disk(5.0, 5.0, 1.0);
        // Rows 5 and 6 (y 5.5 and 4.5) hold centres 4.5 and 5.5.
        let runs = c.runs();
        assert_eq!(runs, vec![(5, 4, 5, 2), (6, 4, 5, 2)]);
    }
}
