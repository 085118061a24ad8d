//! Scenario files (JSON, SPEC section 5), the five built-in scenarios (SPEC
//! sections 3 and 4), and their validation into a [`Problem`]. Every error
//! names the file (or built-in), the field and the value at fault.

use crate::frames::{self, Rect};
use crate::geo::{Geo, Georef};
use crate::params::MAX_NODES;
use crate::path::Bounds;
pub use crate::types::Origin;
use crate::problem::{Frame, Problem, Terrain, TerrainCheck, Threat};
use crate::terrain;
use crate::zones::{self, Zone};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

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
}

/// Names of the built-in scenarios; the first is the default.
pub const BUILTIN_NAMES: [&str; 6] = [
    "field",
    "christmas-1",
    "christmas-2",
    "christmas-3",
    "christmas-4",
    "christmas-geo",
];

fn threats(list: &[(f64, f64, f64)]) -> Vec<ThreatSpec> {
    list.iter()
        .map(|&(x, y, radius)| ThreatSpec::Frame(Threat { x, y, radius }))
        .collect()
}

fn christmas(
    name: &str,
    dem: &str,
    start: [f64; 3],
    goal: [f64; 3],
    list: &[(f64, f64, f64)],
) -> Scenario {
    Scenario {
        name: name.to_string(),
        frame: Frame::Grid,
        origin: None,
        terrain: TerrainSpec::Dem(dem.to_string()),
        start: Position::Frame(start),
        goal: Position::Frame(goal),
        altitude: Altitude {
            min: 100.0,
            max: 200.0,
        },
        uav: Uav {
            size: 1.0,
            danger_distance: 10.0,
        },
        threats: threats(list),
        area: None,
        no_fly: None,
        nodes: 10,
        // The paper's model, so results compare with the paper's and the
        // authors' code.
        terrain_check: TerrainCheck::Nodes,
    }
}

/// `christmas-geo`: christmas-3's mission over the same ground as an
/// operator would give it: the DEM in EPSG:4326 (`data/ChristmasGeo.tif`,
/// made with gdalwarp, see `data/README.md`), start, goal and threats in
/// latitude / longitude, lengths in metres, a drone's 30..120 m band checked
/// along the segments, a planning area 300 m around start and goal, and two
/// no-fly zones (`data/christmas-geo-zones.geojson`: a polygon and a
/// circle).
fn christmas_geo() -> Scenario {
    let at = |lat: f64, lon: f64, agl: f64| Position::LatLon(LatLonAgl { lat, lon, agl });
    let threat =
        |lat: f64, lon: f64, radius: f64| ThreatSpec::LatLon(LatLonRadius { lat, lon, radius });
    Scenario {
        name: "christmas-geo".to_string(),
        frame: Frame::Geo,
        origin: None,
        terrain: TerrainSpec::Dem("ChristmasGeo.tif".to_string()),
        start: at(-10.466086, 105.573821, 60.0),
        goal: at(-10.499937, 105.608152, 60.0),
        altitude: Altitude {
            min: 30.0,
            max: 120.0,
        },
        uav: Uav {
            size: 5.0,
            danger_distance: 50.0,
        },
        threats: vec![
            threat(-10.474213, 105.580689, 350.0),
            threat(-10.475084, 105.598966, 350.0),
            threat(-10.488663, 105.592139, 350.0),
            threat(-10.490902, 105.603565, 250.0),
            threat(-10.486423, 105.580712, 300.0),
            threat(-10.499963, 105.594445, 300.0),
        ],
        area: Some(AreaSpec { margin: 300.0 }),
        no_fly: Some(CHRISTMAS_GEO_ZONES.to_string()),
        nodes: 10,
        terrain_check: TerrainCheck::Segments,
    }
}

/// `christmas-geo`'s zone file, as `scenarios/christmas-geo.json` names it.
const CHRISTMAS_GEO_ZONES: &str = "../data/christmas-geo-zones.geojson";

