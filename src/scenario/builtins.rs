//! The built-in scenarios (SPEC sections 3 and 4): `field`, the paper's four
//! Christmas Island scenarios and `christmas-geo`, its geo-frame twin.

use super::{Altitude, AreaSpec, LatLonAgl, LatLonRadius, Uav};
use super::{Position, Scenario, TerrainSpec, ThreatSpec};
use crate::problem::{Frame, TerrainCheck, Threat};
use crate::types::Origin;

/// Names of the built-in scenarios; the first is the default.
pub const BUILTIN_NAMES: [&str; 6] = [
    "field",
    "christmas-1",
    "christmas-2",
    "christmas-3",
    "christmas-4",
    "christmas-geo",
];

pub(super) fn threats(list: &[(f64, f64, f64)]) -> Vec<ThreatSpec> {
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
            speeds: None,
        },
        threats: threats(list),
        area: None,
        no_fly: None,
        nodes: 10,
        // The paper's model, so results compare with the paper's and the
        // authors' code.
        terrain_check: TerrainCheck::Nodes,
        objectives: None,
        vertical_datum: None,
    }
}

/// `field`: a 100 m square of flat ground with four threats, the quick
/// local-frame scenario.
fn field() -> Scenario {
    Scenario {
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
            speeds: None,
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
        objectives: None,
        vertical_datum: None,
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
            speeds: None,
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
        objectives: None,
        vertical_datum: None,
    }
}

/// `christmas-geo`'s zone file, as `scenarios/christmas-geo.json` names it.
const CHRISTMAS_GEO_ZONES: &str = "../data/christmas-geo-zones.geojson";

/// The zone files built into the binary, by the name their built-in
/// scenario gives: a built-in has no directory to find them in.
pub(super) const BUILT_IN_ZONES: [(&str, &str); 1] = [(
    CHRISTMAS_GEO_ZONES,
    include_str!("../../data/christmas-geo-zones.geojson"),
)];

/// A built-in scenario by name (SPEC sections 3 and 4). The paper's four
/// Christmas Island missions stay a table here, side by side, so their
/// DEMs, starts, goals and threats compare at a glance.
pub fn builtin(name: &str) -> Option<Scenario> {
    const SIMPLE: &str = "ChrismasTerrain.tif";
    const COMPLEX: &str = "ChrismasTerrain2.tif";
    let s = match name {
        "field" => field(),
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
