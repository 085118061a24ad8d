//! The outputs of `nmopso compare` made from its outcomes: the metrics of
//! every front (hypervolume, IGD against the union of a scenario's fronts,
//! s_d, per-objective statistics), their mean and standard deviation over
//! the seeds in the layout of the paper's two tables (`compare.md`,
//! `compare.csv`), the per-run metrics (`runs.csv`), the median
//! hypervolume with a rank-sum test against NMOPSO, and the convergence
//! quartiles behind the pictures (`convergence.csv`).

use super::ranksum::rank_sum;
use super::{Algorithm, Budget, CHECKPOINTS, Outcome};
use crate::metrics::{self, SD_DIVISIONS};
use crate::objective;
use crate::optim::baseline::weighted_sum;
use crate::pareto::dominates;
use crate::problem::Objectives;
use std::fmt::Write;

/// Files written into the output directory besides the fronts and pictures.
pub const OUTPUTS: [&str; 4] = ["compare.md", "compare.csv", "runs.csv", "convergence.csv"];

/// The metrics of one front.
#[derive(Debug, Clone)]
pub struct RunMetrics {
    pub size: usize,
    pub hypervolume: f64,
    /// Infinite for an empty front.
    pub igd: f64,
    pub sd: f64,
    /// Per objective: max, min, mean, std over the front (None when empty).
    pub stats: Option<Vec<[f64; 4]>>,
    /// The member with the smallest F = F1 + F2 + F3 + F4.
    pub best: Option<Objectives>,
}

/// The non-dominated subset of `points`, one per objective vector.
pub fn non_dominated(points: &[Objectives]) -> Vec<Objectives> {
    let mut sorted: Vec<Objectives> = points.to_vec();
    sorted.sort_by(|a, b| weighted_sum(a).total_cmp(&weighted_sum(b)));
    let mut out: Vec<Objectives> = Vec::new();
    // A point can only be dominated by one with a smaller sum, so one pass
    // in order of the sum suffices.
    for p in sorted {
        if !out.iter().any(|q| dominates(q, &p) || *q == p) {
            out.push(p);
        }
    }
    out
}

pub fn run_metrics(front: &[Objectives], reference: &[Objectives]) -> RunMetrics {
    let m = metrics::front_metrics(front, SD_DIVISIONS, metrics::hv_reference(front));
    let stats = (!front.is_empty()).then(|| {
        let row = |o: &metrics::ObjectiveStats| [o.max, o.min, o.mean, o.std];
        m.objectives.iter().map(row).collect()
    });
    let best = front
        .iter()
        .copied()
        .min_by(|a, b| weighted_sum(a).total_cmp(&weighted_sum(b)));
    RunMetrics {
        size: front.len(),
        hypervolume: m.hypervolume,
        igd: metrics::igd(front, reference),
        sd: m.sd,
        stats,
        best,
    }
}

/// Mean and sample standard deviation; NaN for no values.
fn mean_std(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let s = metrics::stats(v);
    (s.mean, s.std)
}

/// Quantile `q` of sorted values, linear between order statistics.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    quantile(&s, 0.5)
}

/// A number as the paper prints them: four decimals, or two significant
/// digits in scientific notation when small; `-` for no value.
pub fn num(v: f64) -> String {
    if v.is_nan() {
        "-".into()
    } else if v.is_infinite() {
        "inf".into()
    } else if v != 0.0 && v.abs() < 1e-3 {
        format!("{v:.2e}")
    } else {
        format!("{v:.4}")
    }
}

fn pm(values: &[f64]) -> String {
    let (m, s) = mean_std(values);
    if m.is_nan() {
        "-".into()
    } else {
        format!("{} ± {}", num(m), num(s))
    }
}

/// What the seeds of one (scenario, algorithm) add up to.
pub struct Summary {
    pub algorithm: Algorithm,
    /// Its population (NMOPSO's swarm, a baseline's population; ABC's colony).
    pub population: usize,
    pub runs: usize,
    pub feasible: usize,
    pub metrics: Vec<RunMetrics>,
    pub hypervolumes: Vec<f64>,
    pub evaluations: Vec<f64>,
    pub seconds: Vec<f64>,
    /// Two-sided rank-sum p-value of the hypervolumes against NMOPSO's.
    pub p_vs_nmopso: Option<f64>,
    /// Convergence: evaluations, first quartile, median, third quartile.
    pub convergence: Vec<[f64; 4]>,
}

