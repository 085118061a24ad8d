//! What the output commands share: the formats `nmopso plan` writes, the
//! terrain of a front file found again for `render` and `export`, and the
//! MCAP writer.

use crate::foxglove;
use crate::frames::{self, Ground, Rect};
use crate::front::{FrontFile, write_atomic};
use crate::geo::Georef;
use crate::problem::{Frame, Problem, Terrain};
use crate::run::IterationStatus;
use crate::scenario::TerrainSpec;
use crate::terrain::{self, Dem, DemSource};
use crate::{Error, Result};
use std::path::{Path, PathBuf};

/// What `nmopso plan` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// The front file, JSON (`nmopso-front/1`).
    Json,
    /// An MCAP file for Foxglove: 3D scene, convergence history and the front.
    Mcap,
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Format, String> {
        match s {
            "json" => Ok(Format::Json),
            "mcap" => Ok(Format::Mcap),
            _ => Err(format!("`{s}`: expected json or mcap")),
        }
    }
}

impl Format {
    /// The names `--format` takes.
    pub const NAMES: [&'static str; 2] = ["json", "mcap"];

    /// `--format` if given, else `mcap` for an `--out` ending in `.mcap`, else `json`.
    pub fn resolve(flag: Option<Format>, out: Option<&Path>) -> Format {
        flag.unwrap_or_else(|| match out.and_then(|p| p.extension()) {
            Some(e) if e.eq_ignore_ascii_case("mcap") => Format::Mcap,
            _ => Format::Json,
        })
    }

    /// The default output name of scenario `name`.
    pub fn default_out(self, name: &str) -> PathBuf {
        match self {
            Format::Json => PathBuf::from(format!("{name}.front.json")),
            Format::Mcap => PathBuf::from(format!("{name}.mcap")),
        }
    }
}

/// The terrain a front was planned over: its DEM found again as in planning
/// ([`terrain::locate`]: `--data-dir`, `$NMOPSO_DATA_DIR`, the front file's
/// directory, `./data`, then the copies built into the binary), or its flat
/// ground.
pub fn front_terrain(front: &FrontFile, path: &Path, data_dir: Option<&Path>) -> Result<Terrain> {
    match &front.problem.terrain {
        Some(TerrainSpec::Flat { height, .. }) => Ok(Terrain::Flat(*height)),
        Some(TerrainSpec::Dem(name)) => {
            let dir = path.parent().map(|p| {
                if p.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    p
                }
            });
            let source = terrain::locate(name, data_dir, dir).map_err(|e| match e {
                Error::DemNotFound { .. } => Error::field(
                    path.display().to_string(),
                    "problem.terrain",
                    name,
                    format!(
                        "{e}; pass --data-dir DIR (or set {}) to the directory that holds it",
                        terrain::DATA_DIR_ENV
                    ),
                ),
                e => e,
            })?;
            if let Some(ground) = front_ground(front, path, &source, name)? {
                check_front_area(front, path, &source, &ground)?;
                return Ok(Terrain::Raster(ground.raster));
            }
            let dem = source.read()?;
            check_front_cells(front, path, name, &dem)?;
            Ok(Terrain::Dem(dem))
        }
        None => Err(Error::field(
            path.display().to_string(),
            "problem.terrain",
            "(missing)",
            "the front file does not say what terrain it was planned over; plan it again",
        )),
    }
}

/// The ground of a `map` or `geo` front (the front file at `path`) from
/// the DEM `source` called `name`, over the front's map, as planning made
/// it; none in the `grid` and `local` frames.
fn front_ground(
    front: &FrontFile,
    path: &Path,
    source: &DemSource,
    name: &str,
) -> Result<Option<Ground>> {
    let origin = path.display().to_string();
    let [x, y] = front.problem.map;
    let area = Rect { x, y };
    Ok(match (front.problem.frame, front.problem.georef) {
        (Frame::Grid | Frame::Local, _) => None,
        (Frame::Map, _) => Some(frames::map_ground(source, name, Some(area), &origin)?),
        (
            Frame::Geo,
            Some(Georef::Geo {
                origin: centre,
                spacing,
            }),
        ) => Some(frames::geo_ground(
            source,
            name,
            centre,
            Some(area),
            Some(spacing),
            &origin,
        )?),
        (Frame::Geo, _) => {
            return Err(Error::field(
                origin,
                "problem.georef",
                "(not a geo frame's)",
                "a `geo` front records its frame's origin and spacing; plan it again",
            ));
        }
    })
}

/// The `ground` found again covers the front's planning area (to 1e-6 of
/// its size): else the DEM found is not the one planned over.
fn check_front_area(
    front: &FrontFile,
    path: &Path,
    source: &DemSource,
    ground: &Ground,
) -> Result<()> {
    let [x, y] = front.problem.map;
    let got = ground.area();
    let off = (0..2)
        .map(|k| (got.x[k] - x[k]).abs().max((got.y[k] - y[k]).abs()))
        .fold(0.0, f64::max);
    if off > 1e-6 * (1.0 + x[1].abs().max(y[1].abs())) {
        return Err(Error::field(
            path.display().to_string(),
            "problem.map",
            format!("{:?}", front.problem.map),
            format!(
                "the DEM found ({}) gives the planning area {}, not the front's",
                source.path().display(),
                got.describe()
            ),
        ));
    }
    Ok(())
}

/// A `grid` front's DEM found again (`name`) has as many cells as the
/// front's map: else it is not the one planned over.
fn check_front_cells(front: &FrontFile, path: &Path, name: &str, dem: &Dem) -> Result<()> {
    let [[_, x1], [_, y1]] = front.problem.map;
    if (dem.columns() as f64, dem.rows() as f64) != (x1, y1) {
        return Err(Error::field(
            path.display().to_string(),
            "problem.terrain.dem",
            name,
            format!(
                "the DEM found ({}) is {} x {} cells, but the front's map is {x1} x {y1}",
                dem.path().display(),
                dem.columns(),
                dem.rows()
            ),
        ));
    }
    Ok(())
}

/// Write the MCAP file of a finished plan, the picked path highlighted.
pub fn write_mcap(
    front: &FrontFile,
    problem: &Problem,
    history: &[IterationStatus],
    picked: usize,
    out: &Path,
) -> Result<()> {
    let bytes = foxglove::mcap(front, problem, history, picked, out)?;
    write_atomic(out, &bytes)
}
