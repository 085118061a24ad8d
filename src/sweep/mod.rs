//! Batch parameter sweeps: the Cartesian product of algorithms x scenarios x
//! parameter values x seeds described by a `SWEEP.json`, run in parallel
//! (rayon over runs), one JSON line appended to a results file per finished
//! run. Every run has a stable id (FNV-1a 64 of a canonical JSON string of its
//! algorithm, scenario, parameters and seed), so a rerun skips what is done
//! and `--shard K/N` splits the same sweep across machines without new code.
//! [`summary`] merges results files into a table.
//!
//! ```text
//! { "scenarios": ["christmas-1", "my.json"],
//!   "seeds": "1..30",                        // or [1, 2, 5]
//!   "params": { "particles": [50, 100],
//!               "kappa": { "from": 1, "to": 4, "steps": 4 } },
//!   "algorithms": ["nmopso"] }               // optional
//! ```

mod results;
pub mod summary;
pub use results::{Existing, Shard, for_each_line, parse_line, read_existing};

use crate::front::{FrontFile, check_writable};
use crate::optim::{Algorithm, Evaluator, run_algorithm};
use crate::params::Params;
use crate::problem::Problem;
use crate::run::{AlgorithmRun, Budget, Progress};
use crate::scenario::{Scenario, Source};
use crate::{Error, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::collections::{BTreeMap, HashMap, HashSet};
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// Most runs one sweep may describe.
pub const MAX_RUNS: u64 = 100_000_000;

/// Most values a `{from, to, steps}` range may expand to.
const MAX_STEPS: u64 = 100_000;

/// The sweep file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    scenarios: Vec<String>,
    seeds: Value,
    #[serde(default)]
    params: Map<String, Value>,
    #[serde(default)]
    algorithms: Option<Vec<String>>,
}

/// One scenario of a sweep: what the file named, and its content.
#[derive(Debug, Clone)]
pub struct SweepScenario {
    /// The name or path as written in the sweep file; reported in result lines.
    pub label: String,
    pub source: Source,
}

/// A validated sweep: every axis of the Cartesian product.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub algorithms: Vec<String>,
    pub scenarios: Vec<SweepScenario>,
    /// Swept parameters in name order, each with its values.
    pub params: Vec<(String, Vec<Value>)>,
    pub seeds: Vec<u64>,
}

/// One run of a sweep.
#[derive(Debug, Clone)]
pub struct RunSpec {
    pub algorithm: String,
    pub scenario: usize,
    pub params: Params,
    pub seed: u64,
    pub run_id: String,
}

/// The metrics of one run, in the order of the result line and of summaries.
pub const METRICS: [&str; 13] = [
    "front_size",
    "f1_min",
    "f1_mean",
    "f2_min",
    "f2_mean",
    "f3_min",
    "f3_mean",
    "f4_min",
    "f4_mean",
    "hypervolume",
    "sd",
    "evaluations",
    "wall_seconds",
];

/// Result-line fields that may differ between two runs of the same id.
pub const VOLATILE: [&str; 1] = ["wall_seconds"];

/// One line of a results file.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ResultLine {
    pub run_id: String,
    pub algorithm: String,
    /// The scenario as named in the sweep file.
    pub scenario: String,
    /// Every parameter used (`nodes` resolved).
    pub params: Params,
    pub seed: u64,
    /// Set when the run failed (no feasible start); the metrics are then absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The [`METRICS`], by name.
    #[serde(flatten)]
    pub metrics: BTreeMap<String, Value>,
}

/// 64-bit FNV-1a: tiny, fixed, the same on every platform.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The stable id of a run: 16 hex digits of FNV-1a 64 over the canonical
/// JSON `{"algorithm":..,"params":{..},"scenario":{..},"seed":..}` (keys
/// sorted, serde_json's shortest round-trip number format), so it depends on
/// the scenario's content, every parameter and the seed, never on paths,
/// thread counts or the order of the sweep file.
pub fn run_id(algorithm: &str, scenario: &Scenario, params: &Params, seed: u64) -> String {
    let canonical = serde_json::json!({
        "algorithm": algorithm,
        "params": params,
        "scenario": scenario,
        "seed": seed,
    });
    // serde_json's Map is a BTreeMap (no `preserve_order`): keys come out sorted.
    format!("{:016x}", fnv1a64(canonical.to_string().as_bytes()))
}

