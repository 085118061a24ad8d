//! The command line: clap definitions, one subcommand a type, and the glue
//! that turns arguments into library calls and printed summaries. Nothing
//! in the library imports from here.

pub mod args;
pub mod compare;
pub mod evaluate;
pub mod outputs;
pub mod progress;
pub mod review;
pub mod scenarios;
pub mod simulate;
pub mod sweep;

use args::{ParamArgs, PickArg, names};
use clap::{Args, Parser, Subcommand};
use nmopso::front::georeference;
use nmopso::front::{FrontFile, check_writable};
use nmopso::metrics::FrontMetrics;
use nmopso::optim::{Algorithm, Evaluator, run_algorithm};
use nmopso::outputs::{self as out, Format};
use nmopso::params::Params;
use nmopso::problem::georef;
use nmopso::problem::{Frame, Problem, Terrain};
use nmopso::raster::Raster;
use nmopso::run::AlgorithmRun;
use nmopso::run::{Budget, Progress};
use nmopso::scenario::{BUILTIN_NAMES, Source, builtin};
use nmopso::terrain::Dem;
use nmopso::{Error, Result};
use progress::Bar;
use std::path::{Path, PathBuf};

/// What `--help` says of exit codes (the same as the README).
const EXIT_CODES: &str = "Exit codes: 0 success, 2 bad input (usage, file, field, value), \
3 no feasible path found, 1 any other failure (an output that cannot be written, an internal error).";

#[derive(Debug, Parser)]
#[command(
    name = "nmopso",
    version,
    about = "Pareto-optimal UAV path planning over real terrain (NMOPSO)",
    after_help = EXIT_CODES
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan a scenario and write its Pareto front.
    Plan(Box<PlanArgs>),
    /// List the built-in scenarios, or write a generated one
    /// (`scenarios generate --seed K [--class christmas|rugged] [--out FILE]`).
    Scenarios(scenarios::ScenariosArgs),
    /// Check a scenario and its DEM and print what was found.
    Validate(ValidateArgs),
    /// Write mission files (QGroundControl, Mission Planner) and GeoJSON from a front file.
    Export(outputs::ExportArgs),
    /// Draw a front file: top view, side profile, Pareto scatter matrix and 3D view (PNG, SVG).
    Render(outputs::RenderArgs),
    /// Run NMOPSO and the paper's baselines on scenarios over many seeds and
    /// write every front, the comparison tables and convergence pictures.
    Compare(Box<compare::CompareArgs>),
    /// Run a parameter sweep (`sweep SWEEP.json --out results.jsonl`), or
    /// summarise results (`sweep summarize results*.jsonl --by a,b`).
    Sweep(Box<sweep::SweepArgs>),
    /// Score paths (waypoints, or decision vectors of either encoding) from
    /// a JSON list under the scenario's F1..F4 and print them as JSON.
    Evaluate(evaluate::EvaluateArgs),
    /// Fly a front file's path as an ArduPilot Copter would (a kinematic
    /// model) and check the flown trajectory against the ground, threats and zones.
    Simulate(simulate::SimulateArgs),
    /// Compare a flight log (MAVLink .tlog, PX4 .ulg) with the front
    /// file's path: cross-track, height above ground, duration, pictures.
    Review(review::ReviewArgs),
}

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// A scenario file or a built-in name (see `nmopso scenarios`).
    #[arg(default_value = "field")]
    pub scenario: String,
    /// The algorithm: nmopso (default, the improved NMOPSO), nmopso-paper
    /// (the paper's, as the SPEC gives it), nmopso-no-mutation, mopso-nav,
    /// mopso, nsga2, pesa2, pso, qpso, theta-pso, abc, de, ga, lattice (the
    /// corridor search alone: one shortest feasible path). A baseline gets
    /// as many cost-function calls as NMOPSO makes at these parameters.
    #[arg(long, default_value = "nmopso", value_parser = parse_algorithm)]
    pub algorithm: Algorithm,
    /// Random seed; the same seed gives the same front on any thread count.
    #[arg(long, default_value_t = 1, value_parser = args::parse_seed, allow_hyphen_values = true)]
    pub seed: u64,
    /// Directory searched first for the scenario's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
    /// Output file; by default `<scenario name>.front.json` (`.mcap` with `--format mcap`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Output format [default: mcap if --out ends in .mcap, else json].
    #[arg(long, value_parser = names::<Format>(&Format::NAMES))]
    pub format: Option<Format>,
    #[command(flatten)]
    pub pick: PickArg,
    /// Print nothing but errors: no progress bar, no summary.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

