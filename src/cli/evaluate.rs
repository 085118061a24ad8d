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
use nmopso::problem::{Problem, Scratch};
use nmopso::scenario::Source;
use nmopso::types::Objectives;
use nmopso::violation::violation;
use nmopso::{Error, Result};
use serde::Deserialize;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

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

/// Score the paths in the file the arguments name and write the scores.
pub fn run(args: &EvaluateArgs) -> Result<()> {
    let source = Source::load(&args.scenario)?;
    let problem = source.problem(args.data_dir.as_deref(), None)?;
    for warning in source.warnings(&problem) {
        nmopso::note!("warning: {warning}");
    }
    let origin = args.paths.display().to_string();
    let entries = read_entries(&args.paths)?;
    let n = problem.nodes;
    let mut scorer = Scorer {
        problem: &problem,
        origin: &origin,
        nav: NavEncoding::for_problem(&problem, &Params::default()),
        cartesian: CartesianEncoding::new(problem.start, problem.goal, n, problem.bounds),
        scratch: Scratch::new(n),
        held: Vec::with_capacity(n),
    };
    let mut out = Vec::with_capacity(entries.len());
    for (i, entry) in entries.iter().enumerate() {
        let cost = scorer.cost(i, entry)?;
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
            entry["violation"] = json!(violation(
                &problem,
                &scorer.held,
                &scorer.scratch.abs,
                &cost
            ));
        }
        out.push(entry);
    }
    let text = serde_json::to_string(&out).map_err(|e| Error::json(&origin, &e))? + "\n";
    match &args.out {
        Some(path) => write_atomic(path, text.as_bytes()),
        None => {
            use std::io::Write as _;
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())
                .and_then(|()| out.flush())
                .map_err(Error::Stdout)
        }
    }
}

/// The entries of the JSON list at `paths` (`-`: stdin).
fn read_entries(paths: &Path) -> Result<Vec<Entry>> {
    let read_error = |source| Error::Read {
        path: paths.to_path_buf(),
        source,
    };
    let text = if paths.as_os_str() == "-" {
        nmopso::input::read_stdin(nmopso::input::Kind::Paths).map_err(read_error)?
    } else {
        nmopso::input::read(paths, nmopso::input::Kind::Paths).map_err(read_error)?
    };
    serde_json::from_str(&text).map_err(|e| Error::json(paths, &e))
}

/// What scoring the entries takes: the problem and its two encodings, and
/// the buffers reused from entry to entry.
struct Scorer<'a> {
    problem: &'a Problem,
    /// The input's name, for errors.
    origin: &'a str,
    nav: NavEncoding,
    cartesian: CartesianEncoding,
    scratch: Scratch,
    /// The interior nodes of the entry just scored, for its violation.
    held: Vec<Point>,
}

impl Scorer<'_> {
    /// The objectives of entry `i` (its points in `scratch.abs`, its
    /// interior nodes in `held`), or why it cannot be scored.
    fn cost(&mut self, i: usize, entry: &Entry) -> Result<Objectives> {
        match entry {
            Entry::Waypoints(points) => self.waypoints_cost(i, points),
            Entry::Nav(x) => self.variables_cost(i, x, "nav"),
            Entry::Cartesian(x) => self.variables_cost(i, x, "cartesian"),
        }
    }

    /// The objectives of interior nodes given as waypoints (start and goal
    /// dropped if the list has them at its ends).
    fn waypoints_cost(&mut self, i: usize, points: &[Point]) -> Result<Objectives> {
        let problem = self.problem;
        let mut nodes: &[Point] = points;
        if nodes.len() >= 2 && nodes[0] == problem.start && nodes[nodes.len() - 1] == problem.goal {
            nodes = &nodes[1..nodes.len() - 1];
        }
        if nodes.iter().flatten().any(|v| !v.is_finite()) {
            return Err(Error::field(
                self.origin,
                format!("[{i}].waypoints"),
                "a non-finite number",
                "every coordinate must be a finite number",
            ));
        }
        self.held.clear();
        self.held.extend_from_slice(nodes);
        Ok(problem.evaluate(nodes, &mut self.scratch.abs))
    }

    /// The objectives of the decision variables `x` of the encoding `name`
    /// (`nav` or `cartesian`), checked for its length and finite.
    fn variables_cost(&mut self, i: usize, x: &[f64], name: &str) -> Result<Objectives> {
        let n = self.problem.nodes;
        let encoding: &dyn Encoding = if name == "nav" {
            &self.nav
        } else {
            &self.cartesian
        };
        let field = format!("[{i}].{name}");
        if x.len() != encoding.dim() {
            return Err(Error::field(
                self.origin,
                field,
                format!("{} numbers", x.len()),
                format!("the scenario has {n} interior nodes: {} numbers", 3 * n),
            ));
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Error::field(
                self.origin,
                field,
                "a non-finite number",
                "every variable must be a finite number",
            ));
        }
        let eval = Evaluator {
            problem: self.problem,
            encoding,
        };
        let cost = eval.cost(x, &mut self.scratch);
        self.held.clear();
        self.held.extend_from_slice(&self.scratch.nodes);
        Ok(cost)
    }
}
