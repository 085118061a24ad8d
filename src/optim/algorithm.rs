//! The algorithms of the crate by name: NMOPSO, its variant without
//! mutation and the paper's ten baselines; how each is built from the
//! shared [`Params`], how the budgets are made equal, and
//! [`run_algorithm`], the one way every command runs an optimiser.

use super::abc::{Abc, AbcParams};
use super::de::{De, DeParams};
use super::ga::{Ga, GaParams};
use super::lattice::Lattice;
use super::mopso::{self, Mopso, MopsoParams};
use super::nmopso::Variant;
use super::nsga2::{Nsga2, Nsga2Params};
use super::pesa2::{Pesa2, Pesa2Params};
use super::pso::{Pso, PsoParams};
use super::qpso::{Qpso, QpsoParams};
use super::theta_pso::ThetaPso;
use super::{Evaluator, Nmopso, Optimizer};
use crate::cartesian::CartesianEncoding;
use crate::params::{Mutation, Params};
use crate::pareto::Member;
use crate::path::{Encoding, NavEncoding};
use crate::problem::Problem;
use crate::run::{AlgorithmRun, Budget, IterationStatus, Plan, RunResult};
use crate::{Error, Result};
use serde_json::{Map, Value};

/// The algorithms of a comparison, in the order of the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Algorithm {
    Nmopso,
    NmopsoPaper,
    NmopsoNoMutation,
    MopsoNav,
    Mopso,
    Nsga2,
    Pesa2,
    Pso,
    Qpso,
    ThetaPso,
    Abc,
    De,
    Ga,
    Lattice,
}

impl Algorithm {
    pub const ALL: [Algorithm; 14] = [
        Algorithm::Nmopso,
        Algorithm::NmopsoPaper,
        Algorithm::NmopsoNoMutation,
        Algorithm::MopsoNav,
        Algorithm::Mopso,
        Algorithm::Nsga2,
        Algorithm::Pesa2,
        Algorithm::Pso,
        Algorithm::Qpso,
        Algorithm::ThetaPso,
        Algorithm::Abc,
        Algorithm::De,
        Algorithm::Ga,
        Algorithm::Lattice,
    ];

