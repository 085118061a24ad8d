//! PESA-II (Corne, Jerram, Knowles and Oates, GECCO 2001): a small internal
//! population bred each generation from an external archive of
//! non-dominated solutions, with selection by region: a binary tournament
//! between two occupied hyperboxes of the archive's grid, the less crowded
//! box winning, then a uniform member of it. A full archive drops a random
//! member of its most crowded box. Variation is SBX and polynomial mutation
//! (real-coded, as the paper's baselines are).

use super::algorithm::{Spec, to_settings};
use super::baseline::{
    ARCHIVE_STREAM, SHARED_STREAM, evaluate_all, initial_population, polynomial_mutation, sbx,
};
use super::{Evaluator, Optimizer, stream};
use crate::Result;
use crate::params::Params;
use crate::pareto::{Cell, Grid, Member, group_by_cell, insert_non_dominated};
use crate::problem::Objectives;
use rand::Rng;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct Pesa2Params {
    /// Internal population: children bred per generation.
    pub internal: usize,
    /// External archive capacity.
    pub archive: usize,
    pub grid_divisions: usize,
    pub crossover_rate: f64,
    pub eta_c: f64,
    pub eta_m: f64,
    /// Per-component mutation probability; `None` is `1 / dimension`.
    pub mutation_rate: Option<f64>,
    pub init_attempts: usize,
}

impl Default for Pesa2Params {
    fn default() -> Self {
        Pesa2Params {
            internal: 100,
            archive: 50,
            grid_divisions: 7,
            crossover_rate: 0.9,
            eta_c: 20.0,
            eta_m: 20.0,
            mutation_rate: None,
            init_attempts: 100,
        }
    }
}

/// The external archive with its hyperboxes.
#[derive(Debug, Clone, Default)]
pub struct Archive {
    members: Vec<Member>,
    /// Occupied boxes and the members in each.
    boxes: Vec<(Cell, Vec<usize>)>,
    divisions: usize,
}

impl Archive {
    pub fn new(divisions: usize) -> Self {
        Archive {
            divisions,
            ..Archive::default()
        }
    }

    pub fn members(&self) -> &[Member] {
        &self.members
    }

    /// Occupied boxes, each with the indices of its members.
    pub fn boxes(&self) -> &[(Cell, Vec<usize>)] {
        &self.boxes
    }

    fn regrid(&mut self) {
        let grid = Grid::new(self.members.iter().map(|m| &m.cost), self.divisions);
        let cells: Vec<Cell> = self.members.iter().map(|m| grid.cell(&m.cost)).collect();
        self.boxes = group_by_cell(&cells);
    }

    /// Add `x` by [`insert_non_dominated`] (feasible, neither dominated by
    /// nor equal to a member; the members it dominates leave); over
    /// `capacity`, drop a uniform member of the most crowded box.
    pub fn insert(
        &mut self,
        x: &[f64],
        cost: &Objectives,
        capacity: usize,
        rng: &mut impl Rng,
    ) -> bool {
        if !insert_non_dominated(&mut self.members, x, cost) {
            return false;
        }
        self.regrid();
        if self.members.len() > capacity {
            let most = self.boxes.iter().map(|(_, g)| g.len()).max().unwrap_or(0);
            let crowded: Vec<&Vec<usize>> = self
                .boxes
                .iter()
                .map(|(_, g)| g)
                .filter(|g| g.len() == most)
                .collect();
            let group = crowded[rng.random_range(0..crowded.len())];
            let victim = group[rng.random_range(0..group.len())];
            self.members.remove(victim);
            self.regrid();
        }
        true
    }

    /// Region-based selection: two uniform occupied boxes, the one with
    /// fewer members wins (the first drawn on a tie), then a uniform member.
    pub fn select(&self, rng: &mut impl Rng) -> Option<&Member> {
        if self.boxes.is_empty() {
            return None;
        }
        let a = rng.random_range(0..self.boxes.len());
        let b = rng.random_range(0..self.boxes.len());
        let winner = if self.boxes[b].1.len() < self.boxes[a].1.len() {
            b
        } else {
            a
        };
        let group = &self.boxes[winner].1;
        Some(&self.members[group[rng.random_range(0..group.len())]])
    }
}

pub struct Pesa2<'a> {
    eval: Evaluator<'a>,
    params: Pesa2Params,
    seed: u64,
    archive: Archive,
    evaluations: u64,
}

impl<'a> Pesa2<'a> {
    pub fn new(eval: Evaluator<'a>, params: Pesa2Params, seed: u64) -> Self {
        Pesa2 {
            eval,
            archive: Archive::new(params.grid_divisions),
            params,
            seed,
            evaluations: 0,
        }
    }

    fn incorporate(&mut self, xs: &[Vec<f64>], costs: &[Objectives], phase: u64) {
        let mut rng = stream(self.seed, phase, ARCHIVE_STREAM);
        for (x, c) in xs.iter().zip(costs) {
            self.archive.insert(x, c, self.params.archive, &mut rng);
        }
    }
}

