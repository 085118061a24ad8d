//! `nmopso compare`: every (scenario, algorithm, seed) of a comparison run
//! in parallel, every front kept in the `nmopso-front/1` format, and the
//! paper's two comparison tables, a hypervolume / IGD table with a Wilcoxon
//! rank-sum test against NMOPSO, and convergence pictures written from
//! them ([`report`], [`plot`]). The algorithms and their equal budgets are
//! [`crate::optim::algorithm`]'s.

pub mod classes;
pub mod fractal;
pub mod generate;
pub mod nofly;
pub mod overlay;
pub mod plot;
pub mod ranksum;
pub mod report;

use crate::front::georeference;
use crate::front::{FrontFile, check_writable};
use crate::geo::Geo;
use crate::metrics;
use crate::optim::{Algorithm, Evaluator, run_algorithm};
use crate::params::Params;
use crate::problem::{Objectives, Problem};
use crate::run::{Budget, Progress};
use crate::{Error, Result};
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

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
    pub geos: Vec<Option<Geo>>,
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

    /// Run every job, in parallel, telling `progress` of each finished one.
    pub fn run_all(&self, progress: &dyn Progress) -> Result<Vec<Outcome>> {
        self.jobs()
            .par_iter()
            .map(|&(s, a, seed)| {
                let o = self.run_one(s, a, seed);
                progress.tick(&format!(
                    "{} {} seed {seed}",
                    self.problems[s].name,
                    a.name()
                ));
                o
            })
            .collect()
    }

    /// Run one job and write its front file.
    pub fn run_one(&self, scenario: usize, algorithm: Algorithm, seed: u64) -> Result<Outcome> {
        let problem = &self.problems[scenario];
        let encoding = algorithm.encoding(problem, &self.params);
        let encoding = encoding.as_ref();
        let eval = Evaluator { problem, encoding };
        let expected = algorithm
            .plan(&self.params, self.budget)
            .expected_evaluations;
        let step = (expected / CHECKPOINTS as u64).max(1);
        let mut next = step;
        let mut checkpoints = Vec::with_capacity(CHECKPOINTS + 1);
        let hypervolume = |archive: &[crate::pareto::Member]| {
            let costs: Vec<Objectives> = archive.iter().map(|m| m.cost).collect();
            metrics::hypervolume(&costs, metrics::hv_reference(&costs))
        };
        let result = run_algorithm(
            algorithm,
            eval,
            &self.params,
            seed,
            self.budget,
            |s, archive| {
                if s.iteration == 0 || s.evaluations >= next {
                    checkpoints.push(Checkpoint {
                        evaluations: s.evaluations,
                        hypervolume: hypervolume(archive),
                    });
                    while next <= s.evaluations {
                        next += step;
                    }
                }
            },
        );
        let done = result?;
        let run = &done.run;
        if checkpoints
            .last()
            .is_none_or(|c| c.evaluations < run.evaluations)
        {
            checkpoints.push(Checkpoint {
                evaluations: run.evaluations,
                hypervolume: hypervolume(&run.members),
            });
        }
        // Nothing feasible to start from: an empty front, said so in the tables.
        let mut front = FrontFile::new(problem, encoding, seed, self.budget, &done);
        if let Some(geo) = &self.geos[scenario] {
            georeference(&mut front, geo)?;
        }
        let file = front_path(&self.out, &problem.name, algorithm, seed);
        front.write(&file)?;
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
