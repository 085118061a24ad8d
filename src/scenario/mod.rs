//! Scenario files (JSON, SPEC section 5), the five built-in scenarios (SPEC
//! sections 3 and 4), and their validation into a [`Problem`]. Every error
//! names the file (or built-in), the field and the value at fault.

use crate::frames::{self, Rect};
use crate::geo::{Geo, Georef};
use crate::path::Bounds;
use crate::problem::{Frame, Problem, Spec, Terrain, TerrainCheck, Threat};
use crate::terrain;
pub use crate::types::{Origin, VerticalDatum};
use crate::zones::{self, Zone};
use crate::{Error, Result};
use builtins::BUILT_IN_ZONES;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use validate::{
    MapArea, Placed, area_warnings, check_finite, check_lat_lon, check_name_and_origin, frame_name,
    frame_position, lat_lon_position, validate_common,
};

mod builtins;
pub use builtins::{BUILTIN_NAMES, builtin};
mod validate;

/// A scenario as written in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    pub frame: Frame,
    /// Geographic origin of a `local` frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Origin>,
    pub terrain: TerrainSpec,
    /// `[x, y, height above ground]`, or `{"lat", "lon", "agl"}` in `geo`.
    pub start: Position,
    /// `[x, y, height above ground]`, or `{"lat", "lon", "agl"}` in `geo`.
    pub goal: Position,
    pub altitude: Altitude,
    pub uav: Uav,
    /// `{"x", "y", "radius"}`, or `{"lat", "lon", "radius"}` in `geo`.
    pub threats: Vec<ThreatSpec>,
    /// The planning area of a `map` or `geo` scenario (default: the whole
    /// DEM).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area: Option<AreaSpec>,
    /// No-fly zones of a `map` or `geo` scenario: a GeoJSON FeatureCollection
    /// in longitude / latitude, the path relative to the scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_fly: Option<String>,
    /// Interior path nodes, n.
    pub nodes: usize,
    /// Where the altitude band is checked: along the segments (the default)
    /// or at the nodes only (the paper's model).
    #[serde(default, skip_serializing_if = "TerrainCheck::is_default")]
    pub terrain_check: TerrainCheck,
    /// The objectives planned, by key: the paper's `["F1", "F2", "F3",
    /// "F4"]` (the default) or those and `"F5"`, the flight time at
    /// `uav.speeds` (metric frames only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objectives: Option<Vec<String>>,
    /// The vertical datum of the DEM's heights (`egm96`, `egm2008`,
    /// `ellipsoid`): what zones' AMSL and WGS84 limits and AMSL exports
    /// are placed by. Not stated: AMSL limits are taken as DEM heights.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_datum: Option<VerticalDatum>,
}

/// A start or goal: `[x, y, agl]` in the frame, or latitude / longitude
/// (degrees, WGS84) and height above ground in `geo`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Position {
    Frame([f64; 3]),
    LatLon(LatLonAgl),
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatLonAgl {
    pub lat: f64,
    pub lon: f64,
    pub agl: f64,
}

/// A threat: a cylinder in the frame, or centred on a latitude / longitude
/// in `geo`; the radius is in frame units (metres in `map` and `geo`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ThreatSpec {
    Frame(Threat),
    LatLon(LatLonRadius),
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatLonRadius {
    pub lat: f64,
    pub lon: f64,
    pub radius: f64,
}

