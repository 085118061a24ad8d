//! Pareto machinery of the optimiser (SPEC section 2): dominance, the
//! hypergrid of eq. (GridLocation), roulette selection over its cells, and the
//! bounded repository of non-dominated solutions with crowding-driven deletion.

use crate::types::{MAX_OBJECTIVES, Objectives};
use rand::Rng;

/// Whether every objective is finite.
#[inline]
pub fn feasible(f: &Objectives) -> bool {
    // Over every slot (the unused ones hold 0): a loop of fixed length.
    f.slots().iter().all(|v| v.is_finite())
}

/// The weighted sum F = F1 + F2 + F3 + F4 (all weights 1, paper eq. (F));
/// infinite when any objective is.
#[inline]
pub fn weighted_sum(f: &Objectives) -> f64 {
    if feasible(f) {
        // The unused slots add 0, which changes no sum of values >= 0.
        f.slots().iter().sum()
    } else {
        f64::INFINITY
    }
}

/// `a` dominates `b`: no worse everywhere, better somewhere, and feasible.
#[inline]
pub fn dominates(a: &Objectives, b: &Objectives) -> bool {
    let mut better = false;
    // Over every slot, a loop of fixed length: the unused ones are 0 in both.
    for (x, y) in a.slots().iter().zip(b.slots()) {
        if !x.is_finite() || x > y {
            return false;
        }
        better |= x < y;
    }
    better
}

/// The adaptive hypergrid over a set of objective vectors.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    // Over every slot of the objective vectors (the unused ones are 0 in
    // all, so their extent is 0 and their coordinate 0: the cells are those
    // of the set's own objectives).
    lower: [f64; MAX_OBJECTIVES],
    upper: [f64; MAX_OBJECTIVES],
    /// The members' minimum and maximum per objective (for the exact form).
    min: [f64; MAX_OBJECTIVES],
    max: [f64; MAX_OBJECTIVES],
    divisions: usize,
    exact: bool,
}

/// A hypercube of the grid, its per-objective coordinates packed in one key.
pub type Cell = u64;

impl Grid {
    /// `G_L = min - eps`, `G_U = max + eps`, `eps = (max - min) / (2 (M - 1))`.
    pub fn new<'a>(costs: impl IntoIterator<Item = &'a Objectives>, divisions: usize) -> Grid {
        let mut min = [f64::INFINITY; MAX_OBJECTIVES];
        let mut max = [f64::NEG_INFINITY; MAX_OBJECTIVES];
        for c in costs {
            for i in 0..MAX_OBJECTIVES {
                min[i] = min[i].min(c.slots()[i]);
                max[i] = max[i].max(c.slots()[i]);
            }
        }
        let mut lower = [0.0; MAX_OBJECTIVES];
        let mut upper = [0.0; MAX_OBJECTIVES];
        let m1 = divisions.saturating_sub(1).max(1) as f64;
        for i in 0..MAX_OBJECTIVES {
            let eps = (max[i] - min[i]) / (2.0 * m1);
            lower[i] = min[i] - eps;
            upper[i] = max[i] + eps;
        }
        Grid {
            lower,
            upper,
            min,
            max,
            divisions,
            exact: false,
        }
    }

    /// The same grid, its coordinates computed in the exact form of
    /// [`crate::metrics::grid_cells`]: `c_i = round((M - 1) t + 1/2)` with
    /// `t = (F_i - min_i) / (max_i - min_i)`. It is the SPEC's formula with
    /// `eps` substituted, but the minimum lands in cell 1 and the maximum in
    /// cell `M` always, where the SPEC's form puts both on a `.5` tie that
    /// rounding noise decides.
    pub fn exact(mut self, exact: bool) -> Grid {
        self.exact = exact;
        self
    }

    /// Per-objective coordinates `c_i = round(M (F_i - G_L) / (G_U - G_L))`;
    /// a dimension with `G_U == G_L` (max equal to min) gets 0.
    pub fn coordinates(&self, f: &Objectives) -> [u64; MAX_OBJECTIVES] {
        let m = self.divisions as f64;
        let f = f.slots();
        // Each objective's coordinate is computed whatever its extent and
        // then zeroed where it has none: no branch per objective.
        if self.exact {
            let m1 = self.divisions.saturating_sub(1).max(1) as f64;
            return std::array::from_fn(|i| {
                let range = self.max[i] - self.min[i];
                let c = rounded_coordinate(m1 * ((f[i] - self.min[i]) / range) + 0.5, m + 1.0);
                if (range > 0.0) & range.is_finite() {
                    c
                } else {
                    0
                }
            });
        }
        std::array::from_fn(|i| {
            let span = self.upper[i] - self.lower[i];
            let c = rounded_coordinate(m * (f[i] - self.lower[i]) / span, m + 1.0);
            if span > 0.0 { c } else { 0 }
        })
    }

    /// The cell holding `f`.
    pub fn cell(&self, f: &Objectives) -> Cell {
        let base = self.divisions as u64 + 2;
        self.coordinates(f)
            .iter()
            .rev()
            .fold(0, |k, &c| k * base + c)
    }
}

