//! No-fly zones in F2: a polygon zone's term worked out by hand for short
//! paths, a circle zone equal to the same cylinder given as a threat (to
//! the bit), a path through a zone infeasible, and no zones leaving F2 as
//! it was.

use nmopso::optim::stream;
use nmopso::path::{Bounds, Point};
use nmopso::problem::{Frame, Problem, Spec, Terrain, Threat, threat_and_zone_cost, threat_cost};
use nmopso::zones::{Zone, ZoneSet};
use rand::Rng;

/// The square [0, 10]^2, and the same with the hole [3, 7]^2.
fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
}

fn ten() -> Zone {
    Zone::Polygon {
        rings: vec![square(0.0, 0.0, 10.0, 10.0)],
        name: None,
        limits: nmopso::zones::Limits::NONE,
    }
}

const D: f64 = 1.0;
const S: f64 = 10.0;

fn near(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} vs {b}");
}

#[test]
fn a_polygon_zone_costs_one_less_its_gap_over_the_danger_distance() {
    let zones = ZoneSet::new(vec![ten()]);
    // Five right of the edge x = 10: 1 - (5 - D) / S = 0.6.
    let one = [[15.0, -5.0, 150.0], [15.0, 20.0, 150.0]];
    near(threat_and_zone_cost(&one, &[], &zones, D, S, &0.0), 0.6);
    // Then along y = 20 from x = 15 to 40: the corner (10, 10) is
    // sqrt(5^2 + 10^2) = 11.18 > D + S away, no cost; 0.6 over two segments.
    let two = [one[0], one[1], [40.0, 20.0, 150.0]];
    near(threat_and_zone_cost(&two, &[], &zones, D, S, &0.0), 0.3);
    // A threat of radius 2 at (50, 20), 10 from the end of segment 1:
    // 1 - (10 - 2 - D) / S = 0.3; (0.6 + 0.3) over 2 x 2 pairs.
    let threat = [Threat {
        x: 50.0,
        y: 20.0,
        radius: 2.0,
    }];
    near(
        threat_and_zone_cost(&two, &threat, &zones, D, S, &0.0),
        0.225,
    );
    // Just outside the UAV size (gap 1.5), and inside it (gap 0.5).
    let close = [[11.5, -5.0, 150.0], [11.5, 20.0, 150.0]];
    near(threat_and_zone_cost(&close, &[], &zones, D, S, &0.0), 0.95);
    let touching = [[10.5, -5.0, 150.0], [10.5, 20.0, 150.0]];
    assert_eq!(
        threat_and_zone_cost(&touching, &[], &zones, D, S, &0.0),
        f64::INFINITY
    );
    // Through the zone: inf, even though both ends are far outside it.
    let through = [[-20.0, 5.0, 150.0], [30.0, 5.0, 150.0]];
    assert_eq!(
        threat_and_zone_cost(&through, &[], &zones, D, S, &0.0),
        f64::INFINITY
    );
}

#[test]
fn a_path_through_a_hole_pays_only_for_the_hole_s_edge() {
    let zones = ZoneSet::new(vec![Zone::Polygon {
        rings: vec![
            square(0.0, 0.0, 100.0, 100.0),
            square(20.0, 20.0, 80.0, 80.0),
        ],
        name: None,
        limits: nmopso::zones::Limits::NONE,
    }]);
    // In the hole, 20 from every edge: free.
    let middle = [[40.0, 50.0, 150.0], [60.0, 50.0, 150.0]];
    assert_eq!(threat_and_zone_cost(&middle, &[], &zones, D, S, &0.0), 0.0);
    // In the hole, 5 from its edge x = 20: 1 - (5 - 1) / 10.
    let edge = [[25.0, 50.0, 150.0], [25.0, 60.0, 150.0]];
    near(threat_and_zone_cost(&edge, &[], &zones, D, S, &0.0), 0.6);
    // Out of the hole into the filled band.
    let out = [[50.0, 50.0, 150.0], [50.0, 90.0, 150.0]];
    assert_eq!(
        threat_and_zone_cost(&out, &[], &zones, D, S, &0.0),
        f64::INFINITY
    );
}

