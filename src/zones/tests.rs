use super::*;

/// Frame = degrees as they are: the geometry below is worked out on the
/// numbers of the file.
fn same(lat: f64, lon: f64) -> Result<[f64; 2]> {
    Ok([lon, lat])
}

fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
}

fn at(x: f64, y: f64) -> [f64; 3] {
    [x, y, 123.0]
}

fn near(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} vs {b}");
}

fn ten() -> Zone {
    Zone::Polygon {
        rings: vec![square(0.0, 0.0, 10.0, 10.0)],
        name: None,
        limits: crate::zones::Limits::NONE,
    }
}

fn ten_with_hole() -> Zone {
    Zone::Polygon {
        rings: vec![square(0.0, 0.0, 10.0, 10.0), square(3.0, 3.0, 7.0, 7.0)],
        name: None,
        limits: crate::zones::Limits::NONE,
    }
}

#[test]
fn gap_to_a_square_is_the_distance_to_its_nearest_edge_or_corner() {
    let z = ten();
    // Parallel to the edge x = 10, two to its right.
    near(z.gap(at(12.0, 2.0), at(12.0, 8.0)), 2.0);
    // Nearest the corner (10, 10) from the start (13, 14): a 3-4-5 triangle.
    near(z.gap(at(13.0, 14.0), at(20.0, 20.0)), 5.0);
    // Below the square, its nearest point (4, -3) to the edge y = 0.
    near(z.gap(at(-4.0, -3.0), at(4.0, -3.0)), 3.0);
    // Through the boundary, and wholly inside.
    assert_eq!(z.gap(at(5.0, 5.0), at(15.0, 5.0)), 0.0);
    assert_eq!(z.gap(at(2.0, 2.0), at(8.0, 8.0)), 0.0);
    // Across the whole square, both ends outside.
    assert_eq!(z.gap(at(-1.0, 5.0), at(11.0, 5.0)), 0.0);
    // A single point one unit off the corner diagonal: sqrt(2).
    near(z.gap(at(11.0, 11.0), at(11.0, 11.0)), 2f64.sqrt());
}

#[test]
fn a_segment_in_a_hole_is_as_far_as_the_hole_s_edge() {
    let z = ten_with_hole();
    // In the hole [3, 7]^2, one from its left and right edges.
    near(z.gap(at(4.0, 5.0), at(6.0, 5.0)), 1.0);
    // The hole's centre: two from every edge.
    near(z.gap(at(5.0, 5.0), at(5.0, 5.0)), 2.0);
    // In the filled band between the outer ring and the hole.
    assert_eq!(z.gap(at(1.0, 1.0), at(2.0, 1.0)), 0.0);
    // From the hole out through its edge x = 7 into the filled band.
    assert_eq!(z.gap(at(4.0, 5.0), at(8.0, 5.0)), 0.0);
    assert!(z.contains(1.0, 1.0) && !z.contains(5.0, 5.0) && !z.contains(11.0, 5.0));
}

#[test]
fn gap_to_a_circle_is_the_distance_to_its_axis_less_the_radius() {
    let z = Zone::Circle {
        x: 0.0,
        y: 0.0,
        radius: 3.0,
        name: None,
        limits: crate::zones::Limits::NONE,
    };
    near(z.gap(at(-10.0, 5.0), at(10.0, 5.0)), 2.0);
    // The axis is nearest the end (6, 8): 10 - 3.
    near(z.gap(at(6.0, 8.0), at(12.0, 16.0)), 7.0);
    assert_eq!(z.gap(at(-10.0, 1.0), at(10.0, 1.0)), 0.0);
    assert_eq!(z.gap(at(1.0, 1.0), at(1.0, 1.0)), 0.0);
    assert_eq!(
        z.bbox(),
        Bbox {
            x: [-3.0, 3.0],
            y: [-3.0, 3.0]
        }
    );
}

#[test]
fn the_box_cull_never_drops_a_segment_within_reach() {
    let b = ten().bbox();
    assert_eq!(
        b,
        Bbox {
            x: [0.0, 10.0],
            y: [0.0, 10.0]
        }
    );
    assert!(b.near(at(12.0, -50.0), at(12.0, 50.0), 2.5));
    assert!(!b.near(at(13.0, -50.0), at(13.0, 50.0), 2.5));
    assert!(!b.near(at(-5.0, 11.0), at(15.0, 11.0), 0.5));
}

