//! The corridor search: a feasibility-first planner on a 3D lattice in the
//! planning frame, usable alone (`plan --algorithm lattice`, `scenarios
//! generate --certify`) and as the seed of the improved NMOPSO.
//!
//! The lattice is the navigation chain's own space `(x, y, h)`: columns
//! about 1/100 of the map's larger side apart, heights on evenly spaced
//! levels inside the altitude band (5 % of its width in from each edge).
//! Each column links to its 16 nearest directions (the 8 neighbours and the
//! 8 knight's moves), at the same level or one up or down where the climb
//! stays within `theta_max`; start and goal link to the columns within two
//! cells. An edge exists when it keeps clear of every threat's collision
//! zone (`D + R`) and every no-fly zone (`D`) by a margin, and, with
//! [`TerrainCheck::Segments`], when its straight segment (altitude linear in
//! `z_abs`) stays in the band over the ground; with [`TerrainCheck::Nodes`]
//! the band holds by construction, as every lattice point is in it. A* over
//! the absolute 3D length (the length F1 measures), optionally weighted by
//! threat danger and distance from the band's middle, finds a path. It is
//! fitted to the problem's `n` nodes three ways: `n` of its own points
//! chosen by dynamic programming so that every chord is an edge and every
//! bend keeps the chain's turn and climb limits; and, on the path pulled
//! straight wherever the straight segment is also an edge, at equal arc
//! lengths or with its corners as nodes. Each fit is turned into
//! navigation variables ([`NavEncoding::encode`]) and evaluated.
//!
//! When no path exists, the search is run again with each constraint
//! relaxed in turn (threats, zones, band, climb) to name the one that
//! binds ([`Report::describe`]).

use crate::params::Params;
use crate::pareto::weighted_sum;
use crate::path::{Encoding, NavEncoding, Point};
use crate::problem::{Objectives, Problem, Scratch, TerrainCheck, distance_to_segment};
use crate::zones::Zone;
use hops::{HopTable, bends_within, distance, heading};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

mod hops;

/// Columns across the map's larger side.
const COLUMNS: f64 = 100.0;
/// Most height levels in the band.
const MAX_LEVELS: usize = 6;
/// The heuristic's weight: A* finds a path within this factor of the
/// lattice's cheapest, expanding far fewer states.
const GREED: f64 = 1.5;
/// The lattice's 16 directions: 8 neighbours, 8 knight's moves.
const DIRECTIONS: [(i32, i32); 16] = [
    (1, 0),
    (0, 1),
    (-1, 0),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
    (2, 1),
    (1, 2),
    (-2, 1),
    (-1, 2),
    (2, -1),
    (1, -2),
    (-2, -1),
    (-1, -2),
];
/// The longest lattice edge, in cells (a knight's move).
const LONGEST: f64 = 2.237;

/// A constraint the search can relax, to find the one that binds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    Threats,
    Zones,
    Band,
    Climb,
}

impl Constraint {
    const ALL: [Constraint; 4] = [
        Constraint::Threats,
        Constraint::Zones,
        Constraint::Band,
        Constraint::Climb,
    ];

    fn name(self) -> &'static str {
        match self {
            Constraint::Threats => "threats",
            Constraint::Zones => "no-fly zones",
            Constraint::Band => "altitude band",
            Constraint::Climb => "climb limit",
        }
    }
}

/// How an A* run prices an edge, beyond its absolute length.
#[derive(Debug, Clone, Copy)]
struct Weights {
    /// Multiplies the edge's largest F2 danger term (0..1).
    danger: f64,
    /// Multiplies the edge's mean distance from the band's middle, as a
    /// fraction of half the band.
    altitude: f64,
}

/// The lattice paths priced for the seeds: the shortest, and one that
/// keeps out of danger zones and near the band's middle.
const PRICES: [Weights; 2] = [
    Weights {
        danger: 0.0,
        altitude: 0.0,
    },
    Weights {
        danger: 4.0,
        altitude: 0.5,
    },
];

