//! Zones with floors and ceilings, ED-269 zone files and the vertical
//! datum, through the binary (docs/frames.md, "Floors and ceilings", "ED-269
//! files", "Vertical datum"; docs/outputs.md on the geofence).

mod common;

use common::{nmopso, ok};
use serde_json::{Value, json};
use std::path::Path;

/// christmas-geo's DEM, by absolute path so a scenario anywhere finds it.
fn dem() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/ChristmasGeo.tif")
        .display()
        .to_string()
}

/// christmas-geo without its threats and zones, with `nodes` nodes, and
/// `extra` merged in (e.g. `no_fly`, `vertical_datum`).
fn scenario(dir: &Path, nodes: usize, extra: Value) {
    let mut s: Value =
        serde_json::from_str(include_str!("../scenarios/christmas-geo.json")).unwrap();
    s["terrain"] = json!({ "dem": dem() });
    s["threats"] = json!([]);
    s["nodes"] = json!(nodes);
    s.as_object_mut().unwrap().remove("no_fly");
    for (k, v) in extra.as_object().unwrap() {
        s[k] = v.clone();
    }
    std::fs::write(dir.join("s.json"), serde_json::to_vec(&s).unwrap()).unwrap();
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Start and goal of christmas-geo, degrees.
const START: (f64, f64) = (-10.466086, 105.573821);
const GOAL: (f64, f64) = (-10.499937, 105.608152);

/// A circle zone of `radius` m on the middle of the start-goal line, with
/// `properties` besides its name and radius.
fn middle_circle(radius: f64, properties: Value) -> Value {
    let (lat, lon) = (0.5 * (START.0 + GOAL.0), 0.5 * (START.1 + GOAL.1));
    let mut p = json!({ "name": "hospital", "radius": radius });
    for (k, v) in properties.as_object().unwrap() {
        p[k] = v.clone();
    }
    json!({ "type": "FeatureCollection", "features": [{
        "type": "Feature", "properties": p,
        "geometry": { "type": "Point", "coordinates": [lon, lat] }
    }]})
}

/// Start and goal of the scenario `s.json` in its frame (`[x, y]`), read
/// from the front of a tiny run.
fn start_and_goal(dir: &Path) -> ([f64; 2], [f64; 2]) {
    ok(&nmopso(
        dir,
        &[
            "plan",
            "s.json",
            "--particles",
            "4",
            "--iterations",
            "1",
            "--quiet",
            "--out",
            "probe.json",
        ],
    ));
    let f: Value = serde_json::from_slice(&std::fs::read(dir.join("probe.json")).unwrap()).unwrap();
    let p = |k: &str| {
        let v = &f["problem"][k];
        [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()]
    };
    (p("start"), p("goal"))
}

/// `n` interior nodes evenly on the straight line from `a` to `b`, all
/// `h` above the ground.
fn straight(a: [f64; 2], b: [f64; 2], n: usize, h: f64) -> Value {
    let nodes: Vec<Value> = (1..=n)
        .map(|k| {
            let t = k as f64 / (n + 1) as f64;
            json!([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), h])
        })
        .collect();
    json!({ "waypoints": nodes })
}

/// `evaluate` of the paths at each height of `heights`: feasible or not,
/// and F2.
fn evaluate(dir: &Path, heights: &[f64], nodes: usize) -> Vec<(bool, Option<f64>)> {
    let (a, b) = start_and_goal(dir);
    let paths: Vec<Value> = heights.iter().map(|&h| straight(a, b, nodes, h)).collect();
    std::fs::write(dir.join("paths.json"), serde_json::to_vec(&paths).unwrap()).unwrap();
    let out: Value =
        serde_json::from_str(&ok(&nmopso(dir, &["evaluate", "s.json", "paths.json"]))).unwrap();
    out.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["feasible"].as_bool().unwrap(),
                r["objectives"][1].as_f64(),
            )
        })
        .collect()
}

const NODES: usize = 24;

