//! The outputs that other tools open (issue 3): georeferencing against
//! coordinates computed independently with pyproj, `--pick`, mission files
//! and GeoJSON parsed back, MCAP read back with the `mcap` crate, PNGs
//! decoded, and the bad input of each command.
//!
//! The grid and Christmas Island cases read the DEMs the crate ships in
//! `data/`.

use nmopso::geo::{Geo, Georef};
use nmopso::pick::Pick;
use nmopso::scenario::Origin;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

/// The crate's own DEM directory, `data/`.
fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

/// Run the binary in `dir` with the DEM directory in its environment.
fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env("NMOPSO_DATA_DIR", data_dir())
        .output()
        .expect("run nmopso")
}

fn ok(out: &Output) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "nmopso failed: {}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// Exit code 2, one `error:` line naming every needle, and no panic.
fn bad(out: &Output, needles: &[&str]) {
    fails(out, 2, needles)
}

/// Exit `code` (2 bad input, 1 an output that cannot be written), one line.
fn fails(out: &Output, code: i32, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "stderr: {err}");
    assert!(
        out.stdout.is_empty(),
        "nothing on stdout on failure: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    assert!(err.starts_with("error: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).expect("read")).expect("JSON")
}

/// Plan `scenario` quickly in `dir`, writing `out`.
fn plan(dir: &Path, scenario: &str, out: &str) {
    ok(&run(
        dir,
        &[
            "plan",
            scenario,
            "--particles",
            "30",
            "--iterations",
            "15",
            "--quiet",
            "--out",
            out,
        ],
    ));
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

// ---------------------------------------------------------------- georeferencing

/// From tests/data/geo_reference.py (pyproj 3.7.2 / PROJ, EPSG:28348 ->
/// EPSG:4326, tiepoints read with tifffile): (DEM, x, y, lat, lon).
const GRID_REFERENCE: [(&str, f64, f64, f64, f64); 10] = [
    (
        "ChrismasTerrain.tif",
        1.0,
        1.0,
        -10.4692757419,
        105.6095998194,
    ),
    (
        "ChrismasTerrain.tif",
        50.0,
        50.0,
        -10.4714871800,
        105.6118428159,
    ),
    (
        "ChrismasTerrain.tif",
        200.0,
        100.0,
        -10.4737348870,
        105.6187003584,
    ),
    (
        "ChrismasTerrain.tif",
        800.0,
        800.0,
        -10.5053334809,
        105.6461783653,
    ),
    (
        "ChrismasTerrain.tif",
        923.0,
        879.0,
        -10.5088942570,
        105.6518059359,
    ),
    (
        "ChrismasTerrain2.tif",
        1.0,
        1.0,
        -10.4638746749,
        105.5715782601,
    ),
    (
        "ChrismasTerrain2.tif",
        50.0,
        50.0,
        -10.4660863982,
        105.5738209611,
    ),
    (
        "ChrismasTerrain2.tif",
        200.0,
        100.0,
        -10.4683349461,
        105.5806781549,
    ),
    (
        "ChrismasTerrain2.tif",
        800.0,
        800.0,
        -10.4999370813,
        105.6081519868,
    ),
    (
        "ChrismasTerrain2.tif",
        923.0,
        879.0,
        -10.5034985634,
        105.6137790607,
    ),
];

/// From tests/data/geo_reference.py (pyproj.Geod.fwd on the WGS84 ellipsoid
/// from the `field` origin): (x east, y north, lat, lon).
const LOCAL_REFERENCE: [(f64, f64, f64, f64); 6] = [
    (5.0, 5.0, -33.8763539225, 151.1923470433),
    (95.0, 95.0, -33.8755425237, 151.1933198128),
    (30.0, 28.0, -33.8761465657, 151.1926172589),
    (100.0, 0.0, -33.8763989953, 151.1933738663),
    (0.0, 100.0, -33.8754974505, 151.1922930000),
    (58.0, 42.0, -33.8760203476, 151.1929198997),
];

/// 1e-7 degrees is about 1 cm.
const DEG_TOL: f64 = 1e-7;

#[test]
fn grid_points_match_pyproj_through_the_dem_crs() {
    for (dem, x, y, lat, lon) in GRID_REFERENCE {
        // Georeferencing as read from the DEM itself.
        let d = nmopso::terrain::Dem::read(&data_dir().join(dem)).expect("DEM");
        let georef = Georef::Grid {
            epsg: d.epsg().expect("EPSG code"),
            tiepoint: d.tiepoint(),
            pixel_scale: d.pixel_scale(),
        };
        let [got_lat, got_lon] = Geo::new(georef).unwrap().to_wgs84(x, y).unwrap();
        assert!(
            (got_lat - lat).abs() < DEG_TOL && (got_lon - lon).abs() < DEG_TOL,
            "{dem} ({x}, {y}): got ({got_lat}, {got_lon}), pyproj ({lat}, {lon})"
        );
    }
}

#[test]
fn local_points_match_geodesics_from_the_origin() {
    let geo = Geo::new(Georef::Local {
        origin: Origin {
            lat: -33.876399,
            lon: 151.192293,
        },
    })
    .unwrap();
    for (x, y, lat, lon) in LOCAL_REFERENCE {
        let [got_lat, got_lon] = geo.to_wgs84(x, y).unwrap();
        assert!(
            (got_lat - lat).abs() < DEG_TOL && (got_lon - lon).abs() < DEG_TOL,
            "({x}, {y}): got ({got_lat}, {got_lon}), pyproj ({lat}, {lon})"
        );
    }
    // The origin itself maps to the origin.
    assert_eq!(
        geo.to_wgs84(0.0, 0.0).unwrap().map(|v| (v * 1e9).round()),
        [(-33.876399f64 * 1e9).round(), (151.192293f64 * 1e9).round()]
    );
}

#[test]
fn unknown_epsg_code_is_an_error_not_a_panic() {
    let e = Geo::new(Georef::Grid {
        epsg: 1,
        tiepoint: [0.0, 0.0],
        pixel_scale: [1.0, 1.0],
    });
    assert!(e.is_err());
}

#[test]
fn plan_fills_geo_of_every_solution() {
    let tmp = tempfile::tempdir().unwrap();
    plan(tmp.path(), "christmas-3", "c3.json");
    let front = read_json(&tmp.path().join("c3.json"));
    assert_eq!(front["problem"]["georef"]["kind"], "grid");
    assert_eq!(front["problem"]["georef"]["epsg"], 28348);
    assert_eq!(front["problem"]["terrain"]["dem"], "ChrismasTerrain2.tif");
    let solutions = front["solutions"].as_array().unwrap();
    // The start (50, 50) of christmas-3 in the pyproj table.
    let (_, _, _, lat, lon) = GRID_REFERENCE[6];
    for s in solutions {
        let geo = s["geo"].as_array().unwrap();
        let wp = s["waypoints"].as_array().unwrap();
        assert_eq!(geo.len(), wp.len());
        assert!((f(&geo[0][0]) - lat).abs() < DEG_TOL && (f(&geo[0][1]) - lon).abs() < DEG_TOL);
        for (g, w) in geo.iter().zip(wp) {
            assert_eq!(g[2], w[2], "geo altitude is the waypoint's z_abs");
        }
    }
}

// ---------------------------------------------------------------- --pick

#[test]
fn pick_parses_every_form_and_rejects_others() {
    assert_eq!("knee".parse::<Pick>(), Ok(Pick::Knee));
    assert_eq!("min-f3".parse::<Pick>(), Ok(Pick::Min(2)));
    assert_eq!("index:7".parse::<Pick>(), Ok(Pick::Index(7)));
    assert_eq!(
        "weights:1,0,0.5,2".parse::<Pick>(),
        Ok(Pick::Weights(o([1.0, 0.0, 0.5, 2.0])))
    );
    for bad in [
        "",
        "min-f6",
        "index:-1",
        "index:x",
        "weights:1,2,3",
        "weights:0,0,0,0",
        "weights:1,nan,0,0",
        "kne",
    ] {
        assert!(bad.parse::<Pick>().is_err(), "{bad} accepted");
    }
}

#[test]
fn pick_selects_by_hand_worked_examples() {
    // Normalised over the front: F1 spans 0..10, F2 0..1, F3 and F4 constant (0).
    // Knee distances: a sqrt(1 + 0) = 1, b sqrt(1 + 0) = 1 , c sqrt(0.16 + 0.25) = 0.64.
    let costs = [
        o([0.0, 1.0, 0.3, 0.2]),  // a
        o([10.0, 0.0, 0.3, 0.2]), // b
        o([4.0, 0.5, 0.3, 0.2]),  // c
    ];
    assert_eq!(Pick::Knee.select(&costs, "t").unwrap(), 2);
    assert_eq!(Pick::Min(0).select(&costs, "t").unwrap(), 0);
    assert_eq!(Pick::Min(1).select(&costs, "t").unwrap(), 1);
    // F3 ties everywhere: the knee distance breaks the tie.
    assert_eq!(Pick::Min(2).select(&costs, "t").unwrap(), 2);
    // weights 1,1: sums a 1, b 1, c 0.9.
    assert_eq!(
        Pick::Weights(o([1.0, 1.0, 0.0, 0.0]))
            .select(&costs, "t")
            .unwrap(),
        2
    );
    // weights 1,3: a 3, b 1, c 1.9.
    assert_eq!(
        Pick::Weights(o([1.0, 3.0, 0.0, 0.0]))
            .select(&costs, "t")
            .unwrap(),
        1
    );
    assert_eq!(Pick::Index(1).select(&costs, "t").unwrap(), 1);
    assert!(Pick::Index(3).select(&costs, "t").is_err());
}

// ---------------------------------------------------------------- mission files

/// Parse a QGC WPL 110 file into (index, current, frame, command, lat, lon, alt).
fn parse_wpl(text: &str) -> Vec<(usize, u8, u32, u32, f64, f64, f64)> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("QGC WPL 110"));
    lines
        .map(|l| {
            let c: Vec<&str> = l.split('\t').collect();
            assert_eq!(c.len(), 12, "12 tab-separated columns: {l}");
            assert_eq!(c[11], "1", "autocontinue");
            (
                c[0].parse().unwrap(),
                c[1].parse().unwrap(),
                c[2].parse().unwrap(),
                c[3].parse().unwrap(),
                c[8].parse().unwrap(),
                c[9].parse().unwrap(),
                c[10].parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn mission_files_parse_back_to_the_picked_path_in_every_altitude_frame() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plan(dir, "christmas-1", "c1.json");
    let front = read_json(&dir.join("c1.json"));
    for (flag, mav_frame, qgc_mode) in [("amsl", 0, 2), ("relative", 3, 1), ("terrain", 10, 4)] {
        let stdout = ok(&run(
            dir,
            &[
                "export",
                "c1.json",
                "--pick",
                "min-f2",
                "--alt-frame",
                flag,
                "--mission",
                "m.plan",
            ],
        ));
        ok(&run(
            dir,
            &[
                "export",
                "c1.json",
                "--pick",
                "min-f2",
                "--alt-frame",
                flag,
                "--mission",
                "m.waypoints",
                "--quiet",
            ],
        ));
        // The printed choice names the solution; find the smallest F2 by hand.
        let sols = front["solutions"].as_array().unwrap();
        let best = (0..sols.len())
            .min_by(|&a, &b| f(&sols[a]["objectives"][1]).total_cmp(&f(&sols[b]["objectives"][1])))
            .unwrap();
        let best_f2 = f(&sols[best]["objectives"][1]);
        let picked = (0..sols.len())
            .find(|&i| stdout.contains(&format!("picked index:{i} (")))
            .expect("choice printed");
        assert_eq!(f(&sols[picked]["objectives"][1]), best_f2, "{stdout}");
        let s = &sols[picked];
        let geo = s["geo"].as_array().unwrap();
        let wp = s["waypoints"].as_array().unwrap();
        let agl = s["agl"].as_array().unwrap();
        let home_ground = f(&wp[0][2]) - f(&agl[0]);
        let expected_alt = |i: usize| match flag {
            "amsl" => f(&wp[i][2]),
            "relative" => f(&wp[i][2]) - home_ground,
            _ => f(&agl[i]),
        };

        let plan = read_json(&dir.join("m.plan"));
        assert_eq!(plan["fileType"], "Plan");
        // Takeoff, the waypoints, land (tests/missions.rs checks the ends).
        let items = plan["mission"]["items"].as_array().unwrap();
        assert_eq!(items.len(), geo.len() + 2);
        let items = &items[1..=geo.len()];
        let home = plan["mission"]["plannedHomePosition"].as_array().unwrap();
        assert_eq!(f(&home[0]), f(&geo[0][0]));
        assert!((f(&home[2]) - home_ground).abs() < 1e-9);
        for (i, item) in items.iter().enumerate() {
            assert_eq!(item["type"], "SimpleItem");
            assert_eq!(item["command"], 16);
            assert_eq!(item["frame"], mav_frame);
            assert_eq!(item["AltitudeMode"], qgc_mode);
            let p = item["params"].as_array().unwrap();
            assert_eq!(f(&p[4]), f(&geo[i][0]), "lat of item {i}");
            assert_eq!(f(&p[5]), f(&geo[i][1]), "lon of item {i}");
            assert!((f(&p[6]) - expected_alt(i)).abs() < 1e-9, "alt of item {i}");
            assert_eq!(f(&item["Altitude"]), f(&p[6]));
        }

        let wpl = parse_wpl(&std::fs::read_to_string(dir.join("m.waypoints")).unwrap());
        assert_eq!(wpl.len(), geo.len() + 3, "home, takeoff, every point, land");
        let (i0, current, frame0, cmd0, lat0, lon0, alt0) = wpl[0];
        assert_eq!((i0, current, frame0, cmd0), (0, 1, 0, 16));
        assert!((lat0 - f(&geo[0][0])).abs() < 1e-8 && (lon0 - f(&geo[0][1])).abs() < 1e-8);
        assert!((alt0 - home_ground).abs() < 1e-3);
        for (k, &(i, current, frame, cmd, lat, lon, alt)) in
            wpl.iter().enumerate().skip(2).take(geo.len())
        {
            assert_eq!((i, current, frame, cmd), (k, 0, mav_frame, 16));
            // 8 decimals of a degree, 3 of a metre.
            assert!((lat - f(&geo[k - 2][0])).abs() <= 5e-9, "lat of line {k}");
            assert!((lon - f(&geo[k - 2][1])).abs() <= 5e-9, "lon of line {k}");
            assert!((alt - expected_alt(k - 2)).abs() <= 5e-4, "alt of line {k}");
        }
    }
}

// ---------------------------------------------------------------- GeoJSON

#[test]
fn geojson_holds_every_path_threat_zone_and_end_in_lon_lat_order() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plan(dir, "field", "f.json");
    ok(&run(
        dir,
        &["export", "f.json", "--geojson", "f.geojson", "--quiet"],
    ));
    let front = read_json(&dir.join("f.json"));
    let g = read_json(&dir.join("f.geojson"));
    assert_eq!(g["type"], "FeatureCollection");
    let features = g["features"].as_array().unwrap();
    let sols = front["solutions"].as_array().unwrap();
    assert_eq!(features.len(), sols.len() + 3 * 4 + 2);
    let kind = |k: &str| {
        features
            .iter()
            .filter(|x| x["properties"]["kind"] == k)
            .collect::<Vec<_>>()
    };
    let paths = kind("path");
    assert_eq!(paths.len(), sols.len());
    assert_eq!(
        paths
            .iter()
            .filter(|p| p["properties"]["picked"] == true)
            .count(),
        1
    );
    for (p, s) in paths.iter().zip(sols) {
        assert_eq!(p["geometry"]["type"], "LineString");
        assert_eq!(p["properties"]["f1"], s["objectives"][0]);
        for (c, geo) in p["geometry"]["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .zip(s["geo"].as_array().unwrap())
        {
            assert_eq!(
                (&c[0], &c[1], &c[2]),
                (&geo[1], &geo[0], &geo[2]),
                "lon, lat, alt"
            );
        }
    }
    for k in ["threat", "collision_zone", "danger_zone"] {
        assert_eq!(kind(k).len(), 4, "{k}");
    }
    // Threat 1 of `field`: (58, 42) radius 10, UAV 0.5, danger 5: the danger
    // zone ring is 15.5 m from the centre, whose pyproj position is LOCAL_REFERENCE[5].
    let (_, _, clat, clon) = LOCAL_REFERENCE[5];
    let zone = kind("danger_zone")
        .into_iter()
        .find(|z| z["properties"]["threat"] == 1)
        .unwrap();
    let ring = zone["geometry"]["coordinates"][0].as_array().unwrap();
    assert_eq!(ring.first(), ring.last(), "closed ring");
    let m_per_deg_lat = 110_900.0; // at 34 S, to 0.1 %
    let m_per_deg_lon = 111_320.0 * clat.to_radians().cos();
    let mut area = 0.0;
    for w in ring.windows(2) {
        let (x, y) = (
            (f(&w[0][0]) - clon) * m_per_deg_lon,
            (f(&w[0][1]) - clat) * m_per_deg_lat,
        );
        assert!(
            (x.hypot(y) - 15.5).abs() < 0.05,
            "ring point {} m from the centre",
            x.hypot(y)
        );
        area += f(&w[0][0]) * f(&w[1][1]) - f(&w[1][0]) * f(&w[0][1]);
    }
    assert!(area > 0.0, "exterior ring counter-clockwise (RFC 7946)");
    let start = &kind("start")[0]["geometry"];
    let (_, _, slat, slon) = LOCAL_REFERENCE[0];
    assert!((f(&start["coordinates"][0]) - slon).abs() < DEG_TOL);
    assert!((f(&start["coordinates"][1]) - slat).abs() < DEG_TOL);
}

// ---------------------------------------------------------------- MCAP

#[test]
fn mcap_reads_back_with_scene_convergence_and_front() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let args = [
        "--particles",
        "30",
        "--iterations",
        "15",
        "--quiet",
        "--pick",
        "min-f1",
    ];
    ok(&run(
        dir,
        &[&["plan", "field", "--out", "run.mcap"][..], &args].concat(),
    ));
    ok(&run(
        dir,
        &[
            &["plan", "field", "--format", "json", "--out", "f.json"][..],
            &args,
        ]
        .concat(),
    ));
    let front = read_json(&dir.join("f.json"));
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();

    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("summary section");
    let mut topics: Vec<(String, String, String, String)> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().expect("schema");
            (
                c.topic.clone(),
                c.message_encoding.clone(),
                s.name.clone(),
                s.encoding.clone(),
            )
        })
        .collect();
    topics.sort();
    let t = |a: &str, b: &str| {
        (
            a.to_string(),
            "json".to_string(),
            b.to_string(),
            "jsonschema".to_string(),
        )
    };
    assert_eq!(
        topics,
        vec![
            t("/convergence", "nmopso.Convergence"),
            t("/front", "nmopso.Front"),
            t("/scene", "foxglove.SceneUpdate"),
        ]
    );

    let mut counts = std::collections::BTreeMap::new();
    let mut scene = None;
    let mut last_conv = None;
    let mut front_msg = None;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        *counts.entry(m.channel.topic.clone()).or_insert(0) += 1;
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        match m.channel.topic.as_str() {
            "/scene" => scene = Some(v),
            "/convergence" => last_conv = Some((m.log_time, v)),
            _ => front_msg = Some(v),
        }
    }
    assert_eq!(counts["/scene"], 1);
    assert_eq!(counts["/convergence"], 15, "one message per iteration");
    assert_eq!(counts["/front"], 1);

    let (time, conv) = last_conv.unwrap();
    assert_eq!(conv["iteration"], 14);
    assert_eq!(time, 15 * 10_000_000, "10 ms an iteration");
    let sols = front["solutions"].as_array().unwrap();
    assert_eq!(conv["repository_size"], sols.len());
    let min_f1 = sols
        .iter()
        .map(|s| f(&s["objectives"][0]))
        .fold(f64::INFINITY, f64::min);
    assert_eq!(f(&conv["best_f1"]), min_f1);

    // The front message holds the front file of the same seed, points as objects.
    let fm = front_msg.unwrap();
    assert_eq!(fm["seed"], front["seed"]);
    assert_eq!(fm["algorithm"], front["algorithm"]);
    assert_eq!(fm["hypervolume"], front["metrics"]["hypervolume"]);
    let msols = fm["solutions"].as_array().unwrap();
    assert_eq!(msols.len(), sols.len());
    for (m, s) in msols.iter().zip(sols) {
        assert_eq!(m["objectives"], s["objectives"]);
        assert_eq!(m["agl"], s["agl"]);
        for (p, w) in m["waypoints"]
            .as_array()
            .unwrap()
            .iter()
            .zip(s["waypoints"].as_array().unwrap())
        {
            assert_eq!([&p["x"], &p["y"], &p["z"]], [&w[0], &w[1], &w[2]]);
        }
    }

    // Every path is a line; the picked one (smallest F1) is the thick one, and
    // its points are the waypoints (the local frame is used as it is).
    let scene = scene.unwrap();
    let entities = scene["entities"].as_array().unwrap();
    let ids: Vec<&str> = entities.iter().map(|e| e["id"].as_str().unwrap()).collect();
    for id in ["terrain", "threats", "start", "goal"] {
        assert!(ids.contains(&id), "{id} in {ids:?}");
    }
    assert_eq!(
        ids.iter().filter(|i| i.starts_with("path-")).count(),
        sols.len()
    );
    let picked = (0..sols.len())
        .min_by(|&a, &b| f(&sols[a]["objectives"][0]).total_cmp(&f(&sols[b]["objectives"][0])))
        .unwrap();
    let line = &entities
        .iter()
        .find(|e| e["id"] == format!("path-{picked}"))
        .unwrap()["lines"][0];
    assert_eq!(line["thickness"], 6);
    for (p, w) in line["points"]
        .as_array()
        .unwrap()
        .iter()
        .zip(sols[picked]["waypoints"].as_array().unwrap())
    {
        assert_eq!((&p["x"], &p["y"], &p["z"]), (&w[0], &w[1], &w[2]));
    }
    let threats = &entities.iter().find(|e| e["id"] == "threats").unwrap()["cylinders"];
    assert_eq!(
        threats.as_array().unwrap().len(),
        8,
        "each threat and its danger zone"
    );
    // Threat 0 of `field`: radius 8 m -> 16 m across.
    assert_eq!(f(&threats[0]["size"]["x"]), 16.0);
    assert_eq!(f(&threats[0]["pose"]["position"]["x"]), 30.0);
}