/// A value list, or `{"from": a, "to": b, "steps": n}` (n evenly spaced
/// values, both ends included).
fn parse_values(origin: &str, name: &str, v: &Value) -> Result<Vec<Value>> {
    let place = format!("params.{name}");
    let known = parameter_names();
    if !known.iter().any(|k| k == name) {
        return Err(Error::field(
            origin,
            place,
            v,
            format!("unknown parameter; known: {}", known.join(", ")),
        ));
    }
    let values = match v {
        Value::Array(list) => list.clone(),
        Value::Object(range) => expand_range(origin, &place, range)?,
        _ => {
            return Err(Error::field(
                origin,
                place,
                v,
                "must be a list of values or {\"from\": a, \"to\": b, \"steps\": n}",
            ));
        }
    };
    if values.is_empty() {
        return Err(Error::field(origin, place, v, "the value list is empty"));
    }
    check_distinct(origin, name, &place, &values)?;
    Ok(values)
}

/// The values of the range `{"from": a, "to": b, "steps": n}` at `place`:
/// `n` evenly spaced, both ends included, integers if both ends are.
fn expand_range(origin: &str, place: &str, range: &Map<String, Value>) -> Result<Vec<Value>> {
    for key in range.keys() {
        if !["from", "to", "steps"].contains(&key.as_str()) {
            return Err(Error::field(
                origin,
                format!("{place}.{key}"),
                &range[key],
                "unknown key; a range is {\"from\": a, \"to\": b, \"steps\": n}",
            ));
        }
    }
    let number = |key: &str| -> Result<f64> {
        let x = range.get(key).unwrap_or(&Value::Null);
        x.as_f64()
            .filter(|f| f.is_finite())
            .ok_or_else(|| Error::field(origin, format!("{place}.{key}"), x, "must be a number"))
    };
    let (from, to) = (number("from")?, number("to")?);
    let s = range.get("steps").unwrap_or(&Value::Null);
    let steps = s
        .as_u64()
        .filter(|n| (1..=MAX_STEPS).contains(n))
        .ok_or_else(|| {
            Error::field(
                origin,
                format!("{place}.steps"),
                s,
                format!("must be an integer in 1..={MAX_STEPS}"),
            )
        })?;
    if steps == 1 && from != to {
        return Err(Error::field(
            origin,
            format!("{place}.steps"),
            s,
            "1 step needs from == to",
        ));
    }
    let integral = ["from", "to"]
        .iter()
        .all(|k| range.get(*k).is_some_and(Value::is_u64));
    Ok((0..steps)
        .map(|i| {
            // (to - from) * i first, then the division: an integer range
            // whose step is an integer gives exact integers (1..1000 in
            // 1000 steps is 1, 2, .. 1000, not 63.99999999999999).
            let x = if i + 1 == steps || steps == 1 {
                if steps == 1 { from } else { to }
            } else {
                from + (to - from) * i as f64 / (steps - 1) as f64
            };
            // Within a few ulps of an integer is that integer.
            let x = if integral && (x - x.round()).abs() <= 4.0 * f64::EPSILON * x.abs().max(1.0) {
                x.round()
            } else {
                x
            };
            // An integer parameter needs integer values: keep them integers.
            if integral && x.fract() == 0.0 {
                Value::from(x as u64)
            } else {
                Value::from(x)
            }
        })
        .collect())
}

/// Each of the `values` of parameter `name` valid, and no two the same as
/// the run sees them: 5 and 5.0 of a float are one value.
fn check_distinct(origin: &str, name: &str, place: &str, values: &[Value]) -> Result<()> {
    let mut seen: HashSet<String> = HashSet::with_capacity(values.len());
    for (i, value) in values.iter().enumerate() {
        let params = params_with(origin, &[(name, value)]).map_err(|e| match e {
            Error::Field { reason, .. } => {
                Error::field(origin, format!("{place}[{i}]"), value, reason)
            }
            e => e,
        })?;
        let resolved = serde_json::to_string(&params).unwrap_or_default();
        // Twice the same value would make the same runs twice, with one id.
        if !seen.insert(resolved) {
            return Err(Error::field(
                origin,
                format!("{place}[{i}]"),
                value,
                "the value is given twice",
            ));
        }
    }
    Ok(())
}