    /// The name on the command line, in front files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Nmopso => "nmopso",
            Algorithm::NmopsoPaper => "nmopso-paper",
            Algorithm::NmopsoNoMutation => "nmopso-no-mutation",
            Algorithm::MopsoNav => "mopso-nav",
            Algorithm::Mopso => "mopso",
            Algorithm::Nsga2 => "nsga2",
            Algorithm::Pesa2 => "pesa2",
            Algorithm::Pso => "pso",
            Algorithm::Qpso => "qpso",
            Algorithm::ThetaPso => "theta-pso",
            Algorithm::Abc => "abc",
            Algorithm::De => "de",
            Algorithm::Ga => "ga",
            Algorithm::Lattice => "lattice",
        }
    }

    /// The name the paper's tables use.
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Nmopso => "NMOPSO",
            Algorithm::NmopsoPaper => "NMOPSO (paper)",
            Algorithm::NmopsoNoMutation => "NMOPSO w/o mutation",
            Algorithm::MopsoNav => "MOPSO (nav)",
            Algorithm::Mopso => "MOPSO",
            Algorithm::Nsga2 => "NSGA-II",
            Algorithm::Pesa2 => "PESA-II",
            Algorithm::Pso => "PSO",
            Algorithm::Qpso => "QPSO",
            Algorithm::ThetaPso => "θ-PSO",
            Algorithm::Abc => "ABC",
            Algorithm::De => "DE",
            Algorithm::Ga => "GA",
            Algorithm::Lattice => "Lattice A*",
        }
    }

    /// Whether it searches for a Pareto front (else it minimises F = F1 + .. + F4).
    pub fn multi_objective(self) -> bool {
        matches!(
            self,
            Algorithm::Nmopso
                | Algorithm::NmopsoPaper
                | Algorithm::NmopsoNoMutation
                | Algorithm::MopsoNav
                | Algorithm::Mopso
                | Algorithm::Nsga2
                | Algorithm::Pesa2
        )
    }

    /// Whether it searches the navigation variables (else Cartesian waypoints).
    pub fn navigation(self) -> bool {
        matches!(
            self,
            Algorithm::Nmopso
                | Algorithm::NmopsoPaper
                | Algorithm::NmopsoNoMutation
                | Algorithm::MopsoNav
                | Algorithm::Lattice
        )
    }

    /// Whether a run of this algorithm depends on the parameter `name` (a
    /// key of [`Params`]) under the equal-evaluations budget. A sweep runs
    /// each algorithm once per distinct set of the parameters it uses.
    pub fn uses(self, name: &str) -> bool {
        // Every algorithm: its population, its start, the problem's nodes and
        // the evaluation budget, which is NMOPSO's calls at these settings.
        const COMMON: [&str; 6] = [
            "particles",
            "iterations",
            "mutation",
            "mu",
            "nodes",
            "init_attempts",
        ];
        const PSO: [&str; 5] = ["w", "w_damp", "c1", "c2", "velocity_limit"];
        const ARCHIVE: [&str; 2] = ["repository", "grid_divisions"];
        const CHAIN: [&str; 2] = ["theta_max", "psi_max"];
        if self == Algorithm::Lattice {
            return name == "nodes" || CHAIN.contains(&name);
        }
        if COMMON.contains(&name) {
            return true;
        }
        if name == "population" {
            return !matches!(
                self,
                Algorithm::Nmopso | Algorithm::NmopsoPaper | Algorithm::NmopsoNoMutation
            );
        }
        match self {
            Algorithm::Nmopso | Algorithm::NmopsoPaper | Algorithm::NmopsoNoMutation => true,
            Algorithm::MopsoNav => ARCHIVE.contains(&name) || CHAIN.contains(&name),
            Algorithm::Mopso | Algorithm::Pesa2 => ARCHIVE.contains(&name),
            Algorithm::Pso | Algorithm::ThetaPso => PSO.contains(&name),
            Algorithm::Nsga2
            | Algorithm::Qpso
            | Algorithm::Abc
            | Algorithm::De
            | Algorithm::Ga
            | Algorithm::Lattice => false,
        }
    }

    /// The iterations and evaluation cap of this algorithm at `params` under `budget`.
    pub fn plan(self, params: &Params, budget: Budget) -> Plan {
        Settings::new(params).plan(self, params, budget)
    }

    /// Parse a name as written by [`Algorithm::name`].
    pub fn from_name(name: &str) -> Option<Algorithm> {
        Algorithm::ALL.into_iter().find(|a| a.name() == name)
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
                    format!(
                        "unknown algorithm; valid: all, {}",
                        Algorithm::ALL.map(Algorithm::name).join(", ")
                    ),
                )
            })?;
            if !out.contains(&a) {
                out.push(a);
            }
        }
        out.sort();
        Ok(out)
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
    let settings = Settings::new(params);
    let plan = settings.plan(algorithm, params, budget);
    let mut opt = settings.build(algorithm, eval, params, seed);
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
        settings: settings.record(algorithm, params),
        infeasible,
    })
}

/// NSGA-II's population when `population` is not given: pymoo's setting
/// in the comparison the issue measured (pymoo 0.6 `NSGA2(pop_size=50)`),
/// which is better than 100 at this budget (docs/RESULTS.md).
pub const NSGA2_POPULATION: usize = 50;

/// The population of the baseline `a` at `p`: `population` if given, else
/// `particles` (NSGA-II: [`NSGA2_POPULATION`], or `particles` if fewer);
/// NMOPSO's is `particles`.
/// ABC's is its colony (employed and onlooker bees), at least 4 as DE's;
/// GA's at least 2.
pub fn population(a: Algorithm, p: &Params) -> usize {
    match (a, p.population) {
        (Algorithm::Nmopso | Algorithm::NmopsoPaper | Algorithm::NmopsoNoMutation, _) => {
            p.particles
        }
        (Algorithm::Abc | Algorithm::De, n) => n.unwrap_or(p.particles).max(4),
        (Algorithm::Ga, n) => n.unwrap_or(p.particles).max(2),
        (_, Some(n)) => n,
        (Algorithm::Nsga2, None) => NSGA2_POPULATION.min(p.particles),
        (_, None) => p.particles,
    }
}

/// The parameters of every baseline from the shared ones: population
/// [`population`], archive `repository`, `init_attempts`; the rest are each
/// algorithm's published defaults.
struct Settings {
    mopso: MopsoParams,
    nsga2: Nsga2Params,
    pesa2: Pesa2Params,
    pso: PsoParams,
    qpso: QpsoParams,
    abc: AbcParams,
    de: DeParams,
    ga: GaParams,
}