fn parse_algorithm(s: &str) -> std::result::Result<Algorithm, String> {
    Algorithm::from_name(s)
        .ok_or_else(|| format!("`{s}`: unknown algorithm; valid: {}", Algorithm::names()))
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// A scenario file or a built-in name.
    pub scenario: String,
    /// Directory searched first for the scenario's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Plan(args) => plan(&args),
        Command::Scenarios(args) => scenarios::run(&args),
        Command::Validate(args) => validate(&args),
        Command::Export(args) => outputs::export(&args),
        Command::Render(args) => outputs::render(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Evaluate(args) => evaluate::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Review(args) => review::run(&args),
    }
}

/// `nmopso plan`: one run of the algorithm on the scenario, its front
/// written as a front file (or an MCAP recording).
fn plan(args: &PlanArgs) -> Result<()> {
    let params = args.params.resolve()?;
    let source = Source::load(&args.scenario)?;
    let problem = source.problem(args.data_dir.as_deref(), params.nodes)?;
    nmopso::params::check_swarm(params.particles, problem.nodes, "command line")?;
    let format = Format::resolve(args.format, args.out.as_deref());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| format.default_out(&problem.name));
    check_writable(&out)?;
    if !args.quiet {
        let grid = grid_warning(&problem);
        for warning in grid.into_iter().chain(source.warnings(&problem)) {
            nmopso::note!("warning: {warning}");
        }
    }
    let geo = georef::for_problem(&problem, source.scenario.origin).unwrap_or_else(|warning| {
        if !args.quiet {
            nmopso::note!("warning: {warning}");
        }
        None
    });

    let encoding = args.algorithm.encoding(&problem, &params);
    let eval = Evaluator {
        problem: &problem,
        encoding: encoding.as_ref(),
    };
    let budget = Budget::Evaluations;
    problem.prepare_terrain_check();
    let bar = Bar::new("iterations", args.quiet);
    bar.start(args.algorithm.plan(&params, budget).iterations as u64, "");
    // The whole run on a rayon worker: each iteration's parallel swarm step
    // then starts without a cross-thread handoff (and its two context switches).
    let done = rayon::scope(|_| {
        run_algorithm(args.algorithm, eval, &params, args.seed, budget, |s, _| {
            bar.tick(&format!("front {}", s.repository_size));
        })
    });
    drop(bar);
    let done = done?;
    if let Some(why) = &done.infeasible {
        return Err(infeasible(&source, &problem, &params, why));
    }

    let mut front = FrontFile::new(&problem, encoding.as_ref(), args.seed, budget, &done);
    if let Some(geo) = &geo {
        georeference(&mut front, geo)?;
    }
    if format == Format::Mcap {
        let picked = args.pick.pick.choose(&front, &out.display().to_string())?;
        out::write_mcap(&front, &problem, &done.run.history, picked, &out)?;
    } else {
        front.write(&out)?;
    }
    if !args.quiet {
        print_plan(args, &params, &front, &done, &out)?;
    }
    Ok(())
}

/// Exit 3 for a run that found no feasible path (`why`), with the
/// corridor search's verdict: nmopso and the lattice give it already, and
/// a baseline that finds nothing says whether a path exists all the same.
fn infeasible(source: &Source, problem: &Problem, params: &Params, why: &str) -> Error {
    let mut why = why.to_string();
    if !why.contains("corridor search:") {
        let report = nmopso::corridor::search(problem, params);
        why.push_str(&format!("; corridor search: {}", report.describe()));
        if report.feasible() {
            why.push_str(" (`--algorithm nmopso` or `lattice` plans it)");
        }
    }
    Error::Infeasible(format!("{}: {why}", source.origin))
}