impl Summary {
    fn feasible_metrics(&self) -> impl Iterator<Item = &RunMetrics> {
        self.metrics.iter().filter(|m| m.size > 0)
    }
    /// Over the feasible runs: statistic `k` (max, min, mean, std) of objective `i`.
    pub fn stat(&self, i: usize, k: usize) -> Vec<f64> {
        self.feasible_metrics()
            .filter_map(|m| m.stats.as_ref().map(|s| s[i][k]))
            .collect()
    }
    /// Over the feasible runs: objective `i` of the best-F member (i = 4 is F).
    pub fn best(&self, i: usize) -> Vec<f64> {
        self.feasible_metrics()
            .filter_map(|m| {
                m.best
                    .map(|b| if i < b.len() { b[i] } else { weighted_sum(&b) })
            })
            .collect()
    }
    pub fn igd(&self) -> Vec<f64> {
        self.feasible_metrics().map(|m| m.igd).collect()
    }
    pub fn sd(&self) -> Vec<f64> {
        self.feasible_metrics().map(|m| m.sd).collect()
    }
    pub fn size(&self) -> Vec<f64> {
        self.metrics.iter().map(|m| m.size as f64).collect()
    }
}

/// Median and quartiles of hypervolume at `CHECKPOINTS` evenly spaced
/// evaluation counts up to the largest of these runs; a run counts with its
/// latest checkpoint at or before each count (0 before its first).
pub fn convergence(outcomes: &[&Outcome]) -> Vec<[f64; 4]> {
    let end = outcomes.iter().map(|o| o.evaluations).max().unwrap_or(0) as f64;
    (1..=CHECKPOINTS)
        .map(|k| {
            let x = end * k as f64 / CHECKPOINTS as f64;
            let mut hv: Vec<f64> = outcomes
                .iter()
                .map(|o| {
                    o.checkpoints
                        .iter()
                        .rev()
                        .find(|c| c.evaluations as f64 <= x + 1e-9)
                        .map_or(0.0, |c| c.hypervolume)
                })
                .collect();
            hv.sort_by(f64::total_cmp);
            [
                x,
                quantile(&hv, 0.25),
                quantile(&hv, 0.5),
                quantile(&hv, 0.75),
            ]
        })
        .collect()
}

/// The summaries of one scenario, one per algorithm, in table order.
/// The summary of every algorithm of `algorithms` over `outcomes` (one
/// scenario's), whose runs used `params`.
pub fn summarise(
    outcomes: &[&Outcome],
    algorithms: &[Algorithm],
    params: &crate::params::Params,
) -> Vec<Summary> {
    let all: Vec<Objectives> = outcomes
        .iter()
        .flat_map(|o| o.front.iter().copied())
        .collect();
    let reference = non_dominated(&all);
    let mut summaries: Vec<Summary> = algorithms
        .iter()
        .map(|&a| {
            let runs: Vec<&Outcome> = outcomes
                .iter()
                .copied()
                .filter(|o| o.algorithm == a)
                .collect();
            let metrics: Vec<RunMetrics> = runs
                .iter()
                .map(|o| run_metrics(&o.front, &reference))
                .collect();
            Summary {
                algorithm: a,
                population: crate::optim::algorithm::population(a, params),
                runs: runs.len(),
                feasible: metrics.iter().filter(|m| m.size > 0).count(),
                hypervolumes: metrics.iter().map(|m| m.hypervolume).collect(),
                metrics,
                evaluations: runs.iter().map(|o| o.evaluations as f64).collect(),
                seconds: runs.iter().map(|o| o.seconds).collect(),
                p_vs_nmopso: None,
                convergence: convergence(&runs),
            }
        })
        .collect();
    let nmopso = summaries
        .iter()
        .find(|s| s.algorithm == Algorithm::Nmopso)
        .map(|s| s.hypervolumes.clone());
    if let Some(base) = nmopso {
        for s in summaries
            .iter_mut()
            .filter(|s| s.algorithm != Algorithm::Nmopso)
        {
            s.p_vs_nmopso = Some(rank_sum(&s.hypervolumes, &base).p);
        }
    }
    summaries
}

