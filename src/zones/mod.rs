//! No-fly zones (SPEC section 1, "No-fly zones"): reading them from an RFC
//! 7946 GeoJSON FeatureCollection in longitude / latitude or from an ED-269
//! document (`ed269.rs`), and the geometry F2 needs. A zone is a vertical
//! prism, like the paper's cylindrical threats: a polygon with holes, or a
//! circle, of infinite height unless it has a floor or a ceiling
//! ([`Limits`], `vertical.rs`). Its term in F2 depends on `g`, the
//! horizontal distance from a segment to the zone's boundary, 0 when the
//! segment crosses the boundary or lies in the zone's filled area
//! ([`Zone::gap`]); with limits, the 3D gap ([`Zone::gap_3d`]).
//!
//! Zones are held in the planning frame (x, y in metres for `map` and
//! `geo`), converted once at load by the caller's `to_frame`. Every check a
//! file can fail names the feature by its index, so one bad polygon among
//! hundreds is found at once; the input is capped ([`MAX_FEATURES`],
//! [`MAX_VERTICES`], [`MAX_RING_VERTICES`]) so no file can make the
//! planner's memory or time blow up.

use crate::{Error, Result};
use index::{BoxTree, PolygonIndex, segment_box};
use serde::{Deserialize, Serialize};

mod ed269;
mod index;
mod read;
mod strict;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_index;
#[cfg(test)]
mod tests_vertical;
mod vertical;

pub use read::{load, load_with, parse, parse_with};
pub use vertical::{FOOT, Ground, Level, Limits, MAX_LIMIT_M, Reference};

/// Most features a zone file may hold.
pub const MAX_FEATURES: usize = 10_000;
/// Most positions (ring vertices and points) a zone file may hold in all.
pub const MAX_VERTICES: usize = 100_000;
/// Most positions one ring may hold: its self-intersection check looks at
/// the pairs of edges whose boxes overlap, few in any real ring but up to
/// all of them in a contrived one (long parallel diagonals).
pub const MAX_RING_VERTICES: usize = 10_000;
/// Largest zone file read, bytes.
pub const MAX_FILE_BYTES: u64 = crate::input::Kind::Zones.cap();

/// A no-fly zone in the planning frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Zone {
    /// A polygon, `[x, y]` vertices: `rings[0]` is the outer ring, the
    /// others are holes in it. Every ring is closed (its last vertex equals
    /// its first), has at least three distinct vertices and does not cross
    /// itself. `name` is the feature's `properties.name`, if it has one.
    Polygon {
        rings: Vec<Vec<[f64; 2]>>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Floor and ceiling; none: the zone blocks every height.
        #[serde(default, skip_serializing_if = "Limits::is_none")]
        limits: Limits,
    },
    /// A circle of `radius` around `(x, y)`: a cylinder like a threat. The
    /// file's radius is metres, and so is every length of the `map` and
    /// `geo` frames that zones are for.
    Circle {
        x: f64,
        y: f64,
        radius: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Floor and ceiling; none: the zone blocks every height.
        #[serde(default, skip_serializing_if = "Limits::is_none")]
        limits: Limits,
    },
}

/// An axis-aligned box `[x_min, x_max] x [y_min, y_max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bbox {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

impl Bbox {
    /// True if the segment `a`-`b` (x, y only) may come within `reach` of
    /// the box; false only when its own box is farther than that along x or
    /// along y, so a false is never wrong.
    #[inline]
    pub fn near(&self, a: [f64; 3], b: [f64; 3], reach: f64) -> bool {
        !((a[0] < self.x[0] - reach && b[0] < self.x[0] - reach)
            || (a[0] > self.x[1] + reach && b[0] > self.x[1] + reach)
            || (a[1] < self.y[0] - reach && b[1] < self.y[0] - reach)
            || (a[1] > self.y[1] + reach && b[1] > self.y[1] + reach))
    }
}

impl Zone {
    /// The horizontal box that holds the zone (for a polygon, its outer
    /// ring, which holds the holes).
    pub fn bbox(&self) -> Bbox {
        match self {
            Zone::Circle { x, y, radius, .. } => Bbox {
                x: [x - radius, x + radius],
                y: [y - radius, y + radius],
            },
            Zone::Polygon { rings, .. } => {
                let mut b = Bbox {
                    x: [f64::INFINITY, f64::NEG_INFINITY],
                    y: [f64::INFINITY, f64::NEG_INFINITY],
                };
                for p in rings.first().map_or(&[][..], |r| &r[..]) {
                    b.x = [b.x[0].min(p[0]), b.x[1].max(p[0])];
                    b.y = [b.y[0].min(p[1]), b.y[1].max(p[1])];
                }
                b
            }
        }
    }