#[test]
fn a_60_m_agl_ceiling_lets_a_path_at_90_m_pass_over_and_refuses_one_at_50_m() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // Without a zone both straight paths are feasible and F2 is 0: what
    // follows is the zone's doing.
    scenario(dir, NODES, json!({}));
    let free = evaluate(dir, &[90.0, 50.0], NODES);
    assert_eq!(free, vec![(true, Some(0.0)), (true, Some(0.0))]);
    // A 300 m circle on the line, from the ground to 60 m AGL.
    let ceiling = json!({ "upper": { "value": 60, "reference": "AGL", "unit": "m" } });
    std::fs::write(
        dir.join("z.geojson"),
        serde_json::to_vec(&middle_circle(300.0, ceiling)).unwrap(),
    )
    .unwrap();
    scenario(dir, NODES, json!({ "no_fly": "z.geojson" }));
    let with = evaluate(dir, &[90.0, 50.0], NODES);
    assert!(
        with[0].0,
        "90 m AGL passes over a 60 m AGL ceiling: {with:?}"
    );
    assert!(!with[1].0, "50 m AGL is inside the zone: {with:?}");
    assert_eq!(with[1].1, None, "F2 is infinite inside it");
    // Over it, the zone is within D + S = 55 m (30 m below, give or take
    // the ground between the nodes): F2 counts it, less than 1.
    let f2 = with[0].1.unwrap();
    assert!(f2 > 0.0 && f2 < 1.0, "{f2}");
    // The same circle without its ceiling, a prism, refuses both.
    std::fs::write(
        dir.join("z.geojson"),
        serde_json::to_vec(&middle_circle(300.0, json!({}))).unwrap(),
    )
    .unwrap();
    let prism = evaluate(dir, &[90.0, 50.0], NODES);
    assert_eq!(prism, vec![(false, None), (false, None)]);
    // The same verdicts in feet.
    let feet = json!({ "upper": { "value": 196.85, "reference": "AGL", "unit": "ft" } });
    std::fs::write(
        dir.join("z.geojson"),
        serde_json::to_vec(&middle_circle(300.0, feet)).unwrap(),
    )
    .unwrap();
    let in_feet = evaluate(dir, &[90.0, 50.0], NODES);
    assert!(in_feet[0].0 && !in_feet[1].0, "{in_feet:?}");
    // 196.85 ft is 60.00018 m: each term moves by at most 0.00018 / S.
    let (m, ft) = (with[0].1.unwrap(), in_feet[0].1.unwrap());
    assert!((m - ft).abs() <= 0.00018 / 50.0, "{m} {ft}");
}

#[test]
fn a_floor_lets_a_path_pass_under_a_zone() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // From 110 m AGL up: the path at 50 m passes under (60 m below, beyond
    // D + S = 55 m only where the ground is even; at least feasible), the
    // one at 115 m is inside.
    let floor = json!({ "lower": { "value": 110, "reference": "AGL" } });
    std::fs::write(
        dir.join("z.geojson"),
        serde_json::to_vec(&middle_circle(300.0, floor)).unwrap(),
    )
    .unwrap();
    scenario(dir, NODES, json!({ "no_fly": "z.geojson" }));
    let r = evaluate(dir, &[50.0, 115.0], NODES);
    assert!(r[0].0, "{r:?}");
    assert!(!r[1].0, "{r:?}");
}

/// The ED-269 fixture: two zones near christmas-geo's path, one a polygon
/// volume from the ground to 60 m AGL, one a circle in feet from the ground
/// up, unlimited.
fn ed269_fixture() -> Value {
    serde_json::from_str(include_str!("data/ed269-christmas.json")).unwrap()
}

