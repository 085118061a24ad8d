//! The planning problem (terrain, threats, start, goal, bounds) and its four
//! objectives F1..F4 (SPEC section 1) with the terrain check.
//! [`Problem::evaluate`] is the hot path of every optimiser: it takes
//! interior nodes `(x, y, h)` and allocates nothing, working in a
//! caller-owned [`Scratch`].

use crate::clearance::{GroundStep, SegmentClearance};
use crate::path::{NavEncoding, segment_limits};
use crate::raster::Raster;
use crate::terrain::Dem;
use crate::types::Georef;
pub use crate::types::{Bounds, Frame, Objectives, Point};
use crate::zones::{Zone, ZoneSet};

pub mod georef;

/// Where a path is held to the altitude band (SPEC section 1, "Terrain
/// check").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TerrainCheck {
    /// Every point of every straight segment, the last leg into the goal
    /// included: what the aircraft flies.
    #[default]
    Segments,
    /// The interior nodes only: the paper's model, kept so results compare
    /// with the paper and the authors' code.
    Nodes,
}

impl TerrainCheck {
    /// True for the default, which scenario files may leave out.
    pub fn is_default(&self) -> bool {
        *self == TerrainCheck::default()
    }

    /// The mode of front files written before the mode was recorded: they
    /// were all checked at the nodes.
    pub fn legacy() -> TerrainCheck {
        TerrainCheck::Nodes
    }
}

/// Segments with an end within this fraction of the band's width from its
/// edge are checked first ([`Problem::segments_in_band`]).
const NEAR_EDGE: f64 = 0.05;

/// Ground height under a horizontal position.
#[derive(Debug, Clone)]
pub enum Terrain {
    Flat(f64),
    /// A DEM in the `grid` frame: nearest-cell ground.
    Dem(Dem),
    /// The ground of the `map` and `geo` frames: bilinear between samples.
    Raster(Raster),
}

impl Terrain {
    /// Terrain height at `(x, y)` in the problem's frame.
    #[inline]
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        match self {
            Terrain::Flat(h) => *h,
            Terrain::Dem(dem) => dem.height_at(x, y),
            Terrain::Raster(r) => r.height_at(x, y),
        }
    }

    /// The terrain check of one straight segment `a`-`b` (`[x, y, z_abs]`,
    /// altitude linear along it): true if every point of it is between
    /// `h_min` and `h_max` above the ground. Every frame's check goes
    /// through here. Flat ground: the height above ground is linear too, so
    /// the endpoints decide. A `grid` DEM: every cell the segment crosses,
    /// exactly ([`Dem::segment_in_band`]). A raster (`map`, `geo`): bilinear
    /// ground sampled at most half a spacing apart ([`Raster::segment_in_band`]).
    #[inline]
    pub fn segment_in_band(&self, a: [f64; 3], b: [f64; 3], h_min: f64, h_max: f64) -> bool {
        match self {
            Terrain::Flat(h) => a[2].min(b[2]) >= h + h_min && a[2].max(b[2]) <= h + h_max,
            Terrain::Dem(dem) => dem.segment_in_band(a, b, h_min, h_max),
            Terrain::Raster(r) => r.segment_in_band(a, b, h_min, h_max),
        }
    }

    /// Lowest and highest height above ground along the segment `a`-`b`,
    /// over the same ground as [`Terrain::segment_in_band`].
    pub fn segment_clearance(&self, a: [f64; 3], b: [f64; 3]) -> SegmentClearance {
        match self {
            Terrain::Flat(h) => {
                let mut c = SegmentClearance::default();
                c.add(0.0, a[2] - h);
                c.add(1.0, b[2] - h);
                c
            }
            Terrain::Dem(dem) => dem.segment_clearance(a, b),
            Terrain::Raster(r) => r.segment_clearance(a, b),
        }
    }

    /// The ground under the segment `a`-`b` as steps ordered along it: one
    /// per DEM cell crossed or raster sample, one for flat ground.
    pub fn ground_under(&self, a: [f64; 3], b: [f64; 3]) -> Vec<GroundStep> {
        match self {
            Terrain::Flat(h) => vec![GroundStep {
                ta: 0.0,
                tb: 1.0,
                ground: *h,
            }],
            Terrain::Dem(dem) => dem.cells_under(a, b),
            Terrain::Raster(r) => r.ground_under(a, b),
        }
    }

    /// True if every segment of the polyline `points` (`[x, y, z_abs]`)
    /// passes [`Terrain::segment_in_band`].
    pub fn path_in_band(&self, points: &[[f64; 3]], h_min: f64, h_max: f64) -> bool {
        points
            .windows(2)
            .all(|w| self.segment_in_band(w[0], w[1], h_min, h_max))
    }

    /// The lowest and highest points above ground along the whole polyline
    /// `points` (`[x, y, z_abs]`, at least two), whatever the terrain check.
    pub fn path_clearance(&self, points: &[[f64; 3]]) -> Option<PathClearance> {
        let mut out: Option<PathClearance> = None;
        for (k, w) in points.windows(2).enumerate() {
            let c = self.segment_clearance(w[0], w[1]);
            let low = Extreme {
                clearance: c.min,
                segment: k,
                point: lerp(w[0], w[1], c.min_t),
            };
            let high = Extreme {
                clearance: c.max,
                segment: k,
                point: lerp(w[0], w[1], c.max_t),
            };
            out = Some(match out {
                None => PathClearance { low, high },
                Some(mut p) => {
                    if low.clearance < p.low.clearance {
                        p.low = low;
                    }
                    if high.clearance > p.high.clearance {
                        p.high = high;
                    }
                    p
                }
            });
        }
        out
    }
}

