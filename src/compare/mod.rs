//! `nmopso compare`: every (scenario, algorithm, seed) of a comparison run
//! in parallel, every front kept in the `nmopso-front/1` format, and the
//! paper's two comparison tables, a hypervolume / IGD table with a Wilcoxon
//! rank-sum test against NMOPSO, and convergence pictures written from
//! them ([`report`], [`plot`]). This module owns the list of algorithms,
//! how each is built from the shared parameters, and the equal budgets.

pub mod command;
pub mod plot;
pub mod ranksum;
pub mod report;

use crate::cartesian::CartesianEncoding;
use crate::cli::nav_encoding;
use crate::front::{FrontFile, check_writable, write_atomic};
use crate::geo::{Geo, Georef, georeference};
use crate::metrics::{self, HV_REFERENCE};
use crate::optim::abc::{Abc, AbcParams};
use crate::optim::de::{De, DeParams};
use crate::optim::ga::{Ga, GaParams};
use crate::optim::mopso::{self, Mopso, MopsoParams};
use crate::optim::nsga2::{Nsga2, Nsga2Params};
use crate::optim::pesa2::{Pesa2, Pesa2Params};
use crate::optim::pso::{Pso, PsoParams};
use crate::optim::qpso::{Qpso, QpsoParams};
use crate::optim::theta_pso::ThetaPso;
use crate::optim::{self, Evaluator, Nmopso, Optimizer, RunResult};
use crate::params::{Mutation, Params};
use crate::path::Encoding;
use crate::problem::{Objectives, Problem};
use crate::{Error, Result};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The algorithms of a comparison, in the order of the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Algorithm {
    Nmopso,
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
}

/// How the budgets of the algorithms are made equal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Budget {
    /// The same number of cost-function calls as NMOPSO makes (on average) at
    /// its iteration count.
    Evaluations,
    /// The same number of iterations (generations, cycles) for every algorithm.
    Iterations,
}

impl Algorithm {
    pub const ALL: [Algorithm; 12] = [
        Algorithm::Nmopso,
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
    ];

    /// The name on the command line, in front files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Nmopso => "nmopso",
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
        }
    }

    /// The name the paper's tables use.
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Nmopso => "NMOPSO",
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
        }
    }

    /// Whether it searches for a Pareto front (else it minimises F = F1 + .. + F4).
    pub fn multi_objective(self) -> bool {
        matches!(
            self,
            Algorithm::Nmopso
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
            Algorithm::Nmopso | Algorithm::NmopsoNoMutation | Algorithm::MopsoNav
        )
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
        _ if t_max > 1 => (0..t_max)
            .map(|t| (1.0 - t as f64 / (t_max - 1) as f64).powf(1.0 / params.mu))
            .sum(),
        _ => t_max as f64,
    };
    let n = params.particles as f64;
    (n * (1.0 + t_max as f64 + mutations)).round() as u64
}

impl Algorithm {
    /// The encoding this algorithm searches on `problem`.
    pub fn encoding(self, problem: &Problem, params: &Params) -> Box<dyn Encoding> {
        if self.navigation() {
            Box::new(nav_encoding(problem, params))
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
/// [`Algorithm::encoding`]'s) with the comparison's rules: each baseline's
/// parameters derived from the shared `params`, its iterations and evaluation
/// cap from `budget`. For callers that want the run without `compare`'s files.
pub fn run_algorithm(
    algorithm: Algorithm,
    eval: Evaluator,
    params: &Params,
    seed: u64,
    budget: Budget,
) -> Result<RunResult> {
    let settings = Settings::new(params);
    let plan = settings.plan(algorithm, params, budget);
    let mut opt = settings.build(algorithm, eval, params, seed);
    optim::run_with(
        opt.as_mut(),
        plan.iterations,
        plan.max_evaluations,
        |_, _| {},
    )
}

/// What one algorithm runs for under a budget.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Plan {
    pub iterations: usize,
    /// Stop before an iteration once this many calls have been made.
    pub max_evaluations: u64,
    /// Expected calls of the whole run, for the convergence checkpoints.
    pub expected_evaluations: u64,
}

/// The parameters of every baseline from the shared ones: population
/// `particles`, archive `repository`, `init_attempts`; the rest are each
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
        let (n, attempts) = (p.particles, p.init_attempts);
        Settings {
            mopso: MopsoParams {
                particles: n,
                repository: p.repository,
                grid_divisions: p.grid_divisions,
                init_attempts: attempts,
                ..MopsoParams::default()
            },
            nsga2: Nsga2Params {
                population: n,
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
                colony: n.max(4),
                init_attempts: attempts,
                ..AbcParams::default()
            },
            de: DeParams {
                population: n.max(4),
                init_attempts: attempts,
                ..DeParams::default()
            },
            ga: GaParams {
                population: n.max(2),
                init_attempts: attempts,
                ..GaParams::default()
            },
        }
    }