/// `v.round().clamp(0.0, top) as u64` for every `v` (NaN gives 0), for
/// `top` a whole number below 2^52, without `f64::round` (a libm call on
/// baseline x86_64, most of a coordinate's cost). Clamped first, `v` is 0
/// or positive, where rounding half away from zero takes the whole part
/// and adds 1 from a fraction of one half: `c - t` is exact below 2^52.
/// `(c + 0.5) as u64` would not do: `0.49999999999999994 + 0.5` is 1.
#[inline]
fn rounded_coordinate(v: f64, top: f64) -> u64 {
    let c = crate::fastmath::clamp(v, 0.0, top);
    // Through i64, which converts to and from f64 in one instruction (u64
    // does not); `c` is within i64's range, NaN goes to 0 as before.
    let t = c as i64;
    (t + i64::from(c - t as f64 >= 0.5)) as u64
}

/// Occupied cells and the members in each, in order of first appearance.
pub fn group_by_cell(cells: &[Cell]) -> Vec<(Cell, Vec<usize>)> {
    let mut groups = Vec::new();
    regroup(cells, &mut groups, &mut Vec::new());
    groups
}

/// [`group_by_cell`] into `groups`, taking the vectors of members from
/// `spare` (where the groups `groups` held go first) instead of allocating.
fn regroup(cells: &[Cell], groups: &mut Vec<(Cell, Vec<usize>)>, spare: &mut Vec<Vec<usize>>) {
    spare.extend(groups.drain(..).map(|(_, mut g)| {
        g.clear();
        g
    }));
    for (i, &c) in cells.iter().enumerate() {
        match groups.iter_mut().find(|(k, _)| *k == c) {
            Some((_, members)) => members.push(i),
            None => {
                let mut members = spare.pop().unwrap_or_default();
                members.push(i);
                groups.push((c, members));
            }
        }
    }
}

/// Index drawn with probability proportional to the weights whose running
/// sums are `sums` (see [`cumulative`]). An index of weight 0 is never drawn
/// (the draw is below the total, and the first sum above it is a step up);
/// when every weight is 0 the draw is uniform.
///
/// # Panics
/// If `sums` is empty.
pub fn roulette(sums: &[f64], rng: &mut impl Rng) -> usize {
    let total = sums.last().copied().unwrap_or(0.0);
    if total <= 0.0 {
        return rng.random_range(0..sums.len());
    }
    let r = rng.random::<f64>() * total;
    sums.partition_point(|&c| c <= r).min(sums.len() - 1)
}

/// Running sums of non-negative `weights`, the input of [`roulette`].
pub fn cumulative(weights: impl IntoIterator<Item = f64>) -> Vec<f64> {
    weights
        .into_iter()
        .scan(0.0, |s, w| {
            *s += w;
            Some(*s)
        })
        .collect()
}

/// A member of the repository: a decision vector and its objectives.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    pub position: Vec<f64>,
    pub cost: Objectives,
}

/// Add `position` to the mutually non-dominated `members` unless its `cost`
/// is infeasible, dominated by a member or equal to a member's (a duplicate
/// adds nothing); the members it dominates leave. Returns whether it was
/// added.
pub fn insert_non_dominated(
    members: &mut Vec<Member>,
    position: &[f64],
    cost: &Objectives,
) -> bool {
    if !admissible(members, cost) {
        return false;
    }
    members.retain(|m| !dominates(cost, &m.cost));
    members.push(Member {
        position: position.to_vec(),
        cost: *cost,
    });
    true
}

/// Whether [`insert_non_dominated`] adds a candidate of objectives `cost` to
/// `members`: it is feasible, and no member dominates or equals it.
fn admissible(members: &[Member], cost: &Objectives) -> bool {
    feasible(cost)
        && !members
            .iter()
            .any(|m| dominates(&m.cost, cost) || m.cost == *cost)
}

/// The bounded archive of non-dominated feasible solutions with its grid.
#[derive(Debug, Clone)]
pub struct Repository {
    members: Vec<Member>,
    capacity: usize,
    divisions: usize,
    grid: Grid,
    groups: Vec<(Cell, Vec<usize>)>,
    /// Cumulative leader weights `exp(-kappa N_m)` over `groups`.
    leader_weights: Vec<f64>,
    kappa: f64,
    exact_grid: bool,
    /// What a rebuild reuses instead of allocating: the members' cells,
    /// vectors for the groups, and `exp(-kappa k)` of every count `k`
    /// met so far, computed once (the same bits as each time).
    cells: Vec<Cell>,
    spare: Vec<Vec<usize>>,
    weight_of_count: Vec<f64>,
}