/// A point of a path and its height above ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// Height above ground, metres (negative: below it).
    pub clearance: f64,
    /// Segment index k: from point k to point k + 1.
    pub segment: usize,
    /// `[x, y, z_abs]`.
    pub point: [f64; 3],
}

/// The lowest and the highest point above ground along a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathClearance {
    pub low: Extreme,
    pub high: Extreme,
}

/// The point at parameter `t` of the segment `a`-`b`, exact at both ends.
fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    std::array::from_fn(|i| {
        if t <= 0.5 {
            a[i] + t * (b[i] - a[i])
        } else {
            b[i] - (1.0 - t) * (b[i] - a[i])
        }
    })
}

/// A vertical cylinder of infinite height.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threat {
    pub x: f64,
    pub y: f64,
    pub radius: f64,
}

/// A validated planning problem.
#[derive(Debug, Clone)]
pub struct Problem {
    pub name: String,
    pub frame: Frame,
    pub terrain: Terrain,
    pub threats: Vec<Threat>,
    /// `(x, y, h)`, h above ground.
    pub start: Point,
    /// `(x, y, h)`, h above ground.
    pub goal: Point,
    pub bounds: Bounds,
    /// Number of interior nodes.
    pub nodes: usize,
    /// UAV size D, frame units.
    pub uav_size: f64,
    /// Danger distance S, frame units.
    pub danger_distance: f64,
    /// Shortest admissible segment (F1), `r_max / 9`.
    pub r_min: f64,
    /// Longest segment of the navigation chain, `3 |goal - start| / nodes`.
    pub r_max: f64,
    /// Where the altitude band is checked.
    pub terrain_check: TerrainCheck,
    /// How a `map` or `geo` frame sits on the Earth (the other frames' come
    /// from their DEM or origin, [`Georef::of`]).
    pub georef: Option<Georef>,
    /// No-fly zones, vertical prisms that count in F2 like the threats
    /// (empty unless [`Problem::with_zones`] gives some).
    pub zones: ZoneSet,
}

/// What [`Problem::new`] assembles a problem from: its fields that do not
/// follow from others and have no default.
#[derive(Debug, Clone)]
pub struct Spec {
    pub name: String,
    pub frame: Frame,
    pub terrain: Terrain,
    pub threats: Vec<Threat>,
    /// `(x, y, h)`, h above ground.
    pub start: Point,
    /// `(x, y, h)`, h above ground.
    pub goal: Point,
    pub bounds: Bounds,
    /// Number of interior nodes.
    pub nodes: usize,
    /// UAV size D, frame units.
    pub uav_size: f64,
    /// Danger distance S, frame units.
    pub danger_distance: f64,
}

/// Buffers reused across evaluations so the hot path never allocates.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    /// Interior nodes `(x, y, h)` as decoded.
    pub nodes: Vec<Point>,
    /// All `n + 2` points `(x, y, z_abs)`.
    pub abs: Vec<[f64; 3]>,
}

impl Scratch {
    pub fn new(nodes: usize) -> Self {
        Scratch {
            nodes: vec![[0.0; 3]; nodes],
            abs: Vec::with_capacity(nodes + 2),
        }
    }
}

