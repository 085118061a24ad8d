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
    }
}

fn ten_with_hole() -> Zone {
    Zone::Polygon {
        rings: vec![square(0.0, 0.0, 10.0, 10.0), square(3.0, 3.0, 7.0, 7.0)],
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
            rings: vec![vec![[20.0, 0.0], [30.0, 0.0], [20.0, 10.0], [20.0, 0.0]]]
        }
    );
    assert_eq!(
        zones[3],
        Zone::Circle {
            x: -3.5,
            y: 40.25,
            radius: 250.0
        }
    );
    // Positions go through the conversion as (lat, lon).
    let shifted = parse(&text, "z.geojson", &|lat, lon| Ok([lon + 100.0, lat * 2.0])).unwrap();
    assert_eq!(
        shifted[3],
        Zone::Circle {
            x: 96.5,
            y: 80.5,
            radius: 250.0
        }
    );
    // The front file's form round-trips.
    let json = serde_json::to_string(&zones).unwrap();
    assert!(json.contains(r#""kind":"circle""#), "{json}");
    assert_eq!(serde_json::from_str::<Vec<Zone>>(&json).unwrap(), zones);
}

fn ten_with_hole_ccw_hole_cw() -> Zone {
    Zone::Polygon {
        rings: vec![
            square(0.0, 0.0, 10.0, 10.0),
            vec![[3.0, 3.0], [3.0, 7.0], [7.0, 7.0], [7.0, 3.0], [3.0, 3.0]],
        ],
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
    assert_eq!(first_blocking(&zones, 5.0, 5.0, 1.0), Some((0, 0.0)));
    // 1.5 right of the square: clear of a UAV of size 1, not of size 2.
    assert_eq!(first_blocking(&zones, 11.5, 5.0, 1.0), None);
    assert_eq!(first_blocking(&zones, 11.5, 5.0, 2.0), Some((0, 1.5)));
    // In the hole of zone 1 but inside zone 0.
    assert_eq!(first_blocking(&zones[1..], 5.0, 5.0, 1.0), None);
}

#[test]
fn check_refuses_tampered_zones() {
    let ok = [
        ten_with_hole(),
        Zone::Circle {
            x: 1.0,
            y: 2.0,
            radius: 3.0,
        },
    ];
    check(&ok, "f.json", "problem.zones", 1e9).unwrap();
    let bad = |z: Zone, field: &str| {
        let e = check(&[ten(), z], "f.json", "problem.zones", 1e9)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("`{field}`")), "want {field}: {e}");
    };
    bad(
        Zone::Circle {
            x: f64::NAN,
            y: 0.0,
            radius: 1.0,
        },
        "problem.zones[1]",
    );
    bad(
        Zone::Circle {
            x: 0.0,
            y: 0.0,
            radius: 0.0,
        },
        "problem.zones[1]",
    );
    bad(Zone::Polygon { rings: vec![] }, "problem.zones[1]");
    let mut open = square(0.0, 0.0, 1.0, 1.0);
    open.pop();
    bad(
        Zone::Polygon { rings: vec![open] },
        "problem.zones[1].rings[0]",
    );
    bad(
        Zone::Polygon {
            rings: vec![vec![
                [0.0, 0.0],
                [1.0, 1.0],
                [1.0, 0.0],
                [0.0, 1.0],
                [0.0, 0.0],
            ]],
        },
        "problem.zones[1].rings[0]",
    );
    bad(
        Zone::Polygon {
            rings: vec![vec![[0.0, 0.0], [2e9, 0.0], [1.0, 1.0], [0.0, 0.0]]],
        },
        "problem.zones[1].rings[0][1]",
    );
    bad(
        Zone::Polygon {
            rings: vec![square(0.0, 0.0, 1.0, 1.0), square(5.0, 5.0, 6.0, 6.0)],
        },
        "problem.zones[1].rings[1]",
    );
}

// ---- The indexed validity checks against the brute-force ones they replace ----

/// The sweep over x that [`find_pair`] replaced, kept as the oracle: edges
/// sorted by their smallest x, each tried against every later one that
/// overlaps it along x and y. Also returns the pairs it stepped over.
fn sweep_find_pair(
    edges: &mut [Edge],
    hit: impl Fn(&Edge, &Edge) -> bool,
) -> (Option<(Edge, Edge)>, usize) {
    let lo = |e: &Edge| e.a[0].min(e.b[0]);
    edges.sort_by(|e, f| lo(e).total_cmp(&lo(f)));
    let mut steps = 0;
    for (i, e) in edges.iter().enumerate() {
        let x_hi = e.a[0].max(e.b[0]);
        let (y_lo, y_hi) = (e.a[1].min(e.b[1]), e.a[1].max(e.b[1]));
        for f in &edges[i + 1..] {
            steps += 1;
            if lo(f) > x_hi {
                break;
            }
            if f.a[1].max(f.b[1]) < y_lo || f.a[1].min(f.b[1]) > y_hi {
                continue;
            }
            if hit(e, f) {
                return (Some((*e, *f)), steps);
            }
        }
    }
    (None, steps)
}

