//! The algorithms of the crate by name: NMOPSO, its variant without
//! mutation and the paper's ten baselines; how each is built from the
//! shared [`Params`], how the budgets are made equal, and
//! [`run_algorithm`], the one way every command runs an optimiser.

use super::{Evaluator, Optimizer};
use crate::cartesian::CartesianEncoding;
use crate::params::{Mutation, Params};
use crate::pareto::Member;
use crate::path::{Encoding, NavEncoding};
use crate::problem::Problem;
use crate::run::{AlgorithmRun, Budget, IterationStatus, Plan, RunResult};
use crate::{Error, Result};
use serde_json::{Map, Value};

/// What an algorithm declares of itself: its names, what it searches, the
/// shared parameters its run depends on, its own settings derived from
/// them, its cost per iteration and how it is built. Each algorithm's file
/// holds its `Spec`; `registry!` below lists them.
pub trait Spec: Sync {
    /// The name on the command line, in front files and tables.
    fn name(&self) -> &'static str;
    /// The name the paper's tables use.
    fn label(&self) -> &'static str;
    /// Whether it searches for a Pareto front (else it minimises F = F1 + .. + F4).
    fn multi_objective(&self) -> bool;
    /// Whether it searches the navigation variables (else Cartesian waypoints).
    fn navigation(&self) -> bool;
    /// The keys of [`Params`], beyond [`COMMON`] and `population`, that
    /// change its run.
    fn parameters(&self) -> &'static [&'static str];
    /// Whether a run depends on the parameter `name` (a key of [`Params`])
    /// under the equal-evaluations budget.
    fn uses(&self, name: &str) -> bool {
        COMMON.contains(&name) || name == "population" || self.parameters().contains(&name)
    }
    /// Its population at `p`: `population` if given, else `particles`.
    fn population(&self, p: &Params) -> usize {
        p.population.unwrap_or(p.particles)
    }
    /// Its own settings at `p`, as the front file records them.
    fn settings(&self, p: &Params) -> Map<String, Value>;
    /// Cost-function calls of one iteration (on average) and of initialisation.
    fn calls(&self, p: &Params) -> (f64, f64) {
        let n = self.population(p) as f64;
        (n, n)
    }
    /// Iterations and evaluation cap under `budget`: NMOPSO's iterations,
    /// or as many iterations as NMOPSO's calls pay for, capped at them.
    fn plan(&self, p: &Params, budget: Budget) -> Plan {
        equal_plan(self.calls(p), p, budget)
    }
    /// The optimiser over `eval` at `p`.
    fn build<'a>(&self, eval: Evaluator<'a>, p: &Params, seed: u64) -> Box<dyn Optimizer + 'a>;
}

/// The plan of an algorithm that calls the cost `per_iteration` times an
/// iteration (on average) and `init` times to start: NMOPSO's iterations
/// under [`Budget::Iterations`]; under [`Budget::Evaluations`], as many
/// iterations as NMOPSO's calls pay for, capped at them.
pub fn equal_plan((per_iteration, init): (f64, f64), p: &Params, budget: Budget) -> Plan {
    let target = nmopso_evaluations(p);
    match budget {
        Budget::Iterations => Plan {
            iterations: p.iterations,
            max_evaluations: u64::MAX,
            expected_evaluations: (init + per_iteration * p.iterations as f64).round() as u64,
        },
        Budget::Evaluations => Plan {
            iterations: ((target as f64 - init).max(0.0) / per_iteration.max(1.0)).ceil() as usize,
            max_evaluations: target,
            expected_evaluations: target,
        },
    }
}

/// The parameters every algorithm but the lattice depends on: its
/// population, its start, the problem's nodes and the evaluation budget,
/// which is NMOPSO's calls at these settings.
pub const COMMON: [&str; 6] = [
    "particles",
    "iterations",
    "mutation",
    "mu",
    "nodes",
    "init_attempts",
];

/// A settings struct as the front file's map of the algorithm's own
/// parameters.
pub fn to_settings(settings: &impl serde::Serialize) -> Map<String, Value> {
    match serde_json::to_value(settings) {
        Ok(Value::Object(map)) => map,
        _ => Map::new(),
    }
}

/// The registry: each line an [`Algorithm`] variant and its [`Spec`], in
/// the order of the tables. Adding an algorithm is its file and one line here.
macro_rules! registry {
    ($($variant:ident => $spec:expr,)*) => {
        /// The algorithms of a comparison, in the order of the tables.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Algorithm {
            $($variant,)*
        }

        impl Algorithm {
            /// Every algorithm, in the order of the tables.
            pub const ALL: &[Algorithm] = &[$(Algorithm::$variant,)*];

            /// What the algorithm declares of itself.
            pub fn spec(self) -> &'static dyn Spec {
                match self {
                    $(Algorithm::$variant => &$spec,)*
                }
            }
        }
    };
}