impl Problem {
    /// Assemble a problem from `spec`; `r_min` and `r_max` follow from
    /// start, goal and nodes. The terrain check is the default, along the
    /// segments ([`Problem::with_terrain_check`] changes it).
    pub fn new(spec: Spec) -> Self {
        let Spec {
            name,
            frame,
            terrain,
            threats,
            start,
            goal,
            bounds,
            nodes,
            uav_size,
            danger_distance,
        } = spec;
        let [r_min, r_max] = segment_limits(start, goal, nodes);
        Problem {
            name,
            frame,
            terrain,
            threats,
            start,
            goal,
            bounds,
            nodes,
            uav_size,
            danger_distance,
            r_min,
            r_max,
            terrain_check: TerrainCheck::default(),
            georef: None,
            zones: ZoneSet::default(),
        }
    }

    /// The same problem placed on the Earth by `georef`.
    pub fn with_georef(mut self, georef: Georef) -> Self {
        self.georef = Some(georef);
        self
    }

    /// The same problem with the no-fly `zones` (planning frame) in F2.
    pub fn with_zones(mut self, zones: Vec<Zone>) -> Self {
        self.zones = ZoneSet::new(zones);
        self
    }

    /// The same problem with the altitude band checked as `check` says.
    pub fn with_terrain_check(mut self, check: TerrainCheck) -> Self {
        self.terrain_check = check;
        self
    }

    /// Altitude above sea level of a point `(x, y, h)`.
    #[inline]
    pub fn absolute(&self, p: Point) -> [f64; 3] {
        [p[0], p[1], p[2] + self.terrain.height_at(p[0], p[1])]
    }

    /// Start loading the ground under the interior `nodes` into cache, for
    /// an evaluation of them a little later ([`Terrain::Flat`]: nothing).
    /// Over a DEM larger than the cache, the lookups of
    /// [`Problem::absolute_path`] otherwise wait for memory.
    pub fn prefetch_ground(&self, nodes: &[Point]) {
        match &self.terrain {
            Terrain::Flat(_) => {}
            Terrain::Dem(dem) => nodes.iter().for_each(|p| dem.prefetch(p[0], p[1])),
            Terrain::Raster(r) => nodes.iter().for_each(|p| r.prefetch(p[0], p[1])),
        }
    }

    /// Fill `abs` with start, the interior `nodes` and goal in `(x, y, z_abs)`.
    pub fn absolute_path(&self, nodes: &[Point], abs: &mut Vec<[f64; 3]>) {
        abs.clear();
        abs.reserve(nodes.len() + 2);
        // One match on the terrain per path, not per point.
        match &self.terrain {
            Terrain::Flat(h) => {
                let lift = |p: &Point| [p[0], p[1], p[2] + *h];
                abs.push(lift(&self.start));
                abs.extend(nodes.iter().map(lift));
                abs.push(lift(&self.goal));
            }
            Terrain::Dem(dem) => {
                let lift = |p: &Point| [p[0], p[1], p[2] + dem.height_at(p[0], p[1])];
                abs.push(lift(&self.start));
                abs.extend(nodes.iter().map(lift));
                abs.push(lift(&self.goal));
            }
            Terrain::Raster(r) => {
                let lift = |p: &Point| [p[0], p[1], p[2] + r.height_at(p[0], p[1])];
                abs.push(lift(&self.start));
                abs.extend(nodes.iter().map(lift));
                abs.push(lift(&self.goal));
            }
        }
    }

    crate::fastmath::avx2_twin! {
        /// F1..F4 of the path through the interior `nodes` (`(x, y, h)`).
        ///
        /// The same values, bit for bit, as [`path_length_cost`],
        /// [`threat_cost`] (or [`threat_and_zone_cost`] when there are zones),
        /// [`altitude_cost`] and [`smoothness_cost`] one by one
        /// (a test holds them equal), with F1 and F4 sharing one pass over the
        /// segments.
        ///
        /// With [`TerrainCheck::Segments`], a path that leaves the altitude band
        /// anywhere along a segment ([`Terrain::path_in_band`]) is infeasible:
        /// F3 is inf, as for a node outside the band. The ground is walked only
        /// for a path that is otherwise feasible (F1, F2 and F3 finite): one
        /// that is not is infeasible whatever the ground says, and keeps the F3
        /// of its nodes, as in the paper's model. In a run most infeasible paths
        /// are so by F1 or F2, and the walk is most of an evaluation's time.
        pub fn evaluate / evaluate_avx2(&self, nodes: &[Point], abs: &mut Vec<[f64; 3]>) -> Objectives = objectives
    }