fn problem(threats: Vec<Threat>) -> Problem {
    Problem::new(Spec {
        name: "zones".into(),
        frame: Frame::Local,
        terrain: Terrain::Flat(20.0),
        threats,
        start: [10.0, 10.0, 150.0],
        goal: [390.0, 290.0, 150.0],
        bounds: Bounds {
            x: [0.0, 400.0],
            y: [0.0, 300.0],
            h: [100.0, 200.0],
        },
        nodes: 6,
        uav_size: D,
        danger_distance: S,
    })
}

/// Three cylinders 50 to 60 off the straight line from start to goal.
fn cylinders() -> [Threat; 3] {
    [
        Threat {
            x: 88.0,
            y: 142.0,
            radius: 25.0,
        },
        Threat {
            x: 271.0,
            y: 134.0,
            radius: 20.0,
        },
        Threat {
            x: 303.0,
            y: 288.0,
            radius: 15.0,
        },
    ]
}

fn circle(t: Threat) -> Zone {
    Zone::Circle {
        x: t.x,
        y: t.y,
        radius: t.radius,
        name: None,
        limits: nmopso::zones::Limits::NONE,
    }
}

#[test]
fn a_circle_zone_is_the_same_cylinder_as_a_threat() {
    let [a, b, c] = cylinders();
    let as_threats = problem(vec![a, b, c]);
    let mixed = problem(vec![a]).with_zones(vec![circle(b), circle(c)]);
    let only_zones = problem(vec![]).with_zones(vec![circle(a), circle(b), circle(c)]);
    let mut rng = stream(11, 0, 0);
    let mut abs = Vec::new();
    let (mut finite, mut infinite) = (0, 0);
    for _ in 0..2000 {
        // Near the straight line from start to goal, so that many paths
        // miss every cylinder and many graze one.
        let nodes: Vec<Point> = (1..=6)
            .map(|k| {
                let t = f64::from(k) / 7.0;
                [
                    10.0 + 380.0 * t + rng.random_range(-40.0..40.0),
                    10.0 + 280.0 * t + rng.random_range(-40.0..40.0),
                    rng.random_range(100.0..200.0),
                ]
            })
            .collect();
        let want = as_threats.evaluate(&nodes, &mut abs);
        for p in [&mixed, &only_zones] {
            let got = p.evaluate(&nodes, &mut abs);
            assert_eq!(bits(&want), bits(&got), "{nodes:?}");
        }
        if want[1].is_finite() {
            finite += usize::from(want[1] > 0.0);
        } else {
            infinite += 1;
        }
    }
    // Both branches of F2 were taken, not only the easy zero.
    assert!(finite > 100 && infinite > 100, "{finite} {infinite}");
}

#[test]
fn no_zones_leave_f2_as_the_threats_alone_give_it() {
    let threats = cylinders().to_vec();
    let plain = problem(threats.clone());
    let empty = problem(threats.clone()).with_zones(Vec::new());
    let mut rng = stream(12, 0, 0);
    let mut abs = Vec::new();
    for _ in 0..500 {
        let nodes: Vec<Point> = (0..6)
            .map(|_| {
                [
                    rng.random_range(0.0..400.0),
                    rng.random_range(0.0..300.0),
                    rng.random_range(100.0..200.0),
                ]
            })
            .collect();
        let f = plain.evaluate(&nodes, &mut abs);
        assert_eq!(f[1].to_bits(), threat_cost(&abs, &threats, D, S).to_bits());
        assert_eq!(
            threat_and_zone_cost(&abs, &threats, &ZoneSet::default(), D, S, &0.0).to_bits(),
            f[1].to_bits()
        );
        let g = empty.evaluate(&nodes, &mut abs);
        assert_eq!(bits(&f), bits(&g));
    }
}

#[test]
fn evaluate_counts_a_polygon_zone_over_threats_plus_zones() {
    // Start, one node and goal: segment 1 runs x = 15 five right of the
    // square (0.6), segment 2 along y = 20 past it (0). One threat far away.
    let far = Threat {
        x: 390.0,
        y: 290.0,
        radius: 5.0,
    };
    let mut p = problem(vec![far]).with_zones(vec![ten()]);
    p.start = [15.0, -5.0, 150.0];
    p.goal = [40.0, 20.0, 150.0];
    p.nodes = 1;
    let mut abs = Vec::new();
    let f = p.evaluate(&[[15.0, 20.0, 150.0]], &mut abs);
    near(f[1], 0.6 / 4.0);
}

// ---- The zones in a front file and in the files `export` writes ----

use serde_json::{Value, json};
use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