registry! {
    Nmopso => super::nmopso::spec::IMPROVED,
    NmopsoPaper => super::nmopso::spec::PAPER,
    NmopsoNoMutation => super::nmopso::spec::NO_MUTATION,
    MopsoNav => super::mopso::NAV,
    Mopso => super::mopso::CARTESIAN,
    Nsga2 => super::nsga2::Nsga2Spec,
    Pesa2 => super::pesa2::Pesa2Spec,
    Pso => super::pso::PsoSpec,
    Qpso => super::qpso::QpsoSpec,
    ThetaPso => super::theta_pso::ThetaPsoSpec,
    Abc => super::abc::AbcSpec,
    De => super::de::DeSpec,
    Ga => super::ga::GaSpec,
    Lattice => super::lattice::LatticeSpec,
}

impl Algorithm {
    /// The name on the command line, in front files and tables.
    pub fn name(self) -> &'static str {
        self.spec().name()
    }

    /// The name the paper's tables use.
    pub fn label(self) -> &'static str {
        self.spec().label()
    }

    /// Whether it searches for a Pareto front (else it minimises F = F1 + .. + F4).
    pub fn multi_objective(self) -> bool {
        self.spec().multi_objective()
    }

    /// Whether it searches the navigation variables (else Cartesian waypoints).
    pub fn navigation(self) -> bool {
        self.spec().navigation()
    }

    /// Whether a run of this algorithm depends on the parameter `name` (a
    /// key of [`Params`]) under the equal-evaluations budget. A sweep runs
    /// each algorithm once per distinct set of the parameters it uses.
    pub fn uses(self, name: &str) -> bool {
        self.spec().uses(name)
    }

    /// The iterations and evaluation cap of this algorithm at `params` under `budget`.
    pub fn plan(self, params: &Params, budget: Budget) -> Plan {
        self.spec().plan(params, budget)
    }

    /// Parse a name as written by [`Algorithm::name`].
    pub fn from_name(name: &str) -> Option<Algorithm> {
        Algorithm::ALL.iter().copied().find(|a| a.name() == name)
    }

    /// Every name, comma-separated, in table order.
    pub fn names() -> String {
        let names: Vec<&str> = Algorithm::ALL.iter().map(|a| a.name()).collect();
        names.join(", ")
    }

    /// Parse `all` or a comma-separated list; unknown names are an error
    /// that lists the valid ones. Duplicates are dropped, table order kept.
    pub fn parse_list(list: &str) -> Result<Vec<Algorithm>> {
        if list.trim() == "all" {
            return Ok(Algorithm::ALL.to_vec());
        }
        let mut out = Vec::new();
        for name in list.split(',').map(str::trim) {
            let a = Algorithm::from_name(name).ok_or_else(|| {
                Error::field(
                    "command line",
                    "--algorithms",
                    format!("`{name}`"),
                    format!("unknown algorithm; valid: all, {}", Algorithm::names()),
                )
            })?;
            if !out.contains(&a) {
                out.push(a);
            }
        }
        out.sort();
        Ok(out)
    }

    /// The algorithm's own parameters, for the front file: its settings,
    /// and the chain's limits when it searches navigation variables.
    pub fn record(self, p: &Params) -> Map<String, Value> {
        let mut map = self.spec().settings(p);
        // The node count is the problem's; the front file records it once.
        map.remove("nodes");
        if self.navigation() {
            map.insert("theta_max".into(), p.theta_max.into());
            map.insert("psi_max".into(), p.psi_max.into());
        }
        map
    }
}

/// NMOPSO's expected cost-function calls at `params`: the initial swarm,
/// one per particle and iteration, and one per mutation, whose rate at
/// iteration t of T is `(1 - t / (T - 1))^(1 / mu)`.
pub fn nmopso_evaluations(params: &Params) -> u64 {
    let t_max = params.iterations;
    let mutations: f64 = match params.mutation {
        Mutation::Off => 0.0,
        _ => (0..t_max)
            .map(|t| super::nmopso::mutation_rate(t, t_max, params.mu))
            .sum(),
    };
    let n = params.particles as f64;
    (n * (1.0 + t_max as f64 + mutations)).round() as u64
}

impl Algorithm {
    /// The encoding this algorithm searches on `problem`.
    pub fn encoding(self, problem: &Problem, params: &Params) -> Box<dyn Encoding> {
        if self.navigation() {
            Box::new(NavEncoding::for_problem(problem, params))
        } else {
            Box::new(CartesianEncoding::new(
                problem.start,
                problem.goal,
                problem.nodes,
                problem.bounds,
            ))
        }
    }
}

