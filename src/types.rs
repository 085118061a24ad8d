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

/// Most objectives a problem may have: the paper's F1..F4 and the flight
/// time F5 ([`crate::objective::ALL`]).
pub const MAX_OBJECTIVES: usize = 5;

/// The objective values of a path, all minimised, in the order of its
/// problem's objective set ([`crate::objective::set`]); `inf` marks an
/// infeasible path. It reads as a slice of its `len` values. The slots past
/// `len` hold 0, so that comparisons over all [`MAX_OBJECTIVES`] slots (a
/// loop of fixed length, [`Objectives::slots`]) give the same answer as over
/// the set's own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objectives {
    values: [f64; MAX_OBJECTIVES],
    len: u8,
}

impl Objectives {
    /// `len` objectives, each `value`.
    ///
    /// # Panics
    /// If `len` exceeds [`MAX_OBJECTIVES`] (an objective set never does).
    #[inline]
    pub fn filled(len: usize, value: f64) -> Objectives {
        assert!(len <= MAX_OBJECTIVES, "{len} objectives");
        let mut values = [0.0; MAX_OBJECTIVES];
        values[..len].fill(value);
        Objectives {
            values,
            len: len as u8,
        }
    }

    /// The objectives `values`, in order.
    ///
    /// # Panics
    /// If there are more than [`MAX_OBJECTIVES`].
    #[inline]
    pub fn new(values: &[f64]) -> Objectives {
        let mut f = Objectives::filled(values.len(), 0.0);
        f.copy_from_slice(values);
        f
    }

    /// Every slot, those past the set's own holding 0.
    #[inline]
    pub fn slots(&self) -> &[f64; MAX_OBJECTIVES] {
        &self.values
    }
}

impl<const N: usize> From<[f64; N]> for Objectives {
    #[inline]
    fn from(values: [f64; N]) -> Objectives {
        Objectives::new(&values)
    }
}

impl std::ops::Deref for Objectives {
    type Target = [f64];
    #[inline]
    fn deref(&self) -> &[f64] {
        &self.values[..self.len as usize]
    }
}

impl std::ops::DerefMut for Objectives {
    #[inline]
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.values[..self.len as usize]
    }
}

impl<'a> IntoIterator for &'a Objectives {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl AsRef<[f64]> for Objectives {
    fn as_ref(&self) -> &[f64] {
        self
    }
}

impl Serialize for Objectives {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        (**self).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Objectives {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Objectives, D::Error> {
        let values = Vec::<f64>::deserialize(d)?;
        if !(1..=MAX_OBJECTIVES).contains(&values.len()) {
            return Err(serde::de::Error::invalid_length(
                values.len(),
                &"1 to 5 objective values",
            ));
        }
        Ok(Objectives::new(&values))
    }
}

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
