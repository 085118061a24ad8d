//! Generated scenario classes, so the optimiser is judged off the paper's
//! shape: `christmas` (the generated scenarios of [`super::generate`],
//! unchanged by default) and `rugged`, seeded threats over a 900 x 900
//! fractal terrain ([`super::fractal`]) written as its own GeoTIFF, in the
//! paper's `grid` frame or, with no-fly zones ([`super::nofly`]), in the
//! `map` frame of that GeoTIFF's projected CRS. Either class takes a threat
//! count, start and goal heights, an altitude band and a terrain check.
//!
//! A scenario is a pure function of the seed K and the options: every draw
//! comes from a ChaCha8 stream keyed by [`stream_key`]`(K, ..)`, one stream
//! for each part (placement, terrain, heights, zones), so changing one
//! option leaves the parts it does not touch as they were.

use super::fractal;
use super::generate::{self, CLEARANCE, endpoints, place_threats};
use super::nofly;
use crate::optim::stream_key;
use crate::problem::{Frame, TerrainCheck};
use crate::scenario::{Altitude, Position, Scenario, TerrainSpec, ThreatSpec, Uav};
use crate::terrain::write::{GeoTiff, geotiff};
use crate::{Error, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The classes, by the names `--class` takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// Threats on a Christmas Island DEM ([`generate::generate`]).
    Christmas,
    /// Threats over a fractal terrain of its own.
    Rugged,
}

impl Class {
    pub const NAMES: [&'static str; 2] = ["christmas", "rugged"];

    pub fn name(self) -> &'static str {
        match self {
            Class::Christmas => "christmas",
            Class::Rugged => "rugged",
        }
    }
}

impl std::str::FromStr for Class {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Class, String> {
        match s {
            "christmas" => Ok(Class::Christmas),
            "rugged" => Ok(Class::Rugged),
            _ => Err(format!(
                "`{s}`: unknown class; valid: {}",
                Class::NAMES.join(", ")
            )),
        }
    }
}

/// Start and goal heights above ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Heights {
    /// Both at the middle of the band.
    Middle,
    /// Start at `[0]`, goal at `[1]`.
    At([f64; 2]),
    /// Each drawn uniformly in the band, [`HEIGHT_MARGIN`] of its width in
    /// from either edge.
    Random,
}

/// How far inside the band random heights stay, as a share of its width.
pub const HEIGHT_MARGIN: f64 = 0.05;

/// The frame of a `rugged` scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClassFrame {
    /// The paper's: raster column and row, pixels.
    Grid,
    /// Easting and northing in metres of the DEM's CRS: every length is the
    /// `grid` instance's times [`CELL`].
    Map,
}

/// What `scenarios generate` was asked for besides the seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    pub class: Class,
    /// None: the class's own (6 to 9 drawn for `christmas`,
    /// [`RUGGED_THREATS`] for `rugged`).
    pub threats: Option<usize>,
    pub heights: Heights,
    /// `[min, max]` metres above ground.
    pub band: [f64; 2],
    /// No-fly zones (`rugged` in the `map` frame only).
    pub zones: usize,
    /// Relief of the `rugged` terrain, metres; None: [`RELIEF`].
    pub relief: Option<f64>,
    /// None: `map` with zones, else `grid`.
    pub frame: Option<ClassFrame>,
    pub check: TerrainCheck,
}

impl Default for Options {
    /// `christmas` as [`generate::generate`] makes it.
    fn default() -> Options {
        Options {
            class: Class::Christmas,
            threats: None,
            heights: Heights::Middle,
            band: BAND,
            zones: 0,
            relief: None,
            frame: None,
            check: TerrainCheck::Nodes,
        }
    }
}