/// How a comparison was run, for the report's header.
pub struct Header<'a> {
    pub scenarios: &'a [String],
    pub seeds: &'a [u64],
    pub budget: Budget,
    pub budget_evaluations: u64,
    pub particles: usize,
    /// The populations the algorithms ran with, in words.
    pub populations: String,
    pub iterations: usize,
    pub threads: usize,
    pub seconds: f64,
    /// How many objectives every scenario plans (one set for all).
    pub objectives: usize,
}

fn seeds_text(seeds: &[u64]) -> String {
    match (seeds.first(), seeds.last()) {
        (Some(a), Some(b)) if seeds.len() as u64 == b - a + 1 => format!("{a}..{b}"),
        _ => seeds
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(","),
    }
}

/// `compare.md`.
pub fn markdown(h: &Header, per_scenario: &[Vec<Summary>]) -> String {
    let mut s = String::new();
    write_header(&mut s, h);
    write_hypervolume_tables(&mut s, h, per_scenario);
    write_single_objective_table(&mut s, h, per_scenario);
    write_multi_objective_table(&mut s, h, per_scenario);
    s
}

/// The budget line of the header: what "equal" meant for this comparison.
fn budget_text(h: &Header) -> String {
    match h.budget {
        Budget::Evaluations => format!(
            "equal evaluations: every algorithm stops at {} cost-function calls, NMOPSO's expected count at {} particles x {} iterations (NMOPSO itself runs its {} iterations)",
            h.budget_evaluations, h.particles, h.iterations, h.iterations
        ),
        Budget::Iterations => format!(
            "equal iterations: every algorithm runs {} iterations with a population of {}",
            h.iterations, h.particles
        ),
    }
}

/// The title, how the comparison was run, and how to read its numbers.
fn write_header(s: &mut String, h: &Header) {
    let _ = writeln!(s, "# nmopso compare\n");
    let _ = writeln!(s, "- scenarios: {}", h.scenarios.join(", "));
    let _ = writeln!(
        s,
        "- seeds: {} ({} runs per scenario and algorithm)",
        seeds_text(h.seeds),
        h.seeds.len()
    );
    let _ = writeln!(s, "- budget: {}", budget_text(h));
    let _ = writeln!(s, "- populations: {}", h.populations);
    let _ = writeln!(
        s,
        "- wall time: {:.1} s on {} threads\n",
        h.seconds, h.threads
    );
    let _ = writeln!(
        s,
        "Every value is the mean ± sample standard deviation over the seeds of a per-run value. \
         Runs that ended with no feasible path count as hypervolume 0 and are left out of every \
         other column; `feasible` says how many there were. Single-objective algorithms report \
         their best path (a front of one). IGD is measured against the non-dominated union of \
         every front of the scenario. `p` is the two-sided Wilcoxon rank-sum test of the \
         per-seed hypervolumes against NMOPSO's; `+` marks a median above NMOPSO's, `-` below.\n"
    );
}

/// The encoding column: NMOPSO's navigation chain or Cartesian waypoints.
fn encoding_name(a: Algorithm) -> &'static str {
    if a.navigation() { "nav" } else { "cartesian" }
}

/// One table per scenario: hypervolume, IGD, s_d and the rank-sum test
/// against NMOPSO, each followed by its convergence picture.
fn write_hypervolume_tables(s: &mut String, h: &Header, per_scenario: &[Vec<Summary>]) {
    let _ = writeln!(
        s,
        "## Hypervolume (reference point (1, 1, 1, 1)), IGD and rank-sum test against NMOPSO\n"
    );
    for (name, sums) in h.scenarios.iter().zip(per_scenario) {
        let nm = sums
            .iter()
            .find(|x| x.algorithm == Algorithm::Nmopso)
            .map(|x| median(&x.hypervolumes));
        let _ = writeln!(s, "### {name}\n");
        let _ = writeln!(
            s,
            "| algorithm | encoding | population | feasible | front size | HV median | HV | p vs NMOPSO | IGD | s_d | evaluations | time (s) |"
        );
        let _ = writeln!(
            s,
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        );
        for x in sums {
            write_hypervolume_row(s, x, nm);
        }
        let _ = writeln!(s, "\n![convergence on {name}](convergence-{name}.svg)\n");
    }
}

