//! `nmopso sweep summarize`: merge results files (the shards of one sweep, or
//! reruns), refuse duplicates that disagree, group the runs by some of their
//! fields and tabulate mean, sample standard deviation and median of every
//! metric per group as CSV.

use super::{METRICS, ResultLine, VOLATILE, fnv1a64, for_each_line, parameter_names};
use crate::compare::report::csv_text;
use crate::metrics::stats;
use crate::{Error, Result};
use serde_json::Value;
use std::cmp::Ordering;
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// Fields a summary can group by besides the parameters.
const RUN_FIELDS: [&str; 3] = ["algorithm", "scenario", "seed"];

/// The runs of one group.
#[derive(Debug, Clone, Default)]
struct Group {
    key: Vec<Value>,
    runs: usize,
    failed: usize,
    /// One column per metric of the table ([`columns`]).
    values: Vec<Vec<f64>>,
}

/// One distinct run as read: where first, what it must agree on, its group
/// key and its metrics (none for a failed run).
struct Run {
    place: String,
    print: u64,
    key: Vec<Value>,
    values: Option<Metrics>,
}

/// A run's metrics: those of [`METRICS`], in order, and the objectives
/// past F4 its line holds ([`extra_objective`]).
struct Metrics {
    fixed: Vec<f64>,
    extras: Vec<(Extra, f64)>,
}

/// A metric of an objective past the paper's four, `f<k>_min` or
/// `f<k>_mean` (k >= 5; F5 is the flight time), as (k, 0 for min or 1 for
/// mean): the order of its columns.
type Extra = (u64, u8);

/// Which objective metric past F4 `name` is, if it is one.
fn extra_objective(name: &str) -> Option<Extra> {
    let (k, stat) = name.strip_prefix('f')?.split_once('_')?;
    let k: u64 = k.parse().ok().filter(|&k| k >= 5)?;
    let extra = match stat {
        "min" => (k, 0),
        "mean" => (k, 1),
        _ => return None,
    };
    // One spelling per column: not `f05_min`.
    (extra_name(extra) == name).then_some(extra)
}

fn extra_name((k, stat): Extra) -> String {
    format!("f{k}_{}", if stat == 0 { "min" } else { "mean" })
}

/// Where the objectives past F4 go among [`METRICS`]: after `f4_mean`.
fn extras_at() -> usize {
    METRICS
        .iter()
        .position(|&m| m == "f4_mean")
        .map_or(0, |i| i + 1)
}

/// The table's metrics: [`METRICS`], with the objectives past F4 that any
/// line holds after F4's.
fn columns(extras: &BTreeSet<Extra>) -> Vec<String> {
    let after = extras_at();
    let mut names: Vec<String> = METRICS[..after].iter().map(|m| m.to_string()).collect();
    names.extend(extras.iter().map(|&e| extra_name(e)));
    names.extend(METRICS[after..].iter().map(|m| m.to_string()));
    names
}

/// What [`summarize`] read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Merged {
    /// Distinct runs.
    pub runs: usize,
    /// Lines that repeated a run already read, with the same result.
    pub duplicates: usize,
    /// Files whose unterminated last line was left out.
    pub torn: Vec<PathBuf>,
}

fn key_value(line: &ResultLine, params: &Value, by: &str) -> Value {
    match by {
        "algorithm" => Value::from(line.algorithm.clone()),
        "scenario" => Value::from(line.scenario.clone()),
        "seed" => Value::from(line.seed),
        p => params.get(p).cloned().unwrap_or(Value::Null),
    }
}

/// Numbers before strings, numbers by value, strings alphabetically.
fn compare(a: &Value, b: &Value) -> Ordering {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (Some(_), None) => Ordering::Less,
        (None, Some(_)) => Ordering::Greater,
        (None, None) => a.to_string().cmp(&b.to_string()),
    }
}

/// Fingerprint of everything two lines of one run must agree on.
fn fingerprint(line: &ResultLine) -> u64 {
    // Serialising a result line cannot fail: every map key is a string.
    let mut value = serde_json::to_value(line).unwrap_or_default();
    if let Some(map) = value.as_object_mut() {
        for k in VOLATILE {
            map.remove(k);
        }
    }
    fnv1a64(value.to_string().as_bytes())
}

/// The median of `values` (sorted in place); 0 when empty.
pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => values[n / 2],
        _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
    }
}