/// The zone files built into the binary, by the name their built-in
/// scenario gives: a built-in has no directory to find them in.
const BUILT_IN_ZONES: [(&str, &str); 1] = [(
    CHRISTMAS_GEO_ZONES,
    include_str!("../data/christmas-geo-zones.geojson"),
)];

/// A built-in scenario by name (SPEC sections 3 and 4).
pub fn builtin(name: &str) -> Option<Scenario> {
    const SIMPLE: &str = "ChrismasTerrain.tif";
    const COMPLEX: &str = "ChrismasTerrain2.tif";
    let s = match name {
        "field" => Scenario {
            name: "field".to_string(),
            frame: Frame::Local,
            origin: Some(Origin {
                lat: -33.876399,
                lon: 151.192293,
            }),
            terrain: TerrainSpec::Flat {
                height: 0.0,
                width: 100.0,
                length: 100.0,
            },
            start: Position::Frame([5.0, 5.0, 10.0]),
            goal: Position::Frame([95.0, 95.0, 10.0]),
            altitude: Altitude {
                min: 5.0,
                max: 30.0,
            },
            uav: Uav {
                size: 0.5,
                danger_distance: 5.0,
            },
            threats: threats(&[
                (30.0, 28.0, 8.0),
                (58.0, 42.0, 10.0),
                (36.0, 70.0, 9.0),
                (76.0, 74.0, 7.0),
            ]),
            area: None,
            no_fly: None,
            nodes: 10,
            terrain_check: TerrainCheck::Segments,
        },
        "christmas-1" => christmas(
            name,
            SIMPLE,
            [200.0, 100.0, 150.0],
            [800.0, 800.0, 150.0],
            &[
                (400.0, 500.0, 80.0),
                (600.0, 200.0, 70.0),
                (500.0, 350.0, 80.0),
                (350.0, 200.0, 70.0),
                (700.0, 550.0, 70.0),
                (650.0, 750.0, 80.0),
            ],
        ),
        "christmas-2" => christmas(
            name,
            SIMPLE,
            [200.0, 100.0, 150.0],
            [800.0, 800.0, 150.0],
            &[
                (400.0, 500.0, 70.0),
                (400.0, 200.0, 65.0),
                (300.0, 350.0, 60.0),
                (600.0, 350.0, 50.0),
                (550.0, 750.0, 40.0),
                (670.0, 650.0, 70.0),
                (800.0, 520.0, 50.0),
            ],
        ),
        "christmas-3" => christmas(
            name,
            COMPLEX,
            [50.0, 50.0, 150.0],
            [800.0, 800.0, 170.0],
            &[
                (200.0, 230.0, 70.0),
                (600.0, 250.0, 70.0),
                (450.0, 550.0, 70.0),
                (700.0, 600.0, 50.0),
                (200.0, 500.0, 60.0),
                (500.0, 800.0, 60.0),
            ],
        ),
        "christmas-4" => christmas(
            name,
            COMPLEX,
            [50.0, 50.0, 150.0],
            [800.0, 800.0, 170.0],
            &[
                (200.0, 200.0, 55.0),
                (150.0, 600.0, 50.0),
                (350.0, 500.0, 70.0),
                (400.0, 700.0, 70.0),
                (520.0, 300.0, 70.0),
                (520.0, 800.0, 55.0),
                (700.0, 700.0, 50.0),
                (750.0, 550.0, 70.0),
            ],
        ),
        "christmas-geo" => christmas_geo(),
        _ => return None,
    };
    Some(s)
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
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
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
        let problem = Problem::new(
            s.name.clone(),
            s.frame,
            placed.terrain,
            placed.threats,
            placed.start,
            placed.goal,
            bounds,
            nodes.unwrap_or(s.nodes),
            s.uav.size,
            s.uav.danger_distance,
        )
        .with_terrain_check(s.terrain_check)
        .with_zones(placed.zones);
        Ok(match placed.georef {
            Some(g) => problem.with_georef(g),
            None => problem,
        })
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
            Some(dir) => zones::load(&dir.join(name), &to_frame),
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
                zones::parse(text, &format!("built-in:{name}"), &to_frame)
            }
        }
    }

    /// The scenario's positions in its frame, its terrain and its planning
    /// area: what the frame and the terrain spec together say.
    fn place(&self, data_dir: Option<&Path>) -> Result<Placed> {
        let s = &self.scenario;
        let o = self.origin.as_str();
        if s.area.is_some() && !matches!(s.frame, Frame::Map | Frame::Geo) {
            return Err(Error::field(
                o,
                "area",
                "{..}",
                "a planning area is for the `map` and `geo` frames",
            ));
        }
        let margin = match s.area {
            Some(a) if !(a.margin.is_finite() && a.margin >= 0.0) => {
                return Err(Error::field(
                    o,
                    "area.margin",
                    a.margin,
                    "must be a finite number of metres >= 0",
                ));
            }
            a => a.map(|a| a.margin),
        };
        match (&s.frame, &s.terrain) {
            (
                Frame::Local,
                TerrainSpec::Flat {
                    height,
                    width,
                    length,
                },
            ) => {
                check_finite(o, "terrain.flat.height", *height)?;
                for (field, v) in [
                    ("terrain.flat.width", *width),
                    ("terrain.flat.length", *length),
                ] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(Error::field(o, field, v, "must be a finite number > 0"));
                    }
                }
                let area = Rect {
                    x: [0.0, *width],
                    y: [0.0, *length],
                };
                Placed::in_frame(s, o, Terrain::Flat(*height), area, None)
            }
            (Frame::Grid, TerrainSpec::Dem(name)) => {
                let dem = terrain::locate(name, data_dir, self.dir.as_deref())?.read()?;
                let area = Rect {
                    x: [1.0, dem.columns() as f64],
                    y: [1.0, dem.rows() as f64],
                };
                Placed::in_frame(s, o, Terrain::Dem(dem), area, None)
            }
            (Frame::Map, TerrainSpec::Dem(name)) => {
                let source = terrain::locate(name, data_dir, self.dir.as_deref())?;
                let [start, goal] = [("start", &s.start), ("goal", &s.goal)]
                    .map(|(field, p)| frame_position(s, o, field, p));
                let (start, goal) = (start?, goal?);
                let want =
                    margin.map(|m| Rect::around(&[[start[0], start[1]], [goal[0], goal[1]]], m));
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
            (Frame::Geo, TerrainSpec::Dem(name)) => {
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
                let xy = |field: &str, lat: f64, lon: f64| {
                    to_frame.from_wgs84(lat, lon).map_err(|_| {
                        Error::field(
                            o,
                            field,
                            format!("(lat {lat}, lon {lon})"),
                            "cannot be put in the local frame",
                        )
                    })
                };
                let a = xy("start", start.lat, start.lon)?;
                let b = xy("goal", goal.lat, goal.lon)?;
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
                    let [x, y] = xy(&field, t.lat, t.lon)?;
                    threats.push(Threat {
                        x,
                        y,
                        radius: t.radius,
                    });
                }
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
}

