//! The command line: clap definitions, one subcommand a type, and the glue
//! that turns arguments into library calls and printed summaries.

use crate::front::{FrontFile, check_writable, write_atomic};
use crate::geo::{Geo, Georef, georeference};
use crate::metrics::FrontMetrics;
use crate::optim::{self, Evaluator, Nmopso};
use crate::outputs::{self, ExportArgs, Format, PickArg, RenderArgs};
use crate::params::{Mutation, Params};
use crate::path::NavEncoding;
use crate::problem::{Problem, Terrain};
use crate::scenario::{BUILTIN_NAMES, Source, builtin};
use crate::{Error, Result};
use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "nmopso",
    version,
    about = "Pareto-optimal UAV path planning over real terrain (NMOPSO)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan a scenario and write its Pareto front.
    Plan(Box<PlanArgs>),
    /// List the built-in scenarios.
    Scenarios,
    /// Check a scenario and its DEM and print what was found.
    Validate(ValidateArgs),
    /// Write mission files (QGroundControl, Mission Planner) and GeoJSON from a front file.
    Export(ExportArgs),
    /// Draw a front file: top view, side profile and Pareto scatter matrix (PNG, SVG).
    Render(RenderArgs),
    /// Run NMOPSO and the paper's baselines on scenarios over many seeds and
    /// write every front, the comparison tables and convergence pictures.
    Compare(Box<crate::compare::command::CompareArgs>),
    /// Run a parameter sweep (`sweep SWEEP.json --out results.jsonl`), or
    /// summarise results (`sweep summarize results*.jsonl --by a,b`).
    Sweep(Box<crate::sweep::command::SweepArgs>),
}

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// A scenario file or a built-in name (see `nmopso scenarios`).
    #[arg(default_value = "field")]
    pub scenario: String,
    /// Random seed; the same seed gives the same front on any thread count.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Directory searched first for the scenario's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
    /// Output file [default: <scenario name>.front.json, or .mcap for --format mcap].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Output format [default: mcap if --out ends in .mcap, else json].
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    #[command(flatten)]
    pub pick: PickArg,
    /// Print nothing but errors: no progress bar, no summary.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

/// Optimiser parameters; each overrides `--params FILE`, which overrides the defaults.
#[derive(Debug, Args)]
pub struct ParamArgs {
    /// JSON file with any subset of the parameters (names as in the front file's `params`).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Swarm size [default: 100].
    #[arg(long)]
    pub particles: Option<usize>,
    /// Iterations [default: 500].
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Repository capacity [default: 50].
    #[arg(long)]
    pub repository: Option<usize>,
    /// Interior path nodes [default: the scenario's].
    #[arg(long)]
    pub nodes: Option<usize>,
    /// Initial inertia weight [default: 1].
    #[arg(long)]
    pub w: Option<f64>,
    /// Inertia damping per iteration [default: 0.98].
    #[arg(long)]
    pub w_damp: Option<f64>,
    /// Cognitive coefficient [default: 1.5].
    #[arg(long)]
    pub c1: Option<f64>,
    /// Social coefficient [default: 1.5].
    #[arg(long)]
    pub c2: Option<f64>,
    /// Hypergrid divisions per objective, M [default: 7].
    #[arg(long)]
    pub grid_divisions: Option<usize>,
    /// Leader selection pressure [default: 2].
    #[arg(long)]
    pub kappa: Option<f64>,
    /// Deletion selection pressure [default: 2].
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Mutation coefficient Delta of the gain tanh(Delta / N_r) [default: 5].
    #[arg(long)]
    pub delta: Option<f64>,
    /// Mutation-rate exponent mu [default: 0.5].
    #[arg(long)]
    pub mu: Option<f64>,
    /// Mutation operator: the paper's, the authors' MATLAB behaviour (to
    /// reproduce their numbers), or none [default: paper].
    #[arg(long, value_enum)]
    pub mutation: Option<Mutation>,
    /// Velocity limit as a fraction of each variable's range [default: 0.5].
    #[arg(long)]
    pub velocity_limit: Option<f64>,
    /// Largest climb angle per node, degrees [default: 45].
    #[arg(long)]
    pub theta_max_deg: Option<f64>,
    /// Largest turn angle per node, degrees [default: 45].
    #[arg(long)]
    pub psi_max_deg: Option<f64>,
    /// Redraws of the initial swarm to find a feasible particle [default: 100].
    #[arg(long)]
    pub init_attempts: Option<usize>,
}