/// The default band, the paper's.
pub const BAND: [f64; 2] = [100.0, 200.0];
/// Threats of a `rugged` scenario unless told.
pub const RUGGED_THREATS: usize = 15;
/// Radii of a `rugged` scenario's threats, cells.
pub const RUGGED_RADII: [f64; 2] = [60.0, 90.0];
/// The `rugged` terrain's relief unless told, metres.
pub const RELIEF: f64 = 1200.0;
/// The `rugged` terrain's side, cells.
pub const SIDE: usize = 900;
/// The `rugged` terrain's cell size, metres.
pub const CELL: f64 = 30.0;
/// The `rugged` terrain's CRS: WGS 84 / UTM zone 33N.
pub const EPSG: u16 = 32633;
const CRS_NAME: &str = "WGS 84 / UTM zone 33N";
/// Model coordinates of the terrain's north-west corner: the raster is
/// centred on (500000, 5000000), on the zone's central meridian (15 E)
/// near 45 N.
pub const TIEPOINT: [f64; 2] = [486_500.0, 5_013_500.0];
/// Most threats a generated scenario may ask for.
pub const MAX_THREATS: usize = 1000;
/// Most no-fly zones a generated scenario may ask for.
pub const MAX_ZONES: usize = 100;
/// Largest relief, metres.
pub const MAX_RELIEF: f64 = 10_000.0;

/// The streams of the classes: `stream_key(K, PHASE, part)`. `christmas`
/// keeps its own `(K, 0, 0)` for placement.
const PHASE: u64 = 1;
const PLACEMENT: u64 = 0;
const TERRAIN: u64 = 1;
const HEIGHTS: u64 = 2;
pub(crate) const ZONES: u64 = 3;

/// The stream of `part` of scenario `k`.
pub(crate) fn stream(k: u64, part: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(stream_key(k, PHASE, part))
}

/// A generated scenario and the files it names, to be written beside it.
#[derive(Debug, Clone)]
pub struct Generated {
    pub scenario: Scenario,
    /// `(file name, bytes)`: the DEM of a `rugged` scenario, its zones.
    pub files: Vec<(String, Vec<u8>)>,
}

/// An error about command-line option `option` holding `value`.
fn bad(option: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> Error {
    Error::field("command line", option, value, reason.into())
}

/// `a,b` as the options write pairs.
fn pair([a, b]: [f64; 2]) -> String {
    format!("{a},{b}")
}

impl Options {
    /// The class's threat count (None: the `christmas` draw).
    fn threat_count(&self) -> Option<usize> {
        match self.class {
            Class::Christmas => self.threats,
            Class::Rugged => Some(self.threats.unwrap_or(RUGGED_THREATS)),
        }
    }

    fn relief(&self) -> f64 {
        self.relief.unwrap_or(RELIEF)
    }

    fn frame(&self) -> ClassFrame {
        self.frame.unwrap_or(if self.zones > 0 {
            ClassFrame::Map
        } else {
            ClassFrame::Grid
        })
    }

    /// Every option in its range and consistent with the others.
    ///
    /// Errors: one naming the option and its value.
    pub fn check(&self) -> Result<()> {
        let [lo, hi] = self.band;
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi) {
            return Err(bad(
                "--band",
                pair(self.band),
                "needs 0 <= LO < HI, metres above ground",
            ));
        }
        if let Heights::At(h) = self.heights {
            for (which, v) in [("start", h[0]), ("goal", h[1])] {
                if !(v.is_finite() && (lo..=hi).contains(&v)) {
                    return Err(bad(
                        "--heights",
                        pair(h),
                        format!("the {which} height {v} is outside the band [{lo}, {hi}] (--band)"),
                    ));
                }
            }
        }
        if let Some(n) = self.threats
            && n > MAX_THREATS
        {
            return Err(bad(
                "--threats",
                n,
                format!("must be at most {MAX_THREATS}"),
            ));
        }
        if self.zones > MAX_ZONES {
            return Err(bad(
                "--zones",
                self.zones,
                format!("must be at most {MAX_ZONES}"),
            ));
        }
        if let Some(r) = self.relief
            && !(r.is_finite() && r > 0.0 && r <= MAX_RELIEF)
        {
            return Err(bad(
                "--relief",
                r,
                format!("must be a number of metres in (0, {MAX_RELIEF}]"),
            ));
        }
        if self.class == Class::Christmas {
            let rugged_only = [
                ("--relief", self.relief.map(|r| r.to_string())),
                ("--zones", (self.zones > 0).then(|| self.zones.to_string())),
                (
                    "--frame",
                    (self.frame == Some(ClassFrame::Map)).then(|| "map".to_string()),
                ),
            ];
            if let Some((option, Some(value))) = rugged_only.into_iter().find(|(_, v)| v.is_some())
            {
                return Err(bad(
                    option,
                    value,
                    "is for --class rugged: class christmas is the Christmas Island DEMs in the grid frame",
                ));
            }
        }
        if self.zones > 0 && self.frame == Some(ClassFrame::Grid) {
            return Err(bad(
                "--zones",
                self.zones,
                "no-fly zones are for the map frame; leave out --frame grid",
            ));
        }
        Ok(())
    }

    /// The scenario's name: `generated-K` (`christmas`) or
    /// `generated-rugged-K`, then a suffix for each option away from its
    /// default, in this order: `-tN` threats, `-bLO_HI` band, `-hA_B` or
    /// `-hrandom` heights, `-rM` relief, `-map` (the map frame without
    /// zones) or `-zN` zones, `-segments` check. Different options give
    /// different names, so scenarios of one K share a directory.
    pub fn name(&self, k: u64) -> String {
        let mut name = match self.class {
            Class::Christmas => format!("generated-{k}"),
            Class::Rugged => format!("generated-rugged-{k}"),
        };
        let default_threats = match self.class {
            Class::Christmas => None,
            Class::Rugged => Some(RUGGED_THREATS),
        };
        if let Some(n) = self.threats
            && Some(n) != default_threats
        {
            name += &format!("-t{n}");
        }
        if self.band != BAND {
            name += &format!("-b{}_{}", self.band[0], self.band[1]);
        }
        let middle = 0.5 * (self.band[0] + self.band[1]);
        match self.heights {
            Heights::At([a, b]) if a != middle || b != middle => {
                name += &format!("-h{a}_{b}");
            }
            Heights::Random => name += "-hrandom",
            _ => {}
        }
        if self.class == Class::Rugged && self.relief() != RELIEF {
            name += &format!("-r{}", self.relief());
        }
        if self.zones > 0 {
            name += &format!("-z{}", self.zones);
        } else if self.class == Class::Rugged && self.frame() == ClassFrame::Map {
            name += "-map";
        }
        if self.check == TerrainCheck::Segments {
            name += "-segments";
        }
        name
    }

    /// Start and goal heights, from the stream `heights` when random.
    fn heights(&self, k: u64) -> [f64; 2] {
        let [lo, hi] = self.band;
        match self.heights {
            Heights::Middle => [0.5 * (lo + hi); 2],
            Heights::At(h) => h,
            Heights::Random => {
                let margin = HEIGHT_MARGIN * (hi - lo);
                let mut rng = stream(k, HEIGHTS);
                [0; 2].map(|_| rng.random_range(lo + margin..=hi - margin))
            }
        }
    }
}

