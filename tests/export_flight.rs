//! `export` flies the picked path before it writes it (issue 26): a front
//! whose planned path keeps 40 m over a ridge everywhere, and whose flown
//! path, the corner over the crest cut by WPNAV_RADIUS, comes lower.
//!
//! The fixture: a tent-shaped ridge (a DEM written here, 10 m cells, the
//! crest 150 m high, the flanks sloping 1 in 2) and one path over it, from
//! 200 m west of the crest to 200 m east, climbing and descending at the
//! flanks' slope, 40 m above them all along. Cut by the chord from `r`
//! before the crest waypoint to `r` after it (both `r / 2` m below it), the
//! copter passes the crest at `40 - r / 2` m.

mod common;

use common::{nmopso, ok};
use nmopso::terrain::write::{GeoTiff, geotiff};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

const CREST_E: f64 = 500_305.0;
const ROW_N: f64 = 4_000_105.0;

fn tent_dem(dir: &Path) {
    let (columns, rows) = (61, 21);
    let mut heights = Vec::with_capacity(columns * rows);
    for _ in 0..rows {
        for i in 0..columns {
            // Cell centres at 500005 + 10 i.
            let e = 500_005.0 + 10.0 * i as f64;
            heights.push((150.0 - 0.5 * (e - CREST_E).abs()).max(0.0) as f32);
        }
    }
    let bytes = geotiff(&GeoTiff {
        columns,
        rows,
        heights: &heights,
        pixel_scale: [10.0, 10.0],
        tiepoint: [500_000.0, 4_000_210.0],
        epsg: 32633,
        citation: "WGS 84 / UTM zone 33N",
    })
    .unwrap();
    std::fs::write(dir.join("tent.tif"), bytes).unwrap();
}

/// Plan the tent with a wide band (any path will do), then put the one
/// path of the fixture in the front, with its clearances worked by hand
/// and a 30..120 m band.
fn tent_front(dir: &Path) -> PathBuf {
    tent_dem(dir);
    let scenario = json!({
        "name": "tent", "frame": "map",
        "terrain": { "dem": "tent.tif" },
        "start": [500_105.0, ROW_N, 40], "goal": [500_505.0, ROW_N, 40],
        "altitude": { "min": 1, "max": 400 },
        "uav": { "size": 1, "danger_distance": 5 },
        "threats": [ { "x": 500_580.0, "y": 4_000_030.0, "radius": 5 } ],
        "nodes": 1
    });
    std::fs::write(dir.join("tent.json"), scenario.to_string()).unwrap();
    ok(&nmopso(
        dir,
        &[
            "plan",
            "tent.json",
            "--particles",
            "10",
            "--iterations",
            "3",
            "--quiet",
            "--out",
            "planned.json",
        ],
    ));
    let text = std::fs::read_to_string(dir.join("planned.json")).unwrap();
    let mut front: Value = serde_json::from_str(&text).unwrap();
    front["problem"]["altitude_min"] = json!(30.0);
    front["problem"]["altitude_max"] = json!(120.0);
    let typed = nmopso::front::FrontFile::read(&dir.join("planned.json")).unwrap();
    let geo = nmopso::geo::Geo::new(typed.problem.georef.unwrap()).unwrap();
    let wps = [
        [500_105.0, ROW_N, 90.0],
        [CREST_E, ROW_N, 190.0],
        [500_505.0, ROW_N, 90.0],
    ];
    let lat_lon: Vec<[f64; 3]> = wps
        .iter()
        .map(|w| {
            let [lat, lon] = geo.to_wgs84(w[0], w[1]).unwrap();
            [lat, lon, w[2]]
        })
        .collect();
    let mut s = front["solutions"][0].clone();
    let obj = s.as_object_mut().unwrap();
    obj.remove("nav");
    obj.insert("waypoints".into(), json!(wps));
    obj.insert("agl".into(), json!([40.0, 40.0, 40.0]));
    obj.insert("geo".into(), json!(lat_lon));
    obj.insert("max_turn_deg".into(), json!(0.0));
    obj.insert("max_climb_deg".into(), json!(0.5f64.atan().to_degrees()));
    let start = json!({ "segment": 0, "point": wps[0] });
    obj.insert("min_clearance".into(), json!(40.0));
    obj.insert("lowest".into(), start.clone());
    obj.insert("max_agl".into(), json!(40.0));
    obj.insert("highest".into(), start);
    front["solutions"] = json!([s]);
    let path = dir.join("tent.front.json");
    std::fs::write(&path, front.to_string()).unwrap();
    path
}