/// The `p vs NMOPSO` cell: the p-value and whether the median hypervolume
/// `hv_median` is above (`+`), below (`-`) or at (`=`) NMOPSO's `nmopso_median`.
fn p_cell(p: Option<f64>, hv_median: f64, nmopso_median: Option<f64>) -> String {
    match (p, nmopso_median) {
        (Some(p), Some(m)) => format!(
            "{} {}",
            num(p),
            if hv_median > m {
                "+"
            } else if hv_median < m {
                "-"
            } else {
                "="
            }
        ),
        _ => "-".into(),
    }
}

/// One algorithm's row of a hypervolume table; `nm` is NMOPSO's median.
fn write_hypervolume_row(s: &mut String, x: &Summary, nm: Option<f64>) {
    let hv_median = median(&x.hypervolumes);
    let p = p_cell(x.p_vs_nmopso, hv_median, nm);
    let _ = writeln!(
        s,
        "| {} | {} | {} | {}/{} | {} | {} | {} | {p} | {} | {} | {:.0} | {:.3} |",
        x.algorithm.label(),
        encoding_name(x.algorithm),
        x.population,
        x.feasible,
        x.runs,
        {
            let (m, sd) = mean_std(&x.size());
            format!("{m:.1} ± {sd:.1}")
        },
        num(hv_median),
        pm(&x.hypervolumes),
        pm(&x.igd()),
        pm(&x.sd()),
        mean_std(&x.evaluations).0,
        mean_std(&x.seconds).0,
    );
}

/// NMOPSO and the single-objective algorithms that were run, in table order.
fn single_objective_columns(per_scenario: &[Vec<Summary>]) -> Vec<Algorithm> {
    Algorithm::ALL
        .iter()
        .copied()
        .filter(|a| *a == Algorithm::Nmopso || !a.multi_objective())
        .filter(|a| {
            per_scenario
                .first()
                .is_some_and(|v| v.iter().any(|x| x.algorithm == *a))
        })
        .collect()
}

/// Table 1: NMOPSO against the single-objective algorithms (nothing when
/// none of them ran).
fn write_single_objective_table(s: &mut String, h: &Header, per_scenario: &[Vec<Summary>]) {
    let singles = single_objective_columns(per_scenario);
    if !singles.iter().any(|a| !a.multi_objective()) {
        return;
    }
    let _ = writeln!(
        s,
        "## Comparison with single-objective algorithms (the paper's first table)\n"
    );
    let sum: Vec<&str> = objective::keys(h.objectives).collect();
    let _ = writeln!(
        s,
        "Objectives of each algorithm's best path (for NMOPSO: the member of its front with the \
         smallest F = {}), mean ± std over the feasible runs.\n",
        sum.join(" + ")
    );
    let _ = write!(s, "| Scen. | Objective |");
    for a in &singles {
        let _ = write!(s, " {} |", a.label());
    }
    let _ = write!(s, "\n| --- | --- |");
    for _ in &singles {
        let _ = write!(s, " --- |");
    }
    let _ = writeln!(s);
    for (name, sums) in h.scenarios.iter().zip(per_scenario) {
        for (i, obj) in objective::keys(h.objectives).chain(["F"]).enumerate() {
            let _ = write!(s, "| {} | {obj} |", if i == 0 { name.as_str() } else { "" });
            for a in &singles {
                let cell = sums
                    .iter()
                    .find(|x| x.algorithm == *a)
                    .map_or("-".into(), |x| {
                        if x.feasible == 0 {
                            "no feasible path".into()
                        } else {
                            pm(&x.best(i))
                        }
                    });
                let _ = write!(s, " {cell} |");
            }
            let _ = writeln!(s);
        }
    }
    let _ = writeln!(s);
}

