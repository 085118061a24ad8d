//! `nmopso scenarios`: list the built-in scenarios, or with `generate`
//! write one of the generated scenarios of [`nmopso::compare::generate`]
//! (the out-of-sample set of docs/RESULTS.md) or of a harder class of
//! [`nmopso::compare::classes`] as a scenario file, with the DEM and zone
//! files it names beside it.

use clap::{Args, Subcommand};
use nmopso::compare::classes::{self, Class, ClassFrame, Heights, Options};
use nmopso::corridor;
use nmopso::front::{write_all_atomic, write_atomic};
use nmopso::params::Params;
use nmopso::problem::TerrainCheck;
use nmopso::scenario::Source;
use nmopso::{Error, Result};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct ScenariosArgs {
    #[command(subcommand)]
    pub command: Option<ScenariosCommand>,
}

#[derive(Debug, Subcommand)]
pub enum ScenariosCommand {
    /// Write generated scenario K as a scenario file that `plan`,
    /// `validate` and `evaluate` read: class christmas (the default,
    /// `generated-K`: seeded threats on a Christmas Island DEM, start and
    /// goal near opposite corners) or rugged (`generated-rugged-K`: a
    /// 900 x 900 fractal terrain of its own, written beside the file).
    Generate(GenerateArgs),
}

#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// The scenario's seed K: the same K and options give the same files.
    #[arg(long, value_parser = super::args::parse_seed, allow_hyphen_values = true)]
    pub seed: u64,
    /// christmas: 6 to 9 threats of radius 40..80 on a Christmas Island
    /// DEM, grid frame. rugged: threats of radius 60..90 cells over a
    /// 900 x 900 fractal terrain (30 m cells, WGS 84 / UTM 33N) written as
    /// `generated-rugged-K.tif` beside the scenario; needs --out.
    #[arg(long, default_value = "christmas", value_parser = parse_class)]
    pub class: Class,
    /// Threat count [default: drawn 6 to 9 for christmas, 15 for rugged].
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub threats: Option<usize>,
    /// Start and goal heights above ground, metres, or `random` (each
    /// uniform in the band, 5 % of its width in from either edge)
    /// [default: the band's middle].
    #[arg(long, value_name = "A,B|random", value_parser = parse_heights, allow_hyphen_values = true)]
    pub heights: Option<Heights>,
    /// The altitude band, metres above ground (operators fly 30,120).
    #[arg(
        long,
        value_name = "LO,HI",
        value_parser = parse_band,
        default_value = "100,200",
        allow_hyphen_values = true
    )]
    pub band: [f64; 2],
    /// No-fly zones (rugged only): circles and polygons in a GeoJSON file
    /// beside the scenario, clear of start and goal; puts the scenario in
    /// the map frame.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 0,
        allow_hyphen_values = true
    )]
    pub zones: usize,
    /// The rugged terrain's relief, highest minus lowest cell, metres
    /// [default: 1200].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub relief: Option<f64>,
    /// The rugged scenario's frame: grid (pixels, the paper's) or map
    /// (metres in the terrain's UTM zone; every length 30 times the grid
    /// one's) [default: map with --zones, else grid].
    #[arg(long, value_parser = parse_frame)]
    pub frame: Option<ClassFrame>,
    /// Where the altitude band is checked: nodes (the paper's model) or
    /// segments (every point the aircraft flies).
    #[arg(long, default_value = "nodes", value_parser = parse_check)]
    pub check: TerrainCheck,
    /// Write the scenario here instead of stdout (required for rugged); its
    /// DEM and zones go in the same directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// After writing, load the scenario as `plan` would and run the
    /// corridor search (a lattice A*, default parameters) on it; print one
    /// line on stdout, `solvable: ...` or `not found: ...` (with the
    /// constraint that binds). Exit 0 either way. Needs --out.
    #[arg(long)]
    pub certify: bool,
}

fn parse_class(s: &str) -> std::result::Result<Class, String> {
    s.parse()
}

fn parse_frame(s: &str) -> std::result::Result<ClassFrame, String> {
    match s {
        "grid" => Ok(ClassFrame::Grid),
        "map" => Ok(ClassFrame::Map),
        _ => Err(format!("`{s}`: unknown frame; valid: grid, map")),
    }
}

fn parse_check(s: &str) -> std::result::Result<TerrainCheck, String> {
    match s {
        "nodes" => Ok(TerrainCheck::Nodes),
        "segments" => Ok(TerrainCheck::Segments),
        _ => Err(format!(
            "`{s}`: unknown terrain check; valid: nodes, segments"
        )),
    }
}

/// `A,B`: two finite numbers.
fn parse_pair(s: &str) -> std::result::Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [a, b] = parts[..] else {
        return Err(format!("`{s}`: need two numbers, A,B"));
    };
    let number = |t: &str| match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("`{t}` in `{s}` is not a finite number")),
    };
    Ok([number(a)?, number(b)?])
}