/// From tests/data/geo_reference.py (pyproj.Geod.fwd from the built-in
/// `field`'s origin -33.876399, 151.192293): (x east, y north, lat, lon).
const FIELD_POINTS: [(f64, f64, f64, f64); 4] = [
    (30.0, 28.0, -33.8761465657, 151.1926172589),
    (58.0, 42.0, -33.8760203476, 151.1929198997),
    (36.0, 70.0, -33.8757679148, 151.1926821090),
    (76.0, 74.0, -33.8757318507, 151.1931144520),
];

/// 1e-7 degrees is about 1 cm.
const DEG_TOL: f64 = 1e-7;

fn nmopso(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env(
            "NMOPSO_DATA_DIR",
            Path::new(env!("CARGO_MANIFEST_DIR")).join("data"),
        )
        .output()
        .expect("run nmopso")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number: {v}"))
}

fn lat_lon_near(got: (f64, f64), want: (f64, f64), what: &str) {
    assert!(
        (got.0 - want.0).abs() < DEG_TOL && (got.1 - want.1).abs() < DEG_TOL,
        "{what}: got {got:?}, pyproj {want:?}"
    );
}

/// Twice the signed area of a closed `[a, b]` ring: positive is
/// counter-clockwise with a east and b north.
fn shoelace(ring: &[Value]) -> f64 {
    ring.windows(2)
        .map(|w| num(&w[0][0]) * num(&w[1][1]) - num(&w[1][0]) * num(&w[0][1]))
        .sum()
}