/// Table 2: per-front objective statistics and s_d of the multi-objective
/// algorithms.
fn write_multi_objective_table(s: &mut String, h: &Header, per_scenario: &[Vec<Summary>]) {
    let _ = writeln!(
        s,
        "## Comparison of multi-objective algorithms (the paper's second table)\n"
    );
    let _ = writeln!(
        s,
        "Per-front max, min, mean and std of each objective, and s_d (M = 7), each averaged over the feasible runs (± std over them).\n"
    );
    let _ = write!(s, "| Scen. | Alg. |");
    let m = h.objectives;
    for f in objective::keys(m) {
        for k in ["max", "min", "mean", "std"] {
            let _ = write!(s, " {f} {k} |");
        }
    }
    let _ = writeln!(s, " s_d |");
    let _ = writeln!(s, "|{}", " --- |".repeat(3 + 4 * m));
    for (name, sums) in h.scenarios.iter().zip(per_scenario) {
        for (j, x) in sums
            .iter()
            .filter(|x| x.algorithm.multi_objective())
            .enumerate()
        {
            let _ = write!(
                s,
                "| {} | {} |",
                if j == 0 { name.as_str() } else { "" },
                x.algorithm.label()
            );
            if x.feasible == 0 {
                let _ = writeln!(s, "{} no feasible path |", " - |".repeat(4 * m));
                continue;
            }
            for i in 0..m {
                for k in 0..4 {
                    let _ = write!(s, " {} |", pm(&x.stat(i, k)));
                }
            }
            let _ = writeln!(s, " {} |", pm(&x.sd()));
        }
    }
}

/// The CSV text of `rows`: the `csv` crate quotes a field that holds a
/// comma, a quote or a line break (a scenario name or a file path may), and
/// ends each row with `\n`. Every CSV the crate writes comes through here
/// (`compare`'s three and `sweep summarize`'s).
pub(crate) fn csv_text(rows: &[Vec<String>]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in rows {
        w.write_record(row)
            .expect("every row as wide as the header, written to memory");
    }
    let bytes = w.into_inner().expect("a Vec takes every byte");
    String::from_utf8(bytes).expect("the fields are text")
}