impl Settings {
    fn new(p: &Params) -> Settings {
        let (n, attempts) = (p.population.unwrap_or(p.particles), p.init_attempts);
        let size = |a| population(a, p);
        Settings {
            mopso: MopsoParams {
                particles: n,
                repository: p.repository,
                grid_divisions: p.grid_divisions,
                init_attempts: attempts,
                ..MopsoParams::default()
            },
            nsga2: Nsga2Params {
                population: size(Algorithm::Nsga2),
                init_attempts: attempts,
                ..Nsga2Params::default()
            },
            pesa2: Pesa2Params {
                internal: n,
                archive: p.repository,
                grid_divisions: p.grid_divisions,
                init_attempts: attempts,
                ..Pesa2Params::default()
            },
            pso: PsoParams {
                particles: n,
                w: p.w,
                w_damp: p.w_damp,
                c1: p.c1,
                c2: p.c2,
                velocity_limit: p.velocity_limit,
                init_attempts: attempts,
            },
            qpso: QpsoParams {
                particles: n,
                init_attempts: attempts,
                ..QpsoParams::default()
            },
            abc: AbcParams {
                colony: size(Algorithm::Abc),
                init_attempts: attempts,
                ..AbcParams::default()
            },
            de: DeParams {
                population: size(Algorithm::De),
                init_attempts: attempts,
                ..DeParams::default()
            },
            ga: GaParams {
                population: size(Algorithm::Ga),
                init_attempts: attempts,
                ..GaParams::default()
            },
        }
    }

    /// The algorithm's own parameters, for the front file: its settings,
    /// and the chain's limits when it searches navigation variables.
    fn record(&self, a: Algorithm, p: &Params) -> Map<String, Value> {
        let value = match a {
            Algorithm::Nmopso | Algorithm::NmopsoPaper => serde_json::to_value(p),
            Algorithm::NmopsoNoMutation => serde_json::to_value(Params {
                mutation: Mutation::Off,
                ..p.clone()
            }),
            Algorithm::MopsoNav | Algorithm::Mopso => serde_json::to_value(&self.mopso),
            Algorithm::Nsga2 => serde_json::to_value(&self.nsga2),
            Algorithm::Pesa2 => serde_json::to_value(&self.pesa2),
            Algorithm::Pso | Algorithm::ThetaPso => serde_json::to_value(&self.pso),
            Algorithm::Qpso => serde_json::to_value(&self.qpso),
            Algorithm::Abc => serde_json::to_value(&self.abc),
            Algorithm::De => serde_json::to_value(&self.de),
            Algorithm::Ga => serde_json::to_value(&self.ga),
            Algorithm::Lattice => serde_json::to_value(Map::new()),
        };
        let mut map = match value {
            Ok(Value::Object(map)) => map,
            _ => Map::new(),
        };
        // The node count is the problem's; the front file records it once.
        map.remove("nodes");
        // NMOPSO's swarm is `particles`; the baselines' population is not its
        // (GA, DE and NSGA-II keep their own `population` field).
        if matches!(
            a,
            Algorithm::Nmopso | Algorithm::NmopsoPaper | Algorithm::NmopsoNoMutation
        ) {
            map.remove("population");
        }
        if a == Algorithm::Nmopso
            && let Ok(v) = serde_json::to_value(Variant::IMPROVED)
        {
            map.insert("variant".into(), v);
        }
        if a.navigation() {
            map.insert("theta_max".into(), p.theta_max.into());
            map.insert("psi_max".into(), p.psi_max.into());
        }
        map
    }

    /// Cost-function calls of one iteration (on average) and of initialisation.
    fn calls(&self, a: Algorithm, p: &Params) -> (f64, f64) {
        let n = population(a, p) as f64;
        match a {
            Algorithm::MopsoNav | Algorithm::Mopso => {
                (mopso::evaluations_per_iteration(&self.mopso), n)
            }
            Algorithm::Abc => (self.abc.colony as f64, (self.abc.colony / 2) as f64),
            Algorithm::De => (self.de.population as f64, self.de.population as f64),
            Algorithm::Ga => (self.ga.population as f64, self.ga.population as f64),
            _ => (n, n),
        }
    }