/// One of two shapes, told apart by whether the JSON value is an array or an
/// object with key `lat`, so a mistake is reported in the shape meant
/// (serde's untagged enums say only "did not match any variant").
fn either<'de, D, A, B, T>(
    d: D,
    frame: fn(A) -> T,
    lat_lon: fn(B) -> T,
    frame_is_array: bool,
    shapes: (&str, &str),
) -> std::result::Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
    A: serde::de::DeserializeOwned,
    B: serde::de::DeserializeOwned,
{
    use serde::de::Error as _;
    let v = serde_json::Value::deserialize(d)?;
    let is_lat_lon = v.get("lat").is_some() || v.get("lon").is_some();
    let is_frame = if frame_is_array {
        v.is_array()
    } else {
        v.is_object() && !is_lat_lon
    };
    if is_frame {
        serde_json::from_value(v)
            .map(frame)
            .map_err(|e| D::Error::custom(format!("expected {}: {e}", shapes.0)))
    } else if is_lat_lon && v.is_object() {
        serde_json::from_value(v)
            .map(lat_lon)
            .map_err(|e| D::Error::custom(format!("expected {}: {e}", shapes.1)))
    } else {
        Err(D::Error::custom(format!(
            "expected {} or {}, found {}",
            shapes.0,
            shapes.1,
            v.to_string().chars().take(80).collect::<String>()
        )))
    }
}

impl<'de> Deserialize<'de> for Position {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        either(
            d,
            Position::Frame,
            Position::LatLon,
            true,
            ("[x, y, agl]", "{\"lat\", \"lon\", \"agl\"}"),
        )
    }
}

impl<'de> Deserialize<'de> for ThreatSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        either(
            d,
            ThreatSpec::Frame,
            ThreatSpec::LatLon,
            false,
            (
                "{\"x\", \"y\", \"radius\"}",
                "{\"lat\", \"lon\", \"radius\"}",
            ),
        )
    }
}

impl Position {
    /// The same position at height `agl` above ground.
    pub fn with_agl(self, agl: f64) -> Position {
        match self {
            Position::Frame([x, y, _]) => Position::Frame([x, y, agl]),
            Position::LatLon(p) => Position::LatLon(LatLonAgl { agl, ..p }),
        }
    }

    /// The position as a scenario writes it, for messages.
    pub fn shown(&self) -> String {
        match self {
            Position::Frame([x, y, h]) => format!("[{x}, {y}, {h}]"),
            Position::LatLon(p) => format!("{{lat {}, lon {}, agl {}}}", p.lat, p.lon, p.agl),
        }
    }
}

/// `"area": {"margin": M}`: the bounding box of start and goal grown by M
/// metres on every side, clipped to the DEM.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AreaSpec {
    pub margin: f64,
}

/// Flat ground of a `local` scenario, or a DEM file of a `grid` one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", try_from = "TerrainFields")]
pub enum TerrainSpec {
    Flat {
        height: f64,
        width: f64,
        length: f64,
    },
    Dem(String),
}