/// The file name of the `rugged` terrain of seed `k` at `relief`: one
/// terrain serves every scenario of that K and relief, whatever their
/// threats, heights, band, frame or zones.
pub fn dem_name(k: u64, relief: f64) -> String {
    if relief == RELIEF {
        format!("generated-rugged-{k}.tif")
    } else {
        format!("generated-rugged-{k}-r{relief}.tif")
    }
}

/// The `rugged` terrain of seed `k`, heights row-major from the north.
pub fn rugged_heights(k: u64, relief: f64) -> Vec<f32> {
    fractal::terrain(&mut stream(k, TERRAIN), SIDE, relief)
}

/// The GeoTIFF of [`rugged_heights`].
pub fn rugged_dem(k: u64, relief: f64) -> Result<Vec<u8>> {
    let heights = rugged_heights(k, relief);
    geotiff(&GeoTiff {
        columns: SIDE,
        rows: SIDE,
        heights: &heights,
        pixel_scale: [CELL, CELL],
        tiepoint: TIEPOINT,
        epsg: EPSG,
        citation: CRS_NAME,
    })
    .map_err(|reason| Error::Dem {
        path: dem_name(k, relief).into(),
        reason,
    })
}

/// A `grid` point (1-based column and row, pixels) of the `rugged`
/// terrain in its `map` frame: the model coordinates the SPEC gives a grid
/// point, easting `E0 + (x - 0.5) sx`, northing `N0 - (y - 0.5) sy`.
pub fn to_map([x, y]: [f64; 2]) -> [f64; 2] {
    [
        TIEPOINT[0] + (x - 0.5) * CELL,
        TIEPOINT[1] - (y - 0.5) * CELL,
    ]
}