    /// [`Problem::evaluate`], for whichever instructions it is compiled.
    #[inline(always)]
    fn objectives(&self, nodes: &[Point], abs: &mut Vec<[f64; 3]>) -> Objectives {
        self.absolute_path(nodes, abs);
        let (f1, f4) = length_and_smoothness(abs, self.r_min);
        let f2 = if self.zones.is_empty() {
            threat_cost(abs, &self.threats, self.uav_size, self.danger_distance)
        } else {
            threat_and_zone_cost(
                abs,
                &self.threats,
                &self.zones,
                self.uav_size,
                self.danger_distance,
            )
        };
        let [h_min, h_max] = self.bounds.h;
        let mut f3 = altitude_cost(nodes.iter().map(|p| p[2]), h_min, h_max);
        if self.terrain_check == TerrainCheck::Segments
            && f1.is_finite()
            && f2.is_finite()
            && f3.is_finite()
            && !self.segments_in_band(nodes, abs)
        {
            f3 = f64::INFINITY;
        }
        [f1, f2, f3, f4]
    }

    /// [`Terrain::path_in_band`] of the polyline `abs` through the interior
    /// `nodes`, in an order that finds a path leaving the band sooner: first
    /// the segments with an end near the band's edge (a node the chain
    /// clamped to the edge leaves the band at the first rise of the ground),
    /// then the others. The order does not change the answer.
    pub fn segments_in_band(&self, nodes: &[Point], abs: &[[f64; 3]]) -> bool {
        let [lo, hi] = self.bounds.h;
        let near = NEAR_EDGE * (hi - lo);
        let edgy = |k: usize| {
            let h = match k {
                0 => self.start[2],
                k if k > nodes.len() => self.goal[2],
                k => nodes[k - 1][2],
            };
            h - lo < near || hi - h < near
        };
        let check = |k: usize| self.terrain.segment_in_band(abs[k], abs[k + 1], lo, hi);
        let segments = abs.len().saturating_sub(1);
        // Bit k: segment k was checked in the first pass (n <= 64 nodes
        // takes one word; more nodes just check the rest in order).
        let mut done = 0u64;
        let mut previous = edgy(0);
        for k in 0..segments.min(64) {
            let next = edgy(k + 1);
            if previous || next {
                if !check(k) {
                    return false;
                }
                done |= 1 << k;
            }
            previous = next;
        }
        (0..segments).all(|k| (k < 64 && done & (1 << k) != 0) || check(k))
    }
}

/// F1 and F4 in one pass that computes each segment once; equal to
/// `(path_length_cost(abs, r_min), smoothness_cost(abs))` bit for bit (same
/// operations in the same order). A zero-length segment, where F4 has to look
/// past it, falls back to [`smoothness_cost`]. Always inlined, so that
/// it is compiled for AVX2 in [`Problem::evaluate`]'s AVX2 copy.
#[inline(always)]
fn length_and_smoothness(abs: &[[f64; 3]], r_min: f64) -> (f64, f64) {
    let n = abs.len().saturating_sub(2);
    if n == 0 {
        return (path_length_cost(abs, r_min), smoothness_cost(abs));
    }
    let mut previous = sub(abs[1], abs[0]);
    let mut zero = is_zero(previous);
    let mut total = norm(previous);
    let mut short = total < r_min;
    let mut turns = 0.0;
    // Segments 1..=n, each with the turn from the one before, by blocks of
    // TURNS: a block's atan2 arguments are gathered, then their arctangents
    // taken at once (in vector lanes) and summed in order.
    let (heads, tails) = (&abs[1..=n], &abs[2..]);
    let mut start = 0;
    while start < n {
        let m = (n - start).min(TURNS);
        let (mut ys, mut xs) = ([0.0; TURNS], [0.0; TURNS]);
        let ends = heads[start..start + m].iter().zip(&tails[start..start + m]);
        for ((a, b), (y, x)) in ends.zip(ys.iter_mut().zip(&mut xs)) {
            let segment = sub(*b, *a);
            let len = norm(segment);
            short |= len < r_min;
            total += len;
            zero |= is_zero(segment);
            (*y, *x) = turn_arguments(previous, segment);
            previous = segment;
        }
        turns = add_turns(turns, &ys[..m], &xs[..m]);
        start += m;
    }
    let f1 = if short {
        f64::INFINITY
    } else if total > 0.0 {
        1.0 - norm(sub(abs[n + 1], abs[0])) / total
    } else {
        0.0
    };
    let f4 = if zero {
        smoothness_cost(abs)
    } else {
        turns / (n as f64 * std::f64::consts::PI)
    };
    (f1, f4)
}