#[test]
fn an_ed269_file_plans_and_exports_with_only_the_expressible_zone_fenced() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(
        dir.join("zones.json"),
        serde_json::to_vec(&ed269_fixture()).unwrap(),
    )
    .unwrap();
    scenario(
        dir,
        10,
        json!({ "no_fly": "zones.json", "vertical_datum": "egm96" }),
    );
    let listed = ok(&nmopso(dir, &["validate", "s.json"]));
    assert!(
        listed.contains("no-fly zones: 2 (from zones.json)"),
        "{listed}"
    );
    assert!(
        listed.contains("\"Ospedale\"") && listed.contains("from 0 m AGL to 60 m AGL"),
        "{listed}"
    );
    ok(&nmopso(
        dir,
        &[
            "plan",
            "s.json",
            "--particles",
            "40",
            "--iterations",
            "30",
            "--seed",
            "3",
            "--quiet",
            "--out",
            "f.json",
        ],
    ));
    let front: Value = serde_json::from_slice(&std::fs::read(dir.join("f.json")).unwrap()).unwrap();
    let zones = front["problem"]["zones"].as_array().unwrap();
    assert_eq!(zones.len(), 2, "{zones:?}");
    assert_eq!(zones[0]["name"], "Ospedale");
    assert_eq!(
        zones[0]["limits"],
        json!({ "lower": { "agl": 0.0 }, "upper": { "agl": 60.0 } })
    );
    // 1,000 ft is 304.8 m, the radius and the limit alike.
    assert_eq!(zones[1]["kind"], "circle");
    assert!((zones[1]["radius"].as_f64().unwrap() - 304.8).abs() < 1e-9);
    assert_eq!(zones[1]["name"], "RADAR");
    assert_eq!(front["problem"]["vertical_datum"], "egm96");
    // Every planned path keeps out of the circle, which blocks all heights:
    // each segment's horizontal distance to its centre exceeds R + D.
    let (cx, cy, r) = (
        zones[1]["x"].as_f64().unwrap(),
        zones[1]["y"].as_f64().unwrap(),
        304.8 + 5.0,
    );
    for s in front["solutions"].as_array().unwrap() {
        let w: Vec<Vec<f64>> = serde_json::from_value(s["waypoints"].clone()).unwrap();
        for p in w.windows(2) {
            let d = common::distance_to_segment(cx, cy, &p[0], &p[1]);
            assert!(d > r, "a segment {d} m from the circle's centre");
        }
    }
    let out = nmopso(
        dir,
        &[
            "export",
            "f.json",
            "--mission",
            "m.plan",
            "--alt-frame",
            "amsl",
        ],
    );
    let text = ok(&out);
    assert!(
        text.contains("heights above sea level (the EGM96 geoid, the DEM's datum)"),
        "{text}"
    );
    let warnings = stderr(&out);
    let left: Vec<&str> = warnings
        .lines()
        .filter(|l| l.contains("the geofence leaves out"))
        .collect();
    assert_eq!(left.len(), 1, "{warnings}");
    assert!(
        left[0].contains("problem.zones[0] (\"Ospedale\") (from 0 m AGL to 60 m AGL)")
            && !left[0].contains("RADAR"),
        "{}",
        left[0]
    );
    assert!(
        !warnings.contains("vertical datum"),
        "the datum is stated: {warnings}"
    );
    let plan: Value = serde_json::from_slice(&std::fs::read(dir.join("m.plan")).unwrap()).unwrap();
    let fence = &plan["geoFence"];
    assert_eq!(fence["polygons"].as_array().unwrap().len(), 0, "{fence}");
    let circles = fence["circles"].as_array().unwrap();
    assert_eq!(
        circles.len(),
        1,
        "no threats, the one unlimited zone: {fence}"
    );
    assert!((circles[0]["circle"]["radius"].as_f64().unwrap() - 304.8).abs() < 1e-6);
}

#[test]
fn an_amsl_export_without_a_stated_datum_warns() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    scenario(dir, 10, json!({}));
    ok(&nmopso(
        dir,
        &[
            "plan",
            "s.json",
            "--particles",
            "10",
            "--iterations",
            "3",
            "--quiet",
            "--out",
            "f.json",
        ],
    ));
    let out = nmopso(dir, &["export", "f.json", "--mission", "m.plan", "--force"]);
    ok(&out);
    let warnings = stderr(&out);
    assert_eq!(
        warnings
            .lines()
            .filter(|l| l.contains("does not state its vertical datum"))
            .count(),
        1,
        "{warnings}"
    );
    // Relative altitudes do not depend on it.
    let out = nmopso(
        dir,
        &[
            "export",
            "f.json",
            "--mission",
            "r.plan",
            "--alt-frame",
            "relative",
            "--force",
        ],
    );
    ok(&out);
    assert!(!stderr(&out).contains("vertical datum"), "{}", stderr(&out));
}

/// Run `validate` on a scenario with the zone file `zones` (written as
/// `file`) and `extra` fields; its exit code and stderr.
fn refused(file: &str, zones: &Value, extra: Value) -> (Option<i32>, String, String) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join(file), serde_json::to_vec(zones).unwrap()).unwrap();
    let mut fields = json!({ "no_fly": file });
    for (k, v) in extra.as_object().unwrap() {
        fields[k] = v.clone();
    }
    scenario(dir, 10, fields);
    let out = nmopso(dir, &["validate", "s.json"]);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr(&out),
    )
}