/// What `plan` prints after a run: the summary table, the run's notes,
/// and where the front went.
fn print_plan(
    args: &PlanArgs,
    params: &Params,
    front: &FrontFile,
    done: &AlgorithmRun,
    out: &Path,
) -> Result<()> {
    nmopso::say!(
        "{}",
        summary(
            &front.scenario,
            args.algorithm.name(),
            args.seed,
            params,
            &front.metrics,
            done.run.evaluations,
            done.run.elapsed_seconds
        )
    );
    for note in &done.run.notes {
        nmopso::say!("{note}");
    }
    nmopso::say!("wrote {}", out.display());
    Ok(())
}

/// Why a `grid` plan over this DEM is not in metres, if it is not.
fn grid_warning(problem: &Problem) -> Option<String> {
    match &problem.terrain {
        Terrain::Dem(dem) if !dem.georeferenced() => Some(format!(
            "{}: the DEM is not georeferenced (no ModelPixelScaleTag nor ModelTiepointTag): \
             read as a plain heightmap, one pixel a unit of length, heights as stored; \
             lengths, radii and climb limits are in pixels",
            dem.path().display()
        )),
        Terrain::Dem(dem) if dem.geographic() => Some(format!(
            "{}: the DEM's CRS is geographic (EPSG:{}): in the grid frame its pixels are \
             degrees, not metres, so lengths, radii and climb limits are distorted",
            dem.path().display(),
            dem.epsg().map_or("unknown".to_string(), |e| e.to_string())
        )),
        _ => None,
    }
}