/// The frame's name as scenarios write it.
fn frame_name(frame: Frame) -> &'static str {
    match frame {
        Frame::Grid => "grid",
        Frame::Local => "local",
        Frame::Map => "map",
        Frame::Geo => "geo",
    }
}

/// What [`Source::place`] found: positions in the frame, the terrain, the
/// planning area and, for `map` and `geo`, the georeferencing.
struct Placed {
    terrain: Terrain,
    area: Rect,
    start: [f64; 3],
    goal: [f64; 3],
    threats: Vec<Threat>,
    georef: Option<Georef>,
    /// No-fly zones in the frame, filled in after placing.
    zones: Vec<Zone>,
}

impl Placed {
    /// A frame whose scenario positions are frame coordinates already.
    fn in_frame(
        s: &Scenario,
        o: &str,
        terrain: Terrain,
        area: Rect,
        georef: Option<Georef>,
    ) -> Result<Placed> {
        let start = frame_position(s, o, "start", &s.start)?;
        let goal = frame_position(s, o, "goal", &s.goal)?;
        let mut threats = Vec::with_capacity(s.threats.len());
        for (i, t) in s.threats.iter().enumerate() {
            match t {
                ThreatSpec::Frame(t) => threats.push(*t),
                ThreatSpec::LatLon(_) => {
                    return Err(Error::field(
                        o,
                        format!("threats[{i}]"),
                        "{lat, lon, ..}",
                        format!(
                            "frame `{}` takes threats as {{\"x\", \"y\", \"radius\"}}; latitude / longitude is for frame `geo`",
                            frame_name(s.frame)
                        ),
                    ));
                }
            }
        }
        Ok(Placed {
            terrain,
            area,
            start,
            goal,
            threats,
            georef,
            zones: Vec::new(),
        })
    }
}