/// The parameter names of `--params` files, sorted.
pub fn parameter_names() -> Vec<String> {
    let all = Params {
        nodes: Some(1),
        population: Some(1),
        ..Params::default()
    };
    match serde_json::to_value(all) {
        Ok(Value::Object(map)) => map.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

/// The default parameters with `values` set by name, validated.
fn params_with(origin: &str, values: &[(&str, &Value)]) -> Result<Params> {
    let object: Map<String, Value> = values
        .iter()
        .map(|(k, v)| (k.to_string(), (*v).clone()))
        .collect();
    let params: Params = serde_json::from_value(Value::Object(object))
        .map_err(|e| Error::field(origin, "params", "", e.to_string()))?;
    params.validate(origin)?;
    Ok(params)
}

/// The sweep file's algorithms: a list, not empty, of known names.
fn check_algorithms(o: &str, algorithms: &[String]) -> Result<()> {
    if algorithms.is_empty() {
        return Err(Error::field(o, "algorithms", "[]", "the list is empty"));
    }
    for (i, a) in algorithms.iter().enumerate() {
        if Algorithm::from_name(a).is_none() {
            return Err(Error::field(
                o,
                format!("algorithms[{i}]"),
                a,
                format!("unknown algorithm; known: {}", Algorithm::names()),
            ));
        }
    }
    Ok(())
}

/// The scenarios the sweep file at `path` names, looked up beside it
/// first, and none the same as another.
fn load_scenarios(o: &str, path: &Path, names: &[String]) -> Result<Vec<SweepScenario>> {
    if names.is_empty() {
        return Err(Error::field(o, "scenarios", "[]", "the list is empty"));
    }
    // Scenario files are looked up relative to the sweep file first.
    let base = path.parent().unwrap_or(Path::new(""));
    let mut scenarios = Vec::with_capacity(names.len());
    // Each scenario's canonical JSON (as run_id sees it), to the index of
    // the first with it: one lookup a scenario, not a pass over those
    // before it (8,000 scenario files took 138 s that way).
    let mut seen: HashMap<String, usize> = HashMap::with_capacity(names.len());
    for name in names {
        let beside = base.join(name);
        let arg = if !Path::new(name).exists() && beside.exists() {
            beside.display().to_string()
        } else {
            name.clone()
        };
        let source = Source::load(&arg)?;
        // A run's id is made of the scenario's content, not its label: one
        // scenario under two labels would write each run twice, under two
        // names, and `summarize` would reject the sweep's own output.
        // Compared as run_id sees them: as canonical JSON strings.
        let content = serde_json::to_value(&source.scenario)
            .map(|v| v.to_string())
            .map_err(|e| {
                Error::field(
                    o,
                    format!("scenarios[{}]", scenarios.len()),
                    name,
                    e.to_string(),
                )
            })?;
        if let Some(&first) = seen.get(&content) {
            let first: &SweepScenario = &scenarios[first];
            return Err(Error::field(
                o,
                format!("scenarios[{}]", scenarios.len()),
                name,
                format!(
                    "the same scenario as {:?}; list each scenario once",
                    first.label
                ),
            ));
        }
        seen.insert(content, scenarios.len());
        scenarios.push(SweepScenario {
            label: name.clone(),
            source,
        });
    }
    Ok(scenarios)
}

impl Sweep {
    /// Read and validate a sweep file; scenarios are loaded (not their DEMs).
    pub fn from_file(path: &Path) -> Result<Sweep> {
        let text =
            crate::input::read(path, crate::input::Kind::Sweep).map_err(|source| Error::Read {
                path: path.to_path_buf(),
                source,
            })?;
        let file: SweepFile = serde_json::from_str(&text).map_err(|e| Error::json(path, &e))?;
        let origin = path.display().to_string();
        let o = origin.as_str();

        let algorithms = file
            .algorithms
            .unwrap_or_else(|| vec!["nmopso".to_string()]);
        check_algorithms(o, &algorithms)?;
        let scenarios = load_scenarios(o, path, &file.scenarios)?;
        let mut params = Vec::with_capacity(file.params.len());
        for (name, v) in &file.params {
            params.push((name.clone(), parse_values(o, name, v)?));
        }
        let seeds = crate::seeds::from_json(o, "seeds", &file.seeds)?;
        let sweep = Sweep {
            algorithms,
            scenarios,
            params,
            seeds,
        };
        sweep.check_size(o)?;
        Ok(sweep)
    }

    /// The largest swarm of any run fits each scenario (checked before the
    /// first run starts), and the sweep has at most [`MAX_RUNS`] runs.
    fn check_size(&self, o: &str) -> Result<()> {
        let largest = |name: &str| {
            self.params
                .iter()
                .find(|(n, _)| n == name)
                .and_then(|(_, values)| {
                    values
                        .iter()
                        .filter_map(Value::as_u64)
                        .max()
                        .map(|v| v as usize)
                })
        };
        let particles = largest("particles").unwrap_or(Params::default().particles);
        for sc in &self.scenarios {
            let nodes = largest("nodes").unwrap_or(sc.source.scenario.nodes);
            crate::params::check_swarm(particles, nodes, o)?;
        }
        if self.len().is_none_or(|n| n > MAX_RUNS) {
            return Err(Error::field(
                o,
                "params",
                "",
                format!("the sweep has more than {MAX_RUNS} runs"),
            ));
        }
        Ok(())
    }

    /// The swept parameters that algorithm number `a` uses: the axes of its
    /// runs. A parameter it does not use would only repeat its runs.
    fn axes(&self, a: usize) -> Vec<&(String, Vec<Value>)> {
        let algorithm = Algorithm::from_name(&self.algorithms[a]);
        self.params
            .iter()
            .filter(|(name, _)| algorithm.is_none_or(|al| al.uses(name)))
            .collect()
    }

    /// For each algorithm, the swept parameters it does not use.
    pub fn unused(&self) -> Vec<(&str, Vec<&str>)> {
        (0..self.algorithms.len())
            .filter_map(|a| {
                let used = self.axes(a);
                let unused: Vec<&str> = self
                    .params
                    .iter()
                    .filter(|p| !used.iter().any(|u| u.0 == p.0))
                    .map(|p| p.0.as_str())
                    .collect();
                (!unused.is_empty()).then(|| (self.algorithms[a].as_str(), unused))
            })
            .collect()
    }

    /// Runs of algorithm number `a` (`None` on overflow).
    fn block(&self, a: usize) -> Option<u64> {
        let mut n = self.scenarios.len() as u64;
        for (_, values) in self.axes(a) {
            n = n.checked_mul(values.len() as u64)?;
        }
        n.checked_mul(self.seeds.len() as u64)
    }

    /// Number of runs (`None` on overflow): for each algorithm, scenarios x
    /// the values of the parameters it uses x seeds.
    pub fn len(&self) -> Option<u64> {
        (0..self.algorithms.len()).try_fold(0u64, |n, a| n.checked_add(self.block(a)?))
    }

    /// Whether the sweep has no runs (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == Some(0)
    }

    /// Run number `index` of the enumeration algorithms, scenarios, the
    /// values of the parameters the algorithm uses (by name), seeds, the
    /// last varying fastest.
    pub fn run(&self, index: u64) -> Result<RunSpec> {
        let mut rest = index;
        let mut a = 0;
        while let Some(n) = self
            .block(a)
            .filter(|&n| rest >= n && a + 1 < self.algorithms.len())
        {
            rest -= n;
            a += 1;
        }
        let mut digit = |n: usize| {
            let d = (rest % n as u64) as usize;
            rest /= n as u64;
            d
        };
        let seed = self.seeds[digit(self.seeds.len())];
        let axes = self.axes(a);
        let mut chosen: Vec<(&str, &Value)> = Vec::with_capacity(axes.len());
        for (name, values) in axes.into_iter().rev() {
            chosen.push((name, &values[digit(values.len())]));
        }
        let scenario = digit(self.scenarios.len());
        let algorithm = self.algorithms[a].clone();
        // Every value was validated alone, and no parameter's range depends
        // on another's, so this only fails on a sweep built by hand.
        let params = params_with("sweep", &chosen)?;
        let source = &self.scenarios[scenario].source;
        let mut resolved = params.clone();
        resolved.nodes = Some(params.nodes.unwrap_or(source.scenario.nodes));
        let run_id = run_id(&algorithm, &source.scenario, &resolved, seed);
        Ok(RunSpec {
            algorithm,
            scenario,
            params: resolved,
            seed,
            run_id,
        })
    }
}

/// Options of [`execute`].
#[derive(Debug, Clone)]
pub struct Options {
    pub out: PathBuf,
    pub shard: Shard,
    pub keep_fronts: Option<PathBuf>,
    pub data_dir: Option<PathBuf>,
}

/// What [`execute`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outcome {
    /// Runs of this shard.
    pub runs: u64,
    /// Runs found in the results file already.
    pub skipped: u64,
    /// Runs made now.
    pub done: u64,
    /// Runs made now that found no feasible start.
    pub failed: u64,
}