/// One run of `algorithm` on `eval` (whose encoding must be
/// [`Algorithm::encoding`]'s): its parameters derived from the shared
/// `params`, its iterations and evaluation cap from `budget`, `observe`
/// called after every iteration. The one way `plan`, `compare` and `sweep`
/// run an optimiser. A run with nothing feasible to start from is not an
/// error here: it comes back with an empty front and the reason.
pub fn run_algorithm(
    algorithm: Algorithm,
    eval: Evaluator,
    params: &Params,
    seed: u64,
    budget: Budget,
    observe: impl FnMut(&IterationStatus, &[Member]),
) -> Result<AlgorithmRun> {
    let plan = algorithm.plan(params, budget);
    let mut opt = algorithm.spec().build(eval, params, seed);
    let clock = std::time::Instant::now();
    let (run, infeasible) =
        match super::run_with(opt.as_mut(), plan.iterations, plan.max_evaluations, observe) {
            Ok(run) => (run, None),
            Err(Error::Infeasible(why)) => (
                RunResult {
                    algorithm: opt.name(),
                    members: Vec::new(),
                    evaluations: opt.evaluations(),
                    elapsed_seconds: clock.elapsed().as_secs_f64(),
                    history: Vec::new(),
                    notes: opt.notes(),
                },
                Some(why),
            ),
            Err(e) => return Err(e),
        };
    Ok(AlgorithmRun {
        run,
        plan,
        settings: algorithm.record(params),
        infeasible,
    })
}

/// The population of `a` at `p` ([`Spec::population`]).
pub fn population(a: Algorithm, p: &Params) -> usize {
    a.spec().population(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nmopso_budget_counts_swarm_iterations_and_mutations() {
        // 10 particles, 3 iterations, mu = 0.5: rates (1 - t/2)^2 = 1, 1/4, 0.
        // 10 * (1 + 3 + 1.25) = 52.5 -> 53 (round half away from zero).
        let p = Params {
            particles: 10,
            iterations: 3,
            ..Params::default()
        };
        assert_eq!(nmopso_evaluations(&p), 53);
        let off = Params {
            mutation: Mutation::Off,
            ..p.clone()
        };
        assert_eq!(nmopso_evaluations(&off), 40);
    }

    #[test]
    fn equal_evaluation_budget_gives_each_algorithm_its_iterations() {
        let p = Params {
            particles: 10,
            iterations: 3,
            ..Params::default()
        };
        // NMOPSO keeps its 3 iterations; PSO gets ceil((53 - 10) / 10) = 5.
        assert_eq!(
            Algorithm::Nmopso.plan(&p, Budget::Evaluations).iterations,
            3
        );
        let pso = Algorithm::Pso.plan(&p, Budget::Evaluations);
        assert_eq!((pso.iterations, pso.max_evaluations), (5, 53));
        // ABC starts with 5 sources, then 10 calls a cycle: ceil(48 / 10) = 5.
        assert_eq!(Algorithm::Abc.plan(&p, Budget::Evaluations).iterations, 5);
        // Equal iterations: everyone 3, no cap.
        let it = Algorithm::Nsga2.plan(&p, Budget::Iterations);
        assert_eq!((it.iterations, it.max_evaluations), (3, u64::MAX));
    }

    #[test]
    fn algorithm_lists_parse_and_unknown_names_list_the_valid_ones() {
        assert_eq!(Algorithm::parse_list("all").unwrap().len(), 14);
        assert_eq!(
            Algorithm::parse_list("pso,nmopso,pso").unwrap(),
            vec![Algorithm::Nmopso, Algorithm::Pso]
        );
        let e = Algorithm::parse_list("nmopso,sa").unwrap_err().to_string();
        assert!(
            e.contains("`sa`") && e.contains("theta-pso") && e.contains("nsga2"),
            "{e}"
        );
    }

    /// A parameter an algorithm does not use leaves what it runs (its own
    /// settings, iterations and cap) unchanged; one it uses changes them.
    #[test]
    fn uses_matches_what_changes_the_run() {
        let base = Params::default();
        let Value::Object(defaults) = serde_json::to_value(&base).unwrap() else {
            panic!("params are an object")
        };
        for &a in Algorithm::ALL {
            for (name, value) in &defaults {
                let changed = match value {
                    Value::String(_) => Value::from("off"),
                    v if v.is_u64() => Value::from(v.as_u64().unwrap() + 3),
                    v => Value::from(v.as_f64().unwrap() * 0.5),
                };
                let mut map = defaults.clone();
                map.insert(name.clone(), changed);
                let other: Params = serde_json::from_value(Value::Object(map)).unwrap();
                let differs = a.record(&base) != a.record(&other)
                    || a.plan(&base, Budget::Evaluations) != a.plan(&other, Budget::Evaluations);
                assert_eq!(a.uses(name), differs, "{} and {name}", a.name());
            }
        }
    }
}