/// A start or goal written as `[x, y, agl]`, as every frame but `geo` takes.
fn frame_position(s: &Scenario, o: &str, field: &str, p: &Position) -> Result<[f64; 3]> {
    match p {
        Position::Frame(p) => Ok(*p),
        Position::LatLon(_) => Err(Error::field(
            o,
            field,
            p.shown(),
            format!(
                "frame `{}` takes [x, y, agl]; latitude / longitude is for frame `geo`",
                frame_name(s.frame)
            ),
        )),
    }
}

/// A start or goal written as `{"lat", "lon", "agl"}`, as `geo` takes.
fn lat_lon_position(o: &str, field: &str, p: &Position) -> Result<LatLonAgl> {
    match p {
        Position::LatLon(q) => {
            check_lat_lon(o, field, q.lat, q.lon)?;
            Ok(*q)
        }
        Position::Frame(_) => Err(Error::field(
            o,
            field,
            p.shown(),
            "frame `geo` takes {\"lat\", \"lon\", \"agl\"}",
        )),
    }
}

/// A finite latitude in [-90, 90] and longitude in [-180, 180].
fn check_lat_lon(o: &str, field: &str, lat: f64, lon: f64) -> Result<()> {
    if lat.is_finite()
        && lon.is_finite()
        && (-90.0..=90.0).contains(&lat)
        && (-180.0..=180.0).contains(&lon)
    {
        Ok(())
    } else {
        Err(Error::field(
            o,
            field,
            format!("(lat {lat}, lon {lon})"),
            "needs a latitude in [-90, 90] and a longitude in [-180, 180]",
        ))
    }
}

fn check_finite(origin: &str, field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::field(origin, field, v, "must be a finite number"))
    }
}

/// A scenario's name becomes the default output file name, so it must be a
/// plain file name: not empty, no path separator, not `.` or `..`, no control
/// character.
fn check_name(name: &str, o: &str) -> Result<()> {
    let reason = if name.trim().is_empty() {
        "must not be empty"
    } else if name.contains(['/', '\\']) {
        "must be a plain file name, without a path separator"
    } else if name == "." || name == ".." {
        "must be a plain file name, not `.` or `..`"
    } else if name.chars().any(char::is_control) {
        "must not hold control characters"
    } else {
        return Ok(());
    };
    Err(Error::field(o, "name", format!("{name:?}"), reason))
}