#[test]
fn mcap_of_a_grid_scenario_is_in_metres_north_up() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    ok(&run(
        dir,
        &[
            "plan",
            "christmas-1",
            "--particles",
            "20",
            "--iterations",
            "3",
            "--quiet",
            "--format",
            "mcap",
        ],
    ));
    let bytes = std::fs::read(dir.join("christmas-1.mcap")).unwrap();
    let scene = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .find(|m| m.channel.topic == "/scene")
        .unwrap();
    let v: Value = serde_json::from_slice(&scene.data).unwrap();
    let start = &v["entities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == "start")
        .unwrap()["spheres"][0]["pose"]["position"];
    // christmas-1 start (200, 100) on a 1045 x 879 DEM of 5 m pixels:
    // x = (200 - 1) * 5 = 995 m east, y = (879 - 100) * 5 = 3895 m north.
    assert_eq!(f(&start["x"]), 995.0);
    assert_eq!(f(&start["y"]), 3895.0);
    let mesh = &v["entities"][0]["triangles"][0];
    let points = mesh["points"].as_array().unwrap().len();
    // 1045 x 879 decimated by ceil(1045 / 160) = 7: 150 x 126 vertices.
    assert_eq!(points, 150 * 126);
    assert_eq!(mesh["indices"].as_array().unwrap().len(), 149 * 125 * 6);
}