impl ParamArgs {
    /// Defaults, then the `--params` file, then the flags.
    pub fn resolve(&self) -> Result<Params> {
        let mut p = match &self.params {
            Some(path) => Params::from_file(path)?,
            None => Params::default(),
        };
        macro_rules! set {
            ($($field:ident),*) => { $( if let Some(v) = self.$field { p.$field = v; } )* };
        }
        set!(
            particles,
            iterations,
            repository,
            w,
            w_damp,
            c1,
            c2,
            grid_divisions,
            kappa,
            gamma,
            delta,
            mu,
            mutation,
            velocity_limit,
            init_attempts
        );
        if self.nodes.is_some() {
            p.nodes = self.nodes;
        }
        if let Some(d) = self.theta_max_deg {
            p.theta_max = d.to_radians();
        }
        if let Some(d) = self.psi_max_deg {
            p.psi_max = d.to_radians();
        }
        p.validate("command line")?;
        Ok(p)
    }
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// A scenario file or a built-in name.
    pub scenario: String,
    /// Directory searched first for the scenario's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
}

/// Largest swarm, in decision variables, a run may hold (about 1 GB of state).
const MAX_SWARM_VARIABLES: usize = 30_000_000;

/// Run the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Plan(args) => plan(&args),
        Command::Scenarios => {
            scenarios();
            Ok(())
        }
        Command::Validate(args) => validate(&args),
        Command::Export(args) => outputs::export(&args),
        Command::Render(args) => outputs::render(&args),
        Command::Compare(args) => crate::compare::command::run(&args),
        Command::Sweep(args) => crate::sweep::command::run(&args),
    }
}

/// The navigation encoding of the paper for `problem`.
pub fn nav_encoding(problem: &Problem, params: &Params) -> NavEncoding {
    NavEncoding::new(
        problem.start,
        problem.goal,
        problem.nodes,
        problem.bounds,
        params.theta_max,
        params.psi_max,
    )
}

fn progress_bar(iterations: usize, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(iterations as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} iterations  {msg}",
    ) {
        bar.set_style(style);
    }
    bar
}

fn plan(args: &PlanArgs) -> Result<()> {
    let params = args.params.resolve()?;
    let source = Source::load(&args.scenario)?;
    let problem = source.problem(args.data_dir.as_deref(), params.nodes)?;
    let variables = params.particles.saturating_mul(3 * problem.nodes);
    if variables > MAX_SWARM_VARIABLES {
        return Err(Error::field(
            "command line",
            "particles",
            params.particles,
            format!(
                "{} particles x {} nodes x 3 = {variables} variables is more than the {MAX_SWARM_VARIABLES} allowed",
                params.particles, problem.nodes
            ),
        ));
    }
    let format = Format::resolve(args.format, args.out.as_deref());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| format.default_out(&problem.name));
    check_writable(&out)?;
    // A CRS that cannot be used costs the latitudes, not the plan.
    let geo = Georef::of(&problem, source.scenario.origin).and_then(|g| match Geo::new(g) {
        Ok(geo) => Some(geo),
        Err(e) => {
            if !args.quiet {
                eprintln!("warning: {e}; the front will have no latitude / longitude");
            }
            None
        }
    });

    let encoding = nav_encoding(&problem, &params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    let mut optimizer = Nmopso::new(eval, &params, args.seed);
    let bar = progress_bar(params.iterations, args.quiet);
    // The whole run on a rayon worker: each iteration's parallel swarm step
    // then starts without a cross-thread handoff (and its two context switches).
    let run = rayon::scope(|_| {
        optim::run(&mut optimizer, params.iterations, |s| {
            bar.set_position(s.iteration as u64 + 1);
            bar.set_message(format!("front {}", s.repository_size));
        })
    });
    bar.finish_and_clear();
    let run = run.map_err(|e| match e {
        Error::Infeasible(why) => Error::Infeasible(format!("{}: {why}", source.origin)),
        e => e,
    })?;

    let mut front = FrontFile::new(&problem, &encoding, &params, args.seed, &run);
    if let Some(geo) = &geo {
        georeference(&mut front, geo)?;
    }
    if format == Format::Mcap {
        outputs::write_mcap(
            &front,
            &problem,
            &run.history,
            args.pick.pick,
            &out,
            args.quiet,
        )?;
    } else {
        let json = serde_json::to_vec_pretty(&front).map_err(|e| Error::Write {
            path: out.clone(),
            source: std::io::Error::other(e),
        })?;
        write_atomic(&out, &json)?;
    }
    if !args.quiet {
        print!(
            "{}",
            summary(
                &front.scenario,
                args.seed,
                &params,
                &front.metrics,
                run.evaluations,
                run.elapsed_seconds
            )
        );
        println!("wrote {}", out.display());
    }
    Ok(())
}