impl Repository {
    pub fn new(capacity: usize, divisions: usize, kappa: f64) -> Self {
        Repository {
            members: Vec::new(),
            capacity,
            divisions,
            grid: Grid::new(&[], divisions),
            groups: Vec::new(),
            leader_weights: Vec::new(),
            kappa,
            exact_grid: false,
            cells: Vec::new(),
            spare: Vec::new(),
            weight_of_count: Vec::new(),
        }
    }

    /// The same repository, its grid in [`Grid::exact`]'s form.
    pub fn with_exact_grid(mut self, exact: bool) -> Self {
        self.exact_grid = exact;
        self
    }

    pub fn members(&self) -> &[Member] {
        &self.members
    }

    /// Number of occupied hypercubes, `N_r`.
    pub fn occupied_cells(&self) -> usize {
        self.groups.len()
    }

    /// Whether [`Repository::update`] could add a candidate of objectives
    /// `cost`: it is feasible and no member dominates or equals it. A
    /// candidate this refuses is refused by the update too, whatever the
    /// update adds before it: a member that leaves does so for a newcomer
    /// that dominates it, and so dominates the candidate as well. So the
    /// swarm can sort out its candidates in parallel, before the sequential
    /// update, and hand it only those admitted.
    pub fn admits(&self, cost: &Objectives) -> bool {
        admissible(&self.members, cost)
    }

