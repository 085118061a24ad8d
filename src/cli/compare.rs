//! The `nmopso compare` command: arguments, loading the scenarios, the
//! parallel run of every job under a progress bar, and writing the report.

use super::args::{ParamArgs, names};
use super::progress::Bar;
use clap::Args;
use nmopso::compare::report::{self, Header};
use nmopso::compare::{Comparison, Outcome, overlay, plot};
use nmopso::front::write_atomic;
use nmopso::optim::Algorithm;
use nmopso::optim::algorithm::{nmopso_evaluations, population};
use nmopso::problem::georef;
use nmopso::run::{Budget, Progress};
use nmopso::scenario::Source;
use nmopso::{Error, Result};
use rayon::prelude::*;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Scenario files or built-in names (see `nmopso scenarios`).
    #[arg(required = true)]
    pub scenarios: Vec<String>,
    /// `all` or a comma-separated list of: nmopso, nmopso-paper, nmopso-no-mutation,
    /// mopso-nav, mopso, nsga2, pesa2, pso, qpso, theta-pso, abc, de, ga,
    /// lattice.
    #[arg(long, default_value = "all")]
    pub algorithms: String,
    /// Seeds: a range A..B (inclusive), one seed N, or a list A,B,C.
    #[arg(long, default_value = "1..30")]
    pub seeds: String,
    /// Equal cost-function evaluations (NMOPSO's), or the paper's equal iterations.
    #[arg(long, default_value = "evaluations", value_parser = names::<Budget>(&Budget::NAMES))]
    pub budget: Budget,
    /// Output directory: fronts, compare.md, compare.csv, runs.csv, convergence pictures.
    #[arg(long, default_value = "compare")]
    pub out: PathBuf,
    /// Directory searched first for the scenarios' DEMs.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

pub fn run(args: &CompareArgs) -> Result<()> {
    let params = args.params.resolve()?;
    let algorithms = Algorithm::parse_list(&args.algorithms)?;
    let seeds = nmopso::seeds::parse("command line", "--seeds", &args.seeds)?;
    let mut problems = Vec::with_capacity(args.scenarios.len());
    let mut geos = Vec::with_capacity(args.scenarios.len());
    for name in &args.scenarios {
        let source = Source::load(name)?;
        let problem = source.problem(args.data_dir.as_deref(), params.nodes)?;
        nmopso::params::check_swarm(params.particles, problem.nodes, "command line")?;
        if let Some(n) = params.population {
            nmopso::params::check_swarm(n, problem.nodes, "command line")?;
        }
        geos.push(
            georef::for_problem(&problem, source.scenario.origin).unwrap_or_else(|warning| {
                if !args.quiet {
                    nmopso::note!("warning: {}: {warning}", problem.name);
                }
                None
            }),
        );
        if problems
            .iter()
            .any(|p: &nmopso::problem::Problem| p.name == problem.name)
        {
            return Err(Error::field(
                "command line",
                "SCENARIO",
                name,
                format!("scenario `{}` is given twice", problem.name),
            ));
        }
        problems.push(problem);
    }
    let comparison = Comparison {
        problems: &problems,
        geos,
        algorithms,
        seeds,
        params,
        budget: args.budget,
        out: args.out.clone(),
    };
    comparison.prepare()?;
    let names: Vec<String> = problems.iter().map(|p| p.name.clone()).collect();
    for name in &names {
        nmopso::front::check_writable(&args.out.join(format!("convergence-{name}.svg")))?;
        nmopso::front::check_writable(&args.out.join(format!("top-view-{name}.svg")))?;
    }

    let bar = Bar::new("runs", args.quiet);
    bar.start(comparison.jobs().len() as u64, "");
    let clock = std::time::Instant::now();
    let outcomes: Vec<Outcome> = comparison.run_all(&bar)?;
    drop(bar);
    let seconds = clock.elapsed().as_secs_f64();

    let per_scenario: Vec<Vec<report::Summary>> = (0..problems.len())
        .into_par_iter()
        .map(|s| {
            let mine: Vec<&Outcome> = outcomes.iter().filter(|o| o.scenario == s).collect();
            report::summarise(&mine, &comparison.algorithms, &comparison.params)
        })
        .collect();
    let header = Header {
        scenarios: &names,
        seeds: &comparison.seeds,
        budget: args.budget,
        budget_evaluations: nmopso_evaluations(&comparison.params),
        particles: comparison.params.particles,
        populations: populations_text(&comparison.algorithms, &comparison.params),
        iterations: comparison.params.iterations,
        threads: rayon::current_num_threads(),
        seconds,
    };
    let all: Vec<&Outcome> = outcomes.iter().collect();
    let out = &args.out;
    write_atomic(
        &out.join("compare.md"),
        report::markdown(&header, &per_scenario).as_bytes(),
    )?;
    write_atomic(
        &out.join("compare.csv"),
        report::csv(&names, &per_scenario).as_bytes(),
    )?;
    write_atomic(
        &out.join("runs.csv"),
        report::runs_csv(&names, &all, &per_scenario).as_bytes(),
    )?;
    write_atomic(
        &out.join("convergence.csv"),
        report::convergence_csv(&names, &per_scenario).as_bytes(),
    )?;
    for (name, sums) in names.iter().zip(&per_scenario) {
        write_atomic(
            &out.join(format!("convergence-{name}.svg")),
            plot::convergence_svg(name, sums).as_bytes(),
        )?;
    }
    for (s, (name, problem)) in names.iter().zip(&problems).enumerate() {
        let mine: Vec<&Outcome> = outcomes.iter().filter(|o| o.scenario == s).collect();
        let paths = overlay::chosen_paths(&mine, &comparison.algorithms)?;
        write_atomic(
            &out.join(format!("top-view-{name}.svg")),
            overlay::top_view_svg(problem, &paths).as_bytes(),
        )?;
    }
    if !args.quiet {
        nmopso::say!(
            "{} runs ({} scenarios x {} algorithms x {} seeds) in {seconds:.1} s",
            outcomes.len(),
            names.len(),
            comparison.algorithms.len(),
            comparison.seeds.len()
        );
        for (name, sums) in names.iter().zip(&per_scenario) {
            let line: Vec<String> = sums
                .iter()
                .map(|x| {
                    let mut hv = x.hypervolumes.clone();
                    hv.sort_by(f64::total_cmp);
                    format!("{} {:.3}", x.algorithm.name(), report::quantile(&hv, 0.5))
                })
                .collect();
            nmopso::say!("{name} median hypervolume: {}", line.join(", "));
        }
        nmopso::say!("wrote {}", out.join("compare.md").display());
    }
    Ok(())
}

/// The header's populations line: each distinct population and the
/// algorithms that ran with it, e.g. "100 (nmopso, ga, ...), 50 (nsga2)".
fn populations_text(algorithms: &[Algorithm], params: &nmopso::params::Params) -> String {
    let mut groups: Vec<(usize, Vec<&str>)> = Vec::new();
    for &a in algorithms {
        let n = population(a, params);
        match groups.iter_mut().find(|(m, _)| *m == n) {
            Some((_, names)) => names.push(a.name()),
            None => groups.push((n, vec![a.name()])),
        }
    }
    groups
        .iter()
        .map(|(n, names)| format!("{n} ({})", names.join(", ")))
        .collect::<Vec<_>>()
        .join("; ")
}
