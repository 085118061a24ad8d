//! What a finished optimiser run hands to metrics and writers, and the
//! [`Progress`] observer that long work reports to. Writers (front file,
//! MCAP, sweep lines) use these types without knowing the optimisers, and
//! the optimisers never know whether a bar is drawn.

use crate::pareto::Member;
use crate::types::Objectives;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// Most entries a run's [`RunResult::history`] keeps (about 4 MB): past
/// that, every other one is dropped and from then on only every second (then
/// fourth, ...) iteration is kept, so the history stays evenly spaced, always
/// ends at the last iteration, and its memory does not grow with
/// `iterations`.
pub const MAX_HISTORY: usize = 65_536;

/// The state of a run after one iteration, for progress and convergence plots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IterationStatus {
    pub iteration: usize,
    pub repository_size: usize,
    pub occupied_cells: usize,
    pub evaluations: u64,
    /// Best value of each objective over the archive.
    pub best: Objectives,
}

/// What a finished run hands to metrics and writers.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub algorithm: &'static str,
    pub members: Vec<Member>,
    pub evaluations: u64,
    pub elapsed_seconds: f64,
    pub history: Vec<IterationStatus>,
    /// What the optimiser has to say of the run beyond its front (the
    /// corridor search it ran, say), a line each.
    pub notes: Vec<String>,
}

/// How the budgets of the algorithms are made equal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Budget {
    /// The same number of cost-function calls as NMOPSO makes (on average) at
    /// its iteration count.
    Evaluations,
    /// The same number of iterations (generations, cycles) for every algorithm.
    Iterations,
}

impl Budget {
    /// The names `--budget` takes.
    pub const NAMES: [&'static str; 2] = ["evaluations", "iterations"];
}

impl std::str::FromStr for Budget {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Budget, String> {
        match s {
            "evaluations" => Ok(Budget::Evaluations),
            "iterations" => Ok(Budget::Iterations),
            _ => Err(format!("`{s}`: expected evaluations or iterations")),
        }
    }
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

/// A finished run of one algorithm, with what it ran under.
#[derive(Debug, Clone)]
pub struct AlgorithmRun {
    pub run: RunResult,
    /// The iterations and evaluation cap it was given.
    pub plan: Plan,
    /// The algorithm's own parameters, as the front file records them.
    pub settings: Map<String, Value>,
    /// Why the run found nothing feasible to start from; its front is then
    /// empty and `run.evaluations` counts the attempts.
    pub infeasible: Option<String>,
}

/// Someone watching long work (a run's iterations, a comparison's or a
/// sweep's runs). The command line draws a bar; the library only reports.
/// Called from worker threads, hence `Sync`.
pub trait Progress: Sync {
    /// The work has `total` units; `note` says what is left out (runs
    /// already done, say).
    fn start(&self, total: u64, note: &str) {
        let _ = (total, note);
    }
    /// One more unit of work is done; `message` says what.
    fn tick(&self, message: &str);
    /// Something the user should know that does not stop the work (a line
    /// of a results file dropped, say); nobody hears it by default.
    fn warn(&self, message: &str) {
        let _ = message;
    }
}

/// Nobody watching.
pub struct Silent;

impl Progress for Silent {
    fn tick(&self, _: &str) {}
}
