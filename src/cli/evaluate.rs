//! `nmopso evaluate SCENARIO PATHS.json`: score any planner's paths under
//! the paper's objectives. The input is a JSON list; each entry is one of
//!
//! - `{"waypoints": [[x, y, h], ...]}`: the interior nodes in the
//!   scenario's frame, `h` above ground (a list that starts at the start
//!   and ends at the goal has those two dropped);
//! - `{"nav": [r_1, theta_1, psi_1, ...]}`: navigation variables, decoded
//!   by the paper's chain (`3 n` numbers);
//! - `{"cartesian": [x_1, y_1, h_1, ...]}`: Cartesian decision variables
//!   (`3 n` numbers, clamped into the map and band as the encoding does).
//!
//! The output (stdout, or `--out FILE`) is a JSON list in the same order:
//! `{"objectives": [F1, F2, F3, F4], "feasible": bool}`, an infeasible
//! objective written as `null` (JSON has no infinity). This is the
//! problem every optimiser of the crate sees, so a peer planner driven
//! through it (scripts/peers/) is scored on the same terms.
//!
//! With `--violation` each entry also has `"violation"`, how far the path
//! is from feasible ([`nmopso::violation`], the measure the baselines rank
//! infeasible paths by): 0 exactly when `feasible` is true, positive
//! otherwise, for a constrained optimiser to rank infeasible paths by.

use clap::Args;
use nmopso::cartesian::CartesianEncoding;
use nmopso::front::write_atomic;
use nmopso::optim::Evaluator;
use nmopso::params::Params;
use nmopso::path::{Encoding, NavEncoding, Point};
use nmopso::problem::Scratch;
use nmopso::scenario::Source;
use nmopso::violation::violation;
use nmopso::{Error, Result};
use serde::Deserialize;
use serde_json::{Value, json};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// A scenario file or a built-in name (see `nmopso scenarios`).
    pub scenario: String,
    /// The JSON list of paths; `-` reads stdin.
    pub paths: PathBuf,
    /// Write the result here instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Directory searched first for the scenario's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
    /// Also give each path's constraint violation (0 exactly when feasible).
    #[arg(long)]
    pub violation: bool,
}

/// One path of the input.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "lowercase")]
enum Entry {
    Waypoints(Vec<[f64; 3]>),
    Nav(Vec<f64>),
    Cartesian(Vec<f64>),
}

pub fn run(args: &EvaluateArgs) -> Result<()> {
    let source = Source::load(&args.scenario)?;
    let problem = source.problem(args.data_dir.as_deref(), None)?;
    let origin = args.paths.display().to_string();
    let text = if args.paths.as_os_str() == "-" {
        std::io::read_to_string(std::io::stdin()).map_err(|source| Error::Read {
            path: args.paths.clone(),
            source,
        })?
    } else {
        std::fs::read_to_string(&args.paths).map_err(|source| Error::Read {
            path: args.paths.clone(),
            source,
        })?
    };
    let entries: Vec<Entry> =
        serde_json::from_str(&text).map_err(|e| Error::json(&args.paths, &e))?;
    let n = problem.nodes;
    let nav = NavEncoding::for_problem(&problem, &Params::default());
    let cartesian = CartesianEncoding::new(problem.start, problem.goal, n, problem.bounds);
    let mut scratch = Scratch::new(n);
    let mut out = Vec::with_capacity(entries.len());
    // The interior nodes of the entry just scored, for its violation.
    let mut held: Vec<Point> = Vec::with_capacity(n);
    for (i, entry) in entries.iter().enumerate() {
        let field = |what: &str| format!("[{i}].{what}");
        let cost = match entry {
            Entry::Waypoints(points) => {
                let mut nodes: &[Point] = points;
                if nodes.len() >= 2
                    && nodes[0] == problem.start
                    && nodes[nodes.len() - 1] == problem.goal
                {
                    nodes = &nodes[1..nodes.len() - 1];
                }
                if nodes.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(Error::field(
                        &origin,
                        field("waypoints"),
                        "a non-finite number",
                        "every coordinate must be a finite number",
                    ));
                }
                held.clear();
                held.extend_from_slice(nodes);
                problem.evaluate(nodes, &mut scratch.abs)
            }
            Entry::Nav(x) | Entry::Cartesian(x) => {
                let (encoding, name): (&dyn Encoding, &str) = match entry {
                    Entry::Nav(_) => (&nav, "nav"),
                    _ => (&cartesian, "cartesian"),
                };
                if x.len() != encoding.dim() {
                    return Err(Error::field(
                        &origin,
                        field(name),
                        format!("{} numbers", x.len()),
                        format!("the scenario has {n} interior nodes: {} numbers", 3 * n),
                    ));
                }
                if x.iter().any(|v| !v.is_finite()) {
                    return Err(Error::field(
                        &origin,
                        field(name),
                        "a non-finite number",
                        "every variable must be a finite number",
                    ));
                }
                let eval = Evaluator {
                    problem: &problem,
                    encoding,
                };
                let cost = eval.cost(x, &mut scratch);
                held.clear();
                held.extend_from_slice(&scratch.nodes);
                cost
            }
        };
        let objectives: Vec<Value> = cost
            .iter()
            .map(|&v| if v.is_finite() { json!(v) } else { Value::Null })
            .collect();
        let feasible = cost.iter().all(|v| v.is_finite());
        let mut entry = json!({
            "objectives": objectives,
            "feasible": feasible,
        });
        if args.violation {
            // The baselines' measure: 0 exactly when feasible, and a path
            // on a constraint's edge (a segment exactly r_min long, exactly
            // D + R from an axis) counts the smallest positive number.
            entry["violation"] = json!(violation(&problem, &held, &scratch.abs, &cost));
        }
        out.push(entry);
    }
    let text = serde_json::to_string(&out).map_err(|e| Error::json(&origin, &e))? + "\n";
    match &args.out {
        Some(path) => write_atomic(path, text.as_bytes()),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}