/// `terrain` as written: one of its keys, and nothing else, so an unknown
/// key is named in the error (serde's enum reader says only "expected value").
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TerrainFields {
    flat: Option<FlatFields>,
    dem: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FlatFields {
    height: f64,
    width: f64,
    length: f64,
}

impl TryFrom<TerrainFields> for TerrainSpec {
    type Error = String;
    fn try_from(t: TerrainFields) -> std::result::Result<TerrainSpec, String> {
        match (t.flat, t.dem) {
            (Some(f), None) => Ok(TerrainSpec::Flat {
                height: f.height,
                width: f.width,
                length: f.length,
            }),
            (None, Some(dem)) => Ok(TerrainSpec::Dem(dem)),
            _ => Err("`terrain` takes exactly one of `flat` or `dem`".to_string()),
        }
    }
}

/// The altitude band, metres above ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Altitude {
    pub min: f64,
    pub max: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uav {
    /// UAV size D, frame units.
    pub size: f64,
    /// Danger distance S, frame units.
    pub danger_distance: f64,
    /// The speeds the flight time F5 times a path at (default: ArduPilot
    /// Copter's); only with F5 among the `objectives`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speeds: Option<crate::objective::time::Speeds>,
}

/// A scenario together with where it came from.
#[derive(Debug, Clone)]
pub struct Source {
    pub scenario: Scenario,
    /// The file path, or `built-in <name>`, for error messages.
    pub origin: String,
    /// The file's directory, searched for its DEM.
    pub dir: Option<PathBuf>,
}

impl Source {
    /// Load `arg`: an existing file path, else a built-in name.
    pub fn load(arg: &str) -> Result<Source> {
        let path = Path::new(arg);
        if !path.exists()
            && let Some(scenario) = builtin(arg)
        {
            return Ok(Source {
                scenario,
                origin: format!("built-in {arg}"),
                dir: None,
            });
        }
        let text = crate::input::read(path, crate::input::Kind::Scenario).map_err(|source| {
            Error::Read {
                path: path.to_path_buf(),
                source: if source.kind() == std::io::ErrorKind::NotFound {
                    std::io::Error::new(
                        source.kind(),
                        format!(
                            "no such file, and not a built-in scenario ({})",
                            BUILTIN_NAMES.join(", ")
                        ),
                    )
                } else {
                    source
                },
            }
        })?;
        let scenario: Scenario = serde_json::from_str(&text).map_err(|e| Error::json(path, &e))?;
        let dir = path.parent().map(|p| {
            if p.as_os_str().is_empty() {
                PathBuf::from(".")
            } else {
                p.to_path_buf()
            }
        });
        Ok(Source {
            scenario,
            origin: path.display().to_string(),
            dir,
        })
    }

    /// Validate the scenario, load its terrain, and build the problem.
    /// `nodes` overrides the scenario's node count.
    pub fn problem(&self, data_dir: Option<&Path>, nodes: Option<usize>) -> Result<Problem> {
        let s = &self.scenario;
        let o = self.origin.as_str();
        check_name_and_origin(s, o)?;
        // Before the threats are put in the frame, one by one.
        crate::params::check_threat_count(s.threats.len(), o, "threats")?;
        let mut placed = self.place(data_dir)?;
        placed.zones = self.zones(placed.georef)?;
        validate_common(s, o, &placed, nodes)?;
        let bounds = Bounds {
            x: placed.area.x,
            y: placed.area.y,
            h: [s.altitude.min, s.altitude.max],
        };
        let problem = Problem::new(Spec {
            name: s.name.clone(),
            frame: s.frame,
            terrain: placed.terrain,
            threats: placed.threats,
            start: placed.start,
            goal: placed.goal,
            bounds,
            nodes: nodes.unwrap_or(s.nodes),
            uav_size: s.uav.size,
            danger_distance: s.uav.danger_distance,
        })
        .with_terrain_check(s.terrain_check)
        .with_zones(placed.zones)
        .with_vertical_datum(s.vertical_datum);
        let problem = match validate::objective_count(s, o)? {
            crate::objective::PAPER => problem,
            _ => problem.with_flight_time(s.uav.speeds.unwrap_or_default()),
        };
        Ok(match placed.georef {
            Some(g) => problem.with_georef(g),
            None => problem,
        })
    }

    /// What the scenario holds that `problem` (which [`Source::problem`]
    /// made of it) accepts but the user may not mean, one line each for a
    /// `warning:`: every threat whose circle does not touch the planning
    /// area, named with the area in the frame's own coordinates.
    pub fn warnings(&self, problem: &Problem) -> Vec<String> {
        let area = Rect {
            x: problem.bounds.x,
            y: problem.bounds.y,
        };
        let map = MapArea::of(self.scenario.frame, area, problem.georef);
        area_warnings(&self.scenario, &self.origin, &map, &problem.threats)
    }

    /// The scenario's no-fly zones in its frame, which `georef` places on
    /// the Earth; none without `no_fly`.
    fn zones(&self, georef: Option<Georef>) -> Result<Vec<Zone>> {
        let s = &self.scenario;
        let o = self.origin.as_str();
        let Some(name) = &s.no_fly else {
            return Ok(Vec::new());
        };
        let Some(georef) = georef.filter(|_| matches!(s.frame, Frame::Map | Frame::Geo)) else {
            return Err(Error::field(
                o,
                "no_fly",
                format!("{name:?}"),
                "no-fly zones are for the `map` and `geo` frames",
            ));
        };
        let geo = Geo::new(georef)?;
        let to_frame = |lat: f64, lon: f64| geo.from_wgs84(lat, lon);
        match &self.dir {
            Some(dir) => zones::load_with(&dir.join(name), &to_frame, s.vertical_datum),
            None => {
                let text = BUILT_IN_ZONES
                    .iter()
                    .find(|(n, _)| n == name)
                    .map(|(_, text)| *text)
                    .ok_or_else(|| {
                        Error::field(
                            o,
                            "no_fly",
                            format!("{name:?}"),
                            "no zone file of that name is built in",
                        )
                    })?;
                zones::parse_with(
                    text,
                    &format!("built-in:{name}"),
                    &to_frame,
                    s.vertical_datum,
                )
            }
        }
    }

    /// The scenario's positions in its frame, its terrain and its planning
    /// area: what the frame and the terrain spec together say.
    fn place(&self, data_dir: Option<&Path>) -> Result<Placed> {
        let s = &self.scenario;
        let o = self.origin.as_str();
        let margin = area_margin(s, o)?;
        match (&s.frame, &s.terrain) {
            (
                Frame::Local,
                TerrainSpec::Flat {
                    height,
                    width,
                    length,
                },
            ) => place_flat(s, o, *height, [*width, *length]),
            (Frame::Grid, TerrainSpec::Dem(name)) => {
                let dem = terrain::locate(name, data_dir, self.dir.as_deref())?.read_grid()?;
                frames::dem_on_earth(&dem)?;
                let area = Rect {
                    x: [1.0, dem.columns() as f64],
                    y: [1.0, dem.rows() as f64],
                };
                Placed::in_frame(s, o, Terrain::Dem(dem), area, None)
            }
            (Frame::Map, TerrainSpec::Dem(name)) => self.place_map(name, data_dir, margin),
            (Frame::Geo, TerrainSpec::Dem(name)) => self.place_geo(name, data_dir, margin),
            (Frame::Local, TerrainSpec::Dem(name)) => Err(Error::field(
                o,
                "terrain.dem",
                name,
                "frame `local` needs `flat` terrain",
            )),
            (_, TerrainSpec::Flat { .. }) => Err(Error::field(
                o,
                "terrain.flat",
                "{..}",
                format!("frame `{}` needs a `dem` terrain", frame_name(s.frame)),
            )),
        }
    }

    /// [`Source::place`] in the `map` frame: the DEM `name`'s raster around
    /// start and goal (`margin` metres beyond them if given), in its CRS.
    fn place_map(
        &self,
        name: &str,
        data_dir: Option<&Path>,
        margin: Option<f64>,
    ) -> Result<Placed> {
        let s = &self.scenario;
        let o = self.origin.as_str();
        let source = terrain::locate(name, data_dir, self.dir.as_deref())?;
        let [start, goal] = [("start", &s.start), ("goal", &s.goal)]
            .map(|(field, p)| frame_position(s, o, field, p));
        let (start, goal) = (start?, goal?);
        let want = margin.map(|m| Rect::around(&[[start[0], start[1]], [goal[0], goal[1]]], m));
        let ground = frames::map_ground(&source, name, want, o)?;
        let area = ground.area();
        Placed::in_frame(
            s,
            o,
            Terrain::Raster(ground.raster),
            area,
            Some(ground.georef),
        )
    }

    /// [`Source::place`] in the `geo` frame: start, goal and threats in
    /// metres from the point halfway between start and goal, over the DEM
    /// `name` resampled there (`margin` metres beyond them if given).
    fn place_geo(
        &self,
        name: &str,
        data_dir: Option<&Path>,
        margin: Option<f64>,
    ) -> Result<Placed> {
        let s = &self.scenario;
        let o = self.origin.as_str();
        let source = terrain::locate(name, data_dir, self.dir.as_deref())?;
        let [start, goal] = [("start", &s.start), ("goal", &s.goal)]
            .map(|(field, p)| lat_lon_position(o, field, p));
        let (start, goal) = (start?, goal?);
        let centre = Origin {
            lat: 0.5 * (start.lat + goal.lat),
            lon: 0.5 * (start.lon + goal.lon),
        };
        let to_frame = Geo::new(Georef::Geo {
            origin: centre,
            spacing: 1.0,
        })?;
        let a = local_xy(&to_frame, o, "start", start.lat, start.lon)?;
        let b = local_xy(&to_frame, o, "goal", goal.lat, goal.lon)?;
        let threats = geo_threats(s, o, &to_frame)?;
        let want = margin.map(|m| Rect::around(&[a, b], m));
        let ground = frames::geo_ground(&source, name, centre, want, None, o)?;
        Ok(Placed {
            area: ground.area(),
            terrain: Terrain::Raster(ground.raster),
            start: [a[0], a[1], start.agl],
            goal: [b[0], b[1], goal.agl],
            threats,
            georef: Some(ground.georef),
            zones: Vec::new(),
        })
    }
}

/// The margin of the scenario's planning area, checked: an area only in
/// the `map` and `geo` frames, its margin finite and not negative.
fn area_margin(s: &Scenario, o: &str) -> Result<Option<f64>> {
    if s.area.is_some() && !matches!(s.frame, Frame::Map | Frame::Geo) {
        return Err(Error::field(
            o,
            "area",
            "{..}",
            "a planning area is for the `map` and `geo` frames",
        ));
    }
    match s.area {
        Some(a) if !(a.margin.is_finite() && a.margin >= 0.0) => Err(Error::field(
            o,
            "area.margin",
            a.margin,
            "must be a finite number of metres >= 0",
        )),
        a => Ok(a.map(|a| a.margin)),
    }
}

/// [`Source::place`] in the `local` frame: flat ground at `height` over
/// `[width, length]` from the origin, both checked.
fn place_flat(s: &Scenario, o: &str, height: f64, [width, length]: [f64; 2]) -> Result<Placed> {
    check_finite(o, "terrain.flat.height", height)?;
    for (field, v) in [
        ("terrain.flat.width", width),
        ("terrain.flat.length", length),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::field(o, field, v, "must be a finite number > 0"));
        }
    }
    let area = Rect {
        x: [0.0, width],
        y: [0.0, length],
    };
    Placed::in_frame(s, o, Terrain::Flat(height), area, None)
}