fn feature(geometry: &str) -> String {
    format!(r#"{{"type": "Feature", "properties": {{}}, "geometry": {geometry}}}"#)
}

fn collection(features: &[String]) -> String {
    format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        features.join(",")
    )
}

fn polygon(rings: &str) -> String {
    feature(&format!(r#"{{"type": "Polygon", "coordinates": {rings}}}"#))
}

const SQUARE: &str = "[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]";

#[test]
fn polygons_multipolygons_and_points_become_zones() {
    let text = collection(&[
        polygon(&format!("[{SQUARE}, [[3, 3], [3, 7], [7, 7], [7, 3], [3, 3]]]")),
        feature(&format!(
            r#"{{"type": "MultiPolygon", "coordinates": [[{SQUARE}], [[[20, 0, 5], [30, 0, 5], [20, 10, 5], [20, 0, 5]]]]}}"#
        )),
        r#"{"type": "Feature", "properties": {"radius": 250, "name": "tower"}, "geometry": {"type": "Point", "coordinates": [-3.5, 40.25]}}"#.into(),
    ]);
    let zones = parse(&text, "z.geojson", &same).unwrap();
    assert_eq!(zones.len(), 4);
    assert_eq!(zones[0], ten_with_hole_ccw_hole_cw());
    assert_eq!(zones[1], ten());
    assert_eq!(
        zones[2],
        Zone::Polygon {
            rings: vec![vec![[20.0, 0.0], [30.0, 0.0], [20.0, 10.0], [20.0, 0.0]]],
            name: None,
            limits: crate::zones::Limits::NONE,
        }
    );
    assert_eq!(
        zones[3],
        Zone::Circle {
            x: -3.5,
            y: 40.25,
            radius: 250.0,
            name: Some("tower".into()),
            limits: crate::zones::Limits::NONE,
        }
    );
    // Positions go through the conversion as (lat, lon).
    let shifted = parse(&text, "z.geojson", &|lat, lon| Ok([lon + 100.0, lat * 2.0])).unwrap();
    assert_eq!(
        shifted[3],
        Zone::Circle {
            x: 96.5,
            y: 80.5,
            radius: 250.0,
            name: Some("tower".into()),
            limits: crate::zones::Limits::NONE,
        }
    );
    // The front file's form round-trips, the name with it.
    let json = serde_json::to_string(&zones).unwrap();
    assert!(json.contains(r#""kind":"circle""#), "{json}");
    assert!(json.contains(r#""name":"tower""#), "{json}");
    assert_eq!(serde_json::from_str::<Vec<Zone>>(&json).unwrap(), zones);
}

fn ten_with_hole_ccw_hole_cw() -> Zone {
    Zone::Polygon {
        rings: vec![
            square(0.0, 0.0, 10.0, 10.0),
            vec![[3.0, 3.0], [3.0, 7.0], [7.0, 7.0], [7.0, 3.0], [3.0, 3.0]],
        ],
        name: None,
        limits: crate::zones::Limits::NONE,
    }
}

#[test]
fn repeated_positions_in_a_row_are_dropped() {
    let text = collection(&[polygon(
        "[[[0, 0], [10, 0], [10, 0], [10, 10], [0, 10], [0, 0]]]",
    )]);
    assert_eq!(parse(&text, "z", &same).unwrap(), vec![ten()]);
}

/// The error of `text`, checked to be one line naming `field`.
fn error(text: &str, field: &str, reason: &str) -> String {
    let e = parse(text, "z.geojson", &same).unwrap_err().to_string();
    assert!(!e.contains('\n'), "{e}");
    assert!(e.starts_with("z.geojson: "), "{e}");
    assert!(e.contains(&format!("`{field}`")), "want {field}: {e}");
    assert!(e.contains(reason), "want {reason:?}: {e}");
    e
}

#[test]
fn a_file_that_is_not_a_feature_collection_is_refused() {
    error(r#"{"type": "Feature"}"#, "type", "FeatureCollection");
    error(r#"[1, 2]"#, "type", "FeatureCollection");
    error(
        r#"{"type": "FeatureCollection", "features": 3}"#,
        "features",
        "array",
    );
    let e = parse("{", "z.geojson", &same).unwrap_err().to_string();
    assert!(e.starts_with("z.geojson: line 1"), "{e}");
}

#[test]
fn each_bad_feature_is_named_by_its_index() {
    let good = polygon(&format!("[{SQUARE}]"));
    let with = |bad: String| collection(&[good.clone(), good.clone(), bad]);
    error(
        &with(feature(
            r#"{"type": "LineString", "coordinates": [[0, 0], [1, 1]]}"#,
        )),
        "features[2].geometry.type",
        "expected Polygon, MultiPolygon or Point",
    );
    error(
        &with(r#"{"type": "Feature", "geometry": null}"#.into()),
        "features[2].geometry",
        "needs a geometry",
    );
    error(
        &with(polygon("[[[0, 0], [10, 0], [10, 10], [0, 10]]]")),
        "features[2].geometry.coordinates[0]",
        "not closed",
    );
    error(
        &with(polygon("[[[0, 0], [10, 0], [0, 0]]]")),
        "features[2].geometry.coordinates[0]",
        "at least 4 positions",
    );
    // A bow tie: edges 0 and 2 cross at (5, 5).
    error(
        &with(polygon("[[[0, 0], [10, 10], [10, 0], [0, 10], [0, 0]]]")),
        "features[2].geometry.coordinates[0]",
        "crosses itself: edge 0",
    );
    // A spike back along the edge it came by.
    error(
        &with(polygon("[[[0, 0], [10, 0], [10, 10], [10, 5], [0, 0]]]")),
        "features[2].geometry.coordinates[0]",
        "crosses itself",
    );
    error(
        &with(polygon("[[[0, 0], [5, 0], [10, 0], [0, 0]]]")),
        "features[2].geometry.coordinates[0]",
        "no area",
    );
}

#[test]
fn each_bad_position_hole_or_point_is_named_by_its_feature_index() {
    let good = polygon(&format!("[{SQUARE}]"));
    let with = |bad: String| collection(&[good.clone(), good.clone(), bad]);
    error(
        &with(polygon("[[[0, 0], [200, 0], [10, 10], [0, 0]]]")),
        "features[2].geometry.coordinates[0][1]",
        "out of range",
    );
    error(
        &with(polygon("[[[0, 0], [10, 95], [10, 10], [0, 0]]]")),
        "features[2].geometry.coordinates[0][1]",
        "out of range",
    );
    error(
        &with(polygon(r#"[[[0, 0], [10, "x"], [10, 10], [0, 0]]]"#)),
        "features[2].geometry.coordinates[0][1]",
        "[lon, lat]",
    );
    error(
        &with(polygon(&format!(
            "[{SQUARE}, [[20, 3], [20, 7], [27, 7], [20, 3]]]"
        ))),
        "features[2].geometry.coordinates[1]",
        "hole outside the outer ring",
    );
    error(
        &with(polygon(&format!(
            "[{SQUARE}, [[5, 5], [15, 5], [15, 6], [5, 5]]]"
        ))),
        "features[2].geometry.coordinates[1]",
        "crosses ring 0",
    );
    error(
        &with(feature(&format!(
            r#"{{"type": "MultiPolygon", "coordinates": [[{SQUARE}], [[[0, 0], [1, 1], [1, 0], [0, 1], [0, 0]]]]}}"#
        ))),
        "features[2].geometry.coordinates[1][0]",
        "crosses itself",
    );
    let point = |props: &str| {
        format!(
            r#"{{"type": "Feature", "properties": {props}, "geometry": {{"type": "Point", "coordinates": [1, 2]}}}}"#
        )
    };
    error(
        &with(point("{}")),
        "features[2].properties.radius",
        "needs a radius",
    );
    error(
        &with(point("null")),
        "features[2].properties.radius",
        "(missing)",
    );
    error(
        &with(point(r#"{"radius": -5}"#)),
        "features[2].properties.radius",
        "> 0",
    );
    error(
        &with(point(r#"{"radius": "50 m"}"#)),
        "features[2].properties.radius",
        "\"50 m\"",
    );
    error(
        &with(r#"{"type": "Point", "coordinates": [1, 2]}"#.into()),
        "features[2].type",
        "must be \"Feature\"",
    );
}

#[test]
fn a_position_the_frame_cannot_hold_names_its_feature() {
    let text = collection(&[polygon(&format!("[{SQUARE}]"))]);
    let e = parse(&text, "z.geojson", &|lat, lon| {
        if lon > 5.0 {
            Err(Error::field("georeferencing", "point", lon, "off the map"))
        } else {
            Ok([lon, lat])
        }
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("`features[0].geometry.coordinates[0][1]` = [10,0]: cannot be placed"),
        "{e}"
    );
    assert!(e.contains("off the map") && !e.contains('\n'), "{e}");
    let nan = parse(&text, "z.geojson", &|_, _| Ok([f64::NAN, 0.0])).unwrap_err();
    assert!(nan.to_string().contains("not a finite point"), "{nan}");
}

#[test]
fn a_file_with_too_many_positions_is_refused_before_it_is_held() {
    let one = "[[[0, 0], [1, 0], [1, 1], [0, 0]]]";
    let many = vec![one; MAX_VERTICES / 4 + 1].join(",");
    let text = collection(&[feature(&format!(
        r#"{{"type": "MultiPolygon", "coordinates": [{many}]}}"#
    ))]);
    error(
        &text,
        "features[0].geometry.coordinates[25000][0][0]",
        "more than 100000 positions",
    );
    let features = vec![polygon(&format!("[{SQUARE}]")); MAX_FEATURES + 1];
    error(&collection(&features), "features", "at most 10000");
}

#[test]
fn a_start_in_or_near_a_zone_is_found() {
    let zones = [ten(), ten_with_hole()];
    assert_eq!(
        first_blocking(&zones, [5.0, 5.0, 0.0], 0.0, 1.0),
        Some((0, 0.0))
    );
    // 1.5 right of the square: clear of a UAV of size 1, not of size 2.
    assert_eq!(first_blocking(&zones, [11.5, 5.0, 0.0], 0.0, 1.0), None);
    assert_eq!(
        first_blocking(&zones, [11.5, 5.0, 0.0], 0.0, 2.0),
        Some((0, 1.5))
    );
    // In the hole of zone 1 but inside zone 0.
    assert_eq!(first_blocking(&zones[1..], [5.0, 5.0, 0.0], 0.0, 1.0), None);
}

/// A circle zone without a name or limits.
fn circle(x: f64, y: f64, radius: f64) -> Zone {
    Zone::Circle {
        x,
        y,
        radius,
        name: None,
        limits: Limits::NONE,
    }
}

/// A polygon zone of `rings` without a name or limits.
fn polygon_zone(rings: Vec<Vec<[f64; 2]>>) -> Zone {
    Zone::Polygon {
        rings,
        name: None,
        limits: Limits::NONE,
    }
}

#[test]
fn check_refuses_tampered_zones() {
    let ok = [ten_with_hole(), circle(1.0, 2.0, 3.0)];
    check(&ok, "f.json", "problem.zones", 1e9).unwrap();
    let bad = |z: Zone, field: &str| {
        let e = check(&[ten(), z], "f.json", "problem.zones", 1e9)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("`{field}`")), "want {field}: {e}");
    };
    bad(circle(f64::NAN, 0.0, 1.0), "problem.zones[1]");
    bad(circle(0.0, 0.0, 0.0), "problem.zones[1]");
    bad(polygon_zone(vec![]), "problem.zones[1]");
    let mut open = square(0.0, 0.0, 1.0, 1.0);
    open.pop();
    bad(polygon_zone(vec![open]), "problem.zones[1].rings[0]");
    bad(
        polygon_zone(vec![vec![
            [0.0, 0.0],
            [1.0, 1.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [0.0, 0.0],
        ]]),
        "problem.zones[1].rings[0]",
    );
    bad(
        polygon_zone(vec![vec![[0.0, 0.0], [2e9, 0.0], [1.0, 1.0], [0.0, 0.0]]]),
        "problem.zones[1].rings[0][1]",
    );
    bad(
        polygon_zone(vec![square(0.0, 0.0, 1.0, 1.0), square(5.0, 5.0, 6.0, 6.0)]),
        "problem.zones[1].rings[1]",
    );
    // Limits a reader would refuse: a floor over its ceiling, an AGL
    // limit below the ground, one beyond 100 km.
    let with = |lower, upper| Zone::Circle {
        x: 0.0,
        y: 0.0,
        radius: 1.0,
        name: None,
        limits: Limits { lower, upper },
    };
    bad(
        with(Some(Level::Agl(80.0)), Some(Level::Agl(60.0))),
        "problem.zones[1].limits",
    );
    bad(
        with(Some(Level::Agl(-1.0)), None),
        "problem.zones[1].limits",
    );
    bad(with(None, Some(Level::Abs(2e5))), "problem.zones[1].limits");
    check(
        &[with(Some(Level::Abs(900.0)), Some(Level::Agl(60.0)))],
        "f.json",
        "problem.zones",
        1e9,
    )
    .unwrap();
}