fn validate_common(s: &Scenario, o: &str, placed: &Placed, nodes: Option<usize>) -> Result<()> {
    for (i, v) in placed.start.iter().enumerate() {
        check_finite(o, &format!("start[{i}]"), *v)?;
    }
    for (i, v) in placed.goal.iter().enumerate() {
        check_finite(o, &format!("goal[{i}]"), *v)?;
    }
    check_altitude_band(s, o)?;
    check_uav(s, o)?;
    check_map_size(s, o, placed)?;
    let n = nodes.unwrap_or(s.nodes);
    if !(1..=MAX_NODES).contains(&n) {
        return Err(Error::field(
            o,
            "nodes",
            n,
            format!("must be in 1..={MAX_NODES}"),
        ));
    }
    let map = MapArea {
        area: placed.area,
        metric: matches!(s.frame, Frame::Map | Frame::Geo),
    };
    check_threats(s, o, &map, &placed.threats)?;
    for (field, p, shown) in [
        ("start", placed.start, &s.start),
        ("goal", placed.goal, &s.goal),
    ] {
        check_endpoint(s, o, &map, placed, field, p, &shown.shown())?;
    }
    if placed.start[..2] == placed.goal[..2] {
        return Err(Error::field(
            o,
            "goal",
            s.goal.shown(),
            "must differ horizontally from start",
        ));
    }
    Ok(())
}

/// A plain file name, and an origin (if any) that is a latitude and longitude.
fn check_name_and_origin(s: &Scenario, o: &str) -> Result<()> {
    check_name(&s.name, o)?;
    if let Some(origin) = s.origin {
        if !(origin.lat.is_finite() && (-90.0..=90.0).contains(&origin.lat)) {
            return Err(Error::field(
                o,
                "origin.lat",
                origin.lat,
                "must be in [-90, 90]",
            ));
        }
        if !(origin.lon.is_finite() && (-180.0..=180.0).contains(&origin.lon)) {
            return Err(Error::field(
                o,
                "origin.lon",
                origin.lon,
                "must be in [-180, 180]",
            ));
        }
    }
    Ok(())
}

/// A finite, non-empty altitude band at or above the ground.
fn check_altitude_band(s: &Scenario, o: &str) -> Result<()> {
    check_finite(o, "altitude.min", s.altitude.min)?;
    check_finite(o, "altitude.max", s.altitude.max)?;
    if s.altitude.min < 0.0 {
        return Err(Error::field(
            o,
            "altitude.min",
            s.altitude.min,
            "must be >= 0 (metres above ground)",
        ));
    }
    if s.altitude.min >= s.altitude.max {
        return Err(Error::field(
            o,
            "altitude",
            format!("{{min: {}, max: {}}}", s.altitude.min, s.altitude.max),
            "the band is empty: min must be below max",
        ));
    }
    Ok(())
}

/// A UAV size >= 0 and a danger distance > 0.
fn check_uav(s: &Scenario, o: &str) -> Result<()> {
    if !(s.uav.size.is_finite() && s.uav.size >= 0.0) {
        return Err(Error::field(
            o,
            "uav.size",
            s.uav.size,
            "must be a finite number >= 0",
        ));
    }
    if !(s.uav.danger_distance.is_finite() && s.uav.danger_distance > 0.0) {
        return Err(Error::field(
            o,
            "uav.danger_distance",
            s.uav.danger_distance,
            "must be a finite number > 0",
        ));
    }
    Ok(())
}

/// A map with room to fly, and lengths no larger than it: what `plan`
/// accepts, the front-file reader (and so `render` and `export`) accepts.
fn check_map_size(s: &Scenario, o: &str, placed: &Placed) -> Result<()> {
    let Rect { x: bx, y: by } = placed.area;
    let (w, h) = (bx[1] - bx[0], by[1] - by[0]);
    if !(w > 0.0 && h > 0.0) {
        return Err(Error::field(
            o,
            "terrain",
            format!("map [{}, {}] x [{}, {}]", bx[0], bx[1], by[0], by[1]),
            "the map must have a width and a length (a DEM needs at least 2 x 2 cells)",
        ));
    }
    let size = w.max(h);
    let lengths = [
        ("uav.size", s.uav.size),
        ("uav.danger_distance", s.uav.danger_distance),
    ];
    let radii = placed
        .threats
        .iter()
        .enumerate()
        .map(|(i, t)| (format!("threats[{i}].radius"), t.radius));
    for (field, v) in lengths
        .iter()
        .map(|(f, v)| (f.to_string(), *v))
        .chain(radii)
    {
        if v > size {
            let shown = if v.abs() >= 1e9 {
                format!("{v:e}")
            } else {
                v.to_string()
            };
            return Err(Error::field(
                o,
                field,
                shown,
                format!("must be at most the map's size, {size}"),
            ));
        }
    }
    Ok(())
}

