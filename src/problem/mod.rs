//! The planning problem (terrain, threats, start, goal, bounds) and its four
//! objectives F1..F4 (SPEC section 1) with the terrain check.
//! [`Problem::evaluate`] is the hot path of every optimiser: it takes
//! interior nodes `(x, y, h)` and allocates nothing, working in a
//! caller-owned [`Scratch`].

use crate::clearance::{GroundStep, SegmentClearance};
pub use crate::objective::altitude::altitude_cost;
pub use crate::objective::danger::{distance_to_segment, threat_and_zone_cost, threat_cost};
pub use crate::objective::length::path_length_cost;
use crate::objective::smoothness::{TURNS, add_turns, turn_arguments};
pub use crate::objective::smoothness::{angle_between, smoothness_cost};
use crate::objective::time::{Speeds, flight_time_cost};
use crate::objective::{Inputs, is_zero, norm, sub};
use crate::path::{NavEncoding, segment_limits};
use crate::raster::Raster;
use crate::terrain::Dem;
use crate::types::Georef;
pub use crate::types::{Bounds, Frame, Objectives, Point, Threat, VerticalDatum};
use crate::zones::{Ground, Zone, ZoneSet};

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

/// The ground of the zones' AGL limits: the terrain check's heights above
/// it along the segment ([`Terrain::segment_clearance`]).
impl Ground for Terrain {
    #[inline]
    fn agl_range(&self, a: [f64; 3], b: [f64; 3]) -> [f64; 2] {
        let c = self.segment_clearance(a, b);
        [c.min, c.max]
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
    /// No-fly zones, vertical prisms (cut by their floors and ceilings)
    /// that count in F2 like the threats (empty unless
    /// [`Problem::with_zones`] gives some).
    pub zones: ZoneSet,
    /// The vehicle's speeds when the problem plans the flight time F5 too
    /// ([`Problem::with_flight_time`]); `None`: the paper's F1..F4.
    pub flight_time: Option<Speeds>,
    /// The vertical datum of the terrain's heights, when the scenario
    /// states it.
    pub vertical_datum: Option<VerticalDatum>,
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
            flight_time: None,
            vertical_datum: None,
        }
    }

    /// The same problem planning the flight time F5 at `speeds` as well.
    pub fn with_flight_time(mut self, speeds: Speeds) -> Self {
        self.flight_time = Some(speeds);
        self
    }

    /// How many objectives the problem plans: its objective vectors' length.
    #[inline]
    pub fn objective_count(&self) -> usize {
        crate::objective::PAPER + usize::from(self.flight_time.is_some())
    }

    /// The same problem over terrain whose heights are above `datum`.
    pub fn with_vertical_datum(mut self, datum: Option<VerticalDatum>) -> Self {
        self.vertical_datum = datum;
        self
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

    /// Build now, on all cores, what the segment check reads over a raster
    /// (its span pyramid), which the first check would otherwise build on
    /// one thread while the swarm's others wait. Nothing for the node
    /// check or other ground. Call it outside the rayon pool's workers.
    pub fn prepare_terrain_check(&self) {
        if let (TerrainCheck::Segments, Terrain::Raster(r)) = (self.terrain_check, &self.terrain) {
            r.prepare_segment_check();
        }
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

    /// What the objectives read of the path `abs` through the interior
    /// `nodes` and of this problem ([`crate::objective::evaluate_each`]).
    pub fn inputs<'a>(&'a self, nodes: &'a [Point], abs: &'a [[f64; 3]]) -> Inputs<'a> {
        Inputs {
            abs,
            nodes,
            r_min: self.r_min,
            threats: &self.threats,
            zones: &self.zones,
            uav_size: self.uav_size,
            danger_distance: self.danger_distance,
            band: self.bounds.h,
            speeds: self.flight_time.unwrap_or_default(),
            m: self.objective_count(),
            ground: &self.terrain,
        }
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
                &self.terrain,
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
        match &self.flight_time {
            None => Objectives::from([f1, f2, f3, f4]),
            Some(speeds) => {
                Objectives::from([f1, f2, f3, f4, flight_time_cost(abs, self.r_min, speeds)])
            }
        }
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