    /// The algorithm's own parameters, for the front file.
    fn json(&self, a: Algorithm, p: &Params) -> serde_json::Value {
        let value = match a {
            Algorithm::Nmopso => serde_json::to_value(p),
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
        };
        value.unwrap_or(serde_json::Value::Null)
    }

    /// Cost-function calls of one iteration (on average) and of initialisation.
    fn calls(&self, a: Algorithm, p: &Params) -> (f64, f64) {
        let n = p.particles as f64;
        match a {
            Algorithm::Nmopso => (n, n),
            Algorithm::MopsoNav | Algorithm::Mopso => {
                (mopso::evaluations_per_iteration(&self.mopso), n)
            }
            Algorithm::Abc => (self.abc.colony as f64, (self.abc.colony / 2) as f64),
            _ => (n, n),
        }
    }

    /// Iterations and evaluation cap of `a` under `budget`.
    fn plan(&self, a: Algorithm, p: &Params, budget: Budget) -> Plan {
        let (per_iteration, init) = self.calls(a, p);
        let target = nmopso_evaluations(p);
        match (budget, a) {
            (Budget::Iterations, _) | (Budget::Evaluations, Algorithm::Nmopso) => Plan {
                iterations: p.iterations,
                max_evaluations: u64::MAX,
                expected_evaluations: if a == Algorithm::Nmopso {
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
            Algorithm::Nmopso => Box::new(Nmopso::new(eval, p, seed)),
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
        }
    }
}

/// Parse `A..B` (inclusive), a single seed `N`, or a list `A,B,C`.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>> {
    let bad = |reason: &str| {
        Error::field(
            "command line",
            "--seeds",
            format!("`{text}`"),
            reason.to_string(),
        )
    };
    let number = |s: &str| {
        s.trim()
            .parse::<u64>()
            .map_err(|_| bad("expected a range A..B (inclusive), a seed N or a list A,B,C of non-negative integers"))
    };
    let seeds: Vec<u64> = if let Some((a, b)) = text.split_once("..") {
        let (a, b) = (number(a)?, number(b.trim_start_matches('='))?);
        if b < a {
            return Err(bad("empty seed range: the end is below the start"));
        }
        if b - a >= MAX_SEEDS {
            return Err(bad(&format!("more than {MAX_SEEDS} seeds")));
        }
        (a..=b).collect()
    } else {
        let mut v = text.split(',').map(number).collect::<Result<Vec<u64>>>()?;
        v.sort_unstable();
        v.dedup();
        v
    };
    if seeds.is_empty() {
        return Err(bad("no seeds"));
    }
    Ok(seeds)
}

/// Most seeds one comparison may run.
pub const MAX_SEEDS: u64 = 100_000;

/// Hypervolume at a point of a run: after `evaluations` calls.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Checkpoint {
    pub evaluations: u64,
    pub hypervolume: f64,
}

/// Number of convergence checkpoints per run.
pub const CHECKPOINTS: usize = 50;

/// One finished (scenario, algorithm, seed).
#[derive(Debug, Clone)]
pub struct Outcome {
    pub scenario: usize,
    pub algorithm: Algorithm,
    pub seed: u64,
    /// The front's objective vectors (empty when nothing feasible was found).
    pub front: Vec<Objectives>,
    pub evaluations: u64,
    pub seconds: f64,
    pub checkpoints: Vec<Checkpoint>,
    /// The front file written.
    pub file: PathBuf,
}

/// A comparison to run.
pub struct Comparison<'p> {
    pub problems: &'p [Problem],
    /// How each problem's frame maps to latitude and longitude, if it does.
    pub georefs: Vec<Option<Georef>>,
    pub algorithms: Vec<Algorithm>,
    pub seeds: Vec<u64>,
    pub params: Params,
    pub budget: Budget,
    pub out: PathBuf,
}

/// Where the front of one run goes: `DIR/<scenario>/<algorithm>.seed<N>.front.json`.
pub fn front_path(out: &Path, scenario: &str, algorithm: Algorithm, seed: u64) -> PathBuf {
    out.join(scenario)
        .join(format!("{}.seed{seed}.front.json", algorithm.name()))
}