fn parse_band(s: &str) -> std::result::Result<[f64; 2], String> {
    let [lo, hi] = parse_pair(s)?;
    if !(lo >= 0.0 && lo < hi) {
        return Err(format!("`{s}`: need 0 <= LO < HI, metres above ground"));
    }
    Ok([lo, hi])
}

fn parse_heights(s: &str) -> std::result::Result<Heights, String> {
    if s == "random" {
        return Ok(Heights::Random);
    }
    parse_pair(s)
        .map(Heights::At)
        .map_err(|e| format!("{e}, or `random`"))
}

impl GenerateArgs {
    fn options(&self) -> Options {
        Options {
            class: self.class,
            threats: self.threats,
            heights: self.heights.unwrap_or(Heights::Middle),
            band: self.band,
            zones: self.zones,
            relief: self.relief,
            frame: self.frame,
            check: self.check,
        }
    }
}

pub fn run(args: &ScenariosArgs) -> Result<()> {
    match &args.command {
        None => super::scenarios(),
        Some(ScenariosCommand::Generate(g)) => write(g),
    }
}

fn scenario_text(scenario: &nmopso::scenario::Scenario, seed: u64) -> Result<String> {
    let origin = format!("generated scenario {seed}");
    serde_json::to_string_pretty(scenario)
        .map(|t| t + "\n")
        .map_err(|e| Error::json(&origin, &e))
}

/// The directory `out` is in (`.` for a bare file name).
fn directory(out: &Path) -> PathBuf {
    match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn write(args: &GenerateArgs) -> Result<()> {
    let options = args.options();
    options.check()?;
    let writes_files = options.class == Class::Rugged;
    let out = match &args.out {
        Some(out) => Some(out),
        None if args.certify => {
            return Err(Error::field(
                "command line",
                "--out",
                "(none)",
                "--certify searches the written scenario; give --out FILE",
            ));
        }
        None if writes_files => {
            return Err(Error::field(
                "command line",
                "--out",
                "(none)",
                format!(
                    "class {} writes its DEM{} beside the scenario file; give --out FILE",
                    options.class.name(),
                    if options.zones > 0 { " and zones" } else { "" }
                ),
            ));
        }
        None => None,
    };
    let generated = classes::generate(args.seed, &options)?;
    let text = scenario_text(&generated.scenario, args.seed)?;
    let Some(out) = out else {
        nmopso::say!("{}", text.trim_end());
        return Ok(());
    };
    if generated.files.is_empty() {
        write_atomic(out, text.as_bytes())?;
    } else {
        write_with_files(out, &text, &generated.files)?;
    }
    if args.certify {
        certify(out, generated.scenario)?;
    }
    Ok(())
}

/// The scenario at `out`, as written, through the corridor search: one
/// line on stdout.
fn certify(out: &Path, scenario: nmopso::scenario::Scenario) -> Result<()> {
    let source = Source {
        scenario,
        origin: out.display().to_string(),
        dir: Some(directory(out)),
    };
    let problem = source.problem(None, None)?;
    let report = corridor::search(&problem, &Params::default());
    nmopso::say!("{}", report.describe());
    Ok(())
}

/// The scenario text at `out` and `files` in its directory, all or none.
fn write_with_files(out: &Path, text: &str, files: &[(String, Vec<u8>)]) -> Result<()> {
    let dir = directory(out);
    if let Some((name, _)) = files
        .iter()
        .find(|(name, _)| out.file_name() == Some(name.as_ref()))
    {
        return Err(Error::field(
            "command line",
            "--out",
            out.display(),
            format!(
                "is the name of the scenario's own {name}, written beside it; name the scenario file otherwise"
            ),
        ));
    }
    let paths: Vec<PathBuf> = files.iter().map(|(n, _)| dir.join(n)).collect();
    let mut outputs: Vec<(&Path, &[u8])> = vec![(out, text.as_bytes())];
    outputs.extend(
        paths
            .iter()
            .zip(files)
            .map(|(p, (_, bytes))| (p.as_path(), bytes.as_slice())),
    );
    write_all_atomic(&outputs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_and_heights_parse_or_say_why() {
        assert_eq!(parse_pair("30,120"), Ok([30.0, 120.0]));
        assert_eq!(parse_pair(" 30 , 120.5 "), Ok([30.0, 120.5]));
        assert!(parse_pair("30").unwrap_err().contains("need two numbers"));
        assert!(parse_pair("30,1,2").is_err());
        assert!(parse_pair("30,nan").unwrap_err().contains("`nan`"));
        assert!(parse_band("120,30").unwrap_err().contains("LO < HI"));
        assert!(parse_band("-5,30").is_err());
        assert_eq!(parse_heights("random"), Ok(Heights::Random));
        assert_eq!(parse_heights("40,60"), Ok(Heights::At([40.0, 60.0])));
        assert!(parse_heights("high").unwrap_err().contains("or `random`"));
    }

    #[test]
    fn a_bare_file_name_is_in_the_current_directory() {
        assert_eq!(directory(Path::new("a.json")), PathBuf::from("."));
        assert_eq!(directory(Path::new("d/a.json")), PathBuf::from("d"));
    }
}