#[inline]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// F1, eq. (F1): `1 - |P_{n+1} - P_0| / sum |P_{j+1} - P_j|`, inf if any
/// segment is shorter than `r_min`.
pub fn path_length_cost(abs: &[[f64; 3]], r_min: f64) -> f64 {
    let mut total = 0.0;
    for w in abs.windows(2) {
        let len = norm(sub(w[1], w[0]));
        if len < r_min {
            return f64::INFINITY;
        }
        total += len;
    }
    match (abs.first(), abs.last()) {
        (Some(&a), Some(&b)) if total > 0.0 => 1.0 - norm(sub(b, a)) / total,
        _ => 0.0,
    }
}

/// Squared horizontal distance from `(cx, cy)` to the segment `a`-`b`.
#[inline]
fn distance_to_segment_squared(cx: f64, cy: f64, a: [f64; 3], b: [f64; 3]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (px, py) = (cx - a[0], cy - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (px - t * dx, py - t * dy);
    ex * ex + ey * ey
}

/// Horizontal distance from `(cx, cy)` to the segment `a`-`b`.
pub fn distance_to_segment(cx: f64, cy: f64, a: [f64; 3], b: [f64; 3]) -> f64 {
    distance_to_segment_squared(cx, cy, a, b).sqrt()
}

/// F2, eqs. (F2, ColisionT), averaged over `K (n + 1)` segment-threat pairs.
///
/// Most segments are far from most threats, so a pair whose bounding boxes
/// are farther apart than the danger zone is skipped before its distance is
/// computed. The test is conservative (a margin of 1e-9 relative and 1e-6
/// frame units, far above the rounding error of the distance for any map
/// under 1e9 units): a skipped pair would have contributed 0, so the sum,
/// taken pair by pair in threat order, is the same to the bit as without it.
pub fn threat_cost(abs: &[[f64; 3]], threats: &[Threat], size: f64, danger: f64) -> f64 {
    let segments = abs.len().saturating_sub(1);
    if threats.is_empty() || segments == 0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for t in threats {
        if !cylinder_terms(abs, t, size, danger, &mut sum) {
            return f64::INFINITY;
        }
    }
    sum / (threats.len() * segments) as f64
}

/// Add the F2 terms of the cylinder `t` with every segment of `abs` to
/// `sum`, segment by segment; false (and `sum` partial) if a segment enters
/// its collision zone. The body of [`threat_cost`]'s loop, shared with the
/// circle zones so a circle zone and the same cylinder as a threat give the
/// same bits.
#[inline(always)]
fn cylinder_terms(abs: &[[f64; 3]], t: &Threat, size: f64, danger: f64, sum: &mut f64) -> bool {
    let collide = size + t.radius;
    let safe = collide + danger;
    let reach = safe * (1.0 + 1e-9) + 1e-6;
    let (x0, x1, y0, y1) = (t.x - reach, t.x + reach, t.y - reach, t.y + reach);
    let Some((&first, rest)) = abs.split_first() else {
        return true;
    };
    let mut previous = first;
    for &b in rest {
        let a = std::mem::replace(&mut previous, b);
        if (a[0] < x0 && b[0] < x0)
            || (a[0] > x1 && b[0] > x1)
            || (a[1] < y0 && b[1] < y0)
            || (a[1] > y1 && b[1] > y1)
        {
            continue;
        }
        // Compare squares first: no square root for a pair out of range.
        let d2 = distance_to_segment_squared(t.x, t.y, a, b);
        if d2 >= safe * safe {
            continue;
        }
        if d2 <= collide * collide {
            return false;
        }
        *sum += 1.0 - (d2.sqrt() - collide) / danger;
    }
    true
}

/// F2 with no-fly zones (SPEC section 1, "No-fly zones"): the threats' terms
/// as in [`threat_cost`], then each zone's with every segment, averaged over
/// `(K + Z) (n + 1)` pairs. A zone's term comes from `g`, the horizontal
/// gap from the segment to it ([`Zone::gap`]): inf for `g <= D`,
/// `1 - (g - D) / S` for `D < g < D + S`, 0 beyond. A circle zone's is
/// computed as a threat's (`g = d - R`), so it equals that threat's to the
/// bit. A polygon more than `D + S` away by bounding boxes (the same margin
/// as [`threat_cost`]'s cull) is skipped: its term would be 0. With no
/// zones this is [`threat_cost`], bit for bit.
pub fn threat_and_zone_cost(
    abs: &[[f64; 3]],
    threats: &[Threat],
    zones: &ZoneSet,
    size: f64,
    danger: f64,
) -> f64 {
    let segments = abs.len().saturating_sub(1);
    if zones.is_empty() || segments == 0 {
        return threat_cost(abs, threats, size, danger);
    }
    let mut sum = 0.0;
    for t in threats {
        if !cylinder_terms(abs, t, size, danger, &mut sum) {
            return f64::INFINITY;
        }
    }
    let safe = size + danger;
    let reach = safe * (1.0 + 1e-9) + 1e-6;
    for (zone, bbox) in zones.with_boxes() {
        match *zone {
            Zone::Circle { x, y, radius } => {
                if !cylinder_terms(abs, &Threat { x, y, radius }, size, danger, &mut sum) {
                    return f64::INFINITY;
                }
            }
            Zone::Polygon { .. } => {
                for w in abs.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    if !bbox.near(a, b, reach) {
                        continue;
                    }
                    let g = zone.gap(a, b);
                    if g >= safe {
                        continue;
                    }
                    if g <= size {
                        return f64::INFINITY;
                    }
                    sum += 1.0 - (g - size) / danger;
                }
            }
        }
    }
    sum / ((threats.len() + zones.len()) * segments) as f64
}