// ---------------------------------------------------------------- pictures

/// Width and height as the PNG's IHDR chunk states them: bytes 16..20 and
/// 20..24 after the 8-byte signature and the chunk's length and type, read
/// here by hand rather than through a decoder's view of the file.
fn png_header_size(bytes: &[u8]) -> (u32, u32) {
    assert!(
        bytes.len() > 24,
        "too short for a PNG: {} bytes",
        bytes.len()
    );
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "IHDR is the first chunk");
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The size of the PNG at `path` from its header, after checking that the
/// image decodes to that size and is not a blank canvas.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("PNG written");
    let header = png_header_size(&bytes);
    let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data decodes");
    // Not a blank canvas: more than a handful of distinct colours.
    let mut colours: Vec<&[u8]> = buf.chunks(3).take(info.buffer_size()).collect();
    colours.sort();
    colours.dedup();
    assert!(
        colours.len() > 50,
        "{} colours in {}",
        colours.len(),
        path.display()
    );
    assert_eq!((info.width, info.height), header, "decoded size");
    header
}

#[test]
fn render_writes_pictures_of_the_expected_sizes() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plan(dir, "field", "f.json");
    plan(dir, "christmas-3", "c3.json");
    std::fs::create_dir(dir.join("pics")).unwrap();
    ok(&run(
        dir,
        &["render", "f.json", "--out-dir", "pics", "--svg", "--quiet"],
    ));
    ok(&run(dir, &["render", "c3.json", "--quiet"]));
    // Top view: an 800 px wide map area as high as the map's aspect ratio
    // makes it, plus 80 + 150 px left / right and 50 + 60 px top / bottom.
    // field is 100 x 100 m: 800 high; christmas-3 is 923 x 1001 pixels of
    // 5 x 5 m: 800 * 1001 / 923 = 867.6 -> 868 high.
    assert_eq!(png_size(&dir.join("pics/field-top.png")), (1030, 910));
    assert_eq!(png_size(&dir.join("christmas-3-top.png")), (1030, 978));
    for d in [dir.join("pics"), dir.to_path_buf()] {
        let name = if d.ends_with("pics") {
            "field"
        } else {
            "christmas-3"
        };
        assert_eq!(
            png_size(&d.join(format!("{name}-profile.png"))),
            (1000, 500)
        );
        assert_eq!(
            png_size(&d.join(format!("{name}-pareto.png"))),
            (1000, 1000)
        );
    }
    for fig in ["top", "profile", "pareto"] {
        let svg = std::fs::read_to_string(dir.join(format!("pics/field-{fig}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{fig}.svg"
        );
    }
    assert!(
        !dir.join("christmas-3-top.svg").exists(),
        "no SVG without --svg"
    );
}

#[test]
fn top_view_height_is_clamped_to_300_and_1200_px() {
    // docs/outputs.md: the map area is 800 px wide and as high as the map's
    // aspect ratio makes it, within 300..1200 px, plus 50 + 60 px top /
    // bottom and 80 + 150 px left / right. A 100 x 10 m map would be 80 px
    // high and a 10 x 100 m one 8000 px: 300 + 110 and 1200 + 110.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    for (name, width, length, goal, expected) in [
        ("wide", 100, 10, [95, 5, 10], (1030, 410)),
        ("tall", 10, 100, [5, 95, 10], (1030, 1310)),
    ] {
        let scenario = serde_json::json!({
            "name": name, "frame": "local",
            "terrain": { "flat": { "height": 0, "width": width, "length": length } },
            "start": [5, 5, 10], "goal": goal,
            "altitude": { "min": 5, "max": 30 },
            "uav": { "size": 0.5, "danger_distance": 1 },
            "threats": [], "nodes": 4
        });
        let file = format!("{name}.json");
        std::fs::write(dir.join(&file), scenario.to_string()).unwrap();
        plan(dir, &file, &format!("{name}.front.json"));
        ok(&run(
            dir,
            &["render", &format!("{name}.front.json"), "--quiet"],
        ));
        assert_eq!(
            png_size(&dir.join(format!("{name}-top.png"))),
            expected,
            "{name}"
        );
    }
}