    /// Iterations and evaluation cap of `a` under `budget`.
    fn plan(&self, a: Algorithm, p: &Params, budget: Budget) -> Plan {
        let (per_iteration, init) = self.calls(a, p);
        let target = nmopso_evaluations(p);
        match (budget, a) {
            // One search, no iterations; its cost is what it reports.
            (_, Algorithm::Lattice) => Plan {
                iterations: 0,
                max_evaluations: u64::MAX,
                expected_evaluations: 0,
            },
            (Budget::Iterations, _)
            | (Budget::Evaluations, Algorithm::Nmopso | Algorithm::NmopsoPaper) => Plan {
                iterations: p.iterations,
                max_evaluations: u64::MAX,
                expected_evaluations: if matches!(a, Algorithm::Nmopso | Algorithm::NmopsoPaper) {
                    target
                } else {
                    (init + per_iteration * p.iterations as f64).round() as u64
                },
            },
            (Budget::Evaluations, _) => Plan {
                iterations: ((target as f64 - init).max(0.0) / per_iteration.max(1.0)).ceil()
                    as usize,
                max_evaluations: target,
                expected_evaluations: target,
            },
        }
    }

    fn build<'a>(
        &self,
        a: Algorithm,
        eval: Evaluator<'a>,
        p: &Params,
        seed: u64,
    ) -> Box<dyn Optimizer + 'a> {
        match a {
            Algorithm::Nmopso => Box::new(Nmopso::with_variant(eval, p, Variant::IMPROVED, seed)),
            Algorithm::NmopsoPaper => Box::new(Nmopso::new(eval, p, seed)),
            Algorithm::NmopsoNoMutation => Box::new(Nmopso::new(
                eval,
                &Params {
                    mutation: Mutation::Off,
                    ..p.clone()
                },
                seed,
            )),
            Algorithm::MopsoNav => {
                Box::new(Mopso::new(eval, "mopso-nav", self.mopso.clone(), seed))
            }
            Algorithm::Mopso => Box::new(Mopso::new(eval, "mopso", self.mopso.clone(), seed)),
            Algorithm::Nsga2 => Box::new(Nsga2::new(eval, self.nsga2.clone(), seed)),
            Algorithm::Pesa2 => Box::new(Pesa2::new(eval, self.pesa2.clone(), seed)),
            Algorithm::Pso => Box::new(Pso::new(eval, self.pso.clone(), seed)),
            Algorithm::Qpso => Box::new(Qpso::new(eval, self.qpso.clone(), seed)),
            Algorithm::ThetaPso => Box::new(ThetaPso::new(eval, self.pso.clone(), seed)),
            Algorithm::Abc => Box::new(Abc::new(eval, self.abc.clone(), seed)),
            Algorithm::De => Box::new(De::new(eval, self.de.clone(), seed)),
            Algorithm::Ga => Box::new(Ga::new(eval, self.ga.clone(), seed)),
            Algorithm::Lattice => Box::new(Lattice::new(eval, p)),
        }
    }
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
        let s = Settings::new(&p);
        // NMOPSO keeps its 3 iterations; PSO gets ceil((53 - 10) / 10) = 5.
        assert_eq!(
            s.plan(Algorithm::Nmopso, &p, Budget::Evaluations)
                .iterations,
            3
        );
        let pso = s.plan(Algorithm::Pso, &p, Budget::Evaluations);
        assert_eq!((pso.iterations, pso.max_evaluations), (5, 53));
        // ABC starts with 5 sources, then 10 calls a cycle: ceil(48 / 10) = 5.
        assert_eq!(
            s.plan(Algorithm::Abc, &p, Budget::Evaluations).iterations,
            5
        );
        // Equal iterations: everyone 3, no cap.
        let it = s.plan(Algorithm::Nsga2, &p, Budget::Iterations);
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
        for a in Algorithm::ALL {
            for (name, value) in &defaults {
                let changed = match value {
                    Value::String(_) => Value::from("off"),
                    v if v.is_u64() => Value::from(v.as_u64().unwrap() + 3),
                    v => Value::from(v.as_f64().unwrap() * 0.5),
                };
                let mut map = defaults.clone();
                map.insert(name.clone(), changed);
                let other: Params = serde_json::from_value(Value::Object(map)).unwrap();
                let (s0, s1) = (Settings::new(&base), Settings::new(&other));
                let differs = s0.record(a, &base) != s1.record(a, &other)
                    || s0.plan(a, &base, Budget::Evaluations)
                        != s1.plan(a, &other, Budget::Evaluations);
                assert_eq!(a.uses(name), differs, "{} and {name}", a.name());
            }
        }
    }
}