    /// True if `(x, y)` is in the zone's filled area: inside the outer ring
    /// and in no hole (a point on the boundary may go either way), or
    /// within the circle.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match self {
            Zone::Circle {
                x: cx,
                y: cy,
                radius,
                ..
            } => (x - cx).hypot(y - cy) <= *radius,
            Zone::Polygon { rings, .. } => match rings.split_first() {
                Some((outer, holes)) => {
                    ring_contains(outer, x, y) && !holes.iter().any(|h| ring_contains(h, x, y))
                }
                None => false,
            },
        }
    }

    /// Horizontal distance from the segment `a`-`b` (x, y only; z is
    /// ignored, the zone has no top) to the zone's boundary: 0 if the
    /// segment crosses or touches the boundary or lies in the filled area.
    /// For a circle, the distance from its centre to the segment minus the
    /// radius, floored at 0.
    pub fn gap(&self, a: [f64; 3], b: [f64; 3]) -> f64 {
        match self {
            Zone::Circle { x, y, radius, .. } => {
                (distance_to_segment_squared([*x, *y], xy(a), xy(b)).sqrt() - radius).max(0.0)
            }
            Zone::Polygon { rings, .. } => {
                let (p, q) = (xy(a), xy(b));
                let mut best = f64::INFINITY;
                for ring in rings {
                    for w in ring.windows(2) {
                        let d2 = segment_distance_squared(p, q, w[0], w[1]);
                        if d2 == 0.0 {
                            return 0.0;
                        }
                        best = best.min(d2);
                    }
                }
                // No boundary crossed or touched: the segment is wholly in
                // the filled area or wholly out of it, and its start says which.
                if self.contains(p[0], p[1]) {
                    0.0
                } else {
                    best.sqrt()
                }
            }
        }
    }

    /// Positions the zone holds (ring vertices, closing repeats included;
    /// 1 for a circle).
    pub fn vertices(&self) -> usize {
        match self {
            Zone::Circle { .. } => 1,
            Zone::Polygon { rings, .. } => rings.iter().map(Vec::len).sum(),
        }
    }

    /// The zone's name (the feature's `properties.name`), if it has one.
    pub fn name(&self) -> Option<&str> {
        match self {
            Zone::Polygon { name, .. } | Zone::Circle { name, .. } => name.as_deref(),
        }
    }

    /// The zone's floor and ceiling.
    pub fn limits(&self) -> &Limits {
        match self {
            Zone::Polygon { limits, .. } | Zone::Circle { limits, .. } => limits,
        }
    }

    /// The 3D gap of the segment `a`-`b` to the zone ([`Limits::gap`] of
    /// its horizontal [`Zone::gap`]), over `ground`: the horizontal gap,
    /// to the bit, for a zone without limits.
    pub fn gap_3d<G: Ground + ?Sized>(&self, a: [f64; 3], b: [f64; 3], ground: &G) -> f64 {
        let g = self.gap(a, b);
        match self.limits().is_none() {
            true => g,
            false => self.limits().gap(g, a, b, ground),
        }
    }

    /// How messages name the zone after its index or field: ` ("quarry")`,
    /// quoted and escaped so that it stays on one line, cut at about 60
    /// characters; empty for a zone without a name.
    pub fn label(&self) -> String {
        self.name().map_or(String::new(), label)
    }

    /// One short line of what the zone is, for `validate`: its kind, its
    /// name, and its size and place in the frame's metres, e.g. `polygon
    /// "quarry": 4 vertices, no holes, 402.1 x 401.3 m around (-8.2, 730.4)`.
    pub fn summary(&self) -> String {
        let named = self
            .name()
            .map_or(String::new(), |n| format!(" {}", quoted(n)));
        let heights = match self.limits().is_none() {
            true => String::new(),
            false => format!(", {}", self.limits().span()),
        };
        let shape = self.shape_summary(&named);
        format!("{shape}{heights}")
    }

    /// [`Zone::summary`] without the limits.
    fn shape_summary(&self, named: &str) -> String {
        match self {
            Zone::Circle { x, y, radius, .. } => {
                format!("circle{named}: radius {radius:.1} m around ({x:.1}, {y:.1})")
            }
            Zone::Polygon { rings, .. } => {
                let b = self.bbox();
                let vertices: usize = rings.iter().map(|r| r.len().saturating_sub(1)).sum();
                let holes = match rings.len().saturating_sub(1) {
                    0 => "no holes".to_string(),
                    1 => "1 hole".to_string(),
                    h => format!("{h} holes"),
                };
                format!(
                    "polygon{named}: {vertices} vertices, {holes}, {:.1} x {:.1} m around ({:.1}, {:.1})",
                    b.x[1] - b.x[0],
                    b.y[1] - b.y[0],
                    0.5 * (b.x[0] + b.x[1]),
                    0.5 * (b.y[0] + b.y[1])
                )
            }
        }
    }
}

