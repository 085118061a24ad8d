//! `nmopso export` and `nmopso render`: read a front file, pick a path,
//! build every output in memory, then write them.

use super::args::{PickArg, names};
use super::simulate::ModelArgs;
use clap::Args;
use nmopso::export::{AltFrame, End, Mission, Step, clearance_verdict, geojson, uav_size_m};
use nmopso::front::{FrontFile, check_writable, write_all_atomic};
use nmopso::outputs::front_terrain;
use nmopso::render::{Scene, render_all};
use nmopso::types::VerticalDatum;
use nmopso::{Error, Result};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct ExportArgs {
    /// A front file written by `nmopso plan`.
    pub front: PathBuf,
    /// Mission file of the picked path: `.plan` (QGroundControl) or
    /// `.waypoints` (Mission Planner / ArduPilot, QGC WPL 110).
    #[arg(long, value_name = "FILE")]
    pub mission: Option<PathBuf>,
    /// Altitude reference of the mission items.
    #[arg(long, default_value = "amsl", value_parser = names::<AltFrame>(&AltFrame::NAMES))]
    pub alt_frame: AltFrame,
    /// Mission item after the last waypoint: land at the goal, return to
    /// launch, or none.
    #[arg(long, default_value = "land", value_parser = names::<End>(&End::NAMES))]
    pub end: End,
    /// GeoJSON FeatureCollection of the whole front, threats, start and goal.
    #[arg(long, value_name = "FILE")]
    pub geojson: Option<PathBuf>,
    #[command(flatten)]
    pub pick: PickArg,
    /// Export the picked path even if it comes closer to the ground than
    /// the UAV size (refused otherwise), and say nothing if it leaves the
    /// altitude band between its waypoints (a warning otherwise); export
    /// it, with a warning, even if its simulated flight breaks a clearance
    /// the planned path keeps.
    #[arg(long)]
    pub force: bool,
    /// The flight model the picked path is simulated with before it is
    /// exported (as `nmopso simulate`).
    #[command(flatten)]
    pub model: ModelArgs,
    /// Directory searched first for the front's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
    /// Print nothing but errors and the altitude band warning.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// A front file written by `nmopso plan`.
    pub front: PathBuf,
    /// Directory for the pictures.
    #[arg(long, default_value = ".")]
    pub out_dir: PathBuf,
    /// Also write SVG files.
    #[arg(long)]
    pub svg: bool,
    /// Directory searched first for the front's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
    #[command(flatten)]
    pub pick: PickArg,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
}

/// Mission file kinds, by extension.
enum MissionKind {
    QgcPlan,
    Wpl,
}

fn mission_kind(path: &Path) -> Result<MissionKind> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("plan") => Ok(MissionKind::QgcPlan),
        Some(e) if e.eq_ignore_ascii_case("waypoints") => Ok(MissionKind::Wpl),
        _ => Err(Error::field(
            "command line",
            "--mission",
            path.display(),
            "the file name must end in .plan (QGroundControl) or .waypoints (Mission Planner)",
        )),
    }
}

fn to_json(v: &serde_json::Value, path: &Path) -> Result<Vec<u8>> {
    serde_json::to_vec_pretty(v).map_err(|e| Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(e),
    })
}

/// Where `path` leads: symbolic links followed, the directory made
/// absolute, so `x.plan`, `./x.plan` and a link to it are one place. None
/// for a character device (`/dev/null`), which may take several outputs.
fn place(path: &Path) -> Option<PathBuf> {
    use std::os::unix::fs::FileTypeExt as _;
    let mut path = path.to_path_buf();
    // Linux's own limit on links followed in one lookup.
    for _ in 0..40 {
        match std::fs::symlink_metadata(&path) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let Ok(link) = std::fs::read_link(&path) else {
                    break;
                };
                path = path.parent().map_or(link.clone(), |dir| dir.join(&link));
            }
            Ok(meta) if meta.file_type().is_char_device() => return None,
            _ => break,
        }
    }
    if let Ok(full) = std::fs::canonicalize(&path) {
        return Some(full);
    }
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    Some(path.file_name().map_or(dir.clone(), |name| dir.join(name)))
}

/// Refuse, before anything is read or written, two of `files` (the flag
/// and its path) that are one file under different spellings: the second
/// output would replace the first, or an output the front it is made from.
fn distinct_targets(files: &[(&str, Option<&Path>)]) -> Result<()> {
    let named: Vec<(&str, &Path, Option<PathBuf>)> = files
        .iter()
        .filter_map(|&(flag, path)| path.map(|p| (flag, p, place(p))))
        .collect();
    for (i, (flag_a, path_a, place_a)) in named.iter().enumerate() {
        for (flag_b, path_b, place_b) in &named[i + 1..] {
            if place_a.is_some() && place_a == place_b {
                return Err(Error::field(
                    "command line",
                    format!("{flag_a} and {flag_b}"),
                    format!("{} and {}", path_a.display(), path_b.display()),
                    "name one file; give each output a file of its own",
                ));
            }
        }
    }
    Ok(())
}