#[test]
fn malformed_limits_are_one_line_naming_file_feature_field_and_value() {
    let cases = [
        (
            json!({ "upper": { "value": 60, "reference": "MSL" } }),
            "features[0] (\"hospital\").properties.upper.reference",
            "\"MSL\"",
        ),
        (
            json!({ "upper": { "value": "60", "reference": "AGL" } }),
            "features[0] (\"hospital\").properties.upper.value",
            "\"60\"",
        ),
        (
            json!({ "lower": { "value": -5, "reference": "AGL" } }),
            "features[0] (\"hospital\").properties.lower.value",
            "-5",
        ),
        (
            json!({ "upper": { "value": 60, "reference": "AGL", "unit": "yd" } }),
            "features[0] (\"hospital\").properties.upper.unit",
            "\"yd\"",
        ),
        (
            json!({ "upper": { "value": 60, "reference": "AGL", "units": "m" } }),
            "features[0] (\"hospital\").properties.upper.units",
            "\"m\"",
        ),
        (
            json!({ "lower": { "value": 80, "reference": "AGL" },
                    "upper": { "value": 60, "reference": "AGL" } }),
            "features[0] (\"hospital\").properties",
            "lower 80 m AGL upper 60 m AGL",
        ),
        (
            json!({ "upper": 60 }),
            "features[0] (\"hospital\").properties.upper",
            "60",
        ),
        // A WGS84 limit needs an ellipsoidal DEM; no datum is stated here.
        (
            json!({ "upper": { "value": 300, "reference": "WGS84" } }),
            "features[0] (\"hospital\").properties.upper.reference",
            "\"WGS84\"",
        ),
    ];
    for (properties, field, value) in cases {
        let (code, stdout, err) =
            refused("z.geojson", &middle_circle(300.0, properties), json!({}));
        assert_eq!(code, Some(2), "{field}: {err}");
        assert!(stdout.is_empty(), "no partial output: {stdout}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{err}");
        assert!(
            lines[0].contains("z.geojson") && lines[0].contains(field) && lines[0].contains(value),
            "{field} {value}: {}",
            lines[0]
        );
    }
}

#[test]
fn the_datum_decides_which_height_references_are_accepted() {
    let wgs84 = json!({ "upper": { "value": 300, "reference": "WGS84" } });
    let amsl = json!({ "upper": { "value": 300, "reference": "AMSL" } });
    let zone = |p: &Value| middle_circle(300.0, p.clone());
    // WGS84 over an ellipsoidal DEM, AMSL over a geoid-based one or an
    // unstated one: accepted.
    for (p, datum) in [
        (&wgs84, json!("ellipsoid")),
        (&amsl, json!("egm2008")),
        (&amsl, Value::Null),
    ] {
        let extra = if datum.is_null() {
            json!({})
        } else {
            json!({ "vertical_datum": datum })
        };
        let (code, stdout, err) = refused("z.geojson", &zone(p), extra);
        assert_eq!(code, Some(0), "{p} {datum}: {err}");
        assert!(stdout.contains("to 300 m (DEM heights)"), "{stdout}");
    }
    // AMSL over an ellipsoidal DEM, WGS84 over EGM96: refused.
    for (p, datum) in [(&amsl, "ellipsoid"), (&wgs84, "egm96")] {
        let (code, _, err) = refused("z.geojson", &zone(p), json!({ "vertical_datum": datum }));
        assert_eq!(code, Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("properties.upper.reference"), "{err}");
    }
    // An unknown datum is the scenario's error.
    let (code, _, err) = refused(
        "z.geojson",
        &zone(&amsl),
        json!({ "vertical_datum": "navd88" }),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("navd88"), "{err}");
}