// ---------------------------------------------------------------- bad input

/// Files of `dir` other than the given ones (to see nothing was half-written).
fn extra_files(dir: &Path, known: &[&str]) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| !known.contains(&n.as_str()))
        .collect()
}

#[test]
fn bad_input_gives_one_line_exit_2_and_no_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plan(dir, "field", "f.json");
    let front = read_json(&dir.join("f.json"));

    let mut other = front.clone();
    other["format"] = "nmopso-front/2".into();
    std::fs::write(dir.join("v2.json"), other.to_string()).unwrap();
    let scenario = serde_json::json!({"name": "x"});
    std::fs::write(dir.join("scenario.json"), scenario.to_string()).unwrap();
    let mut flat = front.clone();
    flat["problem"].as_object_mut().unwrap().remove("georef");
    for s in flat["solutions"].as_array_mut().unwrap() {
        s.as_object_mut().unwrap().remove("geo");
    }
    std::fs::write(dir.join("nogeo.json"), flat.to_string()).unwrap();
    let mut no_terrain = front.clone();
    no_terrain["problem"]
        .as_object_mut()
        .unwrap()
        .remove("terrain");
    std::fs::write(dir.join("noterrain.json"), no_terrain.to_string()).unwrap();
    let mut dem = front.clone();
    dem["problem"]["terrain"] = serde_json::json!({"dem": "Missing.tif"});
    std::fs::write(dir.join("nodem.json"), dem.to_string()).unwrap();
    let mut short = front.clone();
    short["solutions"][0]["waypoints"] = serde_json::json!([[5.0, 5.0, 10.0]]);
    std::fs::write(dir.join("short.json"), short.to_string()).unwrap();
    let mut flat_map = front.clone();
    flat_map["problem"]["map"] = serde_json::json!([[0.0, 0.0], [0.0, 100.0]]);
    std::fs::write(dir.join("flatmap.json"), flat_map.to_string()).unwrap();
    let known = [
        "short.json",
        "flatmap.json",
        "f.json",
        "v2.json",
        "scenario.json",
        "nogeo.json",
        "noterrain.json",
        "nodem.json",
    ];

    bad(
        &run(dir, &["export", "v2.json", "--geojson", "o.geojson"]),
        &["v2.json", "format", "nmopso-front/2", "nmopso-front/1"],
    );
    bad(
        &run(dir, &["export", "short.json", "--mission", "o.plan"]),
        &["short.json", "solutions[0]", "1 waypoints"],
    );
    bad(
        &run(dir, &["render", "flatmap.json"]),
        &["flatmap.json", "problem.map", "max > min"],
    );
    bad(
        &run(dir, &["render", "scenario.json"]),
        &["scenario.json", "format", "missing"],
    );
    bad(
        &run(
            dir,
            &[
                "export",
                "f.json",
                "--pick",
                "index:999",
                "--mission",
                "o.plan",
            ],
        ),
        &["f.json", "--pick", "index:999", "solutions"],
    );
    bad(
        &run(dir, &["render", "f.json", "--pick", "index:999"]),
        &["index:999"],
    );
    bad(
        &run(
            dir,
            &[
                "plan",
                "field",
                "--particles",
                "10",
                "--iterations",
                "2",
                "--out",
                "o.mcap",
                "--pick",
                "index:999",
            ],
        ),
        &["index:999"],
    );
    bad(
        &run(dir, &["export", "nogeo.json", "--mission", "o.waypoints"]),
        &["nogeo.json", "geo", "not georeferenced"],
    );
    bad(
        &run(dir, &["export", "nogeo.json", "--geojson", "o.geojson"]),
        &["nogeo.json", "georef", "not georeferenced"],
    );
    bad(
        &run(dir, &["export", "f.json", "--mission", "o.kml"]),
        &["--mission", "o.kml", ".plan", ".waypoints"],
    );
    bad(
        &run(dir, &["export", "f.json"]),
        &["--mission", "--geojson"],
    );
    bad(
        &run(dir, &["export", "missing.json", "--geojson", "o.geojson"]),
        &["missing.json", "cannot read"],
    );
    fails(
        &run(
            dir,
            &["export", "f.json", "--geojson", "no/such/dir/o.geojson"],
        ),
        1,
        &["no/such/dir/o.geojson", "cannot write"],
    );
    // The mission is valid, the GeoJSON target is not: neither is written.
    fails(
        &run(
            dir,
            &[
                "export",
                "f.json",
                "--mission",
                "o.plan",
                "--geojson",
                "no/such/dir/o.geojson",
            ],
        ),
        1,
        &["cannot write"],
    );
    fails(
        // A directory cannot be made under a regular file.
        &run(dir, &["render", "f.json", "--out-dir", "f.json/pics"]),
        1,
        &["f.json/pics", "cannot write"],
    );
    bad(
        &run(dir, &["render", "noterrain.json"]),
        &["noterrain.json", "problem.terrain"],
    );
    bad(
        &run(dir, &["render", "nodem.json"]),
        &["Missing.tif", "not found"],
    );
    fails(
        &run(dir, &["plan", "field", "--out", "no/such/dir/run.mcap"]),
        1,
        &["run.mcap", "cannot write"],
    );
    let out = run(
        dir,
        &[
            "export",
            "f.json",
            "--pick",
            "weights:1,2",
            "--geojson",
            "o.geojson",
        ],
    );
    assert_eq!(out.status.code(), Some(2), "clap rejects a bad --pick");
    assert!(String::from_utf8_lossy(&out.stderr).contains("four or five numbers"));
    assert_eq!(
        extra_files(dir, &known),
        Vec::<String>::new(),
        "nothing half-written"
    );
}

