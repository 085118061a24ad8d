//! No-fly zones for a `rugged` scenario in the `map` frame
//! ([`super::classes`]): a GeoJSON FeatureCollection in longitude /
//! latitude, as [`crate::zones`] reads it, of circles (Point features with
//! a `radius` in metres) and star-shaped polygons, each placed in the
//! terrain's interior and drawn again until start and goal are clear of it.

use super::classes::{CELL, EPSG, ZONES, stream, to_map};
use super::generate::{CLEARANCE, INTERIOR, MAP};
use crate::geo::{Geo, Georef};
use crate::scenario::Uav;
use crate::zones::{self, Zone};
use crate::{Error, Result};
use rand::Rng;
use serde_json::{Value, json};

/// Radii of circle zones, cells.
pub const CIRCLE_RADII: [f64; 2] = [40.0, 80.0];
/// Outer radii of polygon zones, cells; each vertex is 0.6 to 1 of it from
/// the centre.
pub const POLYGON_RADII: [f64; 2] = [50.0, 90.0];
/// Vertices of a polygon zone.
pub const POLYGON_VERTICES: [usize; 2] = [5, 8];

/// Degrees kept in the file: 1e-7, about a centimetre.
fn round7(v: f64) -> f64 {
    (v * 1e7).round() / 1e7
}

/// One zone as drawn: its feature in longitude / latitude, and the zone
/// the loader makes of that feature (rounded positions put back in the
/// frame), which is what start and goal must be clear of.
struct Drawn {
    feature: Value,
    zone: Zone,
}

/// `[lon, lat]` of map point `p`, rounded, and that rounded position back
/// in the frame.
fn place(geo: &Geo, p: [f64; 2]) -> Result<([f64; 2], [f64; 2])> {
    let [lat, lon] = geo.to_wgs84(p[0], p[1])?;
    let (lat, lon) = (round7(lat), round7(lon));
    Ok(([lon, lat], geo.from_wgs84(lat, lon)?))
}

/// A circle or a polygon (a fair coin), centred in the interior square.
fn draw(rng: &mut impl Rng, geo: &Geo, i: usize) -> Result<Drawn> {
    let circle = rng.random_bool(0.5);
    let cx = rng.random_range(INTERIOR..MAP - INTERIOR);
    let cy = rng.random_range(INTERIOR..MAP - INTERIOR);
    let centre = to_map([cx, cy]);
    let name = format!("zone-{i}");
    if circle {
        let radius = (rng.random_range(CIRCLE_RADII[0]..CIRCLE_RADII[1]) * CELL).round();
        let (lon_lat, [x, y]) = place(geo, centre)?;
        return Ok(Drawn {
            feature: json!({
                "type": "Feature",
                "properties": { "name": name, "radius": radius },
                "geometry": { "type": "Point", "coordinates": lon_lat },
            }),
            zone: Zone::Circle {
                x,
                y,
                radius,
                name: Some(name),
                limits: crate::zones::Limits::NONE,
            },
        });
    }
    let m = rng.random_range(POLYGON_VERTICES[0]..=POLYGON_VERTICES[1]);
    let outer = rng.random_range(POLYGON_RADII[0]..POLYGON_RADII[1]) * CELL;
    let mut coordinates = Vec::with_capacity(m + 1);
    let mut ring = Vec::with_capacity(m + 1);
    for j in 0..m {
        // Angles strictly increasing (each in its own sector), so the
        // ring, star-shaped about the centre, never crosses itself, and
        // counter-clockwise, as RFC 7946 wants an outer ring.
        let angle = (j as f64 + rng.random_range(0.0..0.8)) * std::f64::consts::TAU / m as f64;
        let r = outer * rng.random_range(0.6..1.0);
        let p = [centre[0] + r * angle.cos(), centre[1] + r * angle.sin()];
        let (lon_lat, back) = place(geo, p)?;
        coordinates.push(lon_lat);
        ring.push(back);
    }
    coordinates.push(coordinates[0]);
    ring.push(ring[0]);
    Ok(Drawn {
        feature: json!({
            "type": "Feature",
            "properties": { "name": name },
            "geometry": { "type": "Polygon", "coordinates": [coordinates] },
        }),
        zone: Zone::Polygon {
            rings: vec![ring],
            name: Some(name),
            limits: crate::zones::Limits::NONE,
        },
    })
}