/// The table printed after a run.
pub fn summary(
    scenario: &str,
    seed: u64,
    params: &Params,
    metrics: &FrontMetrics,
    evaluations: u64,
    seconds: f64,
) -> String {
    let mut s = format!(
        "scenario {scenario}  seed {seed}  particles {}  iterations {}\n\
         front: {} solutions, {evaluations} evaluations, {seconds:.3} s\n\
         {:<12}{:>10}{:>10}{:>10}{:>10}\n",
        params.particles, params.iterations, metrics.size, "objective", "min", "max", "mean", "std"
    );
    let names = ["F1 length", "F2 threat", "F3 altitude", "F4 smooth"];
    for (name, o) in names.iter().zip(&metrics.objectives) {
        s += &format!(
            "{name:<12}{:>10.4}{:>10.4}{:>10.4}{:>10.4}\n",
            o.min, o.max, o.mean, o.std
        );
    }
    s += &format!(
        "hypervolume {:.4}   s_d {:.3}\n",
        metrics.hypervolume, metrics.sd
    );
    s
}

fn scenarios() {
    for name in BUILTIN_NAMES {
        if let Some(s) = builtin(name) {
            let terrain = match &s.terrain {
                crate::scenario::TerrainSpec::Flat { width, length, .. } => {
                    format!("flat {width} x {length} m")
                }
                crate::scenario::TerrainSpec::Dem(file) => format!("DEM {file}"),
            };
            let default = if name == BUILTIN_NAMES[0] {
                "  (default)"
            } else {
                ""
            };
            println!(
                "{name:<12} {:<6} {terrain:<26} {} threats, start {:?} goal {:?}{default}",
                format!("{:?}", s.frame).to_lowercase(),
                s.threats.len(),
                s.start,
                s.goal
            );
        }
    }
}

fn validate(args: &ValidateArgs) -> Result<()> {
    let source = Source::load(&args.scenario)?;
    let problem = source.problem(args.data_dir.as_deref(), None)?;
    let b = problem.bounds;
    println!("scenario {} ({}): valid", problem.name, source.origin);
    match &problem.terrain {
        Terrain::Flat(h) => println!(
            "terrain: flat at {h} m, map {} x {} m",
            b.x[1] - b.x[0],
            b.y[1] - b.y[0]
        ),
        Terrain::Dem(dem) => {
            println!("terrain: {}", dem.path().display());
            println!(
                "  size {} x {} cells, pixel {} x {} m, CRS {}",
                dem.columns(),
                dem.rows(),
                dem.pixel_scale()[0],
                dem.pixel_scale()[1],
                dem.epsg()
                    .map_or("unknown".to_string(), |e| format!("EPSG:{e}"))
            );
            println!(
                "  heights {:.1} .. {:.1} m, {} NoData cells (read as 0)",
                dem.min_height(),
                dem.max_height(),
                dem.nodata_cells()
            );
        }
    }
    println!(
        "bounds: x [{}, {}], y [{}, {}], altitude {}..{} m above ground",
        b.x[0], b.x[1], b.y[0], b.y[1], b.h[0], b.h[1]
    );
    println!(
        "start {:?}  goal {:?}  nodes {}",
        problem.start, problem.goal, problem.nodes
    );
    println!(
        "uav size {}, danger distance {}, segment length {:.3}..{:.3}",
        problem.uav_size, problem.danger_distance, problem.r_min, problem.r_max
    );
    println!("threats: {}", problem.threats.len());
    for (i, t) in problem.threats.iter().enumerate() {
        println!("  [{i}] x {} y {} radius {}", t.x, t.y, t.radius);
    }
    Ok(())
}