/// A name as messages show it: quoted, escaped, at most about 60 characters.
fn quoted(name: &str) -> String {
    if name.chars().count() <= 60 {
        format!("{name:?}")
    } else {
        let cut: String = name.chars().take(57).collect();
        let cut = format!("{cut}...");
        format!("{cut:?}")
    }
}

/// ` ("name")`, [`Zone::label`]'s form.
pub(crate) fn label(name: &str) -> String {
    format!(" ({})", quoted(name))
}

/// Polygons with at least this many edges get a [`PolygonIndex`]; below
/// it, asking every edge is as quick.
const INDEX_MIN_EDGES: usize = 32;

/// The zones of a problem with their boxes, computed once so F2's cull of
/// far zones costs nothing per evaluation, and an index of the edges of
/// each large polygon, so that its gap to a segment asks only the edges
/// near it. Reads as a slice of [`Zone`]; built from a `Vec<Zone>` only,
/// so a box or an index can never go stale.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ZoneSet {
    zones: Vec<Zone>,
    boxes: Vec<Bbox>,
    indexes: Vec<Option<PolygonIndex>>,
}

impl ZoneSet {
    pub fn new(zones: Vec<Zone>) -> ZoneSet {
        let boxes = zones.iter().map(Zone::bbox).collect();
        let indexes = zones
            .iter()
            .map(|z| match z {
                Zone::Polygon { rings, .. } if z.vertices() >= INDEX_MIN_EDGES => {
                    Some(PolygonIndex::new(rings))
                }
                _ => None,
            })
            .collect();
        ZoneSet {
            zones,
            boxes,
            indexes,
        }
    }

    /// Each zone with its box.
    pub fn with_boxes(&self) -> impl Iterator<Item = (&Zone, &Bbox)> {
        self.zones.iter().zip(&self.boxes)
    }

    /// [`Zone::gap`] of zone `k` to the segment `a`-`b`, to the bit, through
    /// its index when it has one.
    #[inline]
    pub fn gap(&self, k: usize, a: [f64; 3], b: [f64; 3]) -> f64 {
        match &self.indexes[k] {
            Some(index) => index.gap(a, b),
            None => self.zones[k].gap(a, b),
        }
    }
}

impl ZoneSet {
    /// [`Zone::gap_3d`] of zone `k`, through [`ZoneSet::gap`].
    #[inline]
    pub fn gap_3d<G: Ground + ?Sized>(
        &self,
        k: usize,
        a: [f64; 3],
        b: [f64; 3],
        ground: &G,
    ) -> f64 {
        let g = self.gap(k, a, b);
        let limits = self.zones[k].limits();
        if limits.is_none() {
            g
        } else {
            limits.gap(g, a, b, ground)
        }
    }
}

impl From<Vec<Zone>> for ZoneSet {
    fn from(zones: Vec<Zone>) -> ZoneSet {
        ZoneSet::new(zones)
    }
}

impl std::ops::Deref for ZoneSet {
    type Target = [Zone];
    fn deref(&self) -> &[Zone] {
        &self.zones
    }
}

/// The first zone (index and 3D gap) that a UAV of `size` at `p` would be
/// in or touch: gap at most `size`. A start or goal there makes every path
/// infeasible, which a scenario reports as an error.
/// `p` is `[x, y, z_abs]` and `ground` the height of the ground under it,
/// so a zone with a floor above `p` or a ceiling below it does not block.
pub fn first_blocking(zones: &[Zone], p: [f64; 3], ground: f64, size: f64) -> Option<(usize, f64)> {
    zones
        .iter()
        .enumerate()
        .map(|(i, z)| (i, z.gap_3d(p, p, &ground)))
        .find(|&(_, g)| g <= size)
}