/// A mean, a standard deviation or a median as a CSV cell: empty for NaN.
fn cell(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

/// `compare.csv`: one row per (scenario, algorithm), every column of both tables.
pub fn csv(scenarios: &[String], objectives: usize, per_scenario: &[Vec<Summary>]) -> String {
    let mut header: Vec<String> = "scenario,algorithm,encoding,population,runs,feasible_runs,front_size_mean,hv_median,hv_mean,hv_std,hv_p_vs_nmopso,igd_mean,igd_std,sd_mean,sd_std"
        .split(',')
        .map(String::from)
        .collect();
    let keys: Vec<String> = objective::keys(objectives).map(str::to_lowercase).collect();
    for f in &keys {
        for k in ["max", "min", "mean", "std"] {
            header.extend([format!("{f}_{k}_mean"), format!("{f}_{k}_std")]);
        }
    }
    for f in keys.iter().map(String::as_str).chain(["f"]) {
        header.extend([format!("best_{f}_mean"), format!("best_{f}_std")]);
    }
    header.extend(["evaluations_mean".into(), "seconds_mean".into()]);
    let mut rows = vec![header];
    for (name, sums) in scenarios.iter().zip(per_scenario) {
        for x in sums {
            let (hv_m, hv_s) = mean_std(&x.hypervolumes);
            let (igd_m, igd_s) = mean_std(&x.igd());
            let (sd_m, sd_s) = mean_std(&x.sd());
            let mut row = vec![
                name.clone(),
                x.algorithm.name().to_string(),
                encoding_name(x.algorithm).to_string(),
                x.population.to_string(),
                x.runs.to_string(),
                x.feasible.to_string(),
                cell(mean_std(&x.size()).0),
                cell(median(&x.hypervolumes)),
                cell(hv_m),
                cell(hv_s),
                x.p_vs_nmopso.map_or(String::new(), cell),
                cell(igd_m),
                cell(igd_s),
                cell(sd_m),
                cell(sd_s),
            ];
            for i in 0..keys.len() {
                for k in 0..4 {
                    let (m, sd) = mean_std(&x.stat(i, k));
                    row.extend([cell(m), cell(sd)]);
                }
            }
            for i in 0..=keys.len() {
                let (m, sd) = mean_std(&x.best(i));
                row.extend([cell(m), cell(sd)]);
            }
            row.extend([
                cell(mean_std(&x.evaluations).0),
                cell(mean_std(&x.seconds).0),
            ]);
            rows.push(row);
        }
    }
    csv_text(&rows)
}

/// `runs.csv`: the metrics of every front.
pub fn runs_csv(
    scenarios: &[String],
    outcomes: &[&Outcome],
    per_scenario: &[Vec<Summary>],
) -> String {
    let header =
        "scenario,algorithm,population,seed,front_size,hypervolume,igd,sd,evaluations,seconds,file";
    let mut rows = vec![header.split(',').map(String::from).collect::<Vec<_>>()];
    for (si, sums) in per_scenario.iter().enumerate() {
        for x in sums {
            let runs = outcomes
                .iter()
                .filter(|o| o.scenario == si && o.algorithm == x.algorithm);
            for (o, m) in runs.zip(&x.metrics) {
                rows.push(vec![
                    scenarios[si].clone(),
                    x.algorithm.name().to_string(),
                    x.population.to_string(),
                    o.seed.to_string(),
                    m.size.to_string(),
                    m.hypervolume.to_string(),
                    if m.igd.is_finite() {
                        m.igd.to_string()
                    } else {
                        String::new()
                    },
                    m.sd.to_string(),
                    o.evaluations.to_string(),
                    o.seconds.to_string(),
                    o.file.display().to_string(),
                ]);
            }
        }
    }
    csv_text(&rows)
}

/// `convergence.csv`: the quartiles behind the pictures.
pub fn convergence_csv(scenarios: &[String], per_scenario: &[Vec<Summary>]) -> String {
    let header = "scenario,algorithm,evaluations,hv_q1,hv_median,hv_q3";
    let mut rows = vec![header.split(',').map(String::from).collect::<Vec<_>>()];
    for (name, sums) in scenarios.iter().zip(per_scenario) {
        for x in sums {
            for [e, q1, q2, q3] in &x.convergence {
                rows.push(vec![
                    name.clone(),
                    x.algorithm.name().to_string(),
                    format!("{e:.0}"),
                    q1.to_string(),
                    q2.to_string(),
                    q3.to_string(),
                ]);
            }
        }
    }
    csv_text(&rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_dominated_union_drops_dominated_and_duplicates() {
        let pts = [
            [0.1, 0.5, 0.0, 0.0],
            [0.5, 0.1, 0.0, 0.0],
            [0.2, 0.6, 0.0, 0.0], // dominated by the first
            [0.1, 0.5, 0.0, 0.0], // duplicate
        ]
        .map(Objectives::from);
        let nd = non_dominated(&pts);
        assert_eq!(nd.len(), 2);
        assert!(nd.contains(&pts[0]) && nd.contains(&pts[1]));
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0];
        // h = q (n - 1): 0.25 -> 0.75 -> 1.75; 0.5 -> 1.5 -> 2.5; 0.75 -> 2.25 -> 3.25.
        assert_eq!(quantile(&v, 0.25), 1.75);
        assert_eq!(quantile(&v, 0.5), 2.5);
        assert_eq!(quantile(&v, 0.75), 3.25);
        assert_eq!(quantile(&[7.0], 0.3), 7.0);
        assert!(quantile(&[], 0.5).is_nan());
    }

    #[test]
    fn numbers_print_like_the_papers_tables() {
        assert_eq!(num(0.01784), "0.0178");
        assert_eq!(num(4.09e-9), "4.09e-9");
        assert_eq!(num(0.0), "0.0000");
        assert_eq!(num(f64::NAN), "-");
    }
}
