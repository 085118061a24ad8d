//! How far an infeasible path is from feasible: the degree of constraint
//! violation the baselines rank infeasible paths by (Deb 2000: feasible
//! beats infeasible, two infeasible paths compare by their violation).
//!
//! [`Problem::evaluate`] gives an infeasible path an infinite objective and
//! nothing else, so without this measure every infeasible path ties with
//! every other. [`violation`] sums, in the problem's frame units (and the
//! band's units for heights), how deep the path goes into each constraint:
//!
//! - **threats**: `D + R - d` for every segment-threat pair whose horizontal
//!   distance `d` from the threat's axis is at most `D + R` (the collision
//!   zone of F2);
//! - **no-fly zones**: `D - g` for every segment-zone pair whose gap `g` is
//!   at most `D` (a circle zone as a threat of its radius);
//! - **short segments**: `r_min - |segment|` for every segment shorter than
//!   `r_min` (F1);
//! - **altitude band**: `h_min - h` or `h - h_max` for every interior node
//!   outside the band (below the ground is below `h_min`); with
//!   [`TerrainCheck::Segments`], when every term so far is zero (the path
//!   is infeasible along its segments only), the same of the lowest and
//!   highest point above ground along every segment instead. As in
//!   [`Problem::evaluate`], the ground is walked only for a path that is
//!   otherwise feasible: the walk is most of an evaluation's time.
//!
//! Every term is zero for a feasible path and the sum is positive for an
//! infeasible one (a path on the very boundary of a constraint, whose depth
//! rounds to zero, counts [`f64::MIN_POSITIVE`]). It is computed only for
//! infeasible paths ([`crate::optim::Evaluator::violation`]), so the
//! feasible hot path pays nothing for it.

use crate::pareto::feasible;
use crate::path::Point;
use crate::problem::{Objectives, Problem, TerrainCheck, distance_to_segment};
use crate::zones::Zone;

/// The degree of violation of the path through the interior `nodes`
/// (`(x, y, h)`), whose absolute polyline `abs` (start, nodes, goal in
/// `(x, y, z_abs)`, as [`Problem::absolute_path`] fills it) and objectives
/// `cost` are given: 0 if `cost` is feasible, else the sum of the module's
/// terms, at least [`f64::MIN_POSITIVE`].
pub fn violation(problem: &Problem, nodes: &[Point], abs: &[[f64; 3]], cost: &Objectives) -> f64 {
    if feasible(cost) {
        return 0.0;
    }
    let mut total = threat_depth(problem, abs)
        + zone_depth(problem, abs)
        + shortness(abs, problem.r_min)
        + node_excess(problem, nodes);
    if total == 0.0 && problem.terrain_check == TerrainCheck::Segments {
        total = segment_excess(problem, abs);
    }
    // NaN (from NaN coordinates) ranks last; a path infeasible by a
    // constraint it only touches still ranks behind every feasible one.
    if total.is_nan() {
        f64::INFINITY
    } else {
        total.max(f64::MIN_POSITIVE)
    }
}

/// Sum over segment-threat pairs of `D + R - d` where it is positive.
pub fn threat_depth(problem: &Problem, abs: &[[f64; 3]]) -> f64 {
    let mut sum = 0.0;
    for t in &problem.threats {
        let collide = problem.uav_size + t.radius;
        for w in abs.windows(2) {
            let d = distance_to_segment(t.x, t.y, w[0], w[1]);
            sum += (collide - d).max(0.0);
        }
    }
    sum
}

/// Sum over segment-zone pairs of `D - g` where it is positive (`g` the
/// zone's gap to the segment, a circle's `d - R`, the 3D gap for a zone
/// with a floor or a ceiling).
pub fn zone_depth(problem: &Problem, abs: &[[f64; 3]]) -> f64 {
    let size = problem.uav_size;
    let mut sum = 0.0;
    for (k, (zone, _)) in problem.zones.with_boxes().enumerate() {
        for w in abs.windows(2) {
            let g = match *zone {
                // A zone with a floor or a ceiling: its 3D gap, as F2's.
                _ if !zone.limits().is_none() => {
                    problem.zones.gap_3d(k, w[0], w[1], &problem.terrain)
                }
                Zone::Circle { x, y, radius, .. } => distance_to_segment(x, y, w[0], w[1]) - radius,
                Zone::Polygon { .. } => problem.zones.gap(k, w[0], w[1]),
            };
            sum += (size - g).max(0.0);
        }
    }
    sum
}

/// Sum over segments (3D, as F1 measures them) of `r_min - length` where
/// it is positive.
pub fn shortness(abs: &[[f64; 3]], r_min: f64) -> f64 {
    abs.windows(2)
        .map(|w| {
            let d = [w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]];
            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            (r_min - len).max(0.0)
        })
        .sum()
}

/// How far the interior nodes leave the altitude band.
pub fn node_excess(problem: &Problem, nodes: &[Point]) -> f64 {
    let [lo, hi] = problem.bounds.h;
    nodes
        .iter()
        .map(|p| (lo - p[2]).max(0.0) + (p[2] - hi).max(0.0))
        .sum()
}

/// How far the path leaves the altitude band along its segments: the
/// lowest and the highest point above ground of each.
pub fn segment_excess(problem: &Problem, abs: &[[f64; 3]]) -> f64 {
    let [lo, hi] = problem.bounds.h;
    abs.windows(2)
        .map(|w| {
            let c = problem.terrain.segment_clearance(w[0], w[1]);
            (lo - c.min).max(0.0) + (c.max - hi).max(0.0)
        })
        .sum()
}