/// The old `on_ring`: every edge asked.
fn brute_on_ring(ring: &[[f64; 2]], p: [f64; 2]) -> bool {
    ring.windows(2).any(|w| on_segment(p, w[0], w[1]))
}

/// The old `polygon_problem`, the sweep and the brute-force `on_ring` in
/// place of the indexed ones, word for word otherwise.
fn brute_polygon_problem(rings: &[Vec<[f64; 2]>]) -> Option<(usize, String)> {
    for (r, ring) in rings.iter().enumerate() {
        if ring.len() < 4 {
            return Some((
                r,
                format!(
                    "has {} distinct vertices; a ring needs at least 3",
                    ring.len().saturating_sub(1)
                ),
            ));
        }
        if ring.windows(2).all(|w| cross(ring[0], w[0], w[1]) == 0.0) {
            return Some((r, "has no area (its vertices are on one line)".into()));
        }
    }
    let mut edges: Vec<Edge> = rings
        .iter()
        .enumerate()
        .flat_map(|(r, ring)| {
            ring.windows(2).enumerate().map(move |(k, w)| Edge {
                ring: r,
                index: k,
                a: w[0],
                b: w[1],
            })
        })
        .collect();
    let sides = |r: usize| rings[r].len() - 1;
    let (found, _) = sweep_find_pair(&mut edges, |e, f| {
        if e.ring != f.ring {
            return properly_cross(e.a, e.b, f.a, f.b);
        }
        let (i, j) = (e.index.min(f.index), e.index.max(f.index));
        let m = sides(e.ring);
        if j == i + 1 || (i == 0 && j == m - 1) {
            let (p, q) = if e.b == f.a { (e, f) } else { (f, e) };
            on_segment(p.a, q.a, q.b) || on_segment(q.b, p.a, p.b)
        } else {
            touch(e.a, e.b, f.a, f.b)
        }
    });
    if let Some((e, f)) = found {
        let (e, f) = if (e.ring, e.index) <= (f.ring, f.index) {
            (e, f)
        } else {
            (f, e)
        };
        return Some(if e.ring == f.ring {
            (
                e.ring,
                format!(
                    "crosses itself: edge {} ({:?} to {:?}) meets edge {} ({:?} to {:?})",
                    e.index, e.a, e.b, f.index, f.a, f.b
                ),
            )
        } else {
            (f.ring, format!("crosses ring {}", e.ring))
        });
    }
    let outer = &rings[0];
    for (r, hole) in rings.iter().enumerate().skip(1) {
        let inside = match hole.iter().find(|&&p| !brute_on_ring(outer, p)) {
            Some(p) => ring_contains(outer, p[0], p[1]),
            None => true,
        };
        if !inside {
            return Some((r, "is a hole outside the outer ring".into()));
        }
        if hole.iter().all(|&p| brute_on_ring(outer, p))
            && outer.iter().all(|&p| brute_on_ring(hole, p))
        {
            return Some((r, "is a hole equal to the outer ring".into()));
        }
    }
    None
}

/// A random closed ring of 3 to 9 vertices on a small integer lattice
/// (so that shared vertices, collinear edges and touching rings are
/// common), consecutive repeats dropped as the reader drops them.
fn lattice_ring(rng: &mut impl rand::Rng, span: i32) -> Vec<[f64; 2]> {
    let n = rng.random_range(3..10);
    let mut ring: Vec<[f64; 2]> = Vec::new();
    for _ in 0..n {
        let p = [
            f64::from(rng.random_range(0..=span)),
            f64::from(rng.random_range(0..=span)),
        ];
        if ring.last() != Some(&p) {
            ring.push(p);
        }
    }
    let first = ring[0];
    if ring.last() != Some(&first) {
        ring.push(first);
    }
    ring
}