/// Scenario `k` of `options`.
///
/// Errors: an option out of range or at odds with another ([`Options::check`]).
pub fn generate(k: u64, options: &Options) -> Result<Generated> {
    options.check()?;
    let [h_start, h_goal] = options.heights(k);
    let Generated {
        mut scenario,
        mut files,
    } = match options.class {
        Class::Christmas => Generated {
            scenario: generate::christmas(k, options.threat_count()),
            files: Vec::new(),
        },
        Class::Rugged => rugged(k, options)?,
    };
    scenario.name = options.name(k);
    scenario.start = scenario.start.with_agl(h_start);
    scenario.goal = scenario.goal.with_agl(h_goal);
    scenario.altitude = Altitude {
        min: options.band[0],
        max: options.band[1],
    };
    scenario.terrain_check = options.check;
    if options.zones > 0 {
        let (start, goal) = match (scenario.start, scenario.goal) {
            (Position::Frame(s), Position::Frame(g)) => ([s[0], s[1]], [g[0], g[1]]),
            _ => unreachable!("generated scenarios place start and goal in the frame"),
        };
        let text = nofly::zones(k, options.zones, [start, goal], scenario.uav)?;
        let name = format!("{}.zones.geojson", scenario.name);
        scenario.no_fly = Some(name.clone());
        files.push((name, text.into_bytes()));
    }
    Ok(Generated { scenario, files })
}

/// The UAV of a `rugged` scenario in the `grid` frame: the Christmas
/// scenarios' (cells).
const GRID_UAV: Uav = Uav {
    size: 1.0,
    danger_distance: 10.0,
    speeds: None,
};