fn csv_value(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Null => String::new(),
        // A parameter read back as a float (kappa 1.0) is written as the
        // sweep file gave it (1): integral values print as integers.
        Value::Number(n)
            if n.as_f64()
                .is_some_and(|x| x.fract() == 0.0 && x.abs() < 9.0e15) =>
        {
            format!("{}", n.as_f64().unwrap_or_default() as i64)
        }
        v => v.to_string(),
    }
}

/// Read `files`, group their runs by the fields `by` and return the CSV table
/// (header `by..., runs, failed, <metric>_mean, <metric>_std, <metric>_median ...`).
pub fn summarize(files: &[PathBuf], by: &[String]) -> Result<(String, Merged)> {
    check_by(by)?;
    // Every distinct run first, then the groups in run-id order: the sums
    // behind the means are then made in one order whatever the order of
    // the lines and files, and the CSV is the same bytes.
    let (runs, merged, seen) = read_runs(files, by)?;
    check_pooling(by, &seen)?;
    let columns = columns(&seen.extras);
    Ok((table(by, &columns, groups(&runs, &seen.extras)), merged))
}

/// The distinct algorithms and scenarios of the runs read, by name, and
/// the objective metrics past F4 that any of them holds.
#[derive(Debug, Default)]
struct Seen {
    algorithms: BTreeSet<String>,
    scenarios: BTreeSet<String>,
    extras: BTreeSet<Extra>,
}

/// Runs of two algorithms or two scenarios are not pooled into one group:
/// their metrics measure different things (another optimiser, another
/// problem's front). Either field that varies must be in `--by`. The
/// parameters and seeds not in `--by` are pooled: averaging over them is
/// what leaving them out asks for.
fn check_pooling(by: &[String], seen: &Seen) -> Result<()> {
    let mut held = Vec::new();
    let mut missing = Vec::new();
    for (field, plural, names) in [
        ("algorithm", "algorithms", &seen.algorithms),
        ("scenario", "scenarios", &seen.scenarios),
    ] {
        if names.len() > 1 && !by.iter().any(|b| b == field) {
            let mut list: Vec<&str> = names.iter().map(String::as_str).take(4).collect();
            if names.len() > list.len() {
                list.push("..");
            }
            held.push(format!("{} {plural} ({})", names.len(), list.join(", ")));
            missing.push(field);
        }
    }
    if held.is_empty() {
        return Ok(());
    }
    Err(Error::field(
        "command line",
        "--by",
        if by.is_empty() {
            "(none)".to_string()
        } else {
            by.join(",")
        },
        format!(
            "the results hold {}, which one group would pool; add {} to --by",
            held.join(" and "),
            missing.join(",")
        ),
    ))
}

/// Every `--by` field is a run field or a parameter.
fn check_by(by: &[String]) -> Result<()> {
    let known: Vec<String> = RUN_FIELDS
        .iter()
        .map(|s| s.to_string())
        .chain(parameter_names())
        .collect();
    for b in by {
        if !known.contains(b) {
            return Err(Error::field(
                "command line",
                "--by",
                b,
                format!("unknown field; known: {}", known.join(", ")),
            ));
        }
    }
    Ok(())
}

/// The distinct runs of `files` by run id, keyed by the `by` fields, and
/// what merging them met (duplicates, torn last lines).
fn read_runs(files: &[PathBuf], by: &[String]) -> Result<(HashMap<String, Run>, Merged, Seen)> {
    let mut runs: HashMap<String, Run> = HashMap::new();
    let mut seen = Seen::default();
    let mut merged = Merged {
        runs: 0,
        duplicates: 0,
        torn: Vec::new(),
    };
    let wall = METRICS.iter().position(|m| VOLATILE.contains(m));
    for file in files {
        let (_, torn) = for_each_line(file, |number, line| {
            let print = fingerprint(&line);
            let values = if line.error.is_some() {
                None
            } else {
                let mut values = Vec::with_capacity(METRICS.len());
                for name in METRICS {
                    let v = line
                        .metrics
                        .get(name)
                        .and_then(Value::as_f64)
                        .ok_or_else(|| Error::Json {
                            path: file.clone(),
                            line: number,
                            column: 1,
                            message: format!(
                                "not a sweep result line: `{name}` missing or not a number"
                            ),
                        })?;
                    values.push(v);
                }
                let extras: Vec<(Extra, f64)> = line
                    .metrics
                    .iter()
                    .filter_map(|(name, v)| Some((extra_objective(name)?, v.as_f64()?)))
                    .collect();
                seen.extras.extend(extras.iter().map(|&(e, _)| e));
                Some(Metrics {
                    fixed: values,
                    extras,
                })
            };
            if let Some(run) = runs.get_mut(&line.run_id) {
                if run.print != print {
                    return Err(Error::Json {
                        path: file.clone(),
                        line: number,
                        column: 1,
                        message: format!(
                            "run {} disagrees with the same run at {}",
                            line.run_id, run.place
                        ),
                    });
                }
                // The same run twice differs only in its volatile metrics:
                // keep the smaller, so the order of the lines does not matter.
                if let (Some(w), Some(kept), Some(new)) = (wall, &mut run.values, &values) {
                    kept.fixed[w] = kept.fixed[w].min(new.fixed[w]);
                }
                merged.duplicates += 1;
                return Ok(());
            }
            if !seen.algorithms.contains(&line.algorithm) {
                seen.algorithms.insert(line.algorithm.clone());
            }
            if !seen.scenarios.contains(&line.scenario) {
                seen.scenarios.insert(line.scenario.clone());
            }
            let params = serde_json::to_value(&line.params).unwrap_or(Value::Null);
            let key: Vec<Value> = by.iter().map(|b| key_value(&line, &params, b)).collect();
            runs.insert(
                line.run_id.clone(),
                Run {
                    place: format!("{}:{number}", file.display()),
                    print,
                    key,
                    values,
                },
            );
            merged.runs += 1;
            Ok(())
        })?;
        if torn {
            merged.torn.push(file.clone());
        }
    }
    Ok((runs, merged, seen))
}