impl Optimizer for Pesa2<'_> {
    fn name(&self) -> &'static str {
        "pesa2"
    }

    fn init(&mut self) -> Result<()> {
        let (x, cost) = initial_population(
            &self.eval,
            self.params.internal,
            self.params.init_attempts,
            self.seed,
            &mut self.evaluations,
        )?;
        self.incorporate(&x, &cost, 0);
        Ok(())
    }

    fn step(&mut self, t: usize, _iterations: usize) {
        let phase = t as u64 + 1;
        let mut rng = stream(self.seed, phase, SHARED_STREAM);
        let (lower, upper) = (self.eval.encoding.lower(), self.eval.encoding.upper());
        let p = &self.params;
        let rate = p.mutation_rate.unwrap_or(1.0 / lower.len().max(1) as f64);
        let mut children = Vec::with_capacity(p.internal);
        while children.len() < p.internal {
            let Some(first) = self.archive.select(&mut rng) else {
                break;
            };
            let mut a = first.position.clone();
            if rng.random::<f64>() < p.crossover_rate {
                let mut b = self
                    .archive
                    .select(&mut rng)
                    .map_or_else(|| a.clone(), |m| m.position.clone());
                sbx(&mut a, &mut b, lower, upper, p.eta_c, &mut rng);
            }
            polynomial_mutation(&mut a, lower, upper, p.eta_m, rate, &mut rng);
            children.push(a);
        }
        let costs = evaluate_all(&self.eval, &children);
        self.evaluations += children.len() as u64;
        self.incorporate(&children, &costs, phase);
    }

    fn archive(&self) -> &[Member] {
        self.archive.members()
    }

    fn occupied_cells(&self) -> usize {
        self.archive.boxes().len()
    }

    fn evaluations(&self) -> u64 {
        self.evaluations
    }
}

/// PESA-II in the registry ([`super::Algorithm`]).
pub struct Pesa2Spec;

impl Pesa2Spec {
    /// Its settings at the shared `p`.
    fn params(&self, p: &Params) -> Pesa2Params {
        Pesa2Params {
            internal: self.population(p),
            archive: p.repository,
            grid_divisions: p.grid_divisions,
            init_attempts: p.init_attempts,
            ..Pesa2Params::default()
        }
    }
}

impl Spec for Pesa2Spec {
    fn name(&self) -> &'static str {
        "pesa2"
    }

    fn label(&self) -> &'static str {
        "PESA-II"
    }

    fn multi_objective(&self) -> bool {
        true
    }

    fn navigation(&self) -> bool {
        false
    }

    fn parameters(&self) -> &'static [&'static str] {
        &["repository", "grid_divisions"]
    }

    fn settings(&self, p: &Params) -> serde_json::Map<String, serde_json::Value> {
        to_settings(&self.params(p))
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Pesa2::new(eval, self.params(p), seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Five mutually non-dominated points on F1 + F2 = 1 (F3 = F4 = 0) in
    /// three boxes: the extremes F1 = 0 and F1 = 1 alone, F1 = 0.4, 0.41,
    /// 0.42 together (over F1 in [0, 1], c = round(6 F1 + 0.5) = 3 for all
    /// three, and c = round(6 F2 + 0.5) = 4 for F2 = 0.6, 0.59, 0.58).
    fn archive() -> Archive {
        let mut a = Archive::new(7);
        let mut rng = stream(0, 0, 0);
        for (i, f1) in [0.0, 0.4, 0.41, 0.42, 1.0].into_iter().enumerate() {
            assert!(a.insert(
                &[i as f64],
                &Objectives::from([f1, 1.0 - f1, 0.0, 0.0]),
                10,
                &mut rng
            ));
        }
        a
    }

    #[test]
    fn region_selection_favours_less_crowded_boxes() {
        let a = archive();
        let sizes: Vec<usize> = a.boxes().iter().map(|(_, g)| g.len()).collect();
        assert_eq!(sizes, vec![1, 3, 1]);
        // Two uniform draws of the boxes A (F1 = 0), B (crowded), C (F1 = 1):
        // of the 9 pairs, B wins only (B, B); A wins (A, A), (A, B), (B, A)
        // and the tie (A, C) drawn first; C likewise: A 4/9, C 4/9, B 1/9,
        // so each crowded member 1/27.
        let mut rng = stream(1, 0, 0);
        let n = 180_000;
        let mut counts = [0usize; 5];
        for _ in 0..n {
            let m = a.select(&mut rng).expect("non-empty");
            counts[m.position[0] as usize] += 1;
        }
        let expected = [4.0 / 9.0, 1.0 / 27.0, 1.0 / 27.0, 1.0 / 27.0, 4.0 / 9.0];
        for (c, p) in counts.iter().zip(expected) {
            assert!((*c as f64 / n as f64 - p).abs() < 0.006, "{counts:?}");
        }
    }

    #[test]
    fn a_full_archive_drops_from_the_most_crowded_box() {
        let mut a = archive();
        let mut rng = stream(2, 0, 0);
        // A sixth non-dominated point in a box of its own; capacity 5: one of
        // the three crowded members must go, never a lone one.
        assert!(a.insert(&[5.0], &Objectives::from([0.7, 0.3, 0.0, 0.0]), 5, &mut rng));
        let kept: Vec<usize> = a.members().iter().map(|m| m.position[0] as usize).collect();
        assert_eq!(kept.len(), 5);
        assert!(kept.contains(&0) && kept.contains(&4) && kept.contains(&5));
        // Dominated, duplicate and infeasible points are refused.
        assert!(!a.insert(
            &[6.0],
            &Objectives::from([0.75, 0.3, 0.0, 0.0]),
            5,
            &mut rng
        ));
        assert!(!a.insert(&[7.0], &Objectives::from([0.7, 0.3, 0.0, 0.0]), 5, &mut rng));
        assert!(!a.insert(
            &[8.0],
            &Objectives::from([0.0, 0.0, f64::INFINITY, 0.0]),
            5,
            &mut rng
        ));
        // A point that dominates members replaces them.
        assert!(a.insert(&[9.0], &Objectives::from([0.6, 0.2, 0.0, 0.0]), 5, &mut rng));
        assert!(!a.members().iter().any(|m| m.position[0] == 5.0));
    }
}