/// A fitted path: navigation variables and what the problem makes of them.
#[derive(Debug, Clone)]
pub struct Seed {
    pub nav: Vec<f64>,
    pub cost: Objectives,
    /// Degree of constraint violation ([`crate::violation`]); 0 if feasible.
    pub violation: f64,
}

/// What [`search`] found and what it cost.
#[derive(Debug, Clone)]
pub struct Report {
    /// Fitted paths, best first (feasible before infeasible, then by the
    /// weighted sum, then by violation).
    pub seeds: Vec<Seed>,
    /// Lattice paths found (before pulling and fitting), `(x, y, h)` from
    /// start to goal.
    pub corridors: Vec<Vec<Point>>,
    /// Segment checks made (each is the work of one segment of an
    /// evaluation) and lattice states expanded.
    pub edge_checks: u64,
    pub expanded: u64,
    /// Column spacing (frame units) and number of height levels.
    pub cell: f64,
    pub levels: usize,
    /// When nothing was found: the constraints each of which, relaxed
    /// alone, lets the search through.
    pub binding: Vec<Constraint>,
    /// The problem's frame unit ("m" or "px") and band, for messages.
    unit: &'static str,
    band: [f64; 2],
}

impl Report {
    /// Whether the lattice holds a path from start to goal.
    pub fn found(&self) -> bool {
        !self.corridors.is_empty()
    }

    /// Whether a fitted path is feasible.
    pub fn feasible(&self) -> bool {
        self.seeds.iter().any(|s| s.violation == 0.0)
    }

    /// The search's cost in evaluations: its segment checks over the
    /// `n + 1` segments of one evaluation, plus the fitted paths evaluated.
    pub fn evaluations(&self, nodes: usize) -> u64 {
        self.edge_checks.div_ceil(nodes as u64 + 1) + self.seeds.len() as u64
    }

    /// One line: what was found, or which constraint binds.
    pub fn describe(&self) -> String {
        let lattice = format!(
            "lattice of columns {:.3} {} apart, {} height levels in {}..{} m",
            self.cell, self.unit, self.levels, self.band[0], self.band[1]
        );
        if self.found() {
            let feasible = self.seeds.iter().filter(|s| s.violation == 0.0).count();
            let verdict = if feasible > 0 {
                "solvable"
            } else {
                "corridor only (no fit to the nodes is feasible)"
            };
            return format!(
                "{verdict}: {} corridor path(s) on a {lattice}; {feasible} of {} fitted to the \
                 nodes feasible ({} states expanded, {} segment checks)",
                self.corridors.len(),
                self.seeds.len(),
                self.expanded,
                self.edge_checks
            );
        }
        let why = match self.binding.as_slice() {
            [] => "no single constraint relaxed alone opens a path".to_string(),
            [one] => format!("the binding constraint is the {}", one.name()),
            many => format!(
                "relaxing any one of {} opens a path",
                many.iter().map(|c| c.name()).collect::<Vec<_>>().join(", ")
            ),
        };
        format!(
            "not found: no path from start to goal on a {lattice} ({} states expanded); {why}",
            self.expanded
        )
    }
}

