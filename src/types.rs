//! Plain value types that every layer may use and that use nothing of the
//! crate: points and bounds, the frames, the objective vector, a geographic
//! origin and the georeferencing a front file carries. Everything else
//! imports downward from here (docs/ARCHITECTURE.md, "Layers").

use serde::{Deserialize, Serialize};

/// A point `(x, y, h)`: horizontal position and height above ground.
pub type Point = [f64; 3];

/// Axis-aligned bounds of the horizontal map and of the altitude band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub x: [f64; 2],
    pub y: [f64; 2],
    /// Height above ground, metres.
    pub h: [f64; 2],
}

/// How many objectives every problem has: the length of
/// [`crate::objective::SET`], which is declared with it.
pub const OBJECTIVES: usize = 4;

/// The objective values in the order of [`crate::objective::SET`], all
/// minimised; `inf` marks an infeasible path.
pub type Objectives = [f64; OBJECTIVES];

/// Coordinate frame of a scenario (SPEC section 1, "Frames").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    /// 1-based raster column / row of a DEM, pixel units.
    Grid,
    /// Metres east / north of a geographic origin over flat ground.
    Local,
    /// Easting / northing, metres, in the DEM's projected CRS.
    Map,
    /// Latitude / longitude in the scenario; planned in metres east / north
    /// of the mission's centre (a local transverse Mercator), into which the
    /// DEM is resampled at load.
    Geo,
}

impl Frame {
    /// Whether the frame's lengths are metres and its angles physical
    /// (every frame but `grid`, whose horizontal unit is the DEM's pixel).
    pub fn is_metric(self) -> bool {
        self != Frame::Grid
    }
}

/// Largest map coordinate a front file may hold (frame units), so a
/// scenario holds no threat beyond it either.
pub const MAX_COORDINATE: f64 = 1e9;

/// A geographic origin: WGS84 latitude and longitude, degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    pub lat: f64,
    pub lon: f64,
}

/// What a front file needs to place its frame on the Earth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Georef {
    /// `grid` frame: the DEM's projected CRS and its raster placement.
    Grid {
        /// EPSG code of the DEM's CRS.
        epsg: u32,
        /// Model coordinates (E0, N0) of the outer corner of the first cell.
        tiepoint: [f64; 2],
        /// Cell size (sx, sy), model units.
        pixel_scale: [f64; 2],
    },
    /// `local` frame: metres east / north of a geographic origin.
    Local { origin: Origin },
    /// `map` frame: easting / northing in the DEM's projected CRS.
    Map {
        /// EPSG code of the DEM's CRS.
        epsg: u32,
    },
    /// `geo` frame: metres east / north in the transverse Mercator projection
    /// centred on `origin` (scale 1, WGS84; [`crate::geo::tmerc`]), into which the DEM
    /// was resampled `spacing` metres apart.
    Geo { origin: Origin, spacing: f64 },
}

/// A vertical cylinder of infinite height.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threat {
    pub x: f64,
    pub y: f64,
    pub radius: f64,
}

/// The vertical datum of a DEM's heights (a scenario's `vertical_datum`):
/// which surface its zero is. Heights above the EGM96 or EGM2008 geoid are
/// what aviation calls AMSL; heights above the WGS84 ellipsoid differ from
/// them by the geoid undulation N (tens of metres, -106..+85 m over the Earth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VerticalDatum {
    /// Above the EGM96 geoid (SRTM, most DEMs from NASA and the USGS).
    Egm96,
    /// Above the EGM2008 geoid (Copernicus DEM).
    Egm2008,
    /// Above the WGS84 ellipsoid (GNSS heights, some lidar products).
    Ellipsoid,
}

impl VerticalDatum {
    /// Its name in scenario and front files: `egm96`, `egm2008`, `ellipsoid`.
    pub fn name(self) -> &'static str {
        match self {
            VerticalDatum::Egm96 => "egm96",
            VerticalDatum::Egm2008 => "egm2008",
            VerticalDatum::Ellipsoid => "ellipsoid",
        }
    }

    /// The warning an export with altitudes above sea level (`--alt-frame
    /// amsl`) needs about heights above `datum`: not stated (the altitudes
    /// assume the DEM's heights are above sea level), or the ellipsoid
    /// (MAVLink's global frame is above sea level, so they are off by the
    /// geoid undulation). None for a geoid.
    pub fn amsl_warning(datum: Option<VerticalDatum>) -> Option<String> {
        match datum {
            None => Some(
                "--alt-frame amsl assumes the DEM's heights are above mean sea level, but the scenario does not state its vertical datum (vertical_datum: egm96, egm2008 or ellipsoid); over a DEM above the WGS84 ellipsoid the altitudes would be off by the geoid undulation, tens of metres".into(),
            ),
            Some(VerticalDatum::Ellipsoid) => Some(
                "--alt-frame amsl writes the DEM's heights, which are above the WGS84 ellipsoid (vertical_datum \"ellipsoid\"), where MAVLink's global frame is above mean sea level: the altitudes are off by the geoid undulation, tens of metres; use --alt-frame relative or terrain".into(),
            ),
            Some(_) => None,
        }
    }
}