/// A 20 x 20 single-band DEM (heights 10 m) whose GeoKeys name EPSG code
/// `epsg` as its projected CRS.
fn write_dem(path: &Path, epsg: u16) {
    use tiff::encoder::{TiffEncoder, colortype};
    use tiff::tags::Tag;
    let (columns, rows) = (20u32, 20u32);
    let heights = vec![10.0f32; (columns * rows) as usize];
    let mut bytes = std::io::Cursor::new(Vec::new());
    {
        let mut tiff = TiffEncoder::new(&mut bytes).unwrap();
        let mut image = tiff
            .new_image::<colortype::Gray32Float>(columns, rows)
            .unwrap();
        let dir = image.encoder();
        dir.write_tag(Tag::ModelPixelScaleTag, &[5.0f64, 5.0, 0.0][..])
            .unwrap();
        dir.write_tag(
            Tag::ModelTiepointTag,
            &[0.0f64, 0.0, 0.0, 400000.0, 9000000.0, 0.0][..],
        )
        .unwrap();
        // Version 1.1.0, one key: ProjectedCSTypeGeoKey (3072) = epsg.
        dir.write_tag(
            Tag::GeoKeyDirectoryTag,
            &[1u16, 1, 0, 1, 3072, 0, 1, epsg][..],
        )
        .unwrap();
        image.write_data(&heights).unwrap();
    }
    std::fs::write(path, bytes.into_inner()).unwrap();
}