fn export(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "export",
        "tent.front.json",
        "--mission",
        "tent.plan",
        "--pick",
        "index:0",
        "--rate",
        "100",
        // Relative altitudes: no vertical-datum warning beside the ones
        // these tests count.
        "--alt-frame",
        "relative",
    ];
    args.extend_from_slice(extra);
    nmopso(dir, &args)
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// The lowest flown height over the crest for a corner radius `r`.
fn crest_clearance(r: f64) -> f64 {
    40.0 - r / 2.0
}

#[test]
fn the_planned_path_keeps_40_m_and_the_default_radius_flies_it_at_39() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    tent_front(dir);
    // simulate agrees with the hand-worked crest clearance.
    ok(&nmopso(
        dir,
        &[
            "simulate",
            "tent.front.json",
            "--pick",
            "index:0",
            "--rate",
            "100",
            "--json",
            "sim.json",
        ],
    ));
    let sim: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sim.json")).unwrap()).unwrap();
    let low = sim["min_clearance_m"].as_f64().unwrap();
    assert!((low - crest_clearance(2.0)).abs() < 0.05, "{low}");
    assert!((sim["min_clearance_at"]["x"].as_f64().unwrap() - CREST_E).abs() < 0.2);
    assert_eq!(sim["planned_in_band"], true);
    assert_eq!(sim["leaves_band"], false);
    let out = export(dir, &[]);
    ok(&out);
    assert!(!stderr(&out).contains("flown"), "{}", stderr(&out));
    assert!(dir.join("tent.plan").exists());
}

#[test]
fn a_radius_that_takes_the_crest_below_the_band_floor_warns() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    tent_front(dir);
    // r = 30: 25 m over the crest, under the 30 m floor.
    let out = export(dir, &["--radius", "30"]);
    ok(&out);
    let err = stderr(&out);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.starts_with(
            "warning: tent.front.json: solutions[0]: flown, it leaves the altitude band 30..120 m"
        ),
        "{err}"
    );
    assert!(
        err.contains(&format!("down to {:.1} m", crest_clearance(30.0))),
        "{err}"
    );
    assert!(dir.join("tent.plan").exists());
    // simulate --pick all names it as the member flown out of the band.
    let stdout = ok(&nmopso(
        dir,
        &[
            "simulate",
            "tent.front.json",
            "--pick",
            "all",
            "--radius",
            "30",
            "--rate",
            "100",
            "--json",
            "all.json",
        ],
    ));
    assert!(
        stdout
            .contains("1 of 1 members leave the altitude band flown that keep it planned: index:0"),
        "{stdout}"
    );
    let all: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("all.json")).unwrap()).unwrap();
    assert_eq!(all["leaves_band"], json!([0]));
    let low = all["members"][0]["min_clearance_m"].as_f64().unwrap();
    assert!((low - crest_clearance(30.0)).abs() < 0.05, "{low}");
}

#[test]
fn a_radius_that_takes_the_crest_into_the_ground_is_refused_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    tent_front(dir);
    // r = 90: 5 m below the crest.
    let out = export(dir, &["--radius", "90", "--geojson", "tent.geojson"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("solutions[0]"), "{err}");
    assert!(
        err.contains(&format!(
            "comes {:.2} m above the ground",
            crest_clearance(90.0)
        )),
        "{err}"
    );
    assert!(err.contains("closer than the UAV size (1 m)"), "{err}");
    assert!(err.contains("keeps 40.00 m"), "{err}");
    assert!(err.contains("--force"), "{err}");
    assert!(out.stdout.is_empty());
    assert!(!dir.join("tent.plan").exists());
    assert!(!dir.join("tent.geojson").exists());
    // Nothing beside them either: no temporary left behind.
    let names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert!(
        names
            .iter()
            .all(|n| !n.contains("tent.plan") && !n.contains("geojson")),
        "{names:?}"
    );

    // --force writes it, and says why it would have been refused.
    let out = export(dir, &["--radius", "90", "--force"]);
    ok(&out);
    let err = stderr(&out);
    assert!(err.contains("closer than the UAV size"), "{err}");
    assert!(err.contains("leaves the altitude band"), "{err}");
    assert!(dir.join("tent.plan").exists());
}
