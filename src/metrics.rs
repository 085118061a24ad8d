//! Quality metrics of a Pareto front given as objective vectors (every
//! objective minimised, normally normalised to `[0, 1]`): the exact
//! hypervolume for any number of objectives ([`hypervolume`]), the paper's
//! solution distribution `s_d = n_p / n_o` over its hypergrid ([`sd`],
//! [`grid_cells`]), per-objective summary statistics with the sample standard
//! deviation ([`stats`]), and the bundle of all of them that the writers
//! serialise ([`front_metrics`], [`FrontMetrics`]). This module only measures
//! fronts; the optimiser's own archive grid lives elsewhere.

use crate::types::MAX_OBJECTIVES;
use serde::{Deserialize, Serialize};

/// Number of hypergrid divisions `M` per objective used for `s_d` in reports.
pub const SD_DIVISIONS: usize = 7;

/// Reference point of the hypervolume for the normalised objectives: 1 in
/// each; the first `m` for a set of `m` ([`hv_reference`]).
pub const HV_REFERENCE: [f64; MAX_OBJECTIVES] = [1.0; MAX_OBJECTIVES];

/// The hypervolume's reference point for `points`: [`HV_REFERENCE`] in as
/// many objectives as they have (none for no points, whose hypervolume is 0).
pub fn hv_reference<P: AsRef<[f64]>>(points: &[P]) -> &'static [f64] {
    &HV_REFERENCE[..points
        .first()
        .map_or(0, |p| p.as_ref().len().min(MAX_OBJECTIVES))]
}

/// Summary of one objective over a front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectiveStats {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
    /// Sample standard deviation (divides by `N - 1`, like MATLAB's `std`).
    pub std: f64,
}

/// All metrics of one front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontMetrics {
    /// Number of points in the front (duplicates included).
    pub size: usize,
    /// One entry per objective, in objective order.
    pub objectives: Vec<ObjectiveStats>,
    /// Solution distribution `s_d = n_p / n_o` (see [`sd`]).
    pub sd: f64,
    /// Exact hypervolume with respect to the reference point given.
    pub hypervolume: f64,
}

/// Computes every metric of a front: its size, [`stats`] of each objective,
/// [`sd`] with `divisions` hypergrid divisions and the [`hypervolume`] with
/// respect to `reference`. An empty front gives size 0, no objective stats,
/// `sd = 0` and `hypervolume = 0`.
///
/// # Panics
/// If the points do not all have the same number of objectives.
pub fn front_metrics<P: AsRef<[f64]>>(
    points: &[P],
    divisions: usize,
    reference: &[f64],
) -> FrontMetrics {
    let d = dimension(points);
    let objectives = (0..d)
        .map(|i| {
            let column: Vec<f64> = points.iter().map(|p| p.as_ref()[i]).collect();
            stats(&column)
        })
        .collect();
    FrontMetrics {
        size: points.len(),
        objectives,
        sd: sd(points, divisions),
        hypervolume: hypervolume(points, reference),
    }
}