    /// Merge `candidates` into the archive one at a time by
    /// [`insert_non_dominated`], rebuild the grid, then while over capacity
    /// delete a member chosen by roulette over cells with weight
    /// `exp(gamma N_m)`. When no candidate enters, nothing changes (the
    /// grid of the same members is the same) and nothing is recomputed.
    pub fn update<'a>(
        &mut self,
        candidates: impl IntoIterator<Item = (&'a [f64], &'a Objectives)>,
        gamma: f64,
        rng: &mut impl Rng,
    ) {
        let mut added = false;
        for (position, cost) in candidates {
            added |= insert_non_dominated(&mut self.members, position, cost);
        }
        if !added {
            return;
        }
        self.rebuild();
        if self.members.len() > self.capacity {
            self.truncate(gamma, rng);
            self.rebuild();
        }
    }

    /// Delete members until `capacity` remain, each chosen by roulette over
    /// the occupied cells (weight `exp(gamma N_m)`, cells in order of first
    /// appearance among the members) and then uniformly in its cell. The
    /// cells are grouped once and kept up to date after each deletion,
    /// instead of grouped again: the same groups in the same order, so the
    /// same draws delete the same members.
    fn truncate(&mut self, gamma: f64, rng: &mut impl Rng) {
        // The rebuild just made them: the cells of the members as they are.
        let mut groups = self.groups.clone();
        // exp(gamma k) of every possible count k, as each draw computed it.
        let weight: Vec<f64> = (0..=self.members.len())
            .map(|k| (gamma * k as f64).exp())
            .collect();
        while self.members.len() > self.capacity {
            let sums = cumulative(groups.iter().map(|(_, g)| weight[g.len()]));
            let chosen = roulette(&sums, rng);
            let at = rng.random_range(0..groups[chosen].1.len());
            let victim = groups[chosen].1.remove(at);
            self.members.remove(victim);
            for (_, g) in &mut groups {
                for i in g.iter_mut().filter(|i| **i > victim) {
                    *i -= 1;
                }
            }
            if groups[chosen].1.is_empty() {
                groups.remove(chosen);
            } else if at == 0 {
                // Its first member is later now: the group moves back past
                // those that now appear first.
                let first = groups[chosen].1[0];
                let mut j = chosen;
                while j + 1 < groups.len() && groups[j + 1].1[0] < first {
                    groups.swap(j, j + 1);
                    j += 1;
                }
            }
        }
    }

    /// Recompute the grid, the occupied cells and the leader weights.
    fn rebuild(&mut self) {
        self.grid =
            Grid::new(self.members.iter().map(|m| &m.cost), self.divisions).exact(self.exact_grid);
        let grid = &self.grid;
        self.cells.clear();
        self.cells
            .extend(self.members.iter().map(|m| grid.cell(&m.cost)));
        regroup(&self.cells, &mut self.groups, &mut self.spare);
        let kappa = self.kappa;
        let largest = self.groups.iter().map(|(_, g)| g.len()).max().unwrap_or(0);
        for k in self.weight_of_count.len()..=largest {
            self.weight_of_count.push((-kappa * k as f64).exp());
        }
        let weight = &self.weight_of_count;
        self.leader_weights = cumulative(self.groups.iter().map(|(_, g)| weight[g.len()]));
    }

    /// A leader: roulette over occupied cells with weight `exp(-kappa N_m)`,
    /// then a uniform member of that cell. `None` when empty.
    pub fn select_leader(&self, rng: &mut impl Rng) -> Option<&Member> {
        if self.groups.is_empty() {
            return None;
        }
        let group = &self.groups[roulette(&self.leader_weights, rng)].1;
        Some(&self.members[group[rng.random_range(0..group.len())]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::stream;

    /// The deletion as first written: the cells grouped again after every
    /// deletion.
    fn truncate_by_regrouping(repo: &mut Repository, gamma: f64, rng: &mut impl Rng) {
        let mut cells: Vec<Cell> = repo
            .members
            .iter()
            .map(|m| repo.grid.cell(&m.cost))
            .collect();
        while repo.members.len() > repo.capacity {
            let groups = group_by_cell(&cells);
            let weights = cumulative(groups.iter().map(|(_, g)| (gamma * g.len() as f64).exp()));
            let group = &groups[roulette(&weights, rng)].1;
            let victim = group[rng.random_range(0..group.len())];
            repo.members.remove(victim);
            cells.remove(victim);
        }
    }

    /// `n` mutually non-dominated members (objectives summing to 3), their
    /// first three objectives multiples of `1 / levels` in [0, 1), so that
    /// several share a cell; member i's position is `[i]`.
    fn on_a_lattice(n: usize, levels: u8, rng: &mut impl Rng) -> Vec<Member> {
        (0..n)
            .map(|i| {
                let f: [f64; 3] = std::array::from_fn(|_| {
                    f64::from(rng.random_range(0..levels)) / f64::from(levels)
                });
                Member {
                    position: vec![i as f64],
                    cost: Objectives::from([f[0], f[1], f[2], 3.0 - f[0] - f[1] - f[2]]),
                }
            })
            .collect()
    }

    #[test]
    fn truncation_deletes_the_members_that_regrouping_would() {
        for seed in 0..300 {
            let mut rng = stream(seed, 0, 0);
            // Objectives summing to 3 are mutually non-dominated; eighths
            // put several members in one cell, and the cell of a deleted
            // group's first member moves in the order.
            let n = rng.random_range(51..140);
            let members = on_a_lattice(n, 8, &mut rng);
            let mut fast = Repository::new(50, 7, 2.0).with_exact_grid(seed % 2 == 0);
            fast.members = members;
            fast.rebuild();
            let mut slow = fast.clone();
            fast.truncate(2.0, &mut stream(seed, 1, 0));
            truncate_by_regrouping(&mut slow, 2.0, &mut stream(seed, 1, 0));
            assert_eq!(fast.members.len(), 50);
            assert_eq!(fast.members, slow.members, "seed {seed}");
        }
    }

    #[test]
    fn rounded_coordinate_is_round_then_clamp_for_every_value() {
        let reference = |v: f64, top: f64| v.round().clamp(0.0, top) as u64;
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            0.49999999999999994,
            1.5,
            2.5,
            1.0 - f64::EPSILON / 4.0,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            4503599627370495.5,
            9.5e18,
            -9.5e18,
        ];
        let mut rng = stream(5, 0, 0);
        for _ in 0..100_000 {
            values.push(rng.random_range(-3.0..15.0));
            // Halves and their neighbours, where the two roundings could part.
            let half = f64::from(rng.random_range(-4..30)) / 2.0;
            values.extend([half, half.next_up(), half.next_down()]);
        }
        for top in [0.0, 1.0, 8.0, 11.0] {
            for &v in &values {
                assert_eq!(rounded_coordinate(v, top), reference(v, top), "{v} {top}");
            }
        }
    }

    /// Rebuilds reuse their buffers: after any sequence of them the groups
    /// and leader weights are those computed afresh from the members.
    #[test]
    fn a_rebuild_after_others_groups_as_afresh() {
        let mut rng = stream(9, 0, 0);
        let mut repo = Repository::new(50, 5, 1.5).with_exact_grid(true);
        for round in 0..200 {
            let n = rng.random_range(1..90);
            repo.members = on_a_lattice(n, 6, &mut rng);
            repo.rebuild();
            let cells: Vec<Cell> = repo
                .members
                .iter()
                .map(|m| repo.grid.cell(&m.cost))
                .collect();
            let groups = group_by_cell(&cells);
            assert_eq!(repo.groups, groups, "round {round}");
            let weights = cumulative(groups.iter().map(|(_, g)| (-1.5 * g.len() as f64).exp()));
            let bits = |w: &[f64]| w.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&repo.leader_weights), bits(&weights), "round {round}");
        }
    }
}