/// A `rugged` scenario (band, heights and name still to set) and its DEM.
fn rugged(k: u64, options: &Options) -> Result<Generated> {
    let relief = options.relief();
    let dem = rugged_dem(k, relief)?;
    let mut rng = stream(k, PLACEMENT);
    let (start, goal) = endpoints(&mut rng);
    let reach = GRID_UAV.size + GRID_UAV.danger_distance + CLEARANCE;
    let count = options.threat_count().unwrap_or(RUGGED_THREATS);
    let mut threats = place_threats(&mut rng, count, RUGGED_RADII, reach, [start, goal]);
    let [mut start, mut goal] = [start, goal];
    let (frame, uav) = match options.frame() {
        ClassFrame::Grid => (Frame::Grid, GRID_UAV),
        ClassFrame::Map => {
            for t in &mut threats {
                [t.x, t.y] = to_map([t.x, t.y]);
                t.radius *= CELL;
            }
            [start, goal] = [to_map(start), to_map(goal)];
            let uav = Uav {
                size: GRID_UAV.size * CELL,
                danger_distance: GRID_UAV.danger_distance * CELL,
                speeds: None,
            };
            (Frame::Map, uav)
        }
    };
    let name = dem_name(k, relief);
    let scenario = Scenario {
        name: String::new(),
        frame,
        origin: None,
        terrain: TerrainSpec::Dem(name.clone()),
        start: Position::Frame([start[0], start[1], 0.0]),
        goal: Position::Frame([goal[0], goal[1], 0.0]),
        altitude: Altitude {
            min: BAND[0],
            max: BAND[1],
        },
        uav,
        threats: threats.into_iter().map(ThreatSpec::Frame).collect(),
        area: None,
        no_fly: None,
        nodes: 10,
        terrain_check: TerrainCheck::Nodes,
        objectives: None,
        vertical_datum: None,
    };
    Ok(Generated {
        scenario,
        files: vec![(name, dem)],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rugged() -> Options {
        Options {
            class: Class::Rugged,
            ..Options::default()
        }
    }

    #[test]
    fn the_default_options_are_generate_exactly() {
        for k in [0, 1, 7, u64::MAX] {
            let g = generate(k, &Options::default()).unwrap();
            assert_eq!(g.scenario, generate::generate(k), "{k}");
            assert!(g.files.is_empty());
        }
    }

    #[test]
    fn names_carry_every_option_away_from_its_default() {
        assert_eq!(Options::default().name(3), "generated-3");
        assert_eq!(rugged().name(3), "generated-rugged-3");
        let explicit_defaults = Options {
            threats: Some(RUGGED_THREATS),
            heights: Heights::At([150.0, 150.0]),
            relief: Some(RELIEF),
            frame: Some(ClassFrame::Grid),
            ..rugged()
        };
        assert_eq!(explicit_defaults.name(3), "generated-rugged-3");
        let all = Options {
            threats: Some(30),
            heights: Heights::At([40.0, 110.5]),
            band: [30.0, 120.0],
            zones: 4,
            relief: Some(800.0),
            check: TerrainCheck::Segments,
            ..rugged()
        };
        assert_eq!(
            all.name(12),
            "generated-rugged-12-t30-b30_120-h40_110.5-r800-z4-segments"
        );
        let map = Options {
            frame: Some(ClassFrame::Map),
            heights: Heights::Random,
            ..rugged()
        };
        assert_eq!(map.name(1), "generated-rugged-1-hrandom-map");
        let christmas = Options {
            threats: Some(8),
            ..Options::default()
        };
        assert_eq!(christmas.name(5), "generated-5-t8");
    }

    #[test]
    fn inconsistent_options_name_the_option_and_its_value() {
        let cases = [
            (
                Options {
                    band: [120.0, 30.0],
                    ..rugged()
                },
                "`--band` = 120,30",
            ),
            (
                Options {
                    band: [-1.0, 30.0],
                    ..rugged()
                },
                "`--band` = -1,30",
            ),
            (
                Options {
                    band: [30.0, 120.0],
                    heights: Heights::At([20.0, 60.0]),
                    ..rugged()
                },
                "`--heights` = 20,60: the start height 20",
            ),
            (
                Options {
                    relief: Some(0.0),
                    ..rugged()
                },
                "`--relief` = 0",
            ),
            (
                Options {
                    zones: 2,
                    ..Options::default()
                },
                "`--zones` = 2: is for --class rugged",
            ),
            (
                Options {
                    relief: Some(500.0),
                    ..Options::default()
                },
                "`--relief` = 500: is for --class rugged",
            ),
            (
                Options {
                    zones: 2,
                    frame: Some(ClassFrame::Grid),
                    ..rugged()
                },
                "`--zones` = 2: no-fly zones are for the map frame",
            ),
            (
                Options {
                    threats: Some(MAX_THREATS + 1),
                    ..rugged()
                },
                "`--threats` = 1001",
            ),
        ];
        for (options, want) in cases {
            let e = generate(1, &options).unwrap_err().to_string();
            assert!(e.starts_with("command line: field "), "{e}");
            assert!(e.contains(want), "{e} lacks {want}");
        }
    }

    #[test]
    fn random_heights_stay_inside_the_band_by_the_margin() {
        let options = Options {
            heights: Heights::Random,
            band: [30.0, 120.0],
            ..Options::default()
        };
        let mut seen = Vec::new();
        for k in 0..200 {
            let [a, b] = options.heights(k);
            for h in [a, b] {
                assert!((34.5..=115.5).contains(&h), "{k}: {h}");
            }
            seen.push(a);
        }
        // Spread over the band, not stuck at one end.
        let lo = seen.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = seen.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(lo < 45.0 && hi > 105.0, "{lo} .. {hi}");
    }

    #[test]
    fn map_coordinates_are_the_grid_points_cell_centres() {
        // Column 1, row 1 is the first cell's centre, half a cell in from
        // the tiepoint; column 900, row 900 the last's.
        assert_eq!(to_map([1.0, 1.0]), [486_515.0, 5_013_485.0]);
        assert_eq!(to_map([900.0, 900.0]), [513_485.0, 4_986_515.0]);
    }

    #[test]
    fn the_map_frame_is_the_grid_instance_in_metres() {
        let grid = generate(4, &rugged()).unwrap().scenario;
        let map = generate(
            4,
            &Options {
                frame: Some(ClassFrame::Map),
                ..rugged()
            },
        )
        .unwrap()
        .scenario;
        assert_eq!(map.frame, Frame::Map);
        assert_eq!(map.uav.size, 30.0);
        assert_eq!(map.uav.danger_distance, 300.0);
        for (g, m) in grid.threats.iter().zip(&map.threats) {
            let (ThreatSpec::Frame(g), ThreatSpec::Frame(m)) = (g, m) else {
                panic!("frame threats");
            };
            assert_eq!([m.x, m.y], to_map([g.x, g.y]));
            assert_eq!(m.radius, g.radius * 30.0);
        }
        assert_eq!(grid.terrain, map.terrain, "one DEM for both frames");
    }
}