/// Minimum, maximum, mean and sample standard deviation (divisor `N - 1`) of
/// `values`. One value gives `std = 0`. An empty slice gives all four fields
/// `0.0` (not NaN, so the result always serialises to JSON). Values are
/// expected to be finite; a NaN makes `mean` and `std` NaN.
pub fn stats(values: &[f64]) -> ObjectiveStats {
    let n = values.len();
    if n == 0 {
        return ObjectiveStats {
            min: 0.0,
            max: 0.0,
            mean: 0.0,
            std: 0.0,
        };
    }
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = values.iter().sum::<f64>() / n as f64;
    let std = if n > 1 {
        // Two-pass formula: numerically stable for clustered values.
        let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
        (ss / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    ObjectiveStats {
        min,
        max,
        mean,
        std,
    }
}

/// The paper's solution distribution `s_d = n_p / n_o`: the number of points
/// divided by the number of distinct occupied hypergrid cells, the cells
/// being those of [`grid_cells`] with `divisions` = `M`. Lower is better
/// spread (1 means every point has a cell of its own). An empty set gives
/// `0.0`.
///
/// # Panics
/// If the points do not all have the same number of objectives.
pub fn sd<P: AsRef<[f64]>>(points: &[P], divisions: usize) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let mut cells = grid_cells(points, divisions);
    cells.sort_unstable();
    cells.dedup();
    points.len() as f64 / cells.len() as f64
}

/// Hypergrid cell of every point (same order as `points`), per the paper:
/// for objective `i` over the set, `eps_i = (max_i - min_i) / (2 (M - 1))`,
/// `G_L = min_i - eps_i`, `G_U = max_i + eps_i` and
/// `c_i = round(M (F_i - G_L) / (G_U - G_L))` (half away from zero).
///
/// Substituting `eps_i` gives exactly `c_i = round((M - 1) t + 1/2)` with
/// `t = (F_i - min_i) / (max_i - min_i)`, which is what is evaluated: it is
/// the same number but keeps the two tie cases exact in floating point, so
/// the minimum always lands in cell 1 and the maximum in cell `M` (the
/// interior of `[min, max)` is split into `M - 1` equal cells `1..M-1`).
///
/// Degenerate cases: a dimension with `max_i == min_i` (or whose range
/// overflows to infinity) gives `c_i = 0` for every point; `divisions < 2` (where `eps` is undefined) puts every point
/// in the cell of all zeros; a non-finite coordinate gets `c_i = 0` and is
/// left out of that dimension's min and max.
///
/// # Panics
/// If the points do not all have the same number of objectives.
pub fn grid_cells<P: AsRef<[f64]>>(points: &[P], divisions: usize) -> Vec<Vec<i64>> {
    let d = dimension(points);
    let mut cells = vec![vec![0_i64; d]; points.len()];
    if divisions < 2 {
        return cells;
    }
    let m1 = (divisions - 1) as f64;
    for i in 0..d {
        let finite = points
            .iter()
            .map(|p| p.as_ref()[i])
            .filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        let range = hi - lo;
        // Constant dimension, no finite value (range -inf) or overflow: c_i = 0.
        if range <= 0.0 || range.is_infinite() {
            continue;
        }
        for (cell, p) in cells.iter_mut().zip(points) {
            let v = p.as_ref()[i];
            if v.is_finite() {
                let t = (v - lo) / range;
                cell[i] = (m1 * t + 0.5).round() as i64;
            }
        }
    }
    cells
}

/// Number of objectives shared by all points (0 for an empty set).
fn dimension<P: AsRef<[f64]>>(points: &[P]) -> usize {
    let d = points.first().map_or(0, |p| p.as_ref().len());
    assert!(
        points.iter().all(|p| p.as_ref().len() == d),
        "metrics: all points must have the same number of objectives"
    );
    d
}

/// Exact hypervolume (Lebesgue measure) of the region dominated by `points`
/// and bounded above by `reference`, for any number of objectives
/// `d = reference.len() >= 1` (all minimised).
///
/// Only points strictly better than the reference in every objective count:
/// a point with any coordinate `>= reference`, any non-finite coordinate, or
/// a length different from `d` is dropped. Dominated and duplicate points add
/// nothing. An empty set, or an empty reference, gives `0.0`. The reference
/// is expected to be finite (an infinite one gives an infinite volume).
///
/// Algorithm: HSO-style slicing. The points are sorted by the last
/// objective and swept; each slab between consecutive distinct values of
/// that objective contributes its thickness times the `(d-1)`-dimensional
/// hypervolume of the points below it, whose set is kept non-dominated in
/// the first `d-1` objectives as the sweep goes (and whose volume is reused
/// while a slab adds only dominated points). The base cases are exact
/// sweeps: `d = 1` is `ref - min`, `d = 2` a sorted sweep in
/// `O(n log n)`, and `d = 3` a sweep that keeps the 2-D staircase and its
/// area incrementally, also `O(n log n)`. Hence `d = 4` costs
/// `O(n^2 log n)` and in general `O(n^(d-2) log n)`.
pub fn hypervolume<P: AsRef<[f64]>>(points: &[P], reference: &[f64]) -> f64 {
    let d = reference.len();
    if d == 0 {
        return 0.0;
    }
    let mut pts: Vec<&[f64]> = points
        .iter()
        .map(AsRef::as_ref)
        .filter(|p| {
            p.len() == d
                && p.iter()
                    .zip(reference)
                    .all(|(&x, &r)| x.is_finite() && x < r)
        })
        .collect();
    if pts.is_empty() {
        return 0.0;
    }
    hv_rec(&mut pts, reference, d)
}

/// Hypervolume of the non-empty `pts` in their first `k` coordinates, every
/// one of which is strictly below `r`. Reorders `pts`.
fn hv_rec(pts: &mut [&[f64]], r: &[f64], k: usize) -> f64 {
    match k {
        1 => r[0] - pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        2 => hv2(pts, r),
        3 => hv3(pts, r),
        _ => {
            let last = k - 1;
            pts.sort_unstable_by(|a, b| a[last].total_cmp(&b[last]));
            // Points so far, non-dominated in the first k-1 coordinates.
            let mut front: Vec<&[f64]> = Vec::with_capacity(pts.len());
            // (k-1)-volume of `front`, None when it has changed.
            let mut slice_volume: Option<f64> = None;
            let mut volume = 0.0;
            for (i, &p) in pts.iter().enumerate() {
                if !front.iter().any(|q| weakly_dominates(q, p, last)) {
                    front.retain(|q| !weakly_dominates(p, q, last));
                    front.push(p);
                    slice_volume = None;
                }
                let next = pts.get(i + 1).map_or(r[last], |q| q[last]);
                let thickness = next - p[last];
                if thickness > 0.0 {
                    let area = *slice_volume.get_or_insert_with(|| hv_rec(&mut front, r, last));
                    volume += area * thickness;
                }
            }
            volume
        }
    }
}

/// `a <= b` in each of the first `k` coordinates.
fn weakly_dominates(a: &[f64], b: &[f64], k: usize) -> bool {
    a[..k].iter().zip(&b[..k]).all(|(x, y)| x <= y)
}

/// 2-D area: sweep up the second objective keeping the smallest first one.
fn hv2(pts: &mut [&[f64]], r: &[f64]) -> f64 {
    pts.sort_unstable_by(|a, b| a[1].total_cmp(&b[1]));
    let mut min_x = f64::INFINITY;
    let mut area = 0.0;
    for (i, p) in pts.iter().enumerate() {
        min_x = min_x.min(p[0]);
        let next = pts.get(i + 1).map_or(r[1], |q| q[1]);
        area += (r[0] - min_x) * (next - p[1]);
    }
    area
}

/// 3-D volume: sweep up the third objective, keeping the 2-D staircase of
/// the points below (x strictly increasing, y strictly decreasing) and its
/// area, updated by each inserted point's exclusive contribution.
fn hv3(pts: &mut [&[f64]], r: &[f64]) -> f64 {
    pts.sort_unstable_by(|a, b| a[2].total_cmp(&b[2]));
    let mut stair: Vec<(f64, f64)> = Vec::with_capacity(pts.len());
    let mut area = 0.0;
    let mut volume = 0.0;
    for (i, p) in pts.iter().enumerate() {
        let (px, py) = (p[0], p[1]);
        // First staircase point with x > px.
        let idx = stair.partition_point(|s| s.0 <= px);
        // Height of the staircase's boundary at x = px.
        let mut h = if idx > 0 { stair[idx - 1].1 } else { r[1] };
        if h > py {
            // Not weakly dominated: add the area only p covers while walking
            // right over the staircase points it dominates, then replace them.
            let start = if idx > 0 && stair[idx - 1].0 == px {
                idx - 1
            } else {
                idx
            };
            let mut u = px;
            let mut j = idx;
            while j < stair.len() && stair[j].1 >= py {
                area += (stair[j].0 - u) * (h - py);
                u = stair[j].0;
                h = stair[j].1;
                j += 1;
            }
            let end_u = stair.get(j).map_or(r[0], |s| s.0);
            area += (end_u - u) * (h - py);
            stair.splice(start..j, [(px, py)]);
        }
        let next = pts.get(i + 1).map_or(r[2], |q| q[2]);
        volume += area * (next - p[2]);
    }
    volume
}

/// Inverted generational distance: the mean, over the points of
/// `reference`, of the Euclidean distance to the nearest point of `front`
/// (objectives as given, no normalisation; lower is better). An empty
/// reference gives `0.0`, an empty front `f64::INFINITY`.
pub fn igd<P: AsRef<[f64]>, Q: AsRef<[f64]>>(front: &[P], reference: &[Q]) -> f64 {
    if reference.is_empty() {
        return 0.0;
    }
    let total: f64 = reference
        .iter()
        .map(|r| {
            front
                .iter()
                .map(|p| {
                    let d2: f64 = p
                        .as_ref()
                        .iter()
                        .zip(r.as_ref())
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum();
                    d2
                })
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .sum();
    total / reference.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const TOL: f64 = 1e-12;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= TOL
    }

    /// Independent route: volume of the union of boxes `[p, ref]` by
    /// inclusion-exclusion over all non-empty subsets (points must already
    /// be inside the reference).
    fn hv_inclusion_exclusion(points: &[Vec<f64>], r: &[f64]) -> f64 {
        let n = points.len();
        let mut total = 0.0;
        for mask in 1_u32..(1 << n) {
            let mut corner = vec![f64::NEG_INFINITY; r.len()];
            for (j, p) in points.iter().enumerate() {
                if mask & (1 << j) != 0 {
                    for (c, &x) in corner.iter_mut().zip(p) {
                        *c = c.max(x);
                    }
                }
            }
            let vol: f64 = corner.iter().zip(r).map(|(c, r)| r - c).product();
            if mask.count_ones() % 2 == 1 {
                total += vol;
            } else {
                total -= vol;
            }
        }
        total
    }

    #[test]
    fn hv_empty_is_zero() {
        let none: Vec<Vec<f64>> = Vec::new();
        assert_eq!(hypervolume(&none, &[1.0, 1.0]), 0.0);
        assert_eq!(hypervolume(&none, &HV_REFERENCE[..4]), 0.0);
        // Empty reference (d = 0): nothing to measure.
        assert_eq!(hypervolume(&[[0.5]], &[]), 0.0);
    }

    #[test]
    fn hv_one_dimension() {
        // Union of [0.3, 1] and [0.6, 1] is [0.3, 1]: 0.7.
        assert!(close(hypervolume(&[[0.3], [0.6]], &[1.0]), 0.7));
        // Point at the reference contributes nothing.
        assert_eq!(hypervolume(&[[1.0]], &[1.0]), 0.0);
    }

    #[test]
    fn hv_two_dimensions() {
        // 0.8*0.4 + 0.5*0.7 - 0.5*0.4 = 0.32 + 0.35 - 0.20 = 0.47.
        let pts = [[0.2, 0.6], [0.5, 0.3]];
        assert!(close(hypervolume(&pts, &[1.0, 1.0]), 0.47));
        // Slabs in y: [0.1,0.3)*0.2 + [0.3,0.6)*0.5 + [0.6,1)*0.8
        // = 0.04 + 0.15 + 0.32 = 0.51.
        let pts = [[0.2, 0.6], [0.5, 0.3], [0.8, 0.1]];
        assert!(close(hypervolume(&pts, &[1.0, 1.0]), 0.51));
        // Adding the dominated (0.6, 0.7) and a duplicate changes nothing: 0.51.
        let pts = [[0.2, 0.6], [0.6, 0.7], [0.5, 0.3], [0.8, 0.1], [0.5, 0.3]];
        assert!(close(hypervolume(&pts, &[1.0, 1.0]), 0.51));
    }

    #[test]
    fn hv_three_dimensions() {
        // Single box: 0.8 * 0.6 * 0.5 = 0.24.
        assert!(close(hypervolume(&[[0.2, 0.4, 0.5]], &[1.0; 3]), 0.24));
        // Boxes 0.8*0.4*0.6 = 0.192 and 0.5*0.7*0.3 = 0.105; their
        // intersection from (0.5, 0.6, 0.7) is 0.5*0.4*0.3 = 0.06;
        // union 0.192 + 0.105 - 0.06 = 0.237.
        let pts = [[0.2, 0.6, 0.4], [0.5, 0.3, 0.7]];
        assert!(close(hypervolume(&pts, &[1.0; 3]), 0.237));
        // Non-unit reference (2, 1, 3): box of (1, 0.5, 1) is 1*0.5*2 = 1.
        assert!(close(
            hypervolume(&[[1.0, 0.5, 1.0]], &[2.0, 1.0, 3.0]),
            1.0
        ));
    }

    #[test]
    fn hv_four_dimensions() {
        // 0.5^4 = 0.0625.
        let single = [[0.5; 4]];
        assert!(close(hypervolume(&single, &HV_REFERENCE[..4]), 0.0625));

        let a = vec![0.1, 0.5, 0.6, 0.2];
        let b = vec![0.4, 0.3, 0.2, 0.5];
        let c = vec![0.7, 0.7, 0.1, 0.9];
        // |a| = 0.9*0.5*0.4*0.8 = 0.144, |b| = 0.6*0.7*0.8*0.5 = 0.168,
        // a∩b from (0.4, 0.5, 0.6, 0.5): 0.6*0.5*0.4*0.5 = 0.06;
        // union 0.144 + 0.168 - 0.06 = 0.252.
        let two = vec![a.clone(), b.clone()];
        assert!(close(hypervolume(&two, &HV_REFERENCE[..4]), 0.252));

        // Adding c: |c| = 0.3*0.3*0.9*0.1 = 0.0081,
        // a∩c from (0.7,0.7,0.6,0.9): 0.3*0.3*0.4*0.1 = 0.0036,
        // b∩c from (0.7,0.7,0.2,0.9): 0.3*0.3*0.8*0.1 = 0.0072,
        // a∩b∩c from (0.7,0.7,0.6,0.9): 0.0036;
        // 0.144 + 0.168 + 0.0081 - 0.06 - 0.0036 - 0.0072 + 0.0036 = 0.2529.
        let three = vec![a.clone(), b.clone(), c.clone()];
        assert!(close(hypervolume(&three, &HV_REFERENCE[..4]), 0.2529));

        // A point dominated by a, a duplicate of b, and points outside the
        // reference (beyond, on it, NaN, infinite, wrong length) leave
        // the volume at 0.2529.
        let dominated = vec![0.5, 0.6, 0.7, 0.6];
        let more = vec![
            a,
            dominated,
            b.clone(),
            vec![1.2, 0.1, 0.1, 0.1],
            c,
            vec![0.0, 0.0, 1.0, 0.0],
            b,
            vec![f64::NAN, 0.0, 0.0, 0.0],
            vec![0.0, f64::NEG_INFINITY, 0.0, 0.0],
            vec![0.0, 0.0, 0.0],
        ];
        assert!(close(hypervolume(&more, &HV_REFERENCE[..4]), 0.2529));
    }

    #[test]
    fn hv_accepts_slices_and_arrays() {
        // Same 2-D front as above (0.47) through &[&[f64]].
        let p: [&[f64]; 2] = [&[0.2, 0.6], &[0.5, 0.3]];
        assert!(close(hypervolume(&p, &[1.0, 1.0]), 0.47));
    }

    #[test]
    fn hv_matches_inclusion_exclusion_on_random_sets() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_4a11);
        for d in 2..=5 {
            let reference: Vec<f64> = (0..d).map(|i| 1.0 + 0.25 * i as f64).collect();
            for trial in 0..60 {
                let n = rng.random_range(1..=8);
                let pts: Vec<Vec<f64>> = (0..n)
                    .map(|_| {
                        reference
                            .iter()
                            .map(|&r| {
                                if trial % 2 == 0 {
                                    rng.random_range(0.0..r)
                                } else {
                                    // Coarse grid: forces ties in coordinates,
                                    // duplicates and dominated points.
                                    rng.random_range(0..4) as f64 * 0.25
                                }
                            })
                            .collect()
                    })
                    .collect();
                let exact = hypervolume(&pts, &reference);
                let ie = hv_inclusion_exclusion(&pts, &reference);
                assert!(
                    (exact - ie).abs() <= TOL,
                    "d={d} trial={trial}: {exact} vs {ie} for {pts:?}"
                );
                // The reference of the large-front test, checked here too.
                if d == 4 {
                    let grid = hv_by_prefix_minima(&pts, &reference);
                    assert!((grid - ie).abs() <= TOL, "trial={trial}: {grid} vs {ie}");
                }
                // Order of the points does not matter.
                let mut rev = pts.clone();
                rev.reverse();
                assert!((hypervolume(&rev, &reference) - exact).abs() <= TOL);
            }
        }
    }

    /// A second independent route, exact and fast enough for large 4-D
    /// sets (checked against [`hv_inclusion_exclusion`] on the random sets
    /// of `hv_matches_inclusion_exclusion_on_random_sets`): compress the
    /// first three coordinates onto the grid of the points' own values (and
    /// the reference). A point `u` inside grid cell `[b_j, b_j+1)` of each
    /// axis is weakly above a point `p` in those axes iff `p` lies at or
    /// below the cell's lower corner, so the dominated part of the cell's
    /// column is `[m, r_3)`, `m` the least last coordinate among the points
    /// at or below that corner: a prefix minimum over the 3-D grid. The
    /// volume is the sum over cells of their volume times `r_3 - m`.
    fn hv_by_prefix_minima(points: &[Vec<f64>], r: &[f64]) -> f64 {
        assert_eq!(r.len(), 4);
        let inside: Vec<&Vec<f64>> = points
            .iter()
            .filter(|p| p.iter().zip(r).all(|(x, r)| x < r))
            .collect();
        let breaks: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                let mut b: Vec<f64> = inside.iter().map(|p| p[k]).chain([r[k]]).collect();
                b.sort_by(f64::total_cmp);
                b.dedup();
                b
            })
            .collect();
        let n: Vec<usize> = breaks.iter().map(|b| b.len() - 1).collect();
        let at = |i: usize, j: usize, k: usize| (i * n[1] + j) * n[2] + k;
        let mut least = vec![r[3]; n[0] * n[1] * n[2]];
        for p in &inside {
            let c: Vec<usize> = (0..3)
                .map(|k| breaks[k].iter().position(|&b| b == p[k]).unwrap())
                .collect();
            let cell = &mut least[at(c[0], c[1], c[2])];
            *cell = cell.min(p[3]);
        }
        for i in 0..n[0] {
            for j in 0..n[1] {
                for k in 0..n[2] {
                    let mut m = least[at(i, j, k)];
                    if i > 0 {
                        m = m.min(least[at(i - 1, j, k)]);
                    }
                    if j > 0 {
                        m = m.min(least[at(i, j - 1, k)]);
                    }
                    if k > 0 {
                        m = m.min(least[at(i, j, k - 1)]);
                    }
                    least[at(i, j, k)] = m;
                }
            }
        }
        let width = |k: usize, j: usize| breaks[k][j + 1] - breaks[k][j];
        let mut volume = 0.0;
        for i in 0..n[0] {
            for j in 0..n[1] {
                for k in 0..n[2] {
                    volume += width(0, i) * width(1, j) * width(2, k) * (r[3] - least[at(i, j, k)]);
                }
            }
        }
        volume
    }

    #[test]
    fn hv_large_fronts_match_the_prefix_minima_route() {
        // 100 points on the simplex sum = 1 in 4-D (mutually non-dominated,
        // every coordinate below 1), then the same with 150 uniform points
        // of the unit cube mixed in (most of them dominated). The grid route
        // sums up to 10^6 cells, so allow for its rounding.
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut pts: Vec<Vec<f64>> = (0..100)
            .map(|_| {
                let w: Vec<f64> = (0..4).map(|_| rng.random_range(0.01..1.0)).collect();
                let s: f64 = w.iter().sum();
                w.iter().map(|x| x / s).collect()
            })
            .collect();
        let v = hypervolume(&pts, &HV_REFERENCE[..4]);
        let expected = hv_by_prefix_minima(&pts, &HV_REFERENCE[..4]);
        assert!((v - expected).abs() < 1e-10, "{v} vs {expected}");
        assert!(v > 0.0 && v < 1.0);
        pts.extend((0..150).map(|_| (0..4).map(|_| rng.random::<f64>()).collect()));
        let v = hypervolume(&pts, &HV_REFERENCE[..4]);
        let expected = hv_by_prefix_minima(&pts, &HV_REFERENCE[..4]);
        assert!((v - expected).abs() < 1e-10, "{v} vs {expected}");
    }

    #[test]
    fn grid_extremes_land_in_first_and_last_cell() {
        // Worked check with M = 7 on an awkward range [0.13, 0.87]:
        // min -> round(0.5) = 1, max -> round(6.5) = 7.
        let pts = [[0.13], [0.87], [0.5]];
        let cells = grid_cells(&pts, 7);
        assert_eq!(cells[0], vec![1]);
        assert_eq!(cells[1], vec![7]);
        // t = 0.37/0.74 = 0.5 (up to rounding): 6*0.5 + 0.5 = 3.5 -> 4,
        // or 3 if t rounds just below 0.5; either way an interior cell.
        assert!((3..=4).contains(&cells[2][0]));
    }

    #[test]
    fn grid_matches_paper_formula_off_ties() {
        // Literal formula with M = 7 on [0, 1]: eps = 1/12, G_L = -1/12,
        // G_U = 13/12, c = round(7 (F + 1/12) / (14/12)) = round(6F + 0.5).
        // F = 0.1 -> 1.1 -> 1, F = 0.3 -> 2.3 -> 2, F = 0.55 -> 3.8 -> 4,
        // F = 0.9 -> 5.9 -> 6; plus min 0 -> 1 and max 1 -> 7.
        let pts = [[0.0], [0.1], [0.3], [0.55], [0.9], [1.0]];
        let cells: Vec<i64> = grid_cells(&pts, 7).into_iter().map(|c| c[0]).collect();
        assert_eq!(cells, vec![1, 1, 2, 4, 6, 7]);
        // And the literal formula evaluated directly agrees.
        let m = 7.0;
        let eps = 1.0 / (2.0 * (m - 1.0));
        let (gl, gu) = (0.0 - eps, 1.0 + eps);
        for (p, &c) in pts.iter().zip(&cells) {
            assert_eq!((m * (p[0] - gl) / (gu - gl)).round() as i64, c);
        }
    }

    #[test]
    fn sd_counts_cells() {
        let none: Vec<Vec<f64>> = Vec::new();
        assert_eq!(sd(&none, 7), 0.0);
        // One point: 1 point / 1 cell = 1.
        assert_eq!(sd(&[[0.3, 0.4]], 7), 1.0);
        // t = 0, 0.1, 1 in both dimensions -> cells 1, round(1.1) = 1, 7:
        // (1,1), (1,1), (7,7): 3 points in 2 cells = 1.5.
        let pts = [[0.0, 0.0], [0.1, 0.1], [1.0, 1.0]];
        assert_eq!(sd(&pts, 7), 1.5);
        // x t = 0, 1, 0.5-ish -> 1, 7, interior; y the mirror:
        // (1,7), (7,1), interior -> 3 cells, s_d = 1.
        let pts = [[0.0, 1.0], [1.0, 0.0], [0.5, 0.5]];
        assert_eq!(sd(&pts, 7), 1.0);
        // Identical points: 4 points, every dimension constant -> c = 0,
        // one cell: s_d = 4.
        let pts = [[0.2, 0.7]; 4];
        assert_eq!(grid_cells(&pts, 7), vec![vec![0, 0]; 4]);
        assert_eq!(sd(&pts, 7), 4.0);
    }

    #[test]
    fn sd_with_constant_dimension() {
        // y constant -> c_y = 0; x in [0, 1]: t = 0 -> 1, 0.25 -> 2, 1 -> 7.
        let pts = [[0.0, 0.5], [0.25, 0.5], [1.0, 0.5]];
        assert_eq!(
            grid_cells(&pts, 7),
            vec![vec![1, 0], vec![2, 0], vec![7, 0]]
        );
        // 3 points, 3 cells.
        assert_eq!(sd(&pts, 7), 1.0);
        // A duplicate of the middle one: 4 points, 3 cells = 4/3.
        let pts = [[0.0, 0.5], [0.25, 0.5], [1.0, 0.5], [0.25, 0.5]];
        assert!(close(sd(&pts, 7), 4.0 / 3.0));
        // Points (0,0), (0.2,0), (0.4,0) with M = 2: x t = 0, 0.5, 1 gives
        // round(0.5) = 1, round(1.0) = 1, round(1.5) = 2; y constant -> 0.
        // Cells (1,0), (1,0), (2,0): 3 points in 2 cells = 1.5.
        let pts = [[0.0, 0.0], [0.2, 0.0], [0.4, 0.0]];
        assert_eq!(sd(&pts, 2), 1.5);
    }

    #[test]
    fn sd_degenerate_divisions_and_non_finite() {
        // M < 2: everything in one cell -> 3 points / 1 cell = 3.
        let pts = [[0.0], [0.5], [1.0]];
        assert_eq!(sd(&pts, 1), 3.0);
        assert_eq!(sd(&pts, 0), 3.0);
        // NaN coordinate goes to c = 0 and does not move the range:
        // cells 1, 7, 0 -> 3 cells.
        let pts = [[0.0], [1.0], [f64::NAN]];
        let cells = grid_cells(&pts, 7);
        assert_eq!(cells, vec![vec![1], vec![7], vec![0]]);
    }

    #[test]
    fn stats_sample_std() {
        // mean 2.5, squared deviations 2.25+0.25+0.25+2.25 = 5, /3 -> sqrt(5/3).
        let s = stats(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.min, 1.0);
        assert_eq!(s.max, 4.0);
        assert!(close(s.mean, 2.5));
        assert!(close(s.std, (5.0_f64 / 3.0).sqrt()));
        // Single value: std 0.
        let s = stats(&[0.7]);
        assert_eq!(
            s,
            ObjectiveStats {
                min: 0.7,
                max: 0.7,
                mean: 0.7,
                std: 0.0
            }
        );
        // Empty: all zeros.
        let s = stats(&[]);
        assert_eq!(
            s,
            ObjectiveStats {
                min: 0.0,
                max: 0.0,
                mean: 0.0,
                std: 0.0
            }
        );
    }

    #[test]
    fn front_metrics_bundle() {
        let pts = vec![
            vec![0.1, 0.6],
            vec![0.3, 0.3],
            vec![0.3, 0.3],
            vec![0.9, 0.1],
        ];
        let m = front_metrics(&pts, SD_DIVISIONS, &[1.0, 1.0]);
        assert_eq!(m.size, 4);
        assert_eq!(m.objectives.len(), 2);
        // Objective 1: [0.1,0.3,0.3,0.9], mean 0.4, squared deviations
        // 0.09+0.01+0.01+0.25 = 0.36, /3 = 0.12.
        assert!(close(m.objectives[0].min, 0.1));
        assert!(close(m.objectives[0].max, 0.9));
        assert!(close(m.objectives[0].mean, 0.4));
        assert!(close(m.objectives[0].std, 0.12_f64.sqrt()));
        // Objective 2: [0.6,0.3,0.3,0.1], mean 0.325, squared deviations
        // 0.075625+0.000625+0.000625+0.050625 = 0.1275, /3 = 0.0425.
        assert!(close(m.objectives[1].mean, 0.325));
        assert!(close(m.objectives[1].std, 0.0425_f64.sqrt()));
        // Cells: x t = 0, 0.25, 0.25, 1 -> 1, 2, 2, 7; y t = 1, 0.4, 0.4, 0
        // -> 7, round(2.9) = 3, 3, 1: (1,7), (2,3), (2,3), (7,1): 4 / 3.
        assert!(close(m.sd, 4.0 / 3.0));
        // Slabs in y: [0.1,0.3)*0.1 + [0.3,0.6)*0.7 + [0.6,1)*0.9
        // = 0.02 + 0.21 + 0.36 = 0.59.
        assert!(close(m.hypervolume, 0.59));

        // Serialises and reads back unchanged.
        let json = serde_json::to_string(&m).unwrap();
        let back: FrontMetrics = serde_json::from_str(&json).unwrap();
        assert_eq!(back, m);
    }

    #[test]
    fn front_metrics_empty() {
        let none: Vec<Vec<f64>> = Vec::new();
        let m = front_metrics(&none, SD_DIVISIONS, &HV_REFERENCE[..4]);
        assert_eq!(
            m,
            FrontMetrics {
                size: 0,
                objectives: vec![],
                sd: 0.0,
                hypervolume: 0.0
            }
        );
    }

    #[test]
    fn igd_of_hand_worked_fronts() {
        // Reference (0, 1), (1, 0); front (0, 1), (0.5, 0.5): distances 0 and
        // |(1, 0) - (0.5, 0.5)| = sqrt(0.5); mean sqrt(0.5) / 2.
        let reference = [[0.0, 1.0], [1.0, 0.0]];
        let front = [[0.0, 1.0], [0.5, 0.5]];
        assert!(close(igd(&front, &reference), 0.5_f64.sqrt() / 2.0));
        // The reference itself: 0. A 3-4-5 triangle: distance 5.
        assert_eq!(igd(&reference, &reference), 0.0);
        assert!(close(igd(&[[3.0, 4.0]], &[[0.0, 0.0]]), 5.0));
        let none: [[f64; 2]; 0] = [];
        assert_eq!(igd(&none, &reference), f64::INFINITY);
        assert_eq!(igd(&front, &none), 0.0);
    }
}