#[test]
fn malformed_ed269_volumes_are_one_line_naming_zone_volume_and_field() {
    let good = ed269_fixture();
    let mut cases: Vec<(Value, &str, &str)> = Vec::new();
    let mut no_unit = good.clone();
    no_unit["features"][1]["geometry"][0]
        .as_object_mut()
        .unwrap()
        .remove("uomDimensions");
    cases.push((
        no_unit,
        "features[1] (\"RADAR\").geometry[0].uomDimensions",
        "(missing)",
    ));
    let mut bad_ref = good.clone();
    bad_ref["features"][0]["geometry"][0]["upperVerticalReference"] = json!("SFC");
    cases.push((
        bad_ref,
        "features[0] (\"Ospedale\").geometry[0].upperVerticalReference",
        "\"SFC\"",
    ));
    let mut bad_shape = good.clone();
    bad_shape["features"][1]["geometry"][0]["horizontalProjection"]["type"] = json!("Ellipse");
    cases.push((
        bad_shape,
        "features[1] (\"RADAR\").geometry[0].horizontalProjection.type",
        "\"Ellipse\"",
    ));
    let mut no_radius = good.clone();
    no_radius["features"][1]["geometry"][0]["horizontalProjection"]["radius"] = json!(0);
    cases.push((
        no_radius,
        "features[1] (\"RADAR\").geometry[0].horizontalProjection.radius",
        "0",
    ));
    let mut open_ring = good.clone();
    open_ring["features"][0]["geometry"][0]["horizontalProjection"]["coordinates"][0]
        .as_array_mut()
        .unwrap()
        .pop();
    cases.push((
        open_ring,
        "features[0] (\"Ospedale\").geometry[0].horizontalProjection.coordinates[0]",
        "",
    ));
    for (doc, field, value) in cases {
        let (code, stdout, err) = refused("zones.json", &doc, json!({}));
        assert_eq!(code, Some(2), "{field}: {err}");
        assert!(stdout.is_empty(), "{stdout}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains("zones.json") && err.contains(field) && err.contains(value),
            "{field} {value}: {err}"
        );
    }
}

/// A 60 m AGL ceiling over christmas-geo's real ground: for segments
/// crossing the zone at heights around the ceiling, the 3D gap is the
/// vertical separation an independent dense sampler of the ground finds
/// (2,000 points a segment, bilinear ground as the problem holds it), to
/// within 0.5 m (the terrain walk samples at most half a spacing apart).
#[test]
fn an_agl_ceiling_over_real_ground_is_measured_along_the_segment() {
    use nmopso::scenario::Source;
    use nmopso::zones::Zone;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let ceiling = json!({ "upper": { "value": 60, "reference": "AGL" } });
    std::fs::write(
        dir.join("z.geojson"),
        serde_json::to_vec(&middle_circle(300.0, ceiling)).unwrap(),
    )
    .unwrap();
    scenario(dir, 10, json!({ "no_fly": "z.geojson" }));
    let problem = Source::load(dir.join("s.json").to_str().unwrap())
        .unwrap()
        .problem(None, None)
        .unwrap();
    let zone: &Zone = &problem.zones[0];
    let Zone::Circle { x, y, .. } = *zone else {
        panic!("a circle")
    };
    let ground = |p: [f64; 2]| problem.terrain.height_at(p[0], p[1]);
    let mut checked = 0;
    for k in 0..40 {
        // Segments through the centre at angle k, 500 m long, from 70 to
        // 110 m above the ground at their ends.
        let angle = k as f64 * 0.157;
        let (dx, dy) = (250.0 * angle.cos(), 250.0 * angle.sin());
        let (p, q) = ([x - dx, y - dy], [x + dx, y + dy]);
        let (h0, h1) = (70.0 + k as f64, 110.0 - k as f64 * 0.5);
        let a = [p[0], p[1], ground(p) + h0];
        let b = [q[0], q[1], ground(q) + h1];
        let lowest = (0..=2000)
            .map(|i| {
                let t = i as f64 / 2000.0;
                let s = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                a[2] + t * (b[2] - a[2]) - ground(s)
            })
            .fold(f64::INFINITY, f64::min);
        let want = (lowest - 60.0).max(0.0);
        let got = zone.gap_3d(a, b, &problem.terrain);
        assert!(
            (got - want).abs() <= 0.5,
            "segment {k}: 3D gap {got}, the dense sampler's {want}"
        );
        checked += usize::from(want > 1.0);
    }
    // Most of them pass over the ceiling, so the vertical part was tested.
    assert!(checked >= 20, "{checked}");
}