#[test]
fn the_indexed_polygon_check_decides_as_the_brute_force_one_did() {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(25);
    let (mut valid, mut kinds) = (0, std::collections::BTreeSet::new());
    for case in 0..40_000 {
        let rings: Vec<Vec<[f64; 2]>> = if case % 4 == 0 {
            // A square shell with random holes, so holes inside, outside,
            // touching and equal to it all come up.
            let mut rings = vec![square(0.0, 0.0, 6.0, 6.0)];
            for _ in 0..rng.random_range(1..3) {
                rings.push(if rng.random_range(0..8) == 0 {
                    square(0.0, 0.0, 6.0, 6.0).into_iter().rev().collect()
                } else {
                    lattice_ring(&mut rng, 6)
                });
            }
            rings
        } else {
            (0..rng.random_range(1..3))
                .map(|_| lattice_ring(&mut rng, 4))
                .collect()
        };
        let want = brute_polygon_problem(&rings);
        assert_eq!(polygon_problem(&rings), want, "{rings:?}");
        match &want {
            None => valid += 1,
            Some((_, reason)) => {
                kinds.insert(reason.split(':').next().unwrap_or("").to_string());
            }
        }
    }
    // Both answers, and every kind of refusal, came up many times.
    assert!(valid > 2_000, "{valid} valid");
    for kind in [
        "distinct vertices",
        "no area",
        "crosses itself",
        "crosses ring",
        "hole outside",
        "equal to the outer ring",
    ] {
        assert!(kinds.iter().any(|k| k.contains(kind)), "{kind}: {kinds:?}");
    }
}

#[test]
fn the_indexed_on_ring_agrees_with_asking_every_edge() {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut on = 0;
    for _ in 0..2_000 {
        let ring = lattice_ring(&mut rng, 8);
        let indexed = IndexedRing::new(&ring);
        for _ in 0..20 {
            // Lattice points and half-lattice points, on edges and off.
            let p = [
                f64::from(rng.random_range(0..=16)) / 2.0,
                f64::from(rng.random_range(0..=16)) / 2.0,
            ];
            let want = brute_on_ring(&ring, p);
            assert_eq!(indexed.holds(p), want, "{p:?} {ring:?}");
            on += usize::from(want);
        }
    }
    assert!(on > 1_000, "{on} on a ring");
}

/// A comb of `n` positions (closed) across x from `x0` to `x1`, its teeth
/// stacked in y from `y0` over `h`: every long edge overlaps every other
/// along x, the case that made the sweep over x quadratic.
fn comb(n: usize, x0: f64, x1: f64, y0: f64, h: f64) -> Vec<[f64; 2]> {
    let k = (n - 3) / 4;
    let d = h / (2 * k) as f64;
    let e = x0 + 10.0;
    let mut ring = vec![[x0, y0]];
    for i in 0..k {
        let y = y0 + (2 * i) as f64 * d;
        ring.extend([[x1, y], [x1, y + d], [e, y + d], [e, y + 2.0 * d]]);
    }
    ring.last_mut().unwrap()[0] = x0;
    ring.push([x0, y0]);
    ring
}

#[test]
fn ten_rings_of_ten_thousand_vertices_cost_a_near_linear_number_of_tests() {
    // A rectangle of 10,000 positions around 9 combs of 10,000 each.
    let mut outer = Vec::new();
    for i in 0..2_500 {
        let t = i as f64 / 2_500.0;
        outer.push([1000.0 * t, 0.0]);
    }
    for i in 0..2_500 {
        outer.push([1000.0, 1000.0 * i as f64 / 2_500.0]);
    }
    for i in 0..2_500 {
        outer.push([1000.0 - 1000.0 * i as f64 / 2_500.0, 1000.0]);
    }
    for i in 0..2_499 {
        outer.push([0.0, 1000.0 - 1000.0 * i as f64 / 2_500.0]);
    }
    outer.push(outer[0]);
    let mut rings = vec![outer];
    for j in 0..9 {
        rings.push(comb(10_000, 20.0, 980.0, 20.0 + 106.0 * j as f64, 90.0));
    }
    assert!(rings.iter().all(|r| r.len() <= MAX_RING_VERTICES));
    assert_eq!(polygon_problem(&rings), None, "a valid polygon");
    let edges: Vec<Edge> = rings
        .iter()
        .enumerate()
        .flat_map(|(r, ring)| {
            ring.windows(2).enumerate().map(move |(k, w)| Edge {
                ring: r,
                index: k,
                a: w[0],
                b: w[1],
            })
        })
        .collect();
    let n = edges.len();
    assert!(n > 99_900, "{n} edges");
    let search = find_pair(&edges, |_, _| false);
    assert!(search.pair.is_none());
    // Each edge's box meets its two neighbours' (they share a vertex) and,
    // at a tooth, the short edge joining two long ones: at most 3 pairs an
    // edge. The tree's tests grow as n log n: 2 log2(n) nodes a query is 34.
    assert!(search.pairs <= 3 * n, "{} pairs for {n} edges", search.pairs);
    assert!(search.boxes <= 60 * n, "{} boxes for {n} edges", search.boxes);
    // The sweep over x steps over every pair of long edges of the combs
    // (9 x 2,500 of them): 2.5e8 steps, against the tree's few million.
    let mut few: Vec<Edge> = edges.iter().filter(|e| e.ring <= 2).copied().collect();
    let (none, steps) = sweep_find_pair(&mut few, |_, _| false);
    assert!(none.is_none());
    assert!(steps > 5_000_000, "{steps} steps for 3 rings");
}