#[test]
fn a_crs_proj4rs_does_not_know_costs_the_latitudes_not_the_plan() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_dem(&dir.join("odd.tif"), 1);
    let scenario = serde_json::json!({
        "name": "odd", "frame": "grid", "terrain": { "dem": "odd.tif" },
        "start": [2, 2, 150], "goal": [19, 19, 150],
        "altitude": { "min": 100, "max": 200 },
        "uav": { "size": 1, "danger_distance": 1 },
        "threats": [], "nodes": 4
    });
    std::fs::write(dir.join("odd.json"), scenario.to_string()).unwrap();
    let out = run(
        dir,
        &[
            "plan",
            "odd.json",
            "--particles",
            "10",
            "--iterations",
            "3",
            "--out",
            "odd.front.json",
        ],
    );
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("warning: ") && err.contains("EPSG:1"),
        "{err}"
    );
    let front = read_json(&dir.join("odd.front.json"));
    assert!(front["problem"].get("georef").is_none());
    assert!(front["solutions"][0].get("geo").is_none());
    ok(&run(dir, &["render", "odd.front.json", "--quiet"]));
    // 20 x 20 cells of 5 x 5 m: a square map, 800 x 800 px plus the margins.
    assert_eq!(png_size(&dir.join("odd-top.png")), (1030, 910));
    bad(
        &run(dir, &["export", "odd.front.json", "--mission", "o.plan"]),
        &["not georeferenced"],
    );
}

/// Four objective values.
fn o(v: [f64; 4]) -> nmopso::types::Objectives {
    v.into()
}