/// Search `problem`'s lattice for paths from start to goal and fit them to
/// its nodes ([`NavEncoding::for_problem`] of `params`).
pub fn search(problem: &Problem, params: &Params) -> Report {
    let mut lattice = Lattice::new(problem, params.theta_max);
    let mut corridors = Vec::new();
    // A margin of one cell first (the fit's chords cut the lattice path's
    // corners), then none.
    for margin in [lattice.cell, 0.0] {
        lattice.margin = margin;
        for weights in PRICES {
            if let Some(path) = lattice.astar(weights) {
                corridors.push(path);
            }
        }
        if !corridors.is_empty() {
            break;
        }
    }
    let mut binding = Vec::new();
    if corridors.is_empty() {
        lattice.margin = 0.0;
        for c in Constraint::ALL {
            lattice.relaxed = Some(c);
            if lattice.astar(PRICES[0]).is_some() {
                binding.push(c);
            }
        }
        lattice.relaxed = None;
    }
    let encoding = NavEncoding::for_problem(problem, params);
    let mut seeds: Vec<Seed> = Vec::new();
    let mut scratch = Scratch::new(problem.nodes);
    for corridor in &corridors {
        for nodes in lattice.fits(corridor, (params.theta_max, params.psi_max)) {
            let nav = encoding.encode(&nodes);
            encoding.decode(&nav, &mut scratch.nodes);
            let cost = problem.evaluate(&scratch.nodes, &mut scratch.abs);
            let violation =
                crate::violation::violation(problem, &scratch.nodes, &scratch.abs, &cost);
            seeds.push(Seed {
                nav,
                cost,
                violation,
            });
        }
    }
    seeds.sort_by(|a, b| {
        let sum = |s: &Seed| weighted_sum(&s.cost);
        (a.violation, sum(a))
            .partial_cmp(&(b.violation, sum(b)))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Report {
        seeds,
        corridors,
        edge_checks: lattice.checks,
        expanded: lattice.expanded,
        cell: lattice.cell,
        levels: lattice.heights.len(),
        binding,
        unit: if problem.frame.is_metric() { "m" } else { "px" },
        band: problem.bounds.h,
    }
}

/// The lattice of one problem, and the counts of its work.
struct Lattice<'a> {
    problem: &'a Problem,
    nx: usize,
    ny: usize,
    origin: [f64; 2],
    cell: f64,
    heights: Vec<f64>,
    /// Ground under every column, row by row.
    ground: Vec<f64>,
    /// Per column, the obstacles (threats, then zones numbered after them)
    /// an edge from it might come near.
    near: Vec<Vec<u32>>,
    tan_climb: f64,
    margin: f64,
    relaxed: Option<Constraint>,
    checks: u64,
    expanded: u64,
}

/// The start and goal's state numbers are the two after the lattice's.
#[derive(Clone, Copy)]
struct Ends {
    start: usize,
    goal: usize,
}

impl<'a> Lattice<'a> {
    fn new(problem: &'a Problem, theta_max: f64) -> Lattice<'a> {
        let b = problem.bounds;
        let (wx, wy) = (b.x[1] - b.x[0], b.y[1] - b.y[0]);
        let cell = (wx.max(wy) / COLUMNS).max(f64::MIN_POSITIVE);
        let nx = (wx / cell).floor() as usize + 1;
        let ny = (wy / cell).floor() as usize + 1;
        let tan_climb = theta_max.tan().max(0.0);
        let [lo, hi] = b.h;
        let inset = 0.05 * (hi - lo);
        let (lo, hi) = (lo + inset, hi - inset);
        // Levels close enough that a one-cell move may change level.
        let spacing = (cell * tan_climb).max(f64::MIN_POSITIVE);
        let levels = (((hi - lo) / spacing).ceil() as usize + 1).clamp(2, MAX_LEVELS);
        let heights = (0..levels)
            .map(|k| lo + (hi - lo) * k as f64 / (levels - 1) as f64)
            .collect();
        let mut lattice = Lattice {
            problem,
            nx,
            ny,
            origin: [b.x[0], b.y[0]],
            cell,
            heights,
            ground: Vec::with_capacity(nx * ny),
            near: Vec::with_capacity(nx * ny),
            tan_climb,
            margin: 0.0,
            relaxed: None,
            checks: 0,
            expanded: 0,
        };
        let reach = LONGEST * cell + cell + problem.uav_size;
        for j in 0..ny {
            for i in 0..nx {
                let [x, y] = lattice.column(i, j);
                lattice.ground.push(problem.terrain.height_at(x, y));
                let p = [x, y, 0.0];
                let threats = problem
                    .threats
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| (t.x - x).hypot(t.y - y) <= t.radius + reach);
                let zones = problem
                    .zones
                    .with_boxes()
                    .enumerate()
                    .filter(|(_, (_, bbox))| bbox.near(p, p, reach));
                let count = problem.threats.len();
                lattice.near.push(
                    threats
                        .map(|(k, _)| k as u32)
                        .chain(zones.map(|(k, _)| (count + k) as u32))
                        .collect(),
                );
            }
        }
        lattice
    }

    fn column(&self, i: usize, j: usize) -> [f64; 2] {
        [
            (self.origin[0] + i as f64 * self.cell).min(self.problem.bounds.x[1]),
            (self.origin[1] + j as f64 * self.cell).min(self.problem.bounds.y[1]),
        ]
    }

    fn states(&self) -> usize {
        self.nx * self.ny * self.heights.len()
    }

    fn ends(&self) -> Ends {
        Ends {
            start: self.states(),
            goal: self.states() + 1,
        }
    }

    /// The point `(x, y, h)` of state `s`.
    fn point(&self, s: usize) -> Point {
        let ends = self.ends();
        if s == ends.start {
            return self.problem.start;
        }
        if s == ends.goal {
            return self.problem.goal;
        }
        let levels = self.heights.len();
        let (c, k) = (s / levels, s % levels);
        let [x, y] = self.column(c % self.nx, c / self.nx);
        [x, y, self.heights[k]]
    }

    fn ground_of(&self, s: usize, p: Point) -> f64 {
        if s < self.states() {
            self.ground[s / self.heights.len()]
        } else {
            self.problem.terrain.height_at(p[0], p[1])
        }
    }

    /// The nearest column to `(x, y)`.
    fn nearest(&self, p: Point) -> (usize, usize) {
        let at =
            |v: f64, o: f64, n: usize| (((v - o) / self.cell).round().max(0.0) as usize).min(n - 1);
        (
            at(p[0], self.origin[0], self.nx),
            at(p[1], self.origin[1], self.ny),
        )
    }

    /// Whether the straight segment `a`-`b` (`(x, y, h)`) is an edge:
    /// within the climb limit, clear of the obstacles `near` lists (all of
    /// them when `None`) by the margin, and in the band along it when the
    /// problem checks segments. Counts one segment check.
    fn clear(&mut self, a: Point, b: Point, near: Option<usize>) -> bool {
        self.checks += 1;
        let p = self.problem;
        if !self.climbable(a, b) {
            return false;
        }
        let count = p.threats.len();
        let blocked = |k: usize| -> bool {
            if k < count {
                let t = &p.threats[k];
                self.relaxed != Some(Constraint::Threats)
                    && distance_to_segment(t.x, t.y, a, b) <= p.uav_size + t.radius + self.margin
            } else {
                let zone = &p.zones[k - count];
                self.relaxed != Some(Constraint::Zones)
                    && match *zone {
                        Zone::Circle { x, y, radius, .. } => {
                            distance_to_segment(x, y, a, b) - radius <= p.uav_size + self.margin
                        }
                        Zone::Polygon { .. } => {
                            p.zones.gap(k - count, a, b) <= p.uav_size + self.margin
                        }
                    }
            }
        };
        let hit = match near {
            Some(c) => self.near[c].iter().any(|&k| blocked(k as usize)),
            None => (0..count + p.zones.len()).any(blocked),
        };
        if hit {
            return false;
        }
        if p.terrain_check == TerrainCheck::Segments && self.relaxed != Some(Constraint::Band) {
            let [lo, hi] = p.bounds.h;
            let (za, zb) = (p.absolute(a), p.absolute(b));
            return p.terrain.segment_in_band(za, zb, lo, hi);
        }
        true
    }

    /// The price of the edge `a`-`b` between states `sa` and `sb`.
    fn price(&self, (sa, a): (usize, Point), (sb, b): (usize, Point), w: Weights) -> f64 {
        let dz = (b[2] + self.ground_of(sb, b)) - (a[2] + self.ground_of(sa, a));
        let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + dz * dz).sqrt();
        let p = self.problem;
        let mut factor = 1.0;
        if w.danger > 0.0 && p.danger_distance > 0.0 {
            let worst = p
                .threats
                .iter()
                .map(|t| {
                    let d = distance_to_segment(t.x, t.y, a, b) - p.uav_size - t.radius;
                    (1.0 - d / p.danger_distance).clamp(0.0, 1.0)
                })
                .fold(0.0, f64::max);
            factor += w.danger * worst;
        }
        if w.altitude > 0.0 {
            let [lo, hi] = p.bounds.h;
            let (mid, half) = (0.5 * (lo + hi), (0.5 * (hi - lo)).max(f64::MIN_POSITIVE));
            factor += w.altitude * (0.5 * (a[2] + b[2]) - mid).abs() / half;
        }
        length * factor
    }

    /// Weighted A* (heuristic times [`GREED`]) from start to goal priced
    /// by `w`, checking each edge lazily, when the state it leads to is
    /// taken from the queue: the states' points, start to goal, or `None`
    /// when the goal cannot be reached.
    fn astar(&mut self, w: Weights) -> Option<Vec<Point>> {
        let ends = self.ends();
        let levels = self.heights.len();
        let goal = self.problem.goal;
        let heuristic = |p: Point| GREED * (goal[0] - p[0]).hypot(goal[1] - p[1]);
        let mut g = vec![f64::INFINITY; self.states() + 2];
        let mut from = vec![usize::MAX; self.states() + 2];
        let mut done = vec![false; self.states() + 2];
        // (priority, state, parent, cost so far); ties by state number.
        let mut heap = BinaryHeap::new();
        g[ends.start] = 0.0;
        heap.push(Reverse((0u64, ends.start, usize::MAX, 0u64)));
        let (gi, gj) = self.nearest(goal);
        let mut next: Vec<usize> = Vec::new();
        while let Some(Reverse((_, s, parent, cost))) = heap.pop() {
            if done[s] {
                continue;
            }
            let a = self.point(s);
            if parent != usize::MAX {
                let near = (parent < self.states()).then(|| parent / levels);
                if !self.clear(self.point(parent), a, near) {
                    continue;
                }
            }
            done[s] = true;
            from[s] = parent;
            self.expanded += 1;
            if s == ends.goal {
                let mut path = vec![a];
                let mut at = s;
                while from[at] != usize::MAX {
                    at = from[at];
                    path.push(self.point(at));
                }
                path.reverse();
                return Some(path);
            }
            next.clear();
            if s == ends.start {
                let (ci, cj) = self.nearest(a);
                for (i, j) in self.around(ci, cj) {
                    next.extend((0..levels).map(|k| (j * self.nx + i) * levels + k));
                }
            } else {
                let c = s / levels;
                let (i, j, k) = (c % self.nx, c / self.nx, s % levels);
                for (di, dj) in DIRECTIONS {
                    let (ni, nj) = (i as i64 + di as i64, j as i64 + dj as i64);
                    if ni < 0 || nj < 0 || ni >= self.nx as i64 || nj >= self.ny as i64 {
                        continue;
                    }
                    let nc = nj as usize * self.nx + ni as usize;
                    next.extend(
                        (k.saturating_sub(1)..(k + 2).min(levels)).map(|nk| nc * levels + nk),
                    );
                }
                if i.abs_diff(gi) <= 2 && j.abs_diff(gj) <= 2 {
                    next.push(ends.goal);
                }
            }
            let base = f64::from_bits(cost);
            for &t in &next {
                if done[t] {
                    continue;
                }
                let b = self.point(t);
                let through = base + self.price((s, a), (t, b), w);
                if through >= g[t] || !self.climbable(a, b) {
                    continue;
                }
                g[t] = through;
                let priority = through + heuristic(b);
                heap.push(Reverse((priority.to_bits(), t, s, through.to_bits())));
            }
        }
        None
    }

    /// Whether `a`-`b` keeps within the climb limit (unless relaxed).
    fn climbable(&self, a: Point, b: Point) -> bool {
        let run = (b[0] - a[0]).hypot(b[1] - a[1]);
        self.relaxed == Some(Constraint::Climb)
            || (b[2] - a[2]).abs() <= self.tan_climb * run + 1e-9
    }

    /// The columns within two cells of column `(i, j)`.
    fn around(&self, i: usize, j: usize) -> impl Iterator<Item = (usize, usize)> + use<> {
        let (nx, ny) = (self.nx, self.ny);
        (j.saturating_sub(2)..(j + 3).min(ny))
            .flat_map(move |j| (i.saturating_sub(2)..(i + 3).min(nx)).map(move |i| (i, j)))
    }

    /// `path` pulled straight: from each kept point, the farthest later
    /// point reached by a run of points each joined to it by an edge.
    fn pull(&mut self, path: &[Point]) -> Vec<Point> {
        let mut out = vec![path[0]];
        let mut i = 0;
        while i + 1 < path.len() {
            let mut j = i + 1;
            while j + 1 < path.len() && self.clear(path[i], path[j + 1], None) {
                j += 1;
            }
            out.push(path[j]);
            i = j;
        }
        out
    }

    /// The problem's `n` interior nodes placed on the lattice path `path`
    /// (`(x, y, h)` from start to goal) in three ways: on its own points
    /// by [`Lattice::hops`]; and on the path pulled straight, at equal arc
    /// lengths,
    /// and with every corner a node and the segments shared among the
    /// pieces by length (when there are no more pieces than segments).
    /// Along a piece, `h` is linear at the nodes check, and `z_abs` at the
    /// segments check (so a node lies on the segment that was checked).
    fn fits(&mut self, path: &[Point], limits: (f64, f64)) -> Vec<Vec<Point>> {
        let n = self.problem.nodes;
        let mut out: Vec<Vec<Point>> = self.hops(path, limits).into_iter().collect();
        let corridor = &self.pull(path);
        let lengths: Vec<f64> = corridor
            .windows(2)
            .map(|w| {
                (w[1][0] - w[0][0])
                    .hypot(w[1][1] - w[0][1])
                    .hypot(w[1][2] - w[0][2])
            })
            .collect();
        let total: f64 = lengths.iter().sum();
        // Equal arc lengths.
        let mut nodes = Vec::with_capacity(n);
        let (mut piece, mut before) = (0, 0.0);
        for k in 1..=n {
            let s = total * k as f64 / (n + 1) as f64;
            while piece + 1 < lengths.len() && before + lengths[piece] < s {
                before += lengths[piece];
                piece += 1;
            }
            let t = if lengths[piece] > 0.0 {
                ((s - before) / lengths[piece]).clamp(0.0, 1.0)
            } else {
                0.0
            };
            nodes.push(self.along(corridor[piece], corridor[piece + 1], t));
        }
        out.push(nodes);
        // Corners kept, by largest remainder.
        let pieces = lengths.len();
        if pieces > 1 && pieces <= n + 1 && total > 0.0 {
            let share: Vec<f64> = lengths
                .iter()
                .map(|l| (n + 1 - pieces) as f64 * l / total)
                .collect();
            let mut counts: Vec<usize> = share.iter().map(|s| 1 + s.floor() as usize).collect();
            let mut order: Vec<usize> = (0..pieces).collect();
            order.sort_by(|&a, &b| {
                (share[b] - share[b].floor()).total_cmp(&(share[a] - share[a].floor()))
            });
            let mut left = n + 1 - counts.iter().sum::<usize>();
            for &k in order.iter().cycle().take(pieces * (n + 1)) {
                if left == 0 {
                    break;
                }
                counts[k] += 1;
                left -= 1;
            }
            let mut nodes = Vec::with_capacity(n);
            for (k, &m) in counts.iter().enumerate() {
                for q in 1..=m {
                    if nodes.len() < n && (k + 1 < pieces || q < m) {
                        nodes.push(self.along(corridor[k], corridor[k + 1], q as f64 / m as f64));
                    }
                }
            }
            if nodes.len() == n {
                out.push(nodes);
            }
        }
        out
    }

    /// `n` of `path`'s own points, in order, such that the `n + 1`
    /// straight segments from start through them to goal are all edges
    /// ([`Lattice::clear`]: obstacles, band, climb), each between `r_min`
    /// and `r_max` long in the chain's space and at least `r_min` in
    /// absolute space (F1), and each turning from the one before (the
    /// first from the start frame's heading, which looks at the goal) by at
    /// most `psi_max` across and `theta_max` in pitch: the choice of least
    /// absolute length, by dynamic programming over (segments so far,
    /// point, point before). A segment spans at most the points that
    /// `r_max` can, so the segment checks are at most the path's points
    /// times that span. `None` when no choice exists.
    fn hops(&mut self, path: &[Point], limits: (f64, f64)) -> Option<Vec<Point>> {
        let p = self.problem;
        let (n, m) = (p.nodes, path.len().checked_sub(1)?);
        let [r_min, r_max] = crate::path::segment_limits(p.start, p.goal, n);
        let abs: Vec<[f64; 3]> = path.iter().map(|&q| p.absolute(q)).collect();
        // Consecutive lattice points are at least one cell apart
        // horizontally, so a segment spans at most this many.
        let span = ((r_max / self.cell).ceil() as usize + 1).min(m).max(1);
        let mut valid: Vec<Option<bool>> = vec![None; (m + 1) * span];
        let mut table = HopTable::new(n, m, span);
        let start_heading = heading(p.start, p.goal);
        for h in 1..=n + 1 {
            for j in 1..=m {
                if (h == n + 1) != (j == m) {
                    continue;
                }
                for i in j.saturating_sub(span)..j {
                    let chain = distance(path[i], path[j]);
                    if chain < r_min || chain > r_max || distance(abs[i], abs[j]) < p.r_min {
                        continue;
                    }
                    // Where the segment into i came from: its slot and
                    // cost, or the start frame for the first segment.
                    let after = heading(path[i], path[j]);
                    let best = if h > 1 {
                        table.best_into(path, h - 1, i, after, limits)
                    } else if i == 0 && bends_within(start_heading, after, limits) {
                        (0.0, usize::MAX)
                    } else {
                        (f64::INFINITY, usize::MAX)
                    };
                    if !best.0.is_finite() {
                        continue;
                    }
                    let slot = j * span + (j - 1 - i);
                    let ok = match valid[slot] {
                        Some(ok) => ok,
                        None => {
                            let ok = self.clear(path[i], path[j], None);
                            valid[slot] = Some(ok);
                            ok
                        }
                    };
                    if ok {
                        let here = table.at(h, j, j - 1 - i);
                        table.cost[here] = best.0 + distance(abs[i], abs[j]);
                        table.from[here] = best.1;
                    }
                }
            }
        }
        table.trace_back(path)
    }

    /// The point at fraction `t` of the piece `a`-`b`, as [`Lattice::fits`]
    /// places it.
    fn along(&self, a: Point, b: Point, t: f64) -> Point {
        let p = self.problem;
        let x = a[0] + t * (b[0] - a[0]);
        let y = a[1] + t * (b[1] - a[1]);
        let h = match p.terrain_check {
            TerrainCheck::Nodes => a[2] + t * (b[2] - a[2]),
            TerrainCheck::Segments => {
                let (za, zb) = (p.absolute(a)[2], p.absolute(b)[2]);
                za + t * (zb - za) - p.terrain.height_at(x, y)
            }
        };
        [x, y, h]
    }
}
