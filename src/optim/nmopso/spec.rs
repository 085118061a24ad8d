//! NMOPSO's three entries in the registry ([`crate::optim::Algorithm`]):
//! the improved default, the paper's algorithm, and the paper's without
//! mutation.

use super::{Nmopso, Variant};
use crate::optim::algorithm::{Spec, nmopso_evaluations, to_settings};
use crate::optim::{Evaluator, Optimizer};
use crate::params::{Mutation, Params};
use crate::run::{Budget, Plan};
use serde_json::{Map, Value};

/// One NMOPSO of the registry: a variant, with or without mutation.
pub struct NmopsoSpec {
    name: &'static str,
    label: &'static str,
    variant: Variant,
    mutation: bool,
}

/// `nmopso`: the improved default.
pub const IMPROVED: NmopsoSpec = NmopsoSpec {
    name: "nmopso",
    label: "NMOPSO",
    variant: Variant::IMPROVED,
    mutation: true,
};
/// `nmopso-paper`: the paper's algorithm as the SPEC gives it.
pub const PAPER: NmopsoSpec = NmopsoSpec {
    name: "nmopso-paper",
    label: "NMOPSO (paper)",
    variant: Variant::PAPER,
    mutation: true,
};
/// `nmopso-no-mutation`: the paper's algorithm without its mutation.
pub const NO_MUTATION: NmopsoSpec = NmopsoSpec {
    name: "nmopso-no-mutation",
    label: "NMOPSO w/o mutation",
    variant: Variant::PAPER,
    mutation: false,
};

impl NmopsoSpec {
    /// The shared parameters as this NMOPSO runs them.
    fn params(&self, p: &Params) -> Params {
        if self.mutation {
            p.clone()
        } else {
            Params {
                mutation: Mutation::Off,
                ..p.clone()
            }
        }
    }
}

impl Spec for NmopsoSpec {
    fn name(&self) -> &'static str {
        self.name
    }

    fn label(&self) -> &'static str {
        self.label
    }

    fn multi_objective(&self) -> bool {
        true
    }

    fn navigation(&self) -> bool {
        true
    }

    fn parameters(&self) -> &'static [&'static str] {
        &[]
    }

    /// Every shared parameter but the baselines' `population`: its swarm
    /// is `particles`.
    fn uses(&self, name: &str) -> bool {
        name != "population"
    }

    fn population(&self, p: &Params) -> usize {
        p.particles
    }

    fn settings(&self, p: &Params) -> Map<String, Value> {
        let mut map = to_settings(&self.params(p));
        map.remove("population");
        if self.variant != Variant::PAPER
            && let Ok(v) = serde_json::to_value(self.variant)
        {
            map.insert("variant".into(), v);
        }
        map
    }

    /// With mutation, NMOPSO's iterations set the budget of every
    /// algorithm ([`nmopso_evaluations`]); without, it is held to it as the
    /// baselines are.
    fn plan(&self, p: &Params, budget: Budget) -> Plan {
        if !self.mutation {
            let n = p.particles as f64;
            return crate::optim::algorithm::equal_plan((n, n), p, budget);
        }
        Plan {
            iterations: p.iterations,
            max_evaluations: u64::MAX,
            expected_evaluations: nmopso_evaluations(p),
        }
    }

    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a> {
        Box::new(Nmopso::with_variant(
            eval,
            &self.params(p),
            self.variant,
            seed,
        ))
    }
}