/// The point at `lat`, `lon` in the local frame `to_frame` (an error on
/// `field` if it cannot be put there).
fn local_xy(to_frame: &Geo, o: &str, field: &str, lat: f64, lon: f64) -> Result<[f64; 2]> {
    to_frame.from_wgs84(lat, lon).map_err(|_| {
        Error::field(
            o,
            field,
            format!("(lat {lat}, lon {lon})"),
            "cannot be put in the local frame",
        )
    })
}

/// The scenario's threats, given by latitude and longitude, in the local
/// frame `to_frame`.
fn geo_threats(s: &Scenario, o: &str, to_frame: &Geo) -> Result<Vec<Threat>> {
    let mut threats = Vec::with_capacity(s.threats.len());
    for (i, t) in s.threats.iter().enumerate() {
        let field = format!("threats[{i}]");
        let ThreatSpec::LatLon(t) = t else {
            return Err(Error::field(
                o,
                field,
                "{x, y, ..}",
                "frame `geo` takes threats as {\"lat\", \"lon\", \"radius\"}",
            ));
        };
        check_lat_lon(o, &field, t.lat, t.lon)?;
        let [x, y] = local_xy(to_frame, o, &field, t.lat, t.lon)?;
        threats.push(Threat {
            x,
            y,
            radius: t.radius,
        });
    }
    Ok(threats)
}