/// `nmopso export`.
pub fn export(args: &ExportArgs) -> Result<()> {
    if args.mission.is_none() && args.geojson.is_none() {
        return Err(Error::field(
            "command line",
            "export",
            args.front.display(),
            "nothing to write: give --mission FILE and / or --geojson FILE",
        ));
    }
    let kind = args.mission.as_deref().map(mission_kind).transpose()?;
    distinct_targets(&[
        ("the front file", Some(args.front.as_path())),
        ("--mission", args.mission.as_deref()),
        ("--geojson", args.geojson.as_deref()),
    ])?;
    let front = FrontFile::read(&args.front)?;
    let origin = args.front.display().to_string();
    let picked = args.pick.pick.choose(&front, &origin)?;
    if !args.force
        && let Some(warning) = clearance_verdict(&front, picked, &origin)?
    {
        nmopso::note!("warning: {warning}");
    }
    fly_before_export(args, &front, picked, &origin)?;
    // Build everything first, then write: no file unless all of them can be made.
    let mut outputs = Vec::new();
    let mut frame_line = None;
    // The mission's warnings wait for the files to be written, so that a
    // write that fails prints its error line alone.
    let mut warnings = Vec::new();
    if let (Some(path), Some(kind)) = (&args.mission, kind) {
        let mission = Mission::new(&front, picked, args.alt_frame, args.end, &origin)?;
        frame_line = Some(alt_frame_line(&mission));
        warnings.extend(mission.warnings.iter().cloned());
        let bytes = match kind {
            MissionKind::QgcPlan => to_json(&mission.qgc_plan(), path)?,
            MissionKind::Wpl => mission.wpl().into_bytes(),
        };
        outputs.push((path, bytes));
    }
    if let Some(path) = &args.geojson {
        outputs.push((path, to_json(&geojson(&front, picked, &origin)?, path)?));
    }
    for (path, _) in &outputs {
        check_writable(path)?;
    }
    // All outputs or none.
    let all: Vec<(&Path, &[u8])> = outputs
        .iter()
        .map(|(p, b)| (p.as_path(), b.as_slice()))
        .collect();
    write_all_atomic(&all)?;
    for warning in &warnings {
        nmopso::note!("warning: {warning}");
    }
    if !args.quiet {
        nmopso::say!("{}", args.pick.pick.describe(&front, picked));
        if let Some(line) = frame_line {
            nmopso::say!("{line}");
        }
        for (path, _) in &outputs {
            nmopso::say!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// Simulate the picked path: refuse it (without `--force`) if the flown
/// trajectory breaks a clearance the planned one keeps, warn if it leaves
/// the band the planned one keeps.
fn fly_before_export(
    args: &ExportArgs,
    front: &FrontFile,
    picked: usize,
    origin: &str,
) -> Result<()> {
    let model = args.model.model()?;
    let terrain = front_terrain(front, &args.front, args.data_dir.as_deref())?;
    let report = nmopso::simulate::simulate(front, picked, &terrain, &model)?;
    let verdict = nmopso::simulate::verdict(front, &report, uav_size_m(front), &terrain);
    if !args.force && !verdict.refuse.is_empty() {
        return Err(Error::field(
            origin,
            format!("solutions[{picked}]"),
            format!("flown with the {} model", model.vehicle.name()),
            format!(
                "{}; pick another path, plan again or change the model's flags, or pass --force to export it anyway",
                verdict.refuse.join("; ")
            ),
        ));
    }
    for line in verdict.refuse.iter().chain(&verdict.warn) {
        nmopso::note!("warning: {origin}: solutions[{picked}]: {line}");
    }
    Ok(())
}

/// What the mission's altitudes mean and what the vehicle flies between
/// its waypoints, in one line (docs/outputs.md, "What the vehicle flies
/// between two waypoints").
fn alt_frame_line(mission: &Mission) -> String {
    const STRAIGHT: &str =
        "between waypoints the vehicle flies the straight segment the planner checked";
    match mission.frame {
        AltFrame::Amsl => {
            let above = match mission.datum {
                None => "heights above sea level".to_string(),
                Some(d @ (VerticalDatum::Egm96 | VerticalDatum::Egm2008)) => format!(
                    "heights above sea level (the {} geoid, the DEM's datum)",
                    d.name().to_uppercase()
                ),
                Some(VerticalDatum::Ellipsoid) => {
                    "heights above the WGS84 ellipsoid (the DEM's datum), not sea level".to_string()
                }
            };
            format!("--alt-frame amsl: {above}; {STRAIGHT}")
        }
        AltFrame::Relative => {
            let land = mission.steps.iter().find_map(|s| match s {
                Step::Land(item) => Some(item.alt),
                _ => None,
            });
            let below = match land {
                // Below home by what rounds to at least 0.1 m.
                Some(alt) if alt <= -0.05 => format!(
                    "; the LAND item is at {alt:.1} m, the goal's ground being {:.1} m below home",
                    -alt
                ),
                _ => String::new(),
            };
            format!(
                "--alt-frame relative: heights relative to home, the ground at the start; {STRAIGHT}{below}"
            )
        }
        AltFrame::Terrain => "--alt-frame terrain: heights above the autopilot's own terrain data; \
             between waypoints the vehicle follows its terrain data, not the straight segment the planner checked"
            .to_string(),
    }
}

/// `nmopso render`.
pub fn render(args: &RenderArgs) -> Result<()> {
    let front = FrontFile::read(&args.front)?;
    let origin = args.front.display().to_string();
    let picked = args.pick.pick.choose(&front, &origin)?;
    let terrain = front_terrain(&front, &args.front, args.data_dir.as_deref())?;
    let scene = Scene {
        front: &front,
        terrain: &terrain,
        picked,
    };
    let written = render_all(&scene, &args.out_dir, args.svg)?;
    if !args.quiet {
        nmopso::say!("{}", args.pick.pick.describe(&front, picked));
        for path in written {
            nmopso::say!("wrote {}", path.display());
        }
    }
    Ok(())
}