/// Build the problem of every (scenario, nodes) of the sweep, once each,
/// from its axes: no pass over the runs, whose number may be large.
fn problems(sweep: &Sweep, data_dir: Option<&Path>) -> Result<HashMap<(usize, usize), Problem>> {
    let nodes: Option<Vec<usize>> =
        sweep
            .params
            .iter()
            .find(|(name, _)| name == "nodes")
            .map(|(_, values)| {
                values
                    .iter()
                    .filter_map(Value::as_u64)
                    .map(|n| n as usize)
                    .collect()
            });
    // Each DEM is read once, however many scenarios and node counts use it.
    let _kept = crate::terrain::cache::hold();
    let mut map = HashMap::new();
    for (index, sc) in sweep.scenarios.iter().enumerate() {
        let own = [sc.source.scenario.nodes];
        for &n in nodes.as_deref().unwrap_or(&own) {
            if let std::collections::hash_map::Entry::Vacant(e) = map.entry((index, n)) {
                // Its runs share it, and its span pyramid, built here on
                // all cores rather than in the first run's check.
                e.insert(sc.source.problem(data_dir, Some(n))?)
                    .prepare_terrain_check();
            }
        }
    }
    Ok(map)
}

/// Run the sweep's runs of `options.shard` that `options.out` does not hold
/// yet, appending one line per finished run.
pub fn execute(sweep: &Sweep, options: &Options, progress: &dyn Progress) -> Result<Outcome> {
    let out = &options.out;
    let write_err = write_error(out);
    let total = sweep.len().unwrap_or(0);
    check_results_file(out)?;
    let existing = read_existing(out)?;
    let shard = options.shard;
    let mine = (shard.k..total).step_by(shard.n as usize);
    let runs = mine.clone().count() as u64;
    // Memory stays flat in the number of runs: they are enumerated, never
    // listed, and only a resume walks them once to count what is done.
    let done = |i: u64| -> Result<bool> {
        let id = sweep.run(i)?.run_id;
        Ok(u64::from_str_radix(&id, 16).is_ok_and(|h| existing.run_ids.contains(&h)))
    };
    let mut skipped = 0;
    if !existing.run_ids.is_empty() {
        for i in mine.clone() {
            skipped += u64::from(done(i)?);
        }
    }
    let todo = runs - skipped;
    // Load every DEM and check every output before the first run.
    let problems = problems(sweep, options.data_dir.as_deref())?;
    if let Some(dir) = &options.keep_fronts {
        std::fs::create_dir_all(dir).map_err(|source| Error::Write {
            path: dir.clone(),
            source,
        })?;
        check_writable(&dir.join("probe.front.json"))?;
    }
    // A results file this sweep creates and then fails before any line is
    // written is removed again: a failure leaves no empty results file.
    let created = std::fs::symlink_metadata(out).is_err();
    let file = Mutex::new(open_results(out, &existing, progress)?);

    progress.start(todo, &format!("{skipped} skipped"));
    let failed = AtomicU64::new(0);
    let made = mine.par_bridge().try_for_each(|i| -> Result<()> {
        if !existing.run_ids.is_empty() && done(i)? {
            return Ok(());
        }
        let spec = sweep.run(i)?;
        let nodes = spec.params.nodes.unwrap_or(0);
        let problem = &problems[&(spec.scenario, nodes)];
        let line = run_one(sweep, &spec, problem, options.keep_fronts.as_deref())?;
        let infeasible = failed.load(Ordering::Relaxed) + u64::from(line.error.is_some());
        if line.error.is_some() {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        append_line(&file, &line, out)?;
        progress.tick(&format!("{infeasible} infeasible"));
        Ok(())
    });
    let file = file
        .into_inner()
        .map_err(|_| write_err(std::io::Error::other("lock poisoned")))?;
    if let Err(e) = made.and_then(|()| file.sync_all().map_err(write_err)) {
        if created && file.metadata().is_ok_and(|m| m.len() == 0) {
            // Ours, and empty: nothing to resume from, and nothing to keep.
            drop(file);
            let _ = std::fs::remove_file(out);
        }
        return Err(e);
    }
    Ok(Outcome {
        runs,
        skipped,
        done: todo,
        failed: failed.into_inner(),
    })
}

/// The error of a failed write to the results file `out`.
fn write_error(out: &Path) -> impl Fn(std::io::Error) -> Error + Copy + '_ {
    move |source| Error::Write {
        path: out.to_path_buf(),
        source,
    }
}

