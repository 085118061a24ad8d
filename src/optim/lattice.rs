//! The corridor search as a comparator (`--algorithm lattice`): the
//! sampling / graph-search row of the field's comparisons. It runs
//! [`crate::corridor::search`] once and keeps the shortest feasible fitted
//! path (least F1), a single-objective answer; it has no iterations.

use super::algorithm::Spec;
use super::{Evaluator, Optimizer};
use crate::corridor;
use crate::params::Params;
use crate::pareto::{Member, feasible};
use crate::run::{Budget, Plan};
use crate::{Error, Result};
use serde_json::{Map, Value};

/// The lattice planner over one evaluator.
pub struct Lattice<'a> {
    eval: Evaluator<'a>,
    params: Params,
    best: Vec<Member>,
    evaluations: u64,
    /// The search's one-line report, once run.
    report: Option<String>,
}

impl<'a> Lattice<'a> {
    pub fn new(eval: Evaluator<'a>, params: &Params) -> Self {
        Lattice {
            eval,
            params: params.clone(),
            best: Vec::new(),
            evaluations: 0,
            report: None,
        }
    }
}

impl Optimizer for Lattice<'_> {
    fn name(&self) -> &'static str {
        "lattice"
    }

    fn init(&mut self) -> Result<()> {
        let report = corridor::search(self.eval.problem, &self.params);
        self.evaluations = report.evaluations(self.eval.problem.nodes);
        self.report = Some(format!("corridor search: {}", report.describe()));
        let best = report
            .seeds
            .iter()
            .filter(|s| feasible(&s.cost))
            .min_by(|a, b| a.cost[0].total_cmp(&b.cost[0]));
        match best {
            Some(s) => {
                self.best = vec![Member {
                    position: s.nav.clone(),
                    cost: s.cost,
                }];
                Ok(())
            }
            None => Err(Error::Infeasible(format!(
                "scenario `{}`: the corridor search found no feasible path: {}",
                self.eval.problem.name,
                report.describe()
            ))),
        }
    }

    fn step(&mut self, _t: usize, _iterations: usize) {}

    fn notes(&self) -> Vec<String> {
        self.report.iter().cloned().collect()
    }

    fn archive(&self) -> &[Member] {
        &self.best
    }

    fn occupied_cells(&self) -> usize {
        self.best.len()
    }

    fn evaluations(&self) -> u64 {
        self.evaluations
    }
}

/// The lattice search in the registry ([`super::Algorithm`]): one search,
/// no iterations, no settings of its own; it depends on the nodes and the
/// chain's limits only.
pub struct LatticeSpec;

impl Spec for LatticeSpec {
    fn name(&self) -> &'static str {
        "lattice"
    }

    fn label(&self) -> &'static str {
        "Lattice A*"
    }

    fn multi_objective(&self) -> bool {
        false
    }

    fn navigation(&self) -> bool {
        true
    }

    fn parameters(&self) -> &'static [&'static str] {
        &["nodes", "theta_max", "psi_max"]
    }

    fn uses(&self, name: &str) -> bool {
        self.parameters().contains(&name)
    }

    fn settings(&self, _: &Params) -> Map<String, Value> {
        Map::new()
    }

    /// One search, no iterations; its cost is what it reports.
    fn plan(&self, _: &Params, _: Budget) -> Plan {
        Plan {
            iterations: 0,
            max_evaluations: u64::MAX,
            expected_evaluations: 0,
        }
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, _: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Lattice::new(eval, p))
    }
}
