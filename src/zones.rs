//! No-fly zones (SPEC section 1, "No-fly zones"): reading them from an RFC
//! 7946 GeoJSON FeatureCollection in longitude / latitude, and the
//! horizontal geometry F2 needs. A zone is a vertical prism of infinite
//! height, like the paper's cylindrical threats: a polygon with holes, or a
//! circle. Its term in F2 depends on `g`, the horizontal distance from a
//! segment to the zone's boundary, 0 when the segment crosses the boundary
//! or lies in the zone's filled area ([`Zone::gap`]).
//!
//! Zones are held in the planning frame (x, y in metres for `map` and
//! `geo`), converted once at load by the caller's `to_frame`. Every check a
//! file can fail names the feature by its index, so one bad polygon among
//! hundreds is found at once; the input is capped ([`MAX_FEATURES`],
//! [`MAX_VERTICES`], [`MAX_RING_VERTICES`]) so no file can make the
//! planner's memory or time blow up.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// Most features a zone file may hold.
pub const MAX_FEATURES: usize = 10_000;
/// Most positions (ring vertices and points) a zone file may hold in all.
pub const MAX_VERTICES: usize = 100_000;
/// Most positions one ring may hold: its self-intersection check is
/// quadratic in the worst case.
pub const MAX_RING_VERTICES: usize = 10_000;
/// Largest zone file read, bytes.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// A no-fly zone in the planning frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Zone {
    /// A polygon, `[x, y]` vertices: `rings[0]` is the outer ring, the
    /// others are holes in it. Every ring is closed (its last vertex equals
    /// its first), has at least three distinct vertices and does not cross
    /// itself.
    Polygon { rings: Vec<Vec<[f64; 2]>> },
    /// A circle of `radius` around `(x, y)`: a cylinder like a threat. The
    /// file's radius is metres, and so is every length of the `map` and
    /// `geo` frames that zones are for.
    Circle { x: f64, y: f64, radius: f64 },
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
            Zone::Circle { x, y, radius } => Bbox {
                x: [x - radius, x + radius],
                y: [y - radius, y + radius],
            },
            Zone::Polygon { rings } => {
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
            } => (x - cx).hypot(y - cy) <= *radius,
            Zone::Polygon { rings } => match rings.split_first() {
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
            Zone::Circle { x, y, radius } => {
                (distance_to_segment_squared([*x, *y], xy(a), xy(b)).sqrt() - radius).max(0.0)
            }
            Zone::Polygon { rings } => {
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
            Zone::Polygon { rings } => rings.iter().map(Vec::len).sum(),
        }
    }
}

/// The zones of a problem with their boxes, computed once so F2's cull of
/// far zones costs nothing per evaluation. Reads as a slice of [`Zone`];
/// built from a `Vec<Zone>` only, so a box can never go stale.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ZoneSet {
    zones: Vec<Zone>,
    boxes: Vec<Bbox>,
}

impl ZoneSet {
    pub fn new(zones: Vec<Zone>) -> ZoneSet {
        let boxes = zones.iter().map(Zone::bbox).collect();
        ZoneSet { zones, boxes }
    }

