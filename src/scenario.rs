//! Scenario files (JSON, SPEC section 5), the five built-in scenarios (SPEC
//! sections 3 and 4), and their validation into a [`Problem`]. Every error
//! names the file (or built-in), the field and the value at fault.

use crate::params::MAX_NODES;
use crate::path::Bounds;
use crate::problem::{Frame, Problem, Terrain, TerrainCheck, Threat};
use crate::terrain;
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
    /// `[x, y, height above ground]`.
    pub start: [f64; 3],
    /// `[x, y, height above ground]`.
    pub goal: [f64; 3],
    pub altitude: Altitude,
    pub uav: Uav,
    pub threats: Vec<Threat>,
    /// Interior path nodes, n.
    pub nodes: usize,
    /// Where the altitude band is checked: along the segments (the default)
    /// or at the nodes only (the paper's model).
    #[serde(default, skip_serializing_if = "TerrainCheck::is_default")]
    pub terrain_check: TerrainCheck,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    pub lat: f64,
    pub lon: f64,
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
pub const BUILTIN_NAMES: [&str; 5] = [
    "field",
    "christmas-1",
    "christmas-2",
    "christmas-3",
    "christmas-4",
];

fn threats(list: &[(f64, f64, f64)]) -> Vec<Threat> {
    list.iter()
        .map(|&(x, y, radius)| Threat { x, y, radius })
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
        start,
        goal,
        altitude: Altitude {
            min: 100.0,
            max: 200.0,
        },
        uav: Uav {
            size: 1.0,
            danger_distance: 10.0,
        },
        threats: threats(list),
        nodes: 10,
        // The paper's model, so results compare with the paper's and the
        // authors' code.
        terrain_check: TerrainCheck::Nodes,
    }
}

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
            start: [5.0, 5.0, 10.0],
            goal: [95.0, 95.0, 10.0],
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
        let (terrain, bounds_xy) = match (&s.frame, &s.terrain) {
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
                (Terrain::Flat(*height), ([0.0, *width], [0.0, *length]))
            }
            (Frame::Grid, TerrainSpec::Dem(name)) => {
                let dem = terrain::locate(name, data_dir, self.dir.as_deref())?.read()?;
                let b = ([1.0, dem.columns() as f64], [1.0, dem.rows() as f64]);
                (Terrain::Dem(dem), b)
            }
            (Frame::Local, TerrainSpec::Dem(name)) => {
                return Err(Error::field(
                    o,
                    "terrain.dem",
                    name,
                    "frame `local` needs `flat` terrain",
                ));
            }
            (Frame::Grid, TerrainSpec::Flat { .. }) => {
                return Err(Error::field(
                    o,
                    "terrain.flat",
                    "{..}",
                    "frame `grid` needs a `dem` terrain",
                ));
            }
        };
        validate_common(s, o, bounds_xy, nodes)?;
        let bounds = Bounds {
            x: bounds_xy.0,
            y: bounds_xy.1,
            h: [s.altitude.min, s.altitude.max],
        };
        Ok(Problem::new(
            s.name.clone(),
            s.frame,
            terrain,
            s.threats.clone(),
            s.start,
            s.goal,
            bounds,
            nodes.unwrap_or(s.nodes),
            s.uav.size,
            s.uav.danger_distance,
        )
        .with_terrain_check(s.terrain_check))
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

fn validate_common(
    s: &Scenario,
    o: &str,
    (bx, by): ([f64; 2], [f64; 2]),
    nodes: Option<usize>,
) -> Result<()> {
    check_name_and_origin(s, o)?;
    for (i, v) in s.start.iter().enumerate() {
        check_finite(o, &format!("start[{i}]"), *v)?;
    }
    for (i, v) in s.goal.iter().enumerate() {
        check_finite(o, &format!("goal[{i}]"), *v)?;
    }
    check_altitude_band(s, o)?;
    check_uav(s, o)?;
    check_map_size(s, o, bx, by)?;
    let n = nodes.unwrap_or(s.nodes);
    if !(1..=MAX_NODES).contains(&n) {
        return Err(Error::field(
            o,
            "nodes",
            n,
            format!("must be in 1..={MAX_NODES}"),
        ));
    }
    let map = MapArea { x: bx, y: by };
    check_threats(s, o, &map)?;
    for (field, p) in [("start", s.start), ("goal", s.goal)] {
        check_endpoint(s, o, &map, field, p)?;
    }
    if s.start[..2] == s.goal[..2] {
        return Err(Error::field(
            o,
            "goal",
            format!("{:?}", s.goal),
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
fn check_map_size(s: &Scenario, o: &str, bx: [f64; 2], by: [f64; 2]) -> Result<()> {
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
    let radii = s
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
    x: [f64; 2],
    y: [f64; 2],
}

impl MapArea {
    fn contains(&self, x: f64, y: f64) -> bool {
        (self.x[0]..=self.x[1]).contains(&x) && (self.y[0]..=self.y[1]).contains(&y)
    }

    /// `[x0, x1] x [y0, y1]`, as error messages name the map.
    fn describe(&self) -> String {
        format!(
            "[{}, {}] x [{}, {}]",
            self.x[0], self.x[1], self.y[0], self.y[1]
        )
    }
}

/// Every threat finite, with a radius > 0 and its centre on the map.
fn check_threats(s: &Scenario, o: &str, map: &MapArea) -> Result<()> {
    crate::params::check_threat_count(s.threats.len(), o, "threats")?;
    for (i, t) in s.threats.iter().enumerate() {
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
                format!("({}, {})", t.x, t.y),
                format!("centre is outside the map {}", map.describe()),
            ));
        }
    }
    Ok(())
}

/// The start or goal `p` (named `field`): on the map, inside the altitude
/// band, and outside every threat's collision zone.
fn check_endpoint(s: &Scenario, o: &str, map: &MapArea, field: &str, p: [f64; 3]) -> Result<()> {
    let value = format!("[{}, {}, {}]", p[0], p[1], p[2]);
    if !map.contains(p[0], p[1]) {
        return Err(Error::field(
            o,
            field,
            value,
            format!("outside the map {}", map.describe()),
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
    for (i, t) in s.threats.iter().enumerate() {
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
