//! The `nmopso compare` command: arguments, loading the scenarios, the
//! parallel run of every job under a progress bar, and writing the report.

use super::args::{ParamArgs, names};
use super::progress::Bar;
use clap::Args;
use nmopso::compare::report::{self, Header};
use nmopso::compare::{Comparison, Outcome, overlay, plot};
use nmopso::front::write_atomic;
use nmopso::geo::Geo;
use nmopso::optim::Algorithm;
use nmopso::optim::algorithm::{nmopso_evaluations, population};
use nmopso::params::Params;
use nmopso::problem::{Problem, georef};
use nmopso::run::{Budget, Progress};
use nmopso::scenario::Source;
use nmopso::{Error, Result};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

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
    #[arg(long, default_value = "1..30", allow_hyphen_values = true)]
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

/// Run the comparison the arguments ask for and write its report.
pub fn run(args: &CompareArgs) -> Result<()> {
    let params = args.params.resolve()?;
    let algorithms = Algorithm::parse_list(&args.algorithms)?;
    let seeds = nmopso::seeds::parse("command line", "--seeds", &args.seeds)?;
    let (problems, geos) = load_problems(args, &params)?;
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
    let results = Results {
        comparison: &comparison,
        names: &names,
        outcomes: &outcomes,
        per_scenario: &per_scenario,
        seconds,
    };
    write_tables(args, &results)?;
    write_pictures(&args.out, &results)?;
    if !args.quiet {
        print_summary(&args.out, &results)?;
    }
    Ok(())
}

/// The scenarios named on the command line as problems, each checked
/// against the swarm sizes and for a name given twice, with the georef
/// of each (none, after a warning, where it has none).
fn load_problems(args: &CompareArgs, params: &Params) -> Result<(Vec<Problem>, Vec<Option<Geo>>)> {
    // Scenarios over one DEM read it once.
    let _kept = nmopso::terrain::cache::hold();
    let mut problems = Vec::with_capacity(args.scenarios.len());
    let mut geos = Vec::with_capacity(args.scenarios.len());
    for name in &args.scenarios {
        let source = Source::load(name)?;
        let problem = source.problem(args.data_dir.as_deref(), params.nodes)?;
        problem.prepare_terrain_check();
        nmopso::params::check_swarm(params.particles, problem.nodes, "command line")?;
        if let Some(n) = params.population {
            nmopso::params::check_swarm(n, problem.nodes, "command line")?;
        }
        if !args.quiet {
            for warning in source.warnings(&problem) {
                nmopso::note!("warning: {warning}");
            }
        }
        geos.push(
            georef::for_problem(&problem, source.scenario.origin).unwrap_or_else(|warning| {
                if !args.quiet {
                    nmopso::note!("warning: {}: {warning}", problem.name);
                }
                None
            }),
        );
        if problems.iter().any(|p: &Problem| p.name == problem.name) {
            return Err(Error::field(
                "command line",
                "SCENARIO",
                name,
                format!("scenario `{}` is given twice", problem.name),
            ));
        }
        if let Some(first) = problems.first()
            && first.objective_count() != problem.objective_count()
        {
            return Err(Error::field(
                "command line",
                "SCENARIO",
                name,
                format!(
                    "scenario `{}` plans {} objectives and `{}` {}: a comparison's tables need one objective set",
                    problem.name,
                    problem.objective_count(),
                    first.name,
                    first.objective_count()
                ),
            ));
        }
        problems.push(problem);
    }
    Ok((problems, geos))
}

/// How many objectives the compared scenarios plan (one set, checked by
/// [`load_problems`]).
fn objective_count(problems: &[Problem]) -> usize {
    problems
        .first()
        .map_or(nmopso::objective::PAPER, Problem::objective_count)
}

/// What a comparison's runs gave: its outcomes and their summaries per
/// scenario (named `names`), and the seconds they took.
struct Results<'a> {
    comparison: &'a Comparison<'a>,
    names: &'a [String],
    outcomes: &'a [Outcome],
    per_scenario: &'a [Vec<report::Summary>],
    seconds: f64,
}

/// compare.md (with its header), compare.csv, runs.csv and convergence.csv.
fn write_tables(args: &CompareArgs, r: &Results) -> Result<()> {
    let c = r.comparison;
    let header = Header {
        scenarios: r.names,
        seeds: &c.seeds,
        budget: args.budget,
        budget_evaluations: nmopso_evaluations(&c.params),
        particles: c.params.particles,
        populations: populations_text(&c.algorithms, &c.params),
        iterations: c.params.iterations,
        threads: rayon::current_num_threads(),
        seconds: r.seconds,
        objectives: objective_count(c.problems),
    };
    let (names, per_scenario) = (r.names, r.per_scenario);
    let all: Vec<&Outcome> = r.outcomes.iter().collect();
    let out = &args.out;
    write_atomic(
        &out.join("compare.md"),
        report::markdown(&header, per_scenario).as_bytes(),
    )?;
    write_atomic(
        &out.join("compare.csv"),
        report::csv(names, header.objectives, per_scenario).as_bytes(),
    )?;
    write_atomic(
        &out.join("runs.csv"),
        report::runs_csv(names, &all, per_scenario).as_bytes(),
    )?;
    write_atomic(
        &out.join("convergence.csv"),
        report::convergence_csv(names, per_scenario).as_bytes(),
    )?;
    Ok(())
}

/// Each scenario's convergence picture, then each one's top view with the
/// path every algorithm chose.
fn write_pictures(out: &Path, r: &Results) -> Result<()> {
    for (name, sums) in r.names.iter().zip(r.per_scenario) {
        write_atomic(
            &out.join(format!("convergence-{name}.svg")),
            plot::convergence_svg(name, sums).as_bytes(),
        )?;
    }
    for (s, (name, problem)) in r.names.iter().zip(r.comparison.problems).enumerate() {
        let mine: Vec<&Outcome> = r.outcomes.iter().filter(|o| o.scenario == s).collect();
        let paths = overlay::chosen_paths(&mine, &r.comparison.algorithms)?;
        write_atomic(
            &out.join(format!("top-view-{name}.svg")),
            overlay::top_view_svg(problem, &paths).as_bytes(),
        )?;
    }
    Ok(())
}

/// The runs' count and time, each scenario's median hypervolumes, and
/// where the report went.
fn print_summary(out: &Path, r: &Results) -> Result<()> {
    let c = r.comparison;
    nmopso::say!(
        "{} runs ({} scenarios x {} algorithms x {} seeds) in {:.1} s",
        r.outcomes.len(),
        r.names.len(),
        c.algorithms.len(),
        c.seeds.len(),
        r.seconds
    );
    for (name, sums) in r.names.iter().zip(r.per_scenario) {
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
    Ok(())
}

/// The header's populations line: each distinct population and the
/// algorithms that ran with it, e.g. "100 (nmopso, ga, ...), 50 (nsga2)".
fn populations_text(algorithms: &[Algorithm], params: &Params) -> String {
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