/// The map's horizontal bounds, for the checks of what must lie on it.
struct MapArea {
    area: Rect,
    /// A `map` or `geo` planning area (named so in messages), not a map.
    metric: bool,
}

impl MapArea {
    fn contains(&self, x: f64, y: f64) -> bool {
        self.area.contains(x, y)
    }

    /// `the map [x0, x1] x [y0, y1]`, or `the planning area ...`.
    fn describe(&self) -> String {
        let Rect { x, y } = self.area;
        if self.metric {
            format!("the planning area {}", self.area.describe())
        } else {
            format!("the map [{}, {}] x [{}, {}]", x[0], x[1], y[0], y[1])
        }
    }
}

/// Every threat finite, with a radius > 0 and its centre on the map.
fn check_threats(s: &Scenario, o: &str, map: &MapArea, threats: &[Threat]) -> Result<()> {
    for (i, t) in threats.iter().enumerate() {
        check_finite(o, &format!("threats[{i}].x"), t.x)?;
        check_finite(o, &format!("threats[{i}].y"), t.y)?;
        check_finite(o, &format!("threats[{i}].radius"), t.radius)?;
        if t.radius <= 0.0 {
            return Err(Error::field(
                o,
                format!("threats[{i}].radius"),
                t.radius,
                "must be > 0",
            ));
        }
        if !map.contains(t.x, t.y) {
            return Err(Error::field(
                o,
                format!("threats[{i}]"),
                match s.threats[i] {
                    ThreatSpec::LatLon(g) => format!("(lat {}, lon {})", g.lat, g.lon),
                    ThreatSpec::Frame(_) => format!("({}, {})", t.x, t.y),
                },
                format!("centre is outside {}", map.describe()),
            ));
        }
    }
    Ok(())
}

/// The start or goal `p` (named `field`): on the map, inside the altitude
/// band, and outside every threat's collision zone.
fn check_endpoint(
    s: &Scenario,
    o: &str,
    map: &MapArea,
    placed: &Placed,
    field: &str,
    p: [f64; 3],
    value: &str,
) -> Result<()> {
    if !map.contains(p[0], p[1]) {
        return Err(Error::field(
            o,
            field,
            value,
            format!("outside {}", map.describe()),
        ));
    }
    if !(s.altitude.min..=s.altitude.max).contains(&p[2]) {
        return Err(Error::field(
            o,
            field,
            value,
            format!(
                "height {} is outside the altitude band [{}, {}]",
                p[2], s.altitude.min, s.altitude.max
            ),
        ));
    }
    if let Some((i, gap)) = zones::first_blocking(&placed.zones, p[0], p[1], s.uav.size) {
        return Err(Error::field(
            o,
            field,
            value,
            format!(
                "inside no-fly zone {i} of `no_fly` or within the UAV size ({}) of it (distance {gap:.3})",
                s.uav.size
            ),
        ));
    }
    for (i, t) in placed.threats.iter().enumerate() {
        let d = (p[0] - t.x).hypot(p[1] - t.y);
        if d <= s.uav.size + t.radius {
            return Err(Error::field(
                o,
                field,
                value,
                format!(
                    "inside the collision zone of threats[{i}] (distance {d:.3} <= radius {} + uav size {})",
                    t.radius, s.uav.size
                ),
            ));
        }
    }
    Ok(())
}