#[inline]
fn xy(p: [f64; 3]) -> [f64; 2] {
    [p[0], p[1]]
}

/// `(a - o) x (b - o)`: positive when `o`, `a`, `b` turn counter-clockwise.
#[inline]
fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Squared distance from `p` to the segment `a`-`b`.
#[inline]
fn distance_to_segment_squared(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (px, py) = (p[0] - a[0], p[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (px - t * dx, py - t * dy);
    ex * ex + ey * ey
}

/// True if the segments `p1`-`p2` and `q1`-`q2` cross at one point inside
/// both (not at an end, not collinear).
#[inline]
fn properly_cross(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let opposite = |u: f64, v: f64| (u > 0.0 && v < 0.0) || (u < 0.0 && v > 0.0);
    opposite(cross(q1, q2, p1), cross(q1, q2, p2)) && opposite(cross(p1, p2, q1), cross(p1, p2, q2))
}

/// True if `p` lies on the segment `a`-`b` (exactly collinear and within it).
#[inline]
fn on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> bool {
    cross(a, b, p) == 0.0
        && p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// True if the segments have any point in common.
fn touch(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    properly_cross(p1, p2, q1, q2)
        || on_segment(p1, q1, q2)
        || on_segment(p2, q1, q2)
        || on_segment(q1, p1, p2)
        || on_segment(q2, p1, p2)
}

/// Distance between the segments `p1`-`p2` and `q1`-`q2`: 0 if they cross,
/// else the shortest distance from an end of one to the other.
pub fn segment_distance(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> f64 {
    segment_distance_squared(p1, p2, q1, q2).sqrt()
}

#[inline]
fn segment_distance_squared(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> f64 {
    if properly_cross(p1, p2, q1, q2) {
        return 0.0;
    }
    distance_to_segment_squared(p1, q1, q2)
        .min(distance_to_segment_squared(p2, q1, q2))
        .min(distance_to_segment_squared(q1, p1, p2))
        .min(distance_to_segment_squared(q2, p1, p2))
}

/// Even-odd test of `(x, y)` against the closed ring.
fn ring_contains(ring: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    for w in ring.windows(2) {
        let (a, b) = (w[0], w[1]);
        if (a[1] > y) != (b[1] > y) {
            let xi = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if x < xi {
                inside = !inside;
            }
        }
    }
    inside
}

/// An edge of a polygon: its ring, its index in the ring, its ends.
#[derive(Clone, Copy)]
struct Edge {
    ring: usize,
    index: usize,
    a: [f64; 2],
    b: [f64; 2],
}

/// What [`find_pair`] found, and the work it did for it.
struct PairSearch {
    /// The first pair `hit` accepts, in the order of a sweep over x.
    pair: Option<(Edge, Edge)>,
    /// Boxes tested in the tree (nodes and edges); the tests count it.
    #[cfg_attr(not(test), allow(dead_code))]
    boxes: usize,
    /// Pairs handed to `hit`; the tests count it.
    #[cfg_attr(not(test), allow(dead_code))]
    pairs: usize,
}

/// The first pair of edges whose boxes overlap (closed intervals) and that
/// `hit` accepts, first in the order of a sweep over x: edges ordered by
/// their smallest x (ties by their place in `edges`), pairs by their first
/// edge, then by their second. `hit` gets the pair in that order. Only the
/// pairs of overlapping boxes are looked at, found through a [`BoxTree`],
/// so a polygon whose edges overlap few others costs about n log n.
fn find_pair(edges: &[Edge], mut hit: impl FnMut(&Edge, &Edge) -> bool) -> PairSearch {
    let lo = |k: usize| edges[k].a[0].min(edges[k].b[0]);
    let before = |i: usize, j: usize| lo(i).total_cmp(&lo(j)).then(i.cmp(&j)).is_lt();
    let tree = BoxTree::new(edges.iter().map(|e| segment_box(e.a, e.b)).collect());
    let mut best: Option<(usize, usize)> = None;
    let (mut boxes, mut pairs) = (0, 0);
    for i in 0..edges.len() {
        boxes += tree.query(&segment_box(edges[i].a, edges[i].b), |j| {
            if j <= i {
                return;
            }
            let (e, f) = if before(i, j) { (i, j) } else { (j, i) };
            if let Some((be, bf)) = best
                && !(before(e, be) || (e == be && before(f, bf)))
            {
                return;
            }
            pairs += 1;
            if hit(&edges[e], &edges[f]) {
                best = Some((e, f));
            }
        });
    }
    PairSearch {
        pair: best.map(|(e, f)| (edges[e], edges[f])),
        boxes,
        pairs,
    }
}

/// A closed ring with a tree over its edges' boxes, to ask whether
/// many points are on it.
struct IndexedRing<'a> {
    ring: &'a [[f64; 2]],
    tree: BoxTree,
}

impl<'a> IndexedRing<'a> {
    fn new(ring: &'a [[f64; 2]]) -> IndexedRing<'a> {
        let boxes = ring.windows(2).map(|w| segment_box(w[0], w[1])).collect();
        IndexedRing {
            ring,
            tree: BoxTree::new(boxes),
        }
    }

    /// True if `p` is on an edge of the ring: a point on an edge is in the edge's box, so the edges
    /// whose boxes hold `p` are all that need asking.
    fn holds(&self, p: [f64; 2]) -> bool {
        let mut on = false;
        self.tree.query(&segment_box(p, p), |k| {
            on = on || on_segment(p, self.ring[k], self.ring[k + 1]);
        });
        on
    }

    /// True if every one of `points` is on the ring.
    fn holds_all(&self, points: &[[f64; 2]]) -> bool {
        points.iter().all(|&p| self.holds(p))
    }
}

/// Why the polygon `rings` (closed, consecutive repeats removed) is not a
/// valid zone, naming the ring (its index in `rings`) at fault; None if it
/// is one. Each ring needs three distinct vertices and an area and may not
/// cross or touch itself; no two rings may cross; every hole must lie in
/// the outer ring. (Holes inside other holes are not looked for.)
fn polygon_problem(rings: &[Vec<[f64; 2]>]) -> Option<(usize, String)> {
    for (r, ring) in rings.iter().enumerate() {
        if ring.len() < 4 {
            return Some((
                r,
                format!(
                    "has {} distinct vertices; a ring needs at least 3",
                    ring.len().saturating_sub(1)
                ),
            ));
        }
        if ring.windows(2).all(|w| cross(ring[0], w[0], w[1]) == 0.0) {
            return Some((r, "has no area (its vertices are on one line)".into()));
        }
    }
    let edges: Vec<Edge> = rings
        .iter()
        .enumerate()
        .flat_map(|(r, ring)| {
            ring.windows(2).enumerate().map(move |(k, w)| Edge {
                ring: r,
                index: k,
                a: w[0],
                b: w[1],
            })
        })
        .collect();
    let sides = |r: usize| rings[r].len() - 1;
    let found = find_pair(&edges, |e, f| {
        if e.ring != f.ring {
            return properly_cross(e.a, e.b, f.a, f.b);
        }
        let (i, j) = (e.index.min(f.index), e.index.max(f.index));
        let m = sides(e.ring);
        if j == i + 1 || (i == 0 && j == m - 1) {
            // Neighbours share a vertex; they overlap only if one turns
            // straight back along the other (a spike).
            // p ends where q starts (for i = 0, j = m - 1: edge m - 1 ends
            // at vertex 0, where edge 0 starts).
            let (p, q) = if e.b == f.a { (e, f) } else { (f, e) };
            on_segment(p.a, q.a, q.b) || on_segment(q.b, p.a, p.b)
        } else {
            touch(e.a, e.b, f.a, f.b)
        }
    })
    .pair;
    if let Some((e, f)) = found {
        let (e, f) = if (e.ring, e.index) <= (f.ring, f.index) {
            (e, f)
        } else {
            (f, e)
        };
        return Some(if e.ring == f.ring {
            (
                e.ring,
                format!(
                    "crosses itself: edge {} ({:?} to {:?}) meets edge {} ({:?} to {:?})",
                    e.index, e.a, e.b, f.index, f.a, f.b
                ),
            )
        } else {
            (f.ring, format!("crosses ring {}", e.ring))
        });
    }
    hole_problem(rings)
}

/// [`polygon_problem`]'s last step, once no rings cross: the first hole
/// outside the outer ring or equal to it.
fn hole_problem(rings: &[Vec<[f64; 2]>]) -> Option<(usize, String)> {
    let outer = &rings[0];
    let indexed = (rings.len() > 1).then(|| IndexedRing::new(outer));
    for (r, hole) in rings.iter().enumerate().skip(1) {
        let on_outer = |p: [f64; 2]| indexed.as_ref().is_some_and(|o| o.holds(p));
        // No crossing: the hole is wholly in or out, and a vertex of it off
        // the outer ring says which.
        let inside = match hole.iter().find(|&&p| !on_outer(p)) {
            Some(p) => ring_contains(outer, p[0], p[1]),
            None => true,
        };
        if !inside {
            return Some((r, "is a hole outside the outer ring".into()));
        }
        // Every vertex of each on the other: the hole is the shell, and
        // the zone covers nothing.
        if hole.iter().all(|&p| on_outer(p)) && IndexedRing::new(hole).holds_all(outer) {
            return Some((r, "is a hole equal to the outer ring".into()));
        }
    }
    None
}

/// Check the polygons of a front file or of a program's own zones: each
/// ring closed, finite, within `limit` of the origin, and the whole
/// polygon valid as [`parse`] checks it; total vertices at most
/// [`MAX_VERTICES`]; limits as a reader accepts them ([`Limits::problem`]). `field` names the list (`problem.zones`).
pub fn check(zones: &[Zone], origin: &str, field: &str, limit: f64) -> Result<()> {
    let mut total = 0usize;
    for (i, z) in zones.iter().enumerate() {
        let name = format!("{field}[{i}]{}", z.label());
        total = total.saturating_add(z.vertices());
        if total > MAX_VERTICES {
            return Err(Error::field(
                origin,
                name,
                format!("{} vertices", z.vertices()),
                format!("the zones hold more than {MAX_VERTICES} vertices in all"),
            ));
        }
        if let Some(reason) = z.limits().problem() {
            return Err(Error::field(
                origin,
                format!("{name}.limits"),
                z.limits().span(),
                reason,
            ));
        }
        let sane = |v: f64| v.is_finite() && v.abs() <= limit;
        match z {
            Zone::Circle { x, y, radius, .. } => {
                if !(sane(*x) && sane(*y) && sane(*radius) && *radius > 0.0) {
                    return Err(Error::field(
                        origin,
                        name,
                        format!("circle ({x}, {y}) radius {radius}"),
                        format!("must be finite, within +-{limit:e}, radius > 0"),
                    ));
                }
            }
            Zone::Polygon { rings, .. } => check_polygon(rings, origin, &name, limit)?,
        }
    }
    Ok(())
}

/// [`check`] of one polygon, `name` its field (`problem.zones[i]`).
fn check_polygon(rings: &[Vec<[f64; 2]>], origin: &str, name: &str, limit: f64) -> Result<()> {
    let sane = |v: f64| v.is_finite() && v.abs() <= limit;
    if rings.is_empty() {
        return Err(Error::field(
            origin,
            name,
            "no rings",
            "a polygon needs an outer ring",
        ));
    }
    for (r, ring) in rings.iter().enumerate() {
        let rname = format!("{name}.rings[{r}]");
        if ring.len() > MAX_RING_VERTICES {
            return Err(Error::field(
                origin,
                rname,
                format!("{} vertices", ring.len()),
                format!("a ring may hold at most {MAX_RING_VERTICES}"),
            ));
        }
        if let Some(k) = ring.iter().position(|p| !(sane(p[0]) && sane(p[1]))) {
            return Err(Error::field(
                origin,
                format!("{rname}[{k}]"),
                format!("{:?}", ring[k]),
                format!("must be finite and within +-{limit:e}"),
            ));
        }
        if ring.len() < 4 || ring.first() != ring.last() {
            return Err(Error::field(
                origin,
                rname,
                format!("{} vertices", ring.len()),
                "a ring must be closed (last vertex = first) with at least 4",
            ));
        }
        if ring.windows(2).any(|w| w[0] == w[1]) {
            return Err(Error::field(
                origin,
                rname,
                format!("{} vertices", ring.len()),
                "repeats a vertex in a row",
            ));
        }
    }
    if let Some((r, reason)) = polygon_problem(rings) {
        return Err(Error::field(
            origin,
            format!("{name}.rings[{r}]"),
            format!("{} vertices", rings[r].len()),
            reason,
        ));
    }
    Ok(())
}