/// The zone file of `count` zones for scenario `k` whose start and goal
/// (map frame, metres) are `ends`: each zone's boundary more than the
/// danger zone's reach (`D + S`) plus 20 cells (`CLEARANCE`) from both, the
/// draws from the stream of part `ZONES` of `k`. JSON, one feature a
/// line, a final newline.
///
/// Errors: a position the CRS cannot convert (none of the terrain's do).
pub fn zones(k: u64, count: usize, ends: [[f64; 2]; 2], uav: Uav) -> Result<String> {
    let geo = Geo::new(Georef::Map {
        epsg: u32::from(EPSG),
    })?;
    let reach = uav.size + uav.danger_distance + CLEARANCE * CELL;
    let mut rng = stream(k, ZONES);
    let mut drawn: Vec<Drawn> = Vec::with_capacity(count);
    while drawn.len() < count {
        let d = draw(&mut rng, &geo, drawn.len())?;
        let clear = |p: [f64; 2]| d.zone.gap([p[0], p[1], 0.0], [p[0], p[1], 0.0]) > reach;
        if ends.iter().all(|&p| clear(p)) {
            drawn.push(d);
        }
    }
    // One feature a line: a reader sees the zones, not a column of numbers.
    let features = drawn
        .iter()
        .map(|d| serde_json::to_string(&d.feature).map(|f| format!("    {f}")))
        .collect::<std::result::Result<Vec<_>, _>>()
        .map_err(|e| Error::json("generated zones", &e))?;
    let text = format!(
        "{{\n  \"type\": \"FeatureCollection\",\n  \"features\": [\n{}\n  ]\n}}\n",
        features.join(",\n")
    );
    // What the scenario's loader will make of the file: the same zones.
    let to_frame = |lat: f64, lon: f64| geo.from_wgs84(lat, lon);
    let read = zones::parse(&text, "generated zones", &to_frame)?;
    debug_assert_eq!(
        read,
        drawn.iter().map(|d| d.zone.clone()).collect::<Vec<_>>()
    );
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::classes::{TIEPOINT, to_map};

    const UAV: Uav = Uav {
        size: 30.0,
        danger_distance: 300.0,
        speeds: None,
    };

    fn ends() -> [[f64; 2]; 2] {
        [to_map([60.0, 70.0]), to_map([840.0, 820.0])]
    }

    #[test]
    fn the_zones_load_avoid_start_and_goal_and_lie_inside_the_terrain() {
        let geo = Geo::new(Georef::Map {
            epsg: u32::from(EPSG),
        })
        .unwrap();
        let to_frame = |lat: f64, lon: f64| geo.from_wgs84(lat, lon);
        let mut kinds = [0, 0];
        for k in 0..10 {
            let text = zones(k, 6, ends(), UAV).unwrap();
            let read = zones::parse(&text, "test", &to_frame).unwrap();
            assert_eq!(read.len(), 6);
            for z in &read {
                for p in ends() {
                    let q = [p[0], p[1], 0.0];
                    assert!(!z.contains(p[0], p[1]));
                    assert!(z.gap(q, q) > 930.0, "{k}: {z:?}");
                }
                let b = z.bbox();
                assert!(b.x[0] > TIEPOINT[0] && b.x[1] < TIEPOINT[0] + 27_000.0);
                assert!(b.y[0] > TIEPOINT[1] - 27_000.0 && b.y[1] < TIEPOINT[1]);
                kinds[usize::from(matches!(z, Zone::Polygon { .. }))] += 1;
            }
        }
        assert!(kinds[0] > 5 && kinds[1] > 5, "{kinds:?} circles, polygons");
    }

    #[test]
    fn a_circle_is_a_point_with_its_radius_in_metres() {
        let text = zones(3, 8, ends(), UAV).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        for f in v["features"].as_array().unwrap() {
            if f["geometry"]["type"] == "Point" {
                let r = f["properties"]["radius"].as_f64().unwrap();
                assert!((1200.0..=2400.0).contains(&r), "{r}");
                assert_eq!(r, r.round());
            } else {
                let ring = f["geometry"]["coordinates"][0].as_array().unwrap();
                assert!((6..=9).contains(&ring.len()));
                assert_eq!(ring.first(), ring.last());
            }
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_file() {
        assert_eq!(
            zones(9, 4, ends(), UAV).unwrap(),
            zones(9, 4, ends(), UAV).unwrap()
        );
        assert_ne!(
            zones(9, 4, ends(), UAV).unwrap(),
            zones(10, 4, ends(), UAV).unwrap()
        );
    }
}