impl Comparison<'_> {
    /// Every (scenario, algorithm, seed), in table order.
    pub fn jobs(&self) -> Vec<(usize, Algorithm, u64)> {
        let mut jobs = Vec::new();
        for s in 0..self.problems.len() {
            for &a in &self.algorithms {
                for &seed in &self.seeds {
                    jobs.push((s, a, seed));
                }
            }
        }
        jobs
    }

    /// Create the output directories and check that everything can be written.
    pub fn prepare(&self) -> Result<()> {
        let mkdir = |dir: &Path| {
            std::fs::create_dir_all(dir).map_err(|source| Error::Write {
                path: dir.to_path_buf(),
                source,
            })
        };
        mkdir(&self.out)?;
        for p in self.problems {
            mkdir(&self.out.join(&p.name))?;
        }
        for name in report::OUTPUTS {
            check_writable(&self.out.join(name))?;
        }
        Ok(())
    }

    /// Run one job and write its front file.
    pub fn run_one(&self, scenario: usize, algorithm: Algorithm, seed: u64) -> Result<Outcome> {
        let problem = &self.problems[scenario];
        let settings = Settings::new(&self.params);
        let encoding = algorithm.encoding(problem, &self.params);
        let encoding = encoding.as_ref();
        let eval = Evaluator { problem, encoding };
        let plan = settings.plan(algorithm, &self.params, self.budget);
        let mut opt = settings.build(algorithm, eval, &self.params, seed);
        let step = (plan.expected_evaluations / CHECKPOINTS as u64).max(1);
        let mut next = step;
        let mut checkpoints = Vec::with_capacity(CHECKPOINTS + 1);
        let clock = std::time::Instant::now();
        let result = optim::run_with(
            opt.as_mut(),
            plan.iterations,
            plan.max_evaluations,
            |s, archive| {
                if s.iteration == 0 || s.evaluations >= next || s.iteration + 1 == plan.iterations {
                    let costs: Vec<Objectives> = archive.iter().map(|m| m.cost).collect();
                    checkpoints.push(Checkpoint {
                        evaluations: s.evaluations,
                        hypervolume: metrics::hypervolume(&costs, &HV_REFERENCE),
                    });
                    while next <= s.evaluations {
                        next += step;
                    }
                }
            },
        );
        let run = match result {
            Ok(run) => run,
            // Nothing feasible to start from: an empty front, said so in the tables.
            Err(Error::Infeasible(_)) => RunResult {
                algorithm: opt.name(),
                members: Vec::new(),
                evaluations: opt.evaluations(),
                elapsed_seconds: clock.elapsed().as_secs_f64(),
                history: Vec::new(),
            },
            Err(e) => return Err(e),
        };
        if checkpoints
            .last()
            .is_none_or(|c| c.evaluations < run.evaluations)
        {
            let costs: Vec<Objectives> = run.members.iter().map(|m| m.cost).collect();
            checkpoints.push(Checkpoint {
                evaluations: run.evaluations,
                hypervolume: metrics::hypervolume(&costs, &HV_REFERENCE),
            });
        }

        let run_params = Params {
            particles: self.params.particles,
            iterations: run.history.len(),
            mutation: if algorithm == Algorithm::NmopsoNoMutation {
                Mutation::Off
            } else {
                self.params.mutation
            },
            ..self.params.clone()
        };
        let mut front = FrontFile::new(problem, encoding, &run_params, seed, &run);
        front.params.algorithm_params = Some(serde_json::json!({
            "budget": self.budget,
            "planned_iterations": plan.iterations,
            "max_evaluations": (plan.max_evaluations != u64::MAX).then_some(plan.max_evaluations),
            "settings": settings.json(algorithm, &self.params),
        }));
        // A CRS that cannot be used costs the latitudes, not the run (as in `plan`).
        if let Some(geo) = self.georefs[scenario].and_then(|g| Geo::new(g).ok()) {
            georeference(&mut front, &geo)?;
        }
        let file = front_path(&self.out, &problem.name, algorithm, seed);
        let json = serde_json::to_vec_pretty(&front).map_err(|e| Error::Write {
            path: file.clone(),
            source: std::io::Error::other(e),
        })?;
        write_atomic(&file, &json)?;
        Ok(Outcome {
            scenario,
            algorithm,
            seed,
            front: run.members.iter().map(|m| m.cost).collect(),
            evaluations: run.evaluations,
            seconds: run.elapsed_seconds,
            checkpoints,
            file,
        })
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
    fn seeds_parse_ranges_lists_and_refuse_empty_ranges() {
        assert_eq!(parse_seeds("1..3").unwrap(), vec![1, 2, 3]);
        assert_eq!(parse_seeds("7").unwrap(), vec![7]);
        assert_eq!(parse_seeds("5,2,5").unwrap(), vec![2, 5]);
        assert!(
            parse_seeds("3..1")
                .unwrap_err()
                .to_string()
                .contains("empty seed range")
        );
        assert!(parse_seeds("a..b").is_err());
        assert!(parse_seeds("").is_err());
    }

    #[test]
    fn algorithm_lists_parse_and_unknown_names_list_the_valid_ones() {
        assert_eq!(Algorithm::parse_list("all").unwrap().len(), 12);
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
}