/// The table printed after a run.
pub fn summary(
    scenario: &str,
    algorithm: &str,
    seed: u64,
    params: &Params,
    metrics: &FrontMetrics,
    evaluations: u64,
    seconds: f64,
) -> String {
    let mut s = format!(
        "scenario {scenario}  algorithm {algorithm}  seed {seed}  particles {}  iterations {}\n\
         front: {} solutions, {evaluations} evaluations, {seconds:.3} s\n\
         {:<12}{:>10}{:>10}{:>10}{:>10}\n",
        params.particles, params.iterations, metrics.size, "objective", "min", "max", "mean", "std"
    );
    for (name, o) in nmopso::objective::labels(metrics.objectives.len())
        .iter()
        .zip(&metrics.objectives)
    {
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

/// `nmopso scenarios`: a header and one line per built-in scenario, each
/// column as wide as its widest cell.
fn scenarios() -> Result<()> {
    let mut rows =
        vec![["name", "frame", "terrain", "threats", "start", "goal", ""].map(String::from)];
    for name in BUILTIN_NAMES {
        if let Some(s) = builtin(name) {
            let terrain = match &s.terrain {
                nmopso::scenario::TerrainSpec::Flat { width, length, .. } => {
                    format!("flat {width} x {length} m")
                }
                nmopso::scenario::TerrainSpec::Dem(file) => format!("DEM {file}"),
            };
            let default = if name == BUILTIN_NAMES[0] {
                "(default)"
            } else {
                ""
            };
            rows.push([
                name.to_string(),
                format!("{:?}", s.frame).to_lowercase(),
                terrain,
                s.threats.len().to_string(),
                s.start.shown(),
                s.goal.shown(),
                default.to_string(),
            ]);
        }
    }
    for line in table(&rows) {
        nmopso::say!("{line}");
    }
    Ok(())
}

/// `rows` as lines of left-aligned columns two spaces apart, each as wide
/// as its widest cell (in characters); no trailing spaces.
fn table<const N: usize>(rows: &[[String; N]]) -> Vec<String> {
    let mut widths = [0; N];
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    rows.iter()
        .map(|row| {
            let mut line = String::new();
            for (cell, w) in row.iter().zip(widths) {
                line += &format!("{cell:<w$}  ");
            }
            line.trim_end().to_string()
        })
        .collect()
}

/// What the problem's frame is, for `validate`.
fn frame_description(problem: &Problem) -> String {
    use nmopso::geo::Georef;
    match (problem.frame, problem.georef) {
        (Frame::Grid, _) => "grid (1-based raster column / row; lengths in pixels)".into(),
        (Frame::Local, _) => "local (metres east / north of the origin over flat ground)".into(),
        (Frame::Map, Some(Georef::Map { epsg })) => format!(
            "map (easting / northing in metres, EPSG:{epsg} {})",
            nmopso::geo::crs_name(epsg).unwrap_or_default()
        ),
        (Frame::Geo, Some(Georef::Geo { origin, .. })) => format!(
            "geo (planned in metres east / north of lat {}, lon {}: {})",
            deg(origin.lat),
            deg(origin.lon),
            nmopso::geo::tmerc(origin)
        ),
        (frame, _) => format!("{frame:?}").to_lowercase(),
    }
}

/// `nmopso validate`: load the scenario and describe the problem it makes.
fn validate(args: &ValidateArgs) -> Result<()> {
    let source = Source::load(&args.scenario)?;
    let problem = source.problem(args.data_dir.as_deref(), None)?;
    let b = problem.bounds;
    for warning in source.warnings(&problem) {
        nmopso::note!("warning: {warning}");
    }
    nmopso::say!("scenario {} ({}): valid", problem.name, source.origin);
    nmopso::say!("frame: {}", frame_description(&problem));
    match &problem.terrain {
        Terrain::Raster(r) => describe_raster(args, &source, &problem, r)?,
        Terrain::Flat(h) => nmopso::say!(
            "terrain: flat at {} m, map {} x {} m",
            num(*h),
            num(b.x[1] - b.x[0]),
            num(b.y[1] - b.y[0])
        ),
        Terrain::Dem(dem) => describe_dem(&problem, dem)?,
    }
    describe_mission(&source, &problem)?;
    describe_zones(&source, &problem)
}

/// A frame coordinate or length as `validate` prints it: to 0.01 (a
/// centimetre, or a hundredth of a `grid` pixel), trailing zeros dropped.
fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// A latitude or longitude as `validate` prints it: degrees to 1e-7
/// (about a centimetre).
fn deg(v: f64) -> String {
    format!("{v:.7}")
}

/// `validate`'s no-fly zones, when the scenario names a zone file: how
/// many were read from which file, then one line a zone (kind, name, size
/// and place in the frame).
fn describe_zones(source: &Source, problem: &Problem) -> Result<()> {
    let Some(file) = &source.scenario.no_fly else {
        return Ok(());
    };
    nmopso::say!("no-fly zones: {} (from {file})", problem.zones.len());
    for (i, z) in problem.zones.iter().enumerate() {
        nmopso::say!("  [{i}] {}", z.summary());
    }
    Ok(())
}

/// `validate`'s terrain lines in the `map` and `geo` frames: the DEM file
/// read, and the raster `r` planned over.
fn describe_raster(
    args: &ValidateArgs,
    source: &Source,
    problem: &Problem,
    r: &Raster,
) -> Result<()> {
    let b = problem.bounds;
    if let nmopso::scenario::TerrainSpec::Dem(name) = &source.scenario.terrain {
        let dem = nmopso::terrain::locate(name, args.data_dir.as_deref(), source.dir.as_deref())?;
        let h = dem.header()?;
        let crs = h.epsg.map_or("unknown".to_string(), |e| {
            format!(
                "EPSG:{e} ({})",
                nmopso::geo::crs_name(e).unwrap_or_else(|| "name unknown".into())
            )
        });
        nmopso::say!(
            "terrain: {}, {} x {} cells, CRS {crs}",
            dem.path().display(),
            h.columns,
            h.rows
        );
    }
    let [dx, dy] = r.spacing();
    nmopso::say!(
        "  pixel {dx:.3} x {dy:.3} m{}",
        if problem.frame == Frame::Geo {
            " (the knot lattice's grid in the local frame; the ground is the DEM's own interpolation)"
        } else {
            ""
        }
    );
    nmopso::say!(
        "  planning area x [{:.2}, {:.2}], y [{:.2}, {:.2}] m: {:.0} x {:.0} m, {} x {} samples",
        b.x[0],
        b.x[1],
        b.y[0],
        b.y[1],
        b.x[1] - b.x[0],
        b.y[1] - b.y[0],
        r.columns(),
        r.rows()
    );
    nmopso::say!(
        "  ground {:.1} .. {:.1} m in the area (NoData and heights below 0 read as 0)",
        r.min_height(),
        r.max_height()
    );
    Ok(())
}

/// `validate`'s terrain lines in the `grid` frame: the DEM's size, pixel
/// and CRS, and its heights as planned and as read.
fn describe_dem(problem: &Problem, dem: &Dem) -> Result<()> {
    nmopso::say!("terrain: {}", dem.path().display());
    let (unit, kind) = if dem.geographic() {
        ("degrees", " (geographic)")
    } else {
        ("m", "")
    };
    // Degrees to 1e-8 (about 1 mm), metres as they are.
    let size = |v: f64| {
        if dem.geographic() {
            format!("{v:.8}")
        } else {
            v.to_string()
        }
    };
    nmopso::say!(
        "  size {} x {} cells, pixel {} x {} {unit}, CRS {}{kind}",
        dem.columns(),
        dem.rows(),
        size(dem.pixel_scale()[0]),
        size(dem.pixel_scale()[1]),
        dem.epsg()
            .map_or("unknown".to_string(), |e| format!("EPSG:{e}"))
    );
    if let Some(warning) = grid_warning(problem) {
        nmopso::say!("  warning: {warning}");
    }
    let (low, high) = dem
        .heights()
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    nmopso::say!(
        "  ground {low:.1} .. {high:.1} m as planned (NoData and heights below 0 read as 0)"
    );
    nmopso::say!(
        "  raw heights {:.1} .. {:.1} m, {} NoData cells",
        dem.min_height(),
        dem.max_height(),
        dem.nodata_cells()
    );
    Ok(())
}

/// `validate`'s lines after the terrain: bounds, start and goal, the UAV,
/// the segment limits and the threats. Positions are in the frame, to the
/// centimetre; a `geo` scenario's also as its file gives them, latitude /
/// longitude to 1e-7 degrees.
fn describe_mission(source: &Source, problem: &Problem) -> Result<()> {
    use nmopso::scenario::{Position, ThreatSpec};
    let b = problem.bounds;
    let local = |x: f64, y: f64| format!("x {}, y {}", num(x), num(y));
    let area = nmopso::frames::Rect { x: b.x, y: b.y };
    let geo = match problem.georef {
        Some(nmopso::geo::Georef::Geo { origin, .. }) if problem.frame == Frame::Geo => {
            Some(origin)
        }
        _ => None,
    };
    let xy = format!(
        "x [{}, {}], y [{}, {}]",
        num(b.x[0]),
        num(b.x[1]),
        num(b.y[0]),
        num(b.y[1])
    );
    let bounds = match geo {
        Some(centre) => format!("{} (local {xy} m)", area.describe_geo(centre)),
        None => xy,
    };
    nmopso::say!(
        "bounds: {bounds}, altitude {}..{} m above ground",
        num(b.h[0]),
        num(b.h[1])
    );
    let position = |p: [f64; 3], shown: &Position| match shown {
        Position::LatLon(q) => format!(
            "lat {}, lon {}, {} m above ground (local {})",
            deg(q.lat),
            deg(q.lon),
            num(q.agl),
            local(p[0], p[1])
        ),
        Position::Frame(_) => format!("[{}, {}, {}]", num(p[0]), num(p[1]), num(p[2])),
    };
    let s = &source.scenario;
    nmopso::say!("start {}", position(problem.start, &s.start));
    nmopso::say!("goal {}", position(problem.goal, &s.goal));
    nmopso::say!("nodes {}", problem.nodes);
    nmopso::say!(
        "uav size {}, danger distance {}, segment length {:.3}..{:.3}",
        num(problem.uav_size),
        num(problem.danger_distance),
        problem.r_min,
        problem.r_max
    );
    nmopso::say!("threats: {}", problem.threats.len());
    for (i, t) in problem.threats.iter().enumerate() {
        let at = match s.threats.get(i) {
            Some(ThreatSpec::LatLon(g)) => format!(
                "lat {}, lon {} (local {})",
                deg(g.lat),
                deg(g.lon),
                local(t.x, t.y)
            ),
            _ => local(t.x, t.y),
        };
        nmopso::say!("  [{i}] {at}, radius {}", num(t.radius));
    }
    Ok(())
}
