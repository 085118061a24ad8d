//! The planning problem (terrain, threats, start, goal, bounds) and its four
//! objectives F1..F4 (SPEC section 1). [`Problem::evaluate`] is the hot path
//! of every optimiser: it takes interior nodes `(x, y, h)` and allocates
//! nothing, working in a caller-owned [`Scratch`].

use crate::path::{Bounds, Point, segment_limits};
use crate::terrain::Dem;

/// The four objective values, all minimised; `inf` marks an infeasible path.
pub type Objectives = [f64; 4];

/// Coordinate frame of a scenario (SPEC section 1, "Frames").
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    /// 1-based raster column / row of a DEM, pixel units.
    Grid,
    /// Metres east / north of a geographic origin over flat ground.
    Local,
}

/// Ground height under a horizontal position.
#[derive(Debug, Clone)]
pub enum Terrain {
    Flat(f64),
    Dem(Dem),
}

impl Terrain {
    /// Terrain height at `(x, y)` in the problem's frame.
    #[inline]
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        match self {
            Terrain::Flat(h) => *h,
            Terrain::Dem(dem) => dem.height_at(x, y),
        }
    }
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
    /// Assemble a problem; `r_min` and `r_max` follow from start, goal and nodes.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: String,
        frame: Frame,
        terrain: Terrain,
        threats: Vec<Threat>,
        start: Point,
        goal: Point,
        bounds: Bounds,
        nodes: usize,
        uav_size: f64,
        danger_distance: f64,
    ) -> Self {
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
        }
    }

    /// Altitude above sea level of a point `(x, y, h)`.
    #[inline]
    pub fn absolute(&self, p: Point) -> [f64; 3] {
        [p[0], p[1], p[2] + self.terrain.height_at(p[0], p[1])]
    }

    /// Fill `abs` with start, the interior `nodes` and goal in `(x, y, z_abs)`.
    pub fn absolute_path(&self, nodes: &[Point], abs: &mut Vec<[f64; 3]>) {
        abs.clear();
        abs.push(self.absolute(self.start));
        abs.extend(nodes.iter().map(|&p| self.absolute(p)));
        abs.push(self.absolute(self.goal));
    }

    /// F1..F4 of the path through the interior `nodes` (`(x, y, h)`).
    pub fn evaluate(&self, nodes: &[Point], abs: &mut Vec<[f64; 3]>) -> Objectives {
        self.absolute_path(nodes, abs);
        [
            path_length_cost(abs, self.r_min),
            threat_cost(abs, &self.threats, self.uav_size, self.danger_distance),
            altitude_cost(
                nodes.iter().map(|p| p[2]),
                self.bounds.h[0],
                self.bounds.h[1],
            ),
            smoothness_cost(abs),
        ]
    }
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
pub fn threat_cost(abs: &[[f64; 3]], threats: &[Threat], size: f64, danger: f64) -> f64 {
    let segments = abs.len().saturating_sub(1);
    if threats.is_empty() || segments == 0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for t in threats {
        let collide = size + t.radius;
        let safe = collide + danger;
        for w in abs.windows(2) {
            // Most segments are far from most threats: compare squares first.
            let d2 = distance_to_segment_squared(t.x, t.y, w[0], w[1]);
            if d2 >= safe * safe {
                continue;
            }
            if d2 <= collide * collide {
                return f64::INFINITY;
            }
            sum += 1.0 - (d2.sqrt() - collide) / danger;
        }
    }
    sum / (threats.len() * segments) as f64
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

/// Angle between two vectors, `atan2(|a x b|, a . b)`, in `[0, pi]`.
#[inline]
pub fn angle_between(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    norm(c).atan2(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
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
    for j in 1..=n {
        let incoming = (0..j).rev().map(seg).find(|v| !is_zero(*v));
        let outgoing = (j..=n).map(seg).find(|v| !is_zero(*v));
        if let (Some(a), Some(b)) = (incoming, outgoing) {
            sum += angle_between(a, b);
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