    /// Each zone with its box.
    pub fn with_boxes(&self) -> impl Iterator<Item = (&Zone, &Bbox)> {
        self.zones.iter().zip(&self.boxes)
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

/// The first zone (index and gap) that a UAV of `size` at `(x, y)` would be
/// in or touch: gap at most `size`. A start or goal there makes every path
/// infeasible, which a scenario reports as an error.
pub fn first_blocking(zones: &[Zone], x: f64, y: f64, size: f64) -> Option<(usize, f64)> {
    let p = [x, y, 0.0];
    zones
        .iter()
        .enumerate()
        .map(|(i, z)| (i, z.gap(p, p)))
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

/// True if `p` is on an edge of the closed ring.
fn on_ring(ring: &[[f64; 2]], p: [f64; 2]) -> bool {
    ring.windows(2).any(|w| on_segment(p, w[0], w[1]))
}

/// An edge of a polygon: its ring, its index in the ring, its ends.
#[derive(Clone, Copy)]
struct Edge {
    ring: usize,
    index: usize,
    a: [f64; 2],
    b: [f64; 2],
}

/// The first pair of edges (in a sweep over x) whose boxes overlap and that
/// `hit` accepts. Only pairs overlapping in x are ever looked at, so a ring
/// that does not double back over itself costs about n log n; the worst
/// case stays quadratic, which [`MAX_RING_VERTICES`] bounds.
fn find_pair(edges: &mut [Edge], hit: impl Fn(&Edge, &Edge) -> bool) -> Option<(Edge, Edge)> {
    let lo = |e: &Edge| e.a[0].min(e.b[0]);
    edges.sort_by(|e, f| lo(e).total_cmp(&lo(f)));
    for (i, e) in edges.iter().enumerate() {
        let x_hi = e.a[0].max(e.b[0]);
        let (y_lo, y_hi) = (e.a[1].min(e.b[1]), e.a[1].max(e.b[1]));
        for f in &edges[i + 1..] {
            if lo(f) > x_hi {
                break;
            }
            if f.a[1].max(f.b[1]) < y_lo || f.a[1].min(f.b[1]) > y_hi {
                continue;
            }
            if hit(e, f) {
                return Some((*e, *f));
            }
        }
    }
    None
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
    let mut edges: Vec<Edge> = rings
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
    let found = find_pair(&mut edges, |e, f| {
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
    });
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
    let outer = &rings[0];
    for (r, hole) in rings.iter().enumerate().skip(1) {
        // No crossing: the hole is wholly in or out, and a vertex of it off
        // the outer ring says which.
        let inside = match hole.iter().find(|&&p| !on_ring(outer, p)) {
            Some(p) => ring_contains(outer, p[0], p[1]),
            None => true,
        };
        if !inside {
            return Some((r, "is a hole outside the outer ring".into()));
        }
    }
    None
}

/// Check the polygons of a front file or of a program's own zones: each
/// ring closed, finite, within `limit` of the origin, and the whole
/// polygon valid as [`parse`] checks it; total vertices at most
/// [`MAX_VERTICES`]. `field` names the list (`problem.zones`).
pub fn check(zones: &[Zone], origin: &str, field: &str, limit: f64) -> Result<()> {
    let mut total = 0usize;
    for (i, z) in zones.iter().enumerate() {
        let name = format!("{field}[{i}]");
        total = total.saturating_add(z.vertices());
        if total > MAX_VERTICES {
            return Err(Error::field(
                origin,
                name,
                format!("{} vertices", z.vertices()),
                format!("the zones hold more than {MAX_VERTICES} vertices in all"),
            ));
        }
        let sane = |v: f64| v.is_finite() && v.abs() <= limit;
        match z {
            Zone::Circle { x, y, radius } => {
                if !(sane(*x) && sane(*y) && sane(*radius) && *radius > 0.0) {
                    return Err(Error::field(
                        origin,
                        name,
                        format!("circle ({x}, {y}) radius {radius}"),
                        format!("must be finite, within +-{limit:e}, radius > 0"),
                    ));
                }
            }
            Zone::Polygon { rings } => {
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
            }
        }
    }
    Ok(())
}

/// Read the zone file at `path` ([`parse`]).
pub fn load(path: &Path, to_frame: &dyn Fn(f64, f64) -> Result<[f64; 2]>) -> Result<Vec<Zone>> {
    let read_error = |source| Error::Read {
        path: path.to_path_buf(),
        source,
    };
    let size = std::fs::metadata(path).map_err(read_error)?.len();
    if size > MAX_FILE_BYTES {
        return Err(Error::field(
            path.display().to_string(),
            "(file)",
            format!("{size} bytes"),
            format!("a zone file may be at most {MAX_FILE_BYTES} bytes"),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(read_error)?;
    parse(&text, &path.display().to_string(), to_frame)
}

/// A JSON value for a message: compact, at most about 60 characters.
fn shown(v: &Value) -> String {
    let text = v.to_string();
    if text.chars().count() <= 60 {
        text
    } else {
        let cut: String = text.chars().take(57).collect();
        format!("{cut}...")
    }
}

/// Parsing state: the file's name, the frame conversion and the running
/// count of positions against [`MAX_VERTICES`].
struct Reader<'a> {
    origin: &'a str,
    to_frame: &'a dyn Fn(f64, f64) -> Result<[f64; 2]>,
    positions: usize,
}

impl Reader<'_> {
    fn error(
        &self,
        field: &str,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Error {
        Error::field(self.origin, field, value, reason)
    }

    /// One `[lon, lat, ...]` position, checked and converted to the frame.
    fn position(&mut self, v: &Value, field: &str) -> Result<[f64; 2]> {
        self.positions += 1;
        if self.positions > MAX_VERTICES {
            return Err(self.error(
                field,
                shown(v),
                format!("the file holds more than {MAX_VERTICES} positions"),
            ));
        }
        let numbers = v
            .as_array()
            .filter(|a| a.len() >= 2)
            .and_then(|a| Some([a[0].as_f64()?, a[1].as_f64()?]));
        let Some([lon, lat]) = numbers else {
            return Err(self.error(field, shown(v), "must be a position [lon, lat]"));
        };
        if !((-180.0..=180.0).contains(&lon) && (-90.0..=90.0).contains(&lat)) {
            return Err(self.error(
                field,
                shown(v),
                "is out of range: longitude must be in [-180, 180] and latitude in [-90, 90]",
            ));
        }
        let p = (self.to_frame)(lat, lon).map_err(|e| {
            self.error(
                field,
                shown(v),
                format!("cannot be placed in the planning frame: {e}"),
            )
        })?;
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(self.error(
                field,
                shown(v),
                format!("lands at {p:?} in the planning frame, not a finite point"),
            ));
        }
        Ok(p)
    }

    /// A ring: at least 4 positions, closed, converted; consecutive repeats
    /// (allowed by RFC 7946) are dropped.
    fn ring(&mut self, v: &Value, field: &str) -> Result<Vec<[f64; 2]>> {
        let Some(list) = v.as_array() else {
            return Err(self.error(field, shown(v), "must be a ring, an array of positions"));
        };
        if list.len() < 4 {
            return Err(self.error(
                field,
                format!("{} positions", list.len()),
                "a ring needs at least 4 positions (3 vertices and the first again)",
            ));
        }
        if list.len() > MAX_RING_VERTICES {
            return Err(self.error(
                field,
                format!("{} positions", list.len()),
                format!("a ring may hold at most {MAX_RING_VERTICES}"),
            ));
        }
        let lon_lat = |p: &Value| {
            p.as_array()
                .map(|a| a.iter().take(2).map(Value::as_f64).collect::<Vec<_>>())
        };
        let (first, last) = (&list[0], &list[list.len() - 1]);
        let mut ring = Vec::with_capacity(list.len());
        for (k, p) in list.iter().enumerate() {
            let q = self.position(p, &format!("{field}[{k}]"))?;
            if ring.last() != Some(&q) {
                ring.push(q);
            }
        }
        // Closed in the file's own numbers, before any conversion rounds them.
        if lon_lat(first) != lon_lat(last) {
            return Err(self.error(
                field,
                format!("first {} last {}", shown(first), shown(last)),
                "the ring is not closed: its last position must repeat its first",
            ));
        }
        // The closing position converts to the first vertex's point.
        if let Some(&a) = ring.first()
            && let Some(b) = ring.last_mut()
        {
            *b = a;
        }
        Ok(ring)
    }

    /// A polygon's rings, outer first, checked as a whole.
    fn polygon(&mut self, v: &Value, field: &str) -> Result<Zone> {
        let Some(list) = v.as_array().filter(|l| !l.is_empty()) else {
            return Err(self.error(
                field,
                shown(v),
                "must be a polygon: an array of rings, the outer one first",
            ));
        };
        let mut rings = Vec::with_capacity(list.len());
        for (r, ring) in list.iter().enumerate() {
            rings.push(self.ring(ring, &format!("{field}[{r}]"))?);
        }
        if let Some((r, reason)) = polygon_problem(&rings) {
            let what = if r == 0 { "outer ring" } else { "hole" };
            return Err(self.error(
                &format!("{field}[{r}]"),
                format!(
                    "{what} of {} positions",
                    list[r].as_array().map_or(0, Vec::len)
                ),
                reason,
            ));
        }
        Ok(Zone::Polygon { rings })
    }

    /// The zones of feature `i`.
    fn feature(&mut self, f: &Value, i: usize, zones: &mut Vec<Zone>) -> Result<()> {
        let name = format!("features[{i}]");
        if f.get("type").and_then(Value::as_str) != Some("Feature") {
            return Err(self.error(
                &format!("{name}.type"),
                f.get("type").map_or("(missing)".into(), shown),
                "must be \"Feature\"",
            ));
        }
        let geometry = match f.get("geometry") {
            Some(g) if g.is_object() => g,
            other => {
                return Err(self.error(
                    &format!("{name}.geometry"),
                    other.map_or("(missing)".into(), shown),
                    "a no-fly zone needs a geometry object",
                ));
            }
        };
        let kind = geometry.get("type").and_then(Value::as_str).unwrap_or("");
        let coordinates = geometry.get("coordinates").unwrap_or(&Value::Null);
        let field = format!("{name}.geometry.coordinates");
        match kind {
            "Polygon" => zones.push(self.polygon(coordinates, &field)?),
            "MultiPolygon" => {
                let Some(list) = coordinates.as_array() else {
                    return Err(self.error(
                        &field,
                        shown(coordinates),
                        "must be an array of polygons",
                    ));
                };
                for (p, poly) in list.iter().enumerate() {
                    zones.push(self.polygon(poly, &format!("{field}[{p}]"))?);
                }
            }
            "Point" => {
                let [x, y] = self.position(coordinates, &field)?;
                let radius = f.get("properties").and_then(|p| p.get("radius"));
                let field = format!("{name}.properties.radius");
                match radius.and_then(Value::as_f64) {
                    Some(r) if r.is_finite() && r > 0.0 => {
                        zones.push(Zone::Circle { x, y, radius: r })
                    }
                    _ => {
                        return Err(self.error(
                            &field,
                            radius.map_or("(missing)".into(), shown),
                            "a Point zone needs a radius in metres, a number > 0",
                        ));
                    }
                }
            }
            _ => {
                return Err(self.error(
                    &format!("{name}.geometry.type"),
                    geometry.get("type").map_or("(missing)".into(), shown),
                    "is not a zone: expected Polygon, MultiPolygon or Point (with a radius property)",
                ));
            }
        }
        Ok(())
    }
}

/// Read the no-fly zones of an RFC 7946 FeatureCollection (positions
/// `[lon, lat]`, WGS84 degrees) named `origin` in messages; `to_frame(lat,
/// lon)` places a position in the planning frame. Polygon features become
/// one [`Zone::Polygon`] each, MultiPolygons one per polygon, Point features
/// with a `radius` property (metres) a [`Zone::Circle`].
///
/// Errors, one line naming the feature: not a FeatureCollection, a geometry
/// that is not a zone, a ring with fewer than 4 positions or not closed, a
/// ring that crosses itself or another, a hole outside its outer ring,
/// coordinates out of range, a missing or non-positive radius, more than
/// [`MAX_FEATURES`] features or [`MAX_VERTICES`] positions.
pub fn parse(
    text: &str,
    origin: &str,
    to_frame: &dyn Fn(f64, f64) -> Result<[f64; 2]>,
) -> Result<Vec<Zone>> {
    let value: Value = serde_json::from_str(text).map_err(|e| Error::json(origin, &e))?;
    let kind = value.get("type");
    if kind.and_then(Value::as_str) != Some("FeatureCollection") {
        return Err(Error::field(
            origin,
            "type",
            kind.map_or("(missing)".into(), shown),
            "a zone file must be a GeoJSON \"FeatureCollection\"",
        ));
    }
    let Some(features) = value.get("features").and_then(Value::as_array) else {
        return Err(Error::field(
            origin,
            "features",
            value.get("features").map_or("(missing)".into(), shown),
            "must be an array of features",
        ));
    };
    if features.len() > MAX_FEATURES {
        return Err(Error::field(
            origin,
            "features",
            format!("{} features", features.len()),
            format!("a zone file may hold at most {MAX_FEATURES}"),
        ));
    }
    let mut reader = Reader {
        origin,
        to_frame,
        positions: 0,
    };
    let mut zones = Vec::new();
    for (i, f) in features.iter().enumerate() {
        reader.feature(f, i, &mut zones)?;
    }
    Ok(zones)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Frame = degrees as they are: the geometry below is worked out on the
    /// numbers of the file.
    fn same(lat: f64, lon: f64) -> Result<[f64; 2]> {
        Ok([lon, lat])
    }

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
    }

    fn at(x: f64, y: f64) -> [f64; 3] {
        [x, y, 123.0]
    }

    fn near(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }

    fn ten() -> Zone {
        Zone::Polygon {
            rings: vec![square(0.0, 0.0, 10.0, 10.0)],
        }
    }

    fn ten_with_hole() -> Zone {
        Zone::Polygon {
            rings: vec![square(0.0, 0.0, 10.0, 10.0), square(3.0, 3.0, 7.0, 7.0)],
        }
    }

    #[test]
    fn gap_to_a_square_is_the_distance_to_its_nearest_edge_or_corner() {
        let z = ten();
        // Parallel to the edge x = 10, two to its right.
        near(z.gap(at(12.0, 2.0), at(12.0, 8.0)), 2.0);
        // Nearest the corner (10, 10) from the start (13, 14): a 3-4-5 triangle.
        near(z.gap(at(13.0, 14.0), at(20.0, 20.0)), 5.0);
        // Below the square, its nearest point (4, -3) to the edge y = 0.
        near(z.gap(at(-4.0, -3.0), at(4.0, -3.0)), 3.0);
        // Through the boundary, and wholly inside.
        assert_eq!(z.gap(at(5.0, 5.0), at(15.0, 5.0)), 0.0);
        assert_eq!(z.gap(at(2.0, 2.0), at(8.0, 8.0)), 0.0);
        // Across the whole square, both ends outside.
        assert_eq!(z.gap(at(-1.0, 5.0), at(11.0, 5.0)), 0.0);
        // A single point one unit off the corner diagonal: sqrt(2).
        near(z.gap(at(11.0, 11.0), at(11.0, 11.0)), 2f64.sqrt());
    }

    #[test]
    fn a_segment_in_a_hole_is_as_far_as_the_hole_s_edge() {
        let z = ten_with_hole();
        // In the hole [3, 7]^2, one from its left and right edges.
        near(z.gap(at(4.0, 5.0), at(6.0, 5.0)), 1.0);
        // The hole's centre: two from every edge.
        near(z.gap(at(5.0, 5.0), at(5.0, 5.0)), 2.0);
        // In the filled band between the outer ring and the hole.
        assert_eq!(z.gap(at(1.0, 1.0), at(2.0, 1.0)), 0.0);
        // From the hole out through its edge x = 7 into the filled band.
        assert_eq!(z.gap(at(4.0, 5.0), at(8.0, 5.0)), 0.0);
        assert!(z.contains(1.0, 1.0) && !z.contains(5.0, 5.0) && !z.contains(11.0, 5.0));
    }

    #[test]
    fn gap_to_a_circle_is_the_distance_to_its_axis_less_the_radius() {
        let z = Zone::Circle {
            x: 0.0,
            y: 0.0,
            radius: 3.0,
        };
        near(z.gap(at(-10.0, 5.0), at(10.0, 5.0)), 2.0);
        // The axis is nearest the end (6, 8): 10 - 3.
        near(z.gap(at(6.0, 8.0), at(12.0, 16.0)), 7.0);
        assert_eq!(z.gap(at(-10.0, 1.0), at(10.0, 1.0)), 0.0);
        assert_eq!(z.gap(at(1.0, 1.0), at(1.0, 1.0)), 0.0);
        assert_eq!(
            z.bbox(),
            Bbox {
                x: [-3.0, 3.0],
                y: [-3.0, 3.0]
            }
        );
    }

    #[test]
    fn the_box_cull_never_drops_a_segment_within_reach() {
        let b = ten().bbox();
        assert_eq!(
            b,
            Bbox {
                x: [0.0, 10.0],
                y: [0.0, 10.0]
            }
        );
        assert!(b.near(at(12.0, -50.0), at(12.0, 50.0), 2.5));
        assert!(!b.near(at(13.0, -50.0), at(13.0, 50.0), 2.5));
        assert!(!b.near(at(-5.0, 11.0), at(15.0, 11.0), 0.5));
    }

    fn feature(geometry: &str) -> String {
        format!(r#"{{"type": "Feature", "properties": {{}}, "geometry": {geometry}}}"#)
    }

    fn collection(features: &[String]) -> String {
        format!(
            r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
            features.join(",")
        )
    }

    fn polygon(rings: &str) -> String {
        feature(&format!(r#"{{"type": "Polygon", "coordinates": {rings}}}"#))
    }

    const SQUARE: &str = "[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]";

    #[test]
    fn polygons_multipolygons_and_points_become_zones() {
        let text = collection(&[
            polygon(&format!("[{SQUARE}, [[3, 3], [3, 7], [7, 7], [7, 3], [3, 3]]]")),
            feature(&format!(
                r#"{{"type": "MultiPolygon", "coordinates": [[{SQUARE}], [[[20, 0, 5], [30, 0, 5], [20, 10, 5], [20, 0, 5]]]]}}"#
            )),
            r#"{"type": "Feature", "properties": {"radius": 250, "name": "tower"}, "geometry": {"type": "Point", "coordinates": [-3.5, 40.25]}}"#.into(),
        ]);
        let zones = parse(&text, "z.geojson", &same).unwrap();
        assert_eq!(zones.len(), 4);
        assert_eq!(zones[0], ten_with_hole_ccw_hole_cw());
        assert_eq!(zones[1], ten());
        assert_eq!(
            zones[2],
            Zone::Polygon {
                rings: vec![vec![[20.0, 0.0], [30.0, 0.0], [20.0, 10.0], [20.0, 0.0]]]
            }
        );
        assert_eq!(
            zones[3],
            Zone::Circle {
                x: -3.5,
                y: 40.25,
                radius: 250.0
            }
        );
        // Positions go through the conversion as (lat, lon).
        let shifted = parse(&text, "z.geojson", &|lat, lon| Ok([lon + 100.0, lat * 2.0])).unwrap();
        assert_eq!(
            shifted[3],
            Zone::Circle {
                x: 96.5,
                y: 80.5,
                radius: 250.0
            }
        );
        // The front file's form round-trips.
        let json = serde_json::to_string(&zones).unwrap();
        assert!(json.contains(r#""kind":"circle""#), "{json}");
        assert_eq!(serde_json::from_str::<Vec<Zone>>(&json).unwrap(), zones);
    }

    fn ten_with_hole_ccw_hole_cw() -> Zone {
        Zone::Polygon {
            rings: vec![
                square(0.0, 0.0, 10.0, 10.0),
                vec![[3.0, 3.0], [3.0, 7.0], [7.0, 7.0], [7.0, 3.0], [3.0, 3.0]],
            ],
        }
    }

    #[test]
    fn repeated_positions_in_a_row_are_dropped() {
        let text = collection(&[polygon(
            "[[[0, 0], [10, 0], [10, 0], [10, 10], [0, 10], [0, 0]]]",
        )]);
        assert_eq!(parse(&text, "z", &same).unwrap(), vec![ten()]);
    }

    /// The error of `text`, checked to be one line naming `field`.
    fn error(text: &str, field: &str, reason: &str) -> String {
        let e = parse(text, "z.geojson", &same).unwrap_err().to_string();
        assert!(!e.contains('\n'), "{e}");
        assert!(e.starts_with("z.geojson: "), "{e}");
        assert!(e.contains(&format!("`{field}`")), "want {field}: {e}");
        assert!(e.contains(reason), "want {reason:?}: {e}");
        e
    }

    #[test]
    fn a_file_that_is_not_a_feature_collection_is_refused() {
        error(r#"{"type": "Feature"}"#, "type", "FeatureCollection");
        error(r#"[1, 2]"#, "type", "FeatureCollection");
        error(
            r#"{"type": "FeatureCollection", "features": 3}"#,
            "features",
            "array",
        );
        let e = parse("{", "z.geojson", &same).unwrap_err().to_string();
        assert!(e.starts_with("z.geojson: line 1"), "{e}");
    }

    #[test]
    fn each_bad_feature_is_named_by_its_index() {
        let good = polygon(&format!("[{SQUARE}]"));
        let with = |bad: String| collection(&[good.clone(), good.clone(), bad]);
        error(
            &with(feature(
                r#"{"type": "LineString", "coordinates": [[0, 0], [1, 1]]}"#,
            )),
            "features[2].geometry.type",
            "expected Polygon, MultiPolygon or Point",
        );
        error(
            &with(r#"{"type": "Feature", "geometry": null}"#.into()),
            "features[2].geometry",
            "needs a geometry",
        );
        error(
            &with(polygon("[[[0, 0], [10, 0], [10, 10], [0, 10]]]")),
            "features[2].geometry.coordinates[0]",
            "not closed",
        );
        error(
            &with(polygon("[[[0, 0], [10, 0], [0, 0]]]")),
            "features[2].geometry.coordinates[0]",
            "at least 4 positions",
        );
        // A bow tie: edges 0 and 2 cross at (5, 5).
        error(
            &with(polygon("[[[0, 0], [10, 10], [10, 0], [0, 10], [0, 0]]]")),
            "features[2].geometry.coordinates[0]",
            "crosses itself: edge 0",
        );
        // A spike back along the edge it came by.
        error(
            &with(polygon("[[[0, 0], [10, 0], [10, 10], [10, 5], [0, 0]]]")),
            "features[2].geometry.coordinates[0]",
            "crosses itself",
        );
        error(
            &with(polygon("[[[0, 0], [5, 0], [10, 0], [0, 0]]]")),
            "features[2].geometry.coordinates[0]",
            "no area",
        );
        error(
            &with(polygon("[[[0, 0], [200, 0], [10, 10], [0, 0]]]")),
            "features[2].geometry.coordinates[0][1]",
            "out of range",
        );
        error(
            &with(polygon("[[[0, 0], [10, 95], [10, 10], [0, 0]]]")),
            "features[2].geometry.coordinates[0][1]",
            "out of range",
        );
        error(
            &with(polygon(r#"[[[0, 0], [10, "x"], [10, 10], [0, 0]]]"#)),
            "features[2].geometry.coordinates[0][1]",
            "[lon, lat]",
        );
        error(
            &with(polygon(&format!(
                "[{SQUARE}, [[20, 3], [20, 7], [27, 7], [20, 3]]]"
            ))),
            "features[2].geometry.coordinates[1]",
            "hole outside the outer ring",
        );
        error(
            &with(polygon(&format!(
                "[{SQUARE}, [[5, 5], [15, 5], [15, 6], [5, 5]]]"
            ))),
            "features[2].geometry.coordinates[1]",
            "crosses ring 0",
        );
        error(
            &with(feature(&format!(
                r#"{{"type": "MultiPolygon", "coordinates": [[{SQUARE}], [[[0, 0], [1, 1], [1, 0], [0, 1], [0, 0]]]]}}"#
            ))),
            "features[2].geometry.coordinates[1][0]",
            "crosses itself",
        );
        let point = |props: &str| {
            format!(
                r#"{{"type": "Feature", "properties": {props}, "geometry": {{"type": "Point", "coordinates": [1, 2]}}}}"#
            )
        };
        error(
            &with(point("{}")),
            "features[2].properties.radius",
            "needs a radius",
        );
        error(
            &with(point("null")),
            "features[2].properties.radius",
            "(missing)",
        );
        error(
            &with(point(r#"{"radius": -5}"#)),
            "features[2].properties.radius",
            "> 0",
        );
        error(
            &with(point(r#"{"radius": "50 m"}"#)),
            "features[2].properties.radius",
            "\"50 m\"",
        );
        error(
            &with(r#"{"type": "Point", "coordinates": [1, 2]}"#.into()),
            "features[2].type",
            "must be \"Feature\"",
        );
    }

    #[test]
    fn a_position_the_frame_cannot_hold_names_its_feature() {
        let text = collection(&[polygon(&format!("[{SQUARE}]"))]);
        let e = parse(&text, "z.geojson", &|lat, lon| {
            if lon > 5.0 {
                Err(Error::field("georeferencing", "point", lon, "off the map"))
            } else {
                Ok([lon, lat])
            }
        })
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`features[0].geometry.coordinates[0][1]` = [10,0]: cannot be placed"),
            "{e}"
        );
        assert!(e.contains("off the map") && !e.contains('\n'), "{e}");
        let nan = parse(&text, "z.geojson", &|_, _| Ok([f64::NAN, 0.0])).unwrap_err();
        assert!(nan.to_string().contains("not a finite point"), "{nan}");
    }

    #[test]
    fn a_file_with_too_many_positions_is_refused_before_it_is_held() {
        let one = "[[[0, 0], [1, 0], [1, 1], [0, 0]]]";
        let many = vec![one; MAX_VERTICES / 4 + 1].join(",");
        let text = collection(&[feature(&format!(
            r#"{{"type": "MultiPolygon", "coordinates": [{many}]}}"#
        ))]);
        error(
            &text,
            "features[0].geometry.coordinates[25000][0][0]",
            "more than 100000 positions",
        );
        let features = vec![polygon(&format!("[{SQUARE}]")); MAX_FEATURES + 1];
        error(&collection(&features), "features", "at most 10000");
    }

    #[test]
    fn a_start_in_or_near_a_zone_is_found() {
        let zones = [ten(), ten_with_hole()];
        assert_eq!(first_blocking(&zones, 5.0, 5.0, 1.0), Some((0, 0.0)));
        // 1.5 right of the square: clear of a UAV of size 1, not of size 2.
        assert_eq!(first_blocking(&zones, 11.5, 5.0, 1.0), None);
        assert_eq!(first_blocking(&zones, 11.5, 5.0, 2.0), Some((0, 1.5)));
        // In the hole of zone 1 but inside zone 0.
        assert_eq!(first_blocking(&zones[1..], 5.0, 5.0, 1.0), None);
    }

    #[test]
    fn check_refuses_tampered_zones() {
        let ok = [
            ten_with_hole(),
            Zone::Circle {
                x: 1.0,
                y: 2.0,
                radius: 3.0,
            },
        ];
        check(&ok, "f.json", "problem.zones", 1e9).unwrap();
        let bad = |z: Zone, field: &str| {
            let e = check(&[ten(), z], "f.json", "problem.zones", 1e9)
                .unwrap_err()
                .to_string();
            assert!(e.contains(&format!("`{field}`")), "want {field}: {e}");
        };
        bad(
            Zone::Circle {
                x: f64::NAN,
                y: 0.0,
                radius: 1.0,
            },
            "problem.zones[1]",
        );
        bad(
            Zone::Circle {
                x: 0.0,
                y: 0.0,
                radius: 0.0,
            },
            "problem.zones[1]",
        );
        bad(Zone::Polygon { rings: vec![] }, "problem.zones[1]");
        let mut open = square(0.0, 0.0, 1.0, 1.0);
        open.pop();
        bad(
            Zone::Polygon { rings: vec![open] },
            "problem.zones[1].rings[0]",
        );
        bad(
            Zone::Polygon {
                rings: vec![vec![
                    [0.0, 0.0],
                    [1.0, 1.0],
                    [1.0, 0.0],
                    [0.0, 1.0],
                    [0.0, 0.0],
                ]],
            },
            "problem.zones[1].rings[0]",
        );
        bad(
            Zone::Polygon {
                rings: vec![vec![[0.0, 0.0], [2e9, 0.0], [1.0, 1.0], [0.0, 0.0]]],
            },
            "problem.zones[1].rings[0][1]",
        );
        bad(
            Zone::Polygon {
                rings: vec![square(0.0, 0.0, 1.0, 1.0), square(5.0, 5.0, 6.0, 6.0)],
            },
            "problem.zones[1].rings[1]",
        );
    }
}
