//! The pieces of the fit to the nodes: distances, headings, the bend test
//! at a node, and the dynamic programme's table over the path's points.

use crate::path::Point;

/// The straight-line distance from `a` to `b`.
pub(super) fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
}

/// The heading `(psi, theta)` of the segment `a`-`b`: across, and in pitch.
pub(super) fn heading(a: Point, b: Point) -> (f64, f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    (dy.atan2(dx), (b[2] - a[2]).atan2(dx.hypot(dy)))
}

/// Whether the turn from heading `before` to `after` is within the limits
/// `(theta_max, psi_max)`.
pub(super) fn bends_within(
    before: (f64, f64),
    after: (f64, f64),
    (theta_max, psi_max): (f64, f64),
) -> bool {
    let turn = (after.0 - before.0 + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    turn.abs() <= psi_max + 1e-9 && (after.1 - before.1).abs() <= theta_max + 1e-9
}

/// [`Lattice::hops`]'s dynamic programme over the `m + 1` points of a path
/// for `n` interior nodes: `cost[at(h, j, i)]` is the least length
/// reaching point `j` in `h` segments, the last from point `j - 1 - i`
/// (`span` slots a point), and `from` the slot of the segment before.
pub(super) struct HopTable {
    pub(super) n: usize,
    pub(super) m: usize,
    pub(super) span: usize,
    pub(super) cost: Vec<f64>,
    pub(super) from: Vec<usize>,
}

impl HopTable {
    /// The table with nothing reached yet.
    pub(super) fn new(n: usize, m: usize, span: usize) -> HopTable {
        let cost = vec![f64::INFINITY; (n + 2) * (m + 1) * span];
        let from = vec![usize::MAX; cost.len()];
        HopTable {
            n,
            m,
            span,
            cost,
            from,
        }
    }

    /// The index of (segments `h`, point `j`, slot `i`).
    pub(super) fn at(&self, h: usize, j: usize, i: usize) -> usize {
        (h * (self.m + 1) + j) * self.span + i
    }

    /// The cheapest way to reach point `i` of `path` in `h` segments whose
    /// last turns into the heading `after` within `limits`: its cost and
    /// slot (infinite if none).
    pub(super) fn best_into(
        &self,
        path: &[Point],
        h: usize,
        i: usize,
        after: (f64, f64),
        limits: (f64, f64),
    ) -> (f64, usize) {
        let mut best = (f64::INFINITY, usize::MAX);
        for k in i.saturating_sub(self.span)..i {
            let c = self.cost[self.at(h, i, i - 1 - k)];
            if c < best.0 && bends_within(heading(path[k], path[i]), after, limits) {
                best = (c, i - 1 - k);
            }
        }
        best
    }

    /// The interior nodes of the cheapest way to the goal: the cheapest
    /// last segment, then back through the slots. `None` if none reached it.
    pub(super) fn trace_back(&self, path: &[Point]) -> Option<Vec<Point>> {
        let (n, m) = (self.n, self.m);
        let (mut slot, total) = (0..self.span)
            .map(|i| (i, self.cost[self.at(n + 1, m, i)]))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        if !total.is_finite() {
            return None;
        }
        let mut nodes = Vec::with_capacity(n);
        let mut j = m;
        for h in (1..=n + 1).rev() {
            let i = j - 1 - slot;
            if h > 1 {
                nodes.push(path[i]);
            }
            slot = self.from[self.at(h, j, slot)];
            j = i;
        }
        nodes.reverse();
        Some(nodes)
    }
}