/// The results file, if there is one, is read back and appended to: a
/// regular file (or a link to one). A FIFO would block the read, and a
/// device holds no results to resume from.
fn check_results_file(out: &Path) -> Result<()> {
    if let Ok(meta) = std::fs::metadata(out)
        && !meta.is_file()
    {
        return Err(write_error(out)(std::io::Error::other(
            "not a regular file; a results file is read back and appended to",
        )));
    }
    Ok(())
}

/// The results file `out` opened to append to, a torn last line (of a run
/// cut short) cut off with a warning.
fn open_results(out: &Path, existing: &Existing, progress: &dyn Progress) -> Result<std::fs::File> {
    let write_err = write_error(out);
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(out)
        .map_err(write_err)?;
    if existing.torn {
        // Cut the unterminated last line so the next line starts clean.
        file.set_len(existing.valid_len).map_err(write_err)?;
        progress.warn(&format!(
            "{}: dropped a torn last line (a run cut short); it runs again",
            out.display()
        ));
    }
    file.seek(std::io::SeekFrom::End(0)).map_err(write_err)?;
    Ok(file)
}

/// Append the result `line` to the results file `out`, in one write of
/// the whole line: a kill leaves whole lines or a torn last one, and a
/// write that fails (a full disk, a file-size limit) is cut back off, so
/// the file keeps only whole lines.
fn append_line(file: &Mutex<std::fs::File>, line: &ResultLine, out: &Path) -> Result<()> {
    let write_err = write_error(out);
    let mut text = serde_json::to_string(line).map_err(|e| write_err(std::io::Error::other(e)))?;
    text.push('\n');
    let mut f = file
        .lock()
        .map_err(|_| write_err(std::io::Error::other("lock poisoned")))?;
    let end = f.stream_position().map_err(write_err)?;
    if let Err(e) = f.write_all(text.as_bytes()).and_then(|()| f.flush()) {
        // Best effort: should the cut fail too, the next sweep drops the
        // torn line as after a kill.
        let _ = f
            .set_len(end)
            .and_then(|()| f.seek(std::io::SeekFrom::Start(end)));
        return Err(write_err(e));
    }
    Ok(())
}