/// F3, eq. (F3): mean of `2 |h - h_mean| / (h_max - h_min)` over the interior
/// heights above ground, inf if one is outside the band.
pub fn altitude_cost(heights: impl ExactSizeIterator<Item = f64>, h_min: f64, h_max: f64) -> f64 {
    let n = heights.len();
    if n == 0 {
        return 0.0;
    }
    let mean = 0.5 * (h_min + h_max);
    let mut sum = 0.0;
    for h in heights {
        if !(h_min..=h_max).contains(&h) {
            return f64::INFINITY;
        }
        sum += 2.0 * (h - mean).abs() / (h_max - h_min);
    }
    sum / n as f64
}

#[inline]
fn is_zero(v: [f64; 3]) -> bool {
    v == [0.0; 3]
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
fn turn_arguments(a: [f64; 3], b: [f64; 3]) -> (f64, f64) {
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    (norm(c), a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
}

/// Turns gathered by [`length_and_smoothness`] for one batch of arctangents.
const TURNS: usize = 16;

/// `sum` plus the angles `atan2(ys[k], xs[k])`, added one by one in
/// order: the same bits as adding [`angle_between`] of each pair in turn.
#[inline(always)]
fn add_turns(sum: f64, ys: &[f64], xs: &[f64]) -> f64 {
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

/// Largest heading change and largest climb-angle change (degrees) at the
/// waypoints of a path, measured in the chain's `(x, y, h)` space, so they
/// compare directly with `psi_max` and `theta_max`. Includes the last leg to
/// the goal, which the chain does not constrain.
pub fn max_turn_and_climb(points: &[Point]) -> (f64, f64) {
    let heading = |a: Point, b: Point| (b[1] - a[1]).atan2(b[0] - a[0]);
    let climb = |a: Point, b: Point| (b[2] - a[2]).atan2((b[0] - a[0]).hypot(b[1] - a[1]));
    let mut turn: f64 = 0.0;
    let mut pitch: f64 = 0.0;
    for w in points.windows(3) {
        let mut dh = heading(w[1], w[2]) - heading(w[0], w[1]);
        dh = (dh + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        turn = turn.max(dh.abs());
        pitch = pitch.max((climb(w[1], w[2]) - climb(w[0], w[1])).abs());
    }
    (turn.to_degrees(), pitch.to_degrees())
}

impl NavEncoding {
    /// The paper's chain for `problem`: from its start towards its goal, with
    /// its node count and bounds, turns and climbs limited by `params`.
    pub fn for_problem(problem: &Problem, params: &crate::params::Params) -> Self {
        let nav = NavEncoding::new(
            problem.start,
            problem.goal,
            problem.nodes,
            problem.bounds,
            params.theta_max,
            params.psi_max,
        );
        match problem.terrain_check {
            TerrainCheck::Segments => nav.steered(),
            TerrainCheck::Nodes => nav,
        }
    }
}