/// The runs grouped by their key, in run-id order within a group, the
/// groups sorted by key; a column per entry of [`columns`] of `extras`.
fn groups(runs: &HashMap<String, Run>, extras: &BTreeSet<Extra>) -> Vec<Group> {
    let mut ids: Vec<&String> = runs.keys().collect();
    ids.sort_unstable();
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut groups: Vec<Group> = Vec::new();
    for id in ids {
        let run = &runs[id];
        let g = *index
            .entry(Value::from(run.key.clone()).to_string())
            .or_insert_with(|| {
                groups.push(Group {
                    key: run.key.clone(),
                    values: vec![Vec::new(); METRICS.len() + extras.len()],
                    ..Group::default()
                });
                groups.len() - 1
            });
        let group = &mut groups[g];
        group.runs += 1;
        match &run.values {
            None => group.failed += 1,
            Some(metrics) => {
                // In [`columns`]' order: METRICS to F4's, the extras, the rest.
                let (head, tail) = metrics.fixed.split_at(extras_at());
                let extra = extras
                    .iter()
                    .map(|e| metrics.extras.iter().find(|(o, _)| o == e).map(|&(_, v)| v));
                let cells = head
                    .iter()
                    .map(|&v| Some(v))
                    .chain(extra)
                    .chain(tail.iter().map(|&v| Some(v)));
                for (column, v) in group.values.iter_mut().zip(cells) {
                    column.extend(v);
                }
            }
        }
    }
    groups.sort_by(|a, b| {
        a.key
            .iter()
            .zip(&b.key)
            .map(|(x, y)| compare(x, y))
            .find(|o| o.is_ne())
            .unwrap_or(Ordering::Equal)
    });
    groups
}

/// The summary CSV: a row per group, each metric's mean, std and median
/// (empty where no run of the group has the metric).
fn table(by: &[String], columns: &[String], groups: Vec<Group>) -> String {
    let mut header: Vec<String> = by.to_vec();
    header.extend(["runs".to_string(), "failed".to_string()]);
    for m in columns {
        header.extend([
            format!("{m}_mean"),
            format!("{m}_std"),
            format!("{m}_median"),
        ]);
    }
    let mut rows = vec![header];
    for mut g in groups {
        let mut row: Vec<String> = g.key.iter().map(csv_value).collect();
        row.extend([g.runs.to_string(), g.failed.to_string()]);
        for column in &mut g.values {
            if column.is_empty() {
                row.extend([String::new(), String::new(), String::new()]);
            } else {
                let s = stats(column);
                row.extend([
                    s.mean.to_string(),
                    s.std.to_string(),
                    median(column).to_string(),
                ]);
            }
        }
        rows.push(row);
    }
    csv_text(&rows)
}

/// Where a summary goes: a file (written atomically) or stdout.
pub fn write(csv: &str, out: Option<&Path>) -> Result<()> {
    match out {
        Some(path) => crate::front::write_atomic(path, csv.as_bytes()),
        None => {
            use std::io::Write as _;
            let mut out = std::io::stdout().lock();
            out.write_all(csv.as_bytes())
                .and_then(|()| out.flush())
                .map_err(Error::Stdout)
        }
    }
}