/// Make one run and its result line (and front file).
fn run_one(
    sweep: &Sweep,
    spec: &RunSpec,
    problem: &Problem,
    fronts: Option<&Path>,
) -> Result<ResultLine> {
    let algorithm = Algorithm::from_name(&spec.algorithm)
        .ok_or_else(|| Error::field("sweep", "algorithm", &spec.algorithm, "unknown algorithm"))?;
    let encoding = algorithm.encoding(problem, &spec.params);
    let eval = Evaluator {
        problem,
        encoding: encoding.as_ref(),
    };
    let mut line = ResultLine {
        run_id: spec.run_id.clone(),
        algorithm: spec.algorithm.clone(),
        scenario: sweep.scenarios[spec.scenario].label.clone(),
        params: spec.params.clone(),
        seed: spec.seed,
        error: None,
        metrics: BTreeMap::new(),
    };
    let done = match run_algorithm(
        algorithm,
        eval,
        &spec.params,
        spec.seed,
        Budget::Evaluations,
        |_, _| {},
    ) {
        Ok(AlgorithmRun {
            infeasible: Some(why),
            ..
        }) => {
            line.error = Some(why);
            return Ok(line);
        }
        result => result?,
    };
    let front = FrontFile::new(
        problem,
        encoding.as_ref(),
        spec.seed,
        Budget::Evaluations,
        &done,
    );
    let m = &front.metrics;
    let mut put = |k: &str, v: Value| line.metrics.insert(k.to_string(), v);
    put("front_size", m.size.into());
    for (i, o) in m.objectives.iter().enumerate() {
        put(&format!("f{}_min", i + 1), o.min.into());
        put(&format!("f{}_mean", i + 1), o.mean.into());
    }
    put("hypervolume", m.hypervolume.into());
    put("sd", m.sd.into());
    put("evaluations", done.run.evaluations.into());
    put("wall_seconds", done.run.elapsed_seconds.into());
    if let Some(dir) = fronts {
        front.write(&dir.join(format!("{}.front.json", spec.run_id)))?;
    }
    Ok(line)
}

#[cfg(test)]
mod tests;