/// `field` planned briefly, then given three zones in its front file: a
/// triangle through three of the pyproj points (counter-clockwise), a circle
/// of 5 m on the fourth, and a square around the whole map with a hole as
/// large as the map, so every path flies in the hole.
fn front_with_zones(dir: &Path) -> Value {
    let out = nmopso(
        dir,
        &[
            "plan",
            "field",
            "--particles",
            "30",
            "--iterations",
            "15",
            "--quiet",
            "--out",
            "f.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let mut front: Value =
        serde_json::from_slice(&std::fs::read(dir.join("f.json")).unwrap()).unwrap();
    assert!(
        front["problem"].get("zones").is_none(),
        "none written when there are none"
    );
    front["problem"]["zones"] = json!([
        { "kind": "polygon", "rings": [[[30.0, 28.0], [58.0, 42.0], [36.0, 70.0], [30.0, 28.0]]] },
        { "kind": "circle", "x": 76.0, "y": 74.0, "radius": 5.0 },
        { "kind": "polygon", "rings": [
            [[-50.0, -50.0], [150.0, -50.0], [150.0, 150.0], [-50.0, 150.0], [-50.0, -50.0]],
            [[-1.0, -1.0], [-1.0, 101.0], [101.0, 101.0], [101.0, -1.0], [-1.0, -1.0]]
        ] }
    ]);
    front
}

#[test]
fn export_fences_every_zone_and_warns_that_a_hole_is_fenced() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let front = front_with_zones(dir);
    std::fs::write(dir.join("z.json"), serde_json::to_vec(&front).unwrap()).unwrap();
    let out = nmopso(
        dir,
        &[
            "export",
            "z.json",
            "--pick",
            "index:0",
            "--mission",
            "m.plan",
            "--geojson",
            "m.geojson",
            "--force",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains(
            "z.json: solutions[0]: problem.zones[2] has 1 hole(s) and the path flies through one"
        ) && err.contains("would breach it"),
        "{err}"
    );
    assert!(
        !err.contains("problem.zones[0]"),
        "no holes, no warning: {err}"
    );

    let plan: Value = serde_json::from_slice(&std::fs::read(dir.join("m.plan")).unwrap()).unwrap();
    let fence = &plan["geoFence"];
    assert_eq!(fence["version"], 2);
    // Four threats, then the circle zone at its own radius, 5 m.
    let circles = fence["circles"].as_array().unwrap();
    assert_eq!(circles.len(), 5);
    let c = &circles[4];
    assert_eq!(c["inclusion"], false);
    assert_eq!(c["version"], 1);
    assert_eq!(num(&c["circle"]["radius"]), 5.0);
    let (_, _, lat, lon) = FIELD_POINTS[3];
    lat_lon_near(
        (
            num(&c["circle"]["center"][0]),
            num(&c["circle"]["center"][1]),
        ),
        (lat, lon),
        "circle zone",
    );
    // The triangle and the holed square's outer ring, as QGroundControl
    // stores a polygon: open (no closing repeat), [lat, lon], clockwise.
    let polygons = fence["polygons"].as_array().unwrap();
    assert_eq!(polygons.len(), 2);
    for p in polygons {
        assert_eq!(p["inclusion"], false);
        assert_eq!(p["version"], 1);
    }
    let triangle = polygons[0]["polygon"].as_array().unwrap();
    assert_eq!(triangle.len(), 3);
    // Clockwise from the first vertex: (30, 28), (36, 70), (58, 42).
    for (k, i) in [0, 2, 1].into_iter().enumerate() {
        let (_, _, lat, lon) = FIELD_POINTS[i];
        lat_lon_near(
            (num(&triangle[k][0]), num(&triangle[k][1])),
            (lat, lon),
            &format!("triangle vertex {k}"),
        );
    }
    let square = polygons[1]["polygon"].as_array().unwrap();
    assert_eq!(square.len(), 4, "the outer ring only, open");
    // Clockwise on the map with [lat, lon] = (north, east): the shoelace of
    // (east, north) is negative.
    let closed: Vec<Value> = square
        .iter()
        .chain(square.first())
        .map(|v| json!([v[1], v[0]]))
        .collect();
    assert!(shoelace(&closed) < 0.0);

    // GeoJSON: each zone a polygon feature, rings closed and by the
    // right-hand rule (outer counter-clockwise, holes clockwise).
    let geojson: Value =
        serde_json::from_slice(&std::fs::read(dir.join("m.geojson")).unwrap()).unwrap();
    let zones: Vec<&Value> = geojson["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["kind"] == "no_fly_zone")
        .collect();
    assert_eq!(zones.len(), 3);
    for (i, z) in zones.iter().enumerate() {
        assert_eq!(z["properties"]["zone"], i);
        assert_eq!(z["geometry"]["type"], "Polygon");
    }
    let tri = zones[0]["geometry"]["coordinates"][0].as_array().unwrap();
    assert_eq!(tri.len(), 4);
    assert_eq!(tri[0], tri[3]);
    assert!(shoelace(tri) > 0.0);
    let (_, _, lat, lon) = FIELD_POINTS[0];
    lat_lon_near(
        (num(&tri[0][1]), num(&tri[0][0])),
        (lat, lon),
        "geojson vertex",
    );
    assert_eq!(
        zones[1]["geometry"]["coordinates"][0]
            .as_array()
            .unwrap()
            .len(),
        65
    );
    let holed = zones[2]["geometry"]["coordinates"].as_array().unwrap();
    assert_eq!(holed.len(), 2);
    assert!(shoelace(holed[0].as_array().unwrap()) > 0.0);
    assert!(shoelace(holed[1].as_array().unwrap()) < 0.0);
}

#[test]
fn a_tampered_zone_in_a_front_file_is_an_error_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut front = front_with_zones(dir);
    // The triangle's ring no longer closed.
    front["problem"]["zones"][0]["rings"][0]
        .as_array_mut()
        .unwrap()
        .pop();
    std::fs::write(dir.join("bad.json"), serde_json::to_vec(&front).unwrap()).unwrap();
    let out = nmopso(dir, &["export", "bad.json", "--mission", "m.plan"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("bad.json: field `problem.zones[0].rings[0]` = 3 vertices")
            && err.contains("closed"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    // A self-crossing ring.
    front["problem"]["zones"][0] = json!({ "kind": "polygon", "rings": [
        [[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0], [0.0, 0.0]]
    ] });
    std::fs::write(dir.join("bad.json"), serde_json::to_vec(&front).unwrap()).unwrap();
    let out = nmopso(dir, &["export", "bad.json", "--mission", "m.plan"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("crosses itself"), "{}", stderr(&out));
    assert!(!dir.join("m.plan").exists());
    // A hole equal to its shell (walked the other way round).
    front["problem"]["zones"][0] = json!({ "kind": "polygon", "rings": [
        [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0], [0.0, 0.0]],
        [[0.0, 0.0], [0.0, 10.0], [10.0, 10.0], [10.0, 0.0], [0.0, 0.0]]
    ] });
    std::fs::write(dir.join("bad.json"), serde_json::to_vec(&front).unwrap()).unwrap();
    let out = nmopso(dir, &["export", "bad.json", "--mission", "m.plan"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("problem.zones[0].rings[1]") && err.contains("equal to the outer ring"),
        "{err}"
    );
    assert!(!dir.join("m.plan").exists());
}

// ---- Planning around zones ----

use nmopso::front::FrontFile;
use nmopso::optim::{Algorithm, Evaluator, run_algorithm};
use nmopso::params::Params;
use nmopso::path::NavEncoding;
use nmopso::run::Budget;
use nmopso::scenario::Source;

/// Distance from `p` to the segment `a`-`b`, written here apart from the
/// planner's own.
fn point_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 == 0.0 {
        0.0
    } else {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

#[test]
fn planned_paths_keep_clear_of_every_zone_and_the_front_records_them() {
    // `field` (100 x 100 m, start (5, 5), goal (95, 95), UAV size 0.5 m)
    // with a square across the straight line and a circle.
    let block = square(44.0, 48.0, 52.0, 56.0);
    let zones = vec![
        Zone::Polygon {
            rings: vec![block.clone()],
            name: None,
            limits: nmopso::zones::Limits::NONE,
        },
        Zone::Circle {
            x: 85.0,
            y: 60.0,
            radius: 4.0,
            name: None,
            limits: nmopso::zones::Limits::NONE,
        },
    ];
    let problem = Source::load("field")
        .unwrap()
        .problem(None, None)
        .unwrap()
        .with_zones(zones.clone());
    let params = Params {
        particles: 40,
        iterations: 40,
        ..Params::default()
    };
    let encoding = NavEncoding::for_problem(&problem, &params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    let done = run_algorithm(
        Algorithm::Nmopso,
        eval,
        &params,
        5,
        Budget::Evaluations,
        |_, _| {},
    )
    .expect("feasible");
    let front = FrontFile::new(&problem, &encoding, 5, Budget::Evaluations, &done);
    assert_eq!(front.problem.zones, zones);
    let d = problem.uav_size;
    for (i, s) in front.solutions.iter().enumerate() {
        for w in s.waypoints.windows(2) {
            for k in 0..=2000 {
                let t = f64::from(k) / 2000.0;
                let p = [
                    w[0][0] + t * (w[1][0] - w[0][0]),
                    w[0][1] + t * (w[1][1] - w[0][1]),
                ];
                let inside = (44.0..=52.0).contains(&p[0]) && (48.0..=56.0).contains(&p[1]);
                let to_square = block
                    .windows(2)
                    .map(|e| point_to_segment(p, e[0], e[1]))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    !inside && to_square > d,
                    "solution {i} at {p:?}: {to_square}"
                );
                let to_circle = (p[0] - 85.0).hypot(p[1] - 60.0) - 4.0;
                assert!(to_circle > d, "solution {i} at {p:?}: {to_circle}");
            }
        }
    }
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("front.json");
    front.write(&path).unwrap();
    assert_eq!(FrontFile::read(&path).unwrap().problem.zones, zones);
}

/// The top view's pixels, RGB.
fn top_pixels(dir: &Path, front: &Value, name: &str) -> Vec<u8> {
    std::fs::write(dir.join(name), serde_json::to_vec(front).unwrap()).unwrap();
    let pics = dir.join(format!("{name}.pics"));
    let out = nmopso(
        dir,
        &[
            "render",
            name,
            "--out-dir",
            pics.to_str().unwrap(),
            "--pick",
            "index:0",
            "--quiet",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let file = std::fs::File::open(pics.join("field-top.png")).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    buf
}

#[test]
fn the_top_view_fills_the_zones() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut front = front_with_zones(dir);
    let zones = front["problem"]["zones"].clone();
    front["problem"]["zones"] = json!([zones[0]]);
    let with = top_pixels(dir, &front, "with.json");
    front["problem"].as_object_mut().unwrap().remove("zones");
    let without = top_pixels(dir, &front, "without.json");
    assert_eq!(with.len(), without.len());
    let changed = with
        .chunks_exact(3)
        .zip(without.chunks_exact(3))
        .filter(|(a, b)| a != b)
        .count();
    // The triangle alone is 546 m^2; the map, 100 m across 800 pixels, has
    // 64 pixels a square metre: at least 34944 pixels, more with its band.
    assert!(changed >= 34_944, "{changed} pixels changed");
    // ... and not the whole map (640000 pixels).
    assert!(changed < 300_000, "{changed} pixels changed");
}

// ---- Zone files as a user writes them: names, duplicate keys, size ----

/// `christmas-geo` as its file gives it, its DEM by name (built in), and
/// `no_fly` the zone file `z.geojson` beside it holding `zones`.
fn geo_scenario(dir: &Path, zones: &Value) {
    let mut s: Value =
        serde_json::from_str(include_str!("../scenarios/christmas-geo.json")).unwrap();
    s["no_fly"] = json!("z.geojson");
    std::fs::write(dir.join("s.json"), serde_json::to_vec(&s).unwrap()).unwrap();
    std::fs::write(dir.join("z.geojson"), serde_json::to_vec(zones).unwrap()).unwrap();
}

/// Metres per degree of latitude and of longitude at christmas-geo's
/// latitude (spherical, 6,371 km): enough to place test zones and to check
/// sizes to a percent.
const M_PER_DEG_LAT: f64 = 111_194.9;
fn m_per_deg_lon(lat: f64) -> f64 {
    M_PER_DEG_LAT * lat.to_radians().cos()
}

/// The number `after` `key` in `line` (up to the next space, comma or
/// bracket).
fn number_after(line: &str, key: &str) -> f64 {
    let rest = &line[line.find(key).unwrap_or_else(|| panic!("{key} in {line}")) + key.len()..];
    let end = rest.find([' ', ',', ')']).unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("a number after {key} in {line}"))
}

#[test]
fn validate_lists_the_zones_with_kind_name_and_size() {
    let tmp = tempfile::tempdir().unwrap();
    let out = nmopso(tmp.path(), &["validate", "christmas-geo"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let head = lines
        .iter()
        .position(|l| l.starts_with("no-fly zones:"))
        .expect(&text);
    assert_eq!(
        lines[head],
        "no-fly zones: 2 (from ../data/christmas-geo-zones.geojson)"
    );
    assert_eq!(lines.len(), head + 3, "one line a zone, last: {text}");
    // data/christmas-geo-zones.geojson: the quarry spans 0.0041104 degrees
    // of longitude and 0.0040683 of latitude near -10.4719.
    let quarry = lines[head + 1];
    assert!(
        quarry.starts_with("  [0] polygon \"quarry\": 4 vertices, no holes, "),
        "{quarry}"
    );
    let width: f64 = quarry
        .split(", ")
        .nth(2)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let height = number_after(quarry, " x ");
    let (w, h) = (
        0.0041104 * m_per_deg_lon(-10.4719),
        0.0040683 * M_PER_DEG_LAT,
    );
    assert!((width / w - 1.0).abs() < 0.01, "{width} vs {w}");
    assert!((height / h - 1.0).abs() < 0.01, "{height} vs {h}");
    assert!(
        lines[head + 2].starts_with("  [1] circle \"mast\": radius 200.0 m around ("),
        "{}",
        lines[head + 2]
    );
    // Without `no_fly`, no zone lines.
    let out = nmopso(tmp.path(), &["validate", "christmas-3"]);
    assert!(!String::from_utf8(out.stdout).unwrap().contains("no-fly"));
}

#[test]
fn a_key_twice_in_a_zone_file_is_one_line_naming_file_and_key_path() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let good: Value =
        serde_json::from_str(include_str!("../data/christmas-geo-zones.geojson")).unwrap();
    geo_scenario(dir, &good);
    let out = nmopso(dir, &["validate", "s.json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    // The mast's name given twice (the JSON text written by hand: a parsed
    // value cannot hold a key twice).
    let text = serde_json::to_string_pretty(&good).unwrap().replacen(
        r#""name": "mast","#,
        r#""name": "mast", "radius": 150, "name": "aerial","#,
        1,
    );
    assert!(text.contains("aerial"), "{text}");
    for (text, path) in [
        (text, "features[1].properties.name"),
        (
            r#"{"type": "FeatureCollection", "features": [], "type": "FeatureCollection"}"#
                .to_string(),
            "type",
        ),
    ] {
        std::fs::write(dir.join("z.geojson"), text).unwrap();
        let out = nmopso(dir, &["validate", "s.json"]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        let err = stderr(&out);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("z.geojson: line "), "{err}");
        assert!(err.contains(&format!("duplicate key `{path}`")), "{err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn zone_names_are_kept_in_errors_fronts_and_the_geojson() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // An error about a named zone names it.
    let mut zones: Value =
        serde_json::from_str(include_str!("../data/christmas-geo-zones.geojson")).unwrap();
    zones["features"][0]["properties"]["name"] = json!("Airport");
    // Its ring no longer closed.
    zones["features"][0]["geometry"]["coordinates"][0][4] = json!([105.0, -10.0]);
    geo_scenario(dir, &zones);
    let out = nmopso(dir, &["validate", "s.json"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("z.geojson: field `features[0] (\"Airport\").geometry.coordinates[0]`"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    // A name must be a string.
    zones["features"][0]["geometry"] = json!(null);
    zones["features"][0]["properties"]["name"] = json!(7);
    geo_scenario(dir, &zones);
    let err = stderr(&nmopso(dir, &["validate", "s.json"]));
    assert!(
        err.contains("`features[0].properties.name` = 7: a zone's name must be a string"),
        "{err}"
    );

    // The built-in's names reach the front file and export's GeoJSON.
    let out = nmopso(
        dir,
        &[
            "plan",
            "christmas-geo",
            "--particles",
            "20",
            "--iterations",
            "3",
            "--quiet",
            "--out",
            "g.json",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let front: Value = serde_json::from_slice(&std::fs::read(dir.join("g.json")).unwrap()).unwrap();
    let names: Vec<&Value> = front["problem"]["zones"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| &z["name"])
        .collect();
    assert_eq!(names, [&json!("quarry"), &json!("mast")]);
    let out = nmopso(dir, &["export", "g.json", "--geojson", "g.geojson"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let geojson: Value =
        serde_json::from_slice(&std::fs::read(dir.join("g.geojson")).unwrap()).unwrap();
    let named: Vec<(Value, Value)> = geojson["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["kind"] == "no_fly_zone")
        .map(|f| {
            (
                f["properties"]["zone"].clone(),
                f["properties"]["name"].clone(),
            )
        })
        .collect();
    assert_eq!(
        named,
        [(json!(0), json!("quarry")), (json!(1), json!("mast"))]
    );
}

#[test]
fn a_hole_warning_names_its_zone() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut front = front_with_zones(dir);
    front["problem"]["zones"][2]["name"] = json!("ring road");
    std::fs::write(dir.join("n.json"), serde_json::to_vec(&front).unwrap()).unwrap();
    let out = nmopso(
        dir,
        &[
            "export",
            "n.json",
            "--pick",
            "index:0",
            "--mission",
            "m.plan",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains(
            "problem.zones[2] (\"ring road\") has 1 hole(s) and the path flies through one"
        ),
        "{}",
        stderr(&out)
    );
}

/// The rectangle of `n` positions (closed) around `[x0, x1] x [y0, y1]`,
/// counter-clockwise, its sides cut into equal steps.
fn fine_rectangle(n: usize, x0: f64, x1: f64, y0: f64, y1: f64) -> Vec<[f64; 2]> {
    let m = (n - 1) / 4;
    let mut ring = Vec::with_capacity(n);
    for i in 0..m {
        let t = i as f64 / m as f64;
        ring.push([x0 + (x1 - x0) * t, y0]);
    }
    for i in 0..m {
        let t = i as f64 / m as f64;
        ring.push([x1, y0 + (y1 - y0) * t]);
    }
    for i in 0..m {
        let t = i as f64 / m as f64;
        ring.push([x1 - (x1 - x0) * t, y1]);
    }
    for i in 0..m {
        let t = i as f64 / m as f64;
        ring.push([x0, y1 - (y1 - y0) * t]);
    }
    ring.push(ring[0]);
    ring
}

/// A comb hole of `n` positions (closed, clockwise) across `[x0, x1]`, its
/// teeth stacked over `[y0, y0 + h]`: every long edge spans nearly the
/// whole width, the case that made the old sweep over x quadratic.
fn comb_hole(n: usize, x0: f64, x1: f64, y0: f64, h: f64) -> Vec<[f64; 2]> {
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
    ring.reverse();
    ring
}

/// One polygon of 10 rings of 10,000 positions (a rectangle around nine
/// combs), metres east and north of (lat0, lon0), in lon / lat.
fn ten_big_rings(lat0: f64, lon0: f64) -> Value {
    let mut rings = vec![fine_rectangle(10_000, -500.0, 500.0, -500.0, 500.0)];
    for j in 0..9 {
        rings.push(comb_hole(
            10_000,
            -480.0,
            480.0,
            -480.0 + 106.0 * f64::from(j),
            90.0,
        ));
    }
    let lon_lat: Vec<Vec<[f64; 2]>> = rings
        .iter()
        .map(|r| {
            r.iter()
                .map(|p| {
                    [
                        lon0 + p[0] / m_per_deg_lon(lat0),
                        lat0 + p[1] / M_PER_DEG_LAT,
                    ]
                })
                .collect()
        })
        .collect();
    json!({"type": "FeatureCollection", "features": [{
        "type": "Feature",
        "properties": {"name": "combs"},
        "geometry": {"type": "Polygon", "coordinates": lon_lat}
    }]})
}

#[test]
fn a_polygon_of_ten_rings_of_ten_thousand_vertices_validates_and_plans() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    geo_scenario(dir, &ten_big_rings(-10.480, 105.600));
    let out = nmopso(dir, &["validate", "s.json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    // The rectangle's 4 x 2,499 distinct vertices and 9 combs of 1 + 4 x
    // 2,499 each, 1 km square.
    let line = text
        .lines()
        .find(|l| l.starts_with("  [0] polygon"))
        .expect(&text);
    assert!(
        line.starts_with("  [0] polygon \"combs\": 99969 vertices, 9 holes, "),
        "{line}"
    );
    let width: f64 = line
        .split(", ")
        .nth(2)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((width / 1000.0 - 1.0).abs() < 0.01, "{line}");
    // A comb's tooth turned back through its neighbour is refused, naming
    // the hole and the two edges.
    let mut zones = ten_big_rings(-10.480, 105.600);
    let hole = zones["features"][0]["geometry"]["coordinates"][4]
        .as_array_mut()
        .unwrap();
    let below = hole[102].clone();
    hole[101] = json!([below[0], num(&below[1]) - 1e-4]);
    geo_scenario(dir, &zones);
    let out = nmopso(dir, &["validate", "s.json"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("z.geojson: field `features[0] (\"combs\").geometry.coordinates[4]`")
            && err.contains("crosses itself"),
        "{err}"
    );
}

/// The objectives' bits, to compare them exactly.
fn bits(f: &[f64]) -> Vec<u64> {
    f.iter().map(|v| v.to_bits()).collect()
}

/// F2 of a circle zone with a 60 m AGL ceiling, worked by hand.
#[test]
fn a_circle_zone_with_a_ceiling_costs_by_its_3d_gap() {
    use nmopso::zones::{Level, Limits};
    // A circle of radius 10 at the origin, ceiling 60 m AGL over flat
    // ground at 0; D = 5, S = 50. A segment right over its centre at 90 m:
    // g = 30, term 1 - (30 - 5) / 50 = 0.5, one pair.
    let zones = ZoneSet::new(vec![Zone::Circle {
        x: 0.0,
        y: 0.0,
        radius: 10.0,
        name: None,
        limits: Limits {
            lower: None,
            upper: Some(Level::Agl(60.0)),
        },
    }]);
    let over = [[-20.0, 0.0, 90.0], [20.0, 0.0, 90.0]];
    assert_eq!(
        threat_and_zone_cost(&over, &[], &zones, 5.0, 50.0, &0.0),
        0.5
    );
    // 4 m above the ceiling is within D: infeasible.
    let grazing = [[-20.0, 0.0, 64.0], [20.0, 0.0, 64.0]];
    assert_eq!(
        threat_and_zone_cost(&grazing, &[], &zones, 5.0, 50.0, &0.0),
        f64::INFINITY
    );
    // 55 m over it (D + S): no cost.
    let high = [[-20.0, 0.0, 115.0], [20.0, 0.0, 115.0]];
    assert_eq!(
        threat_and_zone_cost(&high, &[], &zones, 5.0, 50.0, &0.0),
        0.0
    );
    // 20 m east of the circle (gap 10) and 30 m over: sqrt(100 + 900),
    // term 1 - (31.6227... - 5) / 50.
    let beside = [[20.0, -20.0, 90.0], [20.0, 20.0, 90.0]];
    let g = 1000f64.sqrt();
    let want = 1.0 - (g - 5.0) / 50.0;
    let got = threat_and_zone_cost(&beside, &[], &zones, 5.0, 50.0, &0.0);
    assert!((got - want).abs() < 1e-12, "{got} {want}");
}
