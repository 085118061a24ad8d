//! The metric frames through the binary and the library: `map` (easting /
//! northing in the DEM's CRS) and `geo` (latitude / longitude, planned in a
//! local transverse Mercator), the planning area, and windowed DEM reads.
//!
//! Expected values come from outside the planner: the fixtures' height
//! formulas, pyproj 3 (reference coordinates below), samplers written here.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use nmopso::geo::{Geo, Georef};
use nmopso::problem::Terrain;
use nmopso::scenario::Origin;
use nmopso::terrain::{Dem, DemSource, Window};
use serde_json::{Value, json};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env_remove("NMOPSO_DATA_DIR")
        .output()
        .expect("run nmopso")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn ok(out: &Output, what: &str) {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{what}\nstdout: {}\nstderr: {}",
        text(&out.stdout),
        text(&out.stderr)
    );
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn point(v: &Value) -> [f64; 3] {
    [f(&v[0]), f(&v[1]), f(&v[2])]
}

// ---------------------------------------------------------------------------
// Windowed reads

#[test]
fn a_window_across_tiles_holds_the_fixtures_heights() {
    // tiled_deflate.tif: 40 x 30 cells in 16 x 16 tiles, height 100 + col +
    // 0.5 row, the last cell NoData, pixel 2.5 m, corner (500000, 8800000).
    let source = DemSource::File(fixture("tiled_deflate.tif"));
    let w = Window {
        col0: 10,
        row0: 12,
        columns: 30,
        rows: 18,
    };
    let dem = source.read_window(w).unwrap();
    assert_eq!((dem.columns(), dem.rows()), (30, 18));
    assert_eq!(dem.tiepoint(), [500_025.0, 8_799_970.0]);
    assert_eq!(dem.epsg(), Some(28348));
    for r in 0..18 {
        for c in 0..30 {
            let (col, row) = (c + 10, r + 12);
            let expected = if (col, row) == (39, 29) {
                0.0
            } else {
                100.0 + col as f32 + 0.5 * row as f32
            };
            assert_eq!(dem.sample(c, r), Some(expected), "cell ({col}, {row})");
        }
    }
    assert_eq!(dem.nodata_cells(), 1);
    // Outside the raster: an error naming the window.
    let err = source
        .read_window(Window {
            col0: 30,
            row0: 0,
            columns: 11,
            rows: 2,
        })
        .unwrap_err()
        .to_string();
    assert!(err.contains("not inside the 40 x 30 raster"), "{err}");
}

/// A float32 GeoTIFF of `columns` x `rows` cells, 3 rows a strip, height
/// 0.25 col + 2 row, 10 m cells from corner (400000, 9000000), with no
/// GeoKeys (so no CRS), written by the `tiff` crate's encoder.
fn stripped_tiff(path: &Path, columns: u32, rows: u32) {
    use tiff::encoder::{TiffEncoder, colortype::Gray32Float};
    use tiff::tags::Tag;
    let heights: Vec<f32> = (0..rows)
        .flat_map(|r| (0..columns).map(move |c| 0.25 * c as f32 + 2.0 * r as f32))
        .collect();
    let mut bytes = std::io::Cursor::new(Vec::new());
    let mut tiff = TiffEncoder::new(&mut bytes).unwrap();
    let mut image = tiff.new_image::<Gray32Float>(columns, rows).unwrap();
    image.rows_per_strip(3).unwrap();
    let dir = image.encoder();
    dir.write_tag(Tag::ModelPixelScaleTag, &[10.0f64, 10.0, 0.0][..])
        .unwrap();
    dir.write_tag(
        Tag::ModelTiepointTag,
        &[0.0f64, 0.0, 0.0, 400_000.0, 9_000_000.0, 0.0][..],
    )
    .unwrap();
    image.write_data(&heights).unwrap();
    std::fs::write(path, bytes.into_inner()).unwrap();
}

#[test]
fn a_window_of_a_stripped_file_holds_its_heights() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("strips.tif");
    stripped_tiff(&path, 300, 200);
    let dem = DemSource::File(path)
        .read_window(Window {
            col0: 37,
            row0: 44,
            columns: 100,
            rows: 61,
        })
        .unwrap();
    assert_eq!(dem.tiepoint(), [400_370.0, 8_999_560.0]);
    for (r, c) in [(0, 0), (0, 99), (60, 0), (60, 99), (17, 42)] {
        let expected = 0.25 * (c + 37) as f32 + 2.0 * (r + 44) as f32;
        assert_eq!(dem.sample(c, r), Some(expected), "window cell ({c}, {r})");
    }
}

// ---------------------------------------------------------------------------
// The map frame over ChrismasTerrain2.tif (EPSG:28348, 5 m cells, corner
// (562550, 8843245), 923 x 1001 cells): christmas-3's mission in metres.

const C2_CORNER: [f64; 2] = [562_550.0, 8_843_245.0];

fn map_scenario(margin: f64) -> Value {
    json!({
        "name": "mapped",
        "frame": "map",
        "terrain": {"dem": "ChrismasTerrain2.tif"},
        "start": [562_797.5, 8_842_997.5, 60.0],
        "goal": [566_547.5, 8_839_247.5, 60.0],
        "altitude": {"min": 30.0, "max": 120.0},
        "uav": {"size": 5.0, "danger_distance": 50.0},
        "threats": [
            {"x": 563_547.5, "y": 8_842_097.5, "radius": 350.0},
            {"x": 565_547.5, "y": 8_841_997.5, "radius": 350.0},
            {"x": 564_797.5, "y": 8_840_497.5, "radius": 350.0}
        ],
        "area": {"margin": margin},
        "nodes": 10
    })
}

/// The height of the DEM's ground under model point `(e, n)`, bilinear
/// between cell centres: written here from the file's cells, not the
/// planner's raster.
fn bilinear(dem: &Dem, e: f64, n: f64) -> f64 {
    let [sx, sy] = dem.pixel_scale();
    let [e0, n0] = dem.tiepoint();
    let u = ((e - e0) / sx - 0.5).clamp(0.0, (dem.columns() - 1) as f64);
    let v = ((n0 - n) / sy - 0.5).clamp(0.0, (dem.rows() - 1) as f64);
    let (i, j) = (
        (u.floor() as usize).min(dem.columns() - 2),
        (v.floor() as usize).min(dem.rows() - 2),
    );
    let (a, b) = (u - i as f64, v - j as f64);
    let h = |c, r| f64::from(dem.sample(c, r).unwrap());
    (1.0 - b) * ((1.0 - a) * h(i, j) + a * h(i + 1, j))
        + b * ((1.0 - a) * h(i, j + 1) + a * h(i + 1, j + 1))
}

/// Heights above `ground` along each segment of the polyline, at points
/// `step` apart horizontally (ends included): per segment, `(s, agl)` with
/// `s` the horizontal distance from the segment's start.
fn profile(
    waypoints: &[[f64; 3]],
    step: f64,
    ground: impl Fn(f64, f64) -> f64,
) -> Vec<Vec<(f64, f64)>> {
    waypoints
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let n = (len / step).ceil().max(1.0) as usize;
            (0..=n)
                .map(|k| {
                    let t = k as f64 / n as f64;
                    let p: Vec<f64> = (0..3).map(|i| a[i] + t * (b[i] - a[i])).collect();
                    (t * len, p[2] - ground(p[0], p[1]))
                })
                .collect()
        })
        .collect()
}

/// Lowest and highest height above the ground over a profile.
fn agl_range(profile: &[Vec<(f64, f64)>]) -> (f64, f64) {
    let all = profile.iter().flatten().map(|&(_, agl)| agl);
    let lo = all.clone().fold(f64::INFINITY, f64::min);
    (lo, all.fold(f64::NEG_INFINITY, f64::max))
}

/// How much the height above ground changes over one step of the profile
/// at point `j` of segment `seg` (the larger of its two neighbours'), plus
/// rounding: how far a point between ours can be from ours.
fn slack(seg: &[(f64, f64)], j: usize) -> f64 {
    let here = seg[j].1;
    let before = if j > 0 {
        (seg[j - 1].1 - here).abs()
    } else {
        0.0
    };
    let after = if j + 1 < seg.len() {
        (seg[j + 1].1 - here).abs()
    } else {
        0.0
    };
    before.max(after) + 1e-6
}

/// The recorded lowest and highest heights above ground of a path (front
/// file's `min_clearance`, `max_agl`) against its profile: SPEC's samples
/// at most half a spacing apart put one within `reach` (a quarter
/// spacing) of the profile's lowest point, so the recorded lowest is at
/// most the highest of the profile within `reach + step` of it, and at
/// least the profile's lowest (either give or take one step's change);
/// the same, mirrored, for the highest. Err says which bound fails.
fn recorded_is_sampled(
    profile: &[Vec<(f64, f64)>],
    min: f64,
    max: f64,
    reach: f64,
    step: f64,
) -> Result<(), String> {
    let points = || {
        profile
            .iter()
            .enumerate()
            .flat_map(|(k, seg)| (0..seg.len()).map(move |j| (k, j)))
    };
    let agl = |(k, j): (usize, usize)| profile[k][j].1;
    let below = |(k, j): (usize, usize)| agl((k, j)) - slack(&profile[k], j);
    let above = |(k, j): (usize, usize)| agl((k, j)) + slack(&profile[k], j);
    let lowest = points().min_by(|&p, &q| agl(p).total_cmp(&agl(q))).unwrap();
    let highest = points().max_by(|&p, &q| agl(p).total_cmp(&agl(q))).unwrap();
    // The points of `(k, i)`'s segment within reach + step of it.
    let near = |(k, i): (usize, usize)| {
        let seg = &profile[k];
        (0..seg.len())
            .filter(move |&j| (seg[j].0 - seg[i].0).abs() <= reach + step)
            .map(move |j| (k, j))
    };
    let floor = points().map(below).fold(f64::INFINITY, f64::min);
    let ceiling = points().map(above).fold(f64::NEG_INFINITY, f64::max);
    let low_cap = near(lowest).map(above).fold(f64::NEG_INFINITY, f64::max);
    let high_floor = near(highest).map(below).fold(f64::INFINITY, f64::min);
    let at = |(k, j): (usize, usize)| {
        format!(
            "{:.3} m on segment {k}, {:.2} m along",
            profile[k][j].1, profile[k][j].0
        )
    };
    if !(floor..=low_cap).contains(&min) {
        return Err(format!(
            "recorded lowest {min:.3} m not in {floor:.3} .. {low_cap:.3} (the profile's lowest: {})",
            at(lowest)
        ));
    }
    if !(high_floor..=ceiling).contains(&max) {
        return Err(format!(
            "recorded highest {max:.3} m not in {high_floor:.3} .. {ceiling:.3} (the profile's highest: {})",
            at(highest)
        ));
    }
    Ok(())
}

/// Where the band check of the `map` and `geo` frames cannot have passed.
///
/// SPEC ("Terrain check"): the check holds bilinear ground at most half a
/// spacing apart along each segment, both ends included, to the band
/// `lo..hi`, so every point of a segment is within `reach` (a quarter
/// spacing) of a point held to it, and the ends are held. On a profile
/// `step` apart (ten times finer than the planner's half spacing, or more),
/// a point outside the band needs a point in the band within `reach + step`
/// of it (the planner's point lies between two of ours), give or take how
/// much the height above ground changes over one step there. The first
/// point with none, `(segment, s, agl)`; None if every point has one.
fn unheld(
    profile: &[Vec<(f64, f64)>],
    reach: f64,
    step: f64,
    lo: f64,
    hi: f64,
) -> Option<(usize, f64, f64)> {
    const ROUNDING: f64 = 1e-6;
    for (k, seg) in profile.iter().enumerate() {
        let n = seg.len() - 1;
        for end in [seg[0], seg[n]] {
            if end.1 < lo - ROUNDING || end.1 > hi + ROUNDING {
                return Some((k, end.0, end.1));
            }
        }
        // Points are `seg[n].0 / n` apart: those within reach + step of
        // point i are at most `m` from it.
        let m = if n > 0 && seg[n].0 > 0.0 {
            ((reach + step) / (seg[n].0 / n as f64)).ceil() as usize
        } else {
            n
        };
        for (i, &(s, agl)) in seg.iter().enumerate() {
            if (lo..=hi).contains(&agl) {
                continue;
            }
            let near = i.saturating_sub(m)..=(i + m).min(n);
            let held = near.into_iter().any(|j| {
                let (sj, aj) = seg[j];
                (sj - s).abs() <= reach + step
                    && aj >= lo - slack(seg, j)
                    && aj <= hi + slack(seg, j)
            });
            if !held {
                return Some((k, s, agl));
            }
        }
    }
    None
}

#[test]
fn a_map_frame_plan_is_in_metres_and_keeps_the_band_along_its_segments() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("mapped.json");
    std::fs::write(&scenario, map_scenario(400.0).to_string()).unwrap();
    let out = run(
        dir.path(),
        &["plan", "mapped.json", "--iterations", "60", "--quiet"],
    );
    ok(&out, "plan");
    let front = read_json(&dir.path().join("mapped.front.json"));
    let p = &front["problem"];
    assert_eq!(p["frame"], "map");
    assert_eq!(p["georef"], json!({"kind": "map", "epsg": 28348}));
    assert!(
        p["frame_definition"]
            .as_str()
            .unwrap()
            .contains("+proj=utm"),
        "{}",
        p["frame_definition"]
    );

    // The area: the start-goal box grown by 400 m, clipped to the DEM's
    // cell centres (562552.5 .. 567162.5 east, 8838247.5 .. 8843242.5
    // north), then shrunk to the centres inside it (x = 562552.5 + 5 k).
    let map = &p["map"];
    // (The file's eastings carry a tail of 9e-10 m.)
    let near = |v: &Value, x: f64| assert!((f(v) - x).abs() < 1e-6, "{v} vs {x}");
    near(&map[0][0], 562_552.5);
    near(&map[0][1], 566_947.5);
    near(&map[1][0], 8_838_847.5);
    near(&map[1][1], 8_843_242.5);

    // Lengths are metres: r_max = 3 |goal - start| / 10 with the heights.
    let d = (3750.0f64.powi(2) * 2.0).sqrt();
    assert!((f(&front["params"]["r_max"]) - 0.3 * d).abs() < 1e-6);

    let dem = DemSource::BuiltIn("ChrismasTerrain2.tif").read().unwrap();
    assert_eq!(dem.tiepoint(), [562_550.000_000_000_9, C2_CORNER[1]]);
    for (i, s) in front["solutions"].as_array().unwrap().iter().enumerate() {
        let w: Vec<[f64; 3]> = s["waypoints"]
            .as_array()
            .unwrap()
            .iter()
            .map(point)
            .collect();
        // This file's sampler every 0.25 m, a twentieth of the 5 m cell
        // (ten times finer than the planner's half cell): no point farther
        // than the planner's half-cell sampling allows from a point in the
        // band.
        let heights = profile(&w, 0.25, |e, n| bilinear(&dem, e, n));
        let (lo, hi) = agl_range(&heights);
        if let Some((k, at, agl)) = unheld(&heights, 1.25, 0.25, 30.0, 120.0) {
            panic!(
                "solution {i}: segment {k}, {at:.2} m along, {agl:.3} m above ground \
                 with no point in 30..120 m within 1.5 m (range {lo:.3} .. {hi:.3})"
            );
        }
        assert!(
            (f(&s["min_clearance"]) - lo).abs() < 0.5,
            "solution {i}: {} vs {lo}",
            s["min_clearance"]
        );
        let (min, max) = (f(&s["min_clearance"]), f(&s["max_agl"]));
        if let Err(e) = recorded_is_sampled(&heights, min, max, 1.25, 0.25) {
            panic!("solution {i}: {e}");
        }
        // Threats cleared by the UAV size, horizontally.
        for t in p["threats"].as_array().unwrap() {
            let (c, r) = ([f(&t["x"]), f(&t["y"])], f(&t["radius"]));
            for seg in w.windows(2) {
                let dist = point_segment(&c, &[seg[0][0], seg[0][1]], &[seg[1][0], seg[1][1]]);
                assert!(
                    dist > r + 5.0,
                    "solution {i} within {dist} m of a threat of radius {r}"
                );
            }
        }
        // geo is the waypoint in WGS84: near Christmas Island.
        let g = point(&s["geo"][0]);
        assert!(
            (g[0] + 10.466).abs() < 0.001 && (g[1] - 105.5738).abs() < 0.001,
            "{g:?}"
        );
    }
}

#[test]
fn render_and_export_rebuild_the_map_frames_ground() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("mapped.json"),
        map_scenario(400.0).to_string(),
    )
    .unwrap();
    ok(
        &run(
            dir.path(),
            &["plan", "mapped.json", "--iterations", "30", "--quiet"],
        ),
        "plan",
    );
    ok(
        &run(
            dir.path(),
            &["render", "mapped.front.json", "--out-dir", "pics"],
        ),
        "render",
    );
    assert!(dir.path().join("pics/mapped-profile.png").is_file());
    let out = run(
        dir.path(),
        &[
            "export",
            "mapped.front.json",
            "--mission",
            "m.plan",
            "--force",
        ],
    );
    ok(&out, "export");
    let plan = read_json(&dir.path().join("m.plan"));
    assert_eq!(plan["mission"]["items"][0]["command"], 22, "takeoff first");
    assert_eq!(plan["geoFence"]["circles"].as_array().unwrap().len(), 3);
}

// ---------------------------------------------------------------------------
// The geo frame: christmas-geo, built in.

/// pyproj 3.7 (PROJ 9): latitude / longitude to the christmas-geo frame,
/// `+proj=tmerc +lat_0=-10.4830115 +lon_0=105.5909865 +k=1 +x_0=0 +y_0=0
/// +datum=WGS84 +units=m`, for its start, goal and six threats.
const PYPROJ_FRAME: [([f64; 2], [f64; 2]); 8] = [
    ([-10.466086, 105.573821], [-1879.270674, 1872.095065]),
    ([-10.499937, 105.608152], [1879.066575, -1872.199485]),
    ([-10.474213, 105.580689], [-1127.335972, 973.192570]),
    ([-10.475084, 105.598966], [873.566618, 876.857760]),
    ([-10.488663, 105.592139], [126.166009, -625.118647]),
    ([-10.490902, 105.603565], [1376.978519, -872.804166]),
    ([-10.486423, 105.580712], [-1124.773955, -377.367966]),
    ([-10.499963, 105.594445], [378.593756, -1875.026162]),
];

/// pyproj 3.7: christmas-geo frame points to latitude / longitude.
const PYPROJ_WGS84: [([f64; 2], [f64; 2]); 4] = [
    ([0.0, 0.0], [-10.4830115000, 105.5909865000]),
    ([1500.0, -1200.0], [-10.4938600274, 105.6046889136]),
    ([-2000.0, 2000.0], [-10.4649295888, 105.5727183105]),
    ([2100.0, -2100.0], [-10.5019963556, 105.6101703804]),
];

#[test]
fn the_geo_frame_matches_pyproj() {
    let geo = Geo::new(Georef::Geo {
        origin: Origin {
            lat: -10.4830115,
            lon: 105.5909865,
        },
        spacing: 5.0,
    })
    .unwrap();
    for ([x, y], [lat, lon]) in PYPROJ_WGS84 {
        let [a, b] = geo.to_wgs84(x, y).unwrap();
        assert!(
            (a - lat).abs() < 1e-7 && (b - lon).abs() < 1e-7,
            "({x}, {y}): {a}, {b}"
        );
    }
    for ([lat, lon], [x, y]) in PYPROJ_FRAME {
        let [a, b] = geo.from_wgs84(lat, lon).unwrap();
        assert!(
            (a - x).abs() < 1e-3 && (b - y).abs() < 1e-3,
            "({lat}, {lon}): {a}, {b}"
        );
    }
}

#[test]
fn christmas_geo_plans_a_flyable_front() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        &["plan", "christmas-geo", "--iterations", "100", "--quiet"],
    );
    ok(&out, "plan christmas-geo");
    let front = read_json(&dir.path().join("christmas-geo.front.json"));
    let p = &front["problem"];
    assert_eq!(p["frame"], "geo");
    assert_eq!(p["terrain_check"], "segments");
    assert_eq!(p["georef"]["kind"], "geo");
    assert!(
        p["frame_definition"]
            .as_str()
            .unwrap()
            .starts_with("+proj=tmerc +lat_0=-10.4830115 +lon_0=105.5909865 +k=1")
    );
    // Start, goal and threats where pyproj puts them.
    let frame_xy = |v: &Value| [f(&v[0]), f(&v[1])];
    let placed: Vec<[f64; 2]> = [frame_xy(&p["start"]), frame_xy(&p["goal"])]
        .into_iter()
        .chain(
            p["threats"]
                .as_array()
                .unwrap()
                .iter()
                .map(|t| [f(&t["x"]), f(&t["y"])]),
        )
        .collect();
    for ((_, expected), got) in PYPROJ_FRAME.iter().zip(&placed) {
        assert!(
            (got[0] - expected[0]).abs() < 1e-3 && (got[1] - expected[1]).abs() < 1e-3,
            "{got:?} vs {expected:?}"
        );
    }
    // The ground as this test reads it: ChristmasGeo.tif (EPSG:4326),
    // bilinear between cell centres in degrees, at points taken along each
    // segment of the frame and converted to latitude / longitude one by
    // one (tests/geo_source.rs does the same with rasterio and pyproj).
    let dem = DemSource::BuiltIn("ChristmasGeo.tif").read().unwrap();
    let ground = match nmopso::scenario::Source::load("christmas-geo")
        .unwrap()
        .problem(None, None)
        .unwrap()
        .terrain
    {
        Terrain::Raster(r) => r,
        other => panic!("christmas-geo's ground is not a raster: {other:?}"),
    };
    let spacing = ground.spacing()[0].min(ground.spacing()[1]);
    assert!((4.9..5.0).contains(&spacing), "{spacing}");
    let frame = Geo::new(Georef::Geo {
        origin: Origin {
            lat: -10.4830115,
            lon: 105.5909865,
        },
        spacing,
    })
    .unwrap();
    let source = |x: f64, y: f64| {
        let [lat, lon] = frame.to_wgs84(x, y).unwrap();
        bilinear(&dem, lon, lat)
    };
    let solutions = front["solutions"].as_array().unwrap();
    assert!(!solutions.is_empty());
    for (i, s) in solutions.iter().enumerate() {
        let geo: Vec<[f64; 3]> = s["geo"].as_array().unwrap().iter().map(point).collect();
        assert!(
            (geo[0][0] + 10.466086).abs() < 1e-7 && (geo[0][1] - 105.573821).abs() < 1e-7,
            "start {:?}",
            geo[0]
        );
        let w: Vec<[f64; 3]> = s["waypoints"]
            .as_array()
            .unwrap()
            .iter()
            .map(point)
            .collect();
        // Every point of every segment is checked against the DEM's own
        // interpolation (the chord of a piece departs from the frame's
        // segment by millimetres): at points a twentieth of a cell apart
        // the band holds to 0.1 m, and the recorded extremes bound them.
        let direct = profile(&w, spacing / 20.0, source);
        let (lo, hi) = agl_range(&direct);
        assert!(
            lo >= 30.0 - 0.1 && hi <= 120.0 + 0.1,
            "solution {i}: {lo:.3} .. {hi:.3} m above the source DEM"
        );
        let (min, max) = (f(&s["min_clearance"]), f(&s["max_agl"]));
        assert!(
            lo >= min - 0.1 && hi <= max + 0.1,
            "solution {i}: recorded {min:.3} .. {max:.3}, source {lo:.3} .. {hi:.3}"
        );
        for t in p["threats"].as_array().unwrap() {
            let (c, r) = ([f(&t["x"]), f(&t["y"])], f(&t["radius"]));
            for seg in w.windows(2) {
                let dist = point_segment(&c, &[seg[0][0], seg[0][1]], &[seg[1][0], seg[1][1]]);
                assert!(
                    dist > r + 5.0,
                    "solution {i} within {dist} m of a threat of radius {r}"
                );
            }
        }
    }
    // The zones of data/christmas-geo-zones.geojson, which were made from
    // these frame points with pyproj: every path keeps the UAV size (5 m)
    // from the quadrilateral and from the 200 m circle at (-350, 200).
    let quad = [
        [-350.0, 1050.0],
        [50.0, 1000.0],
        [100.0, 1400.0],
        [-300.0, 1450.0],
    ];
    for (i, s) in solutions.iter().enumerate() {
        let w: Vec<[f64; 3]> = s["waypoints"]
            .as_array()
            .unwrap()
            .iter()
            .map(point)
            .collect();
        for seg in w.windows(2) {
            let (a, b) = ([seg[0][0], seg[0][1]], [seg[1][0], seg[1][1]]);
            assert!(
                point_segment(&[-350.0, 200.0], &a, &b) > 205.0,
                "solution {i} in the circle zone"
            );
            for k in 0..4 {
                let (p, q) = (quad[k], quad[(k + 1) % 4]);
                let d = segment_segment(&a, &b, &p, &q);
                assert!(d > 5.0, "solution {i} within {d} m of the polygon zone");
            }
            assert!(
                !inside_convex(&quad, &a),
                "solution {i} starts a segment in the polygon zone"
            );
        }
    }
    // The mission: a takeoff, the threats in the fence.
    let out = run(
        dir.path(),
        &["export", "christmas-geo.front.json", "--mission", "m.plan"],
    );
    ok(&out, "export");
    let plan = read_json(&dir.path().join("m.plan"));
    let items = plan["mission"]["items"].as_array().unwrap();
    assert_eq!(items[0]["command"], 22);
    assert!(
        (f(&items[0]["params"][4]) + 10.466086).abs() < 1e-7,
        "{}",
        items[0]
    );
    assert_eq!(plan["geoFence"]["version"], 2);
    // Six threats and the circle zone as circles, the quadrilateral as an
    // exclusion polygon of four vertices.
    assert_eq!(plan["geoFence"]["circles"].as_array().unwrap().len(), 7);
    let polygons = plan["geoFence"]["polygons"].as_array().unwrap();
    assert_eq!(polygons.len(), 1);
    assert_eq!(polygons[0]["inclusion"], false);
    assert_eq!(polygons[0]["polygon"].as_array().unwrap().len(), 4);
}

/// Horizontal distance from point `c` to the segment `a`-`b`.
fn point_segment(c: &[f64; 2], a: &[f64; 2], b: &[f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let u = if len2 > 0.0 {
        (((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a[0] + u * dx - c[0]).hypot(a[1] + u * dy - c[1])
}

/// Distance between two segments: 0 if they cross, else the least of the
/// four endpoint-to-segment distances.
fn segment_segment(a: &[f64; 2], b: &[f64; 2], p: &[f64; 2], q: &[f64; 2]) -> f64 {
    let cross = |o: &[f64; 2], s: &[f64; 2], t: &[f64; 2]| {
        (s[0] - o[0]) * (t[1] - o[1]) - (s[1] - o[1]) * (t[0] - o[0])
    };
    let (d1, d2) = (cross(p, q, a), cross(p, q, b));
    let (d3, d4) = (cross(a, b, p), cross(a, b, q));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    point_segment(a, p, q)
        .min(point_segment(b, p, q))
        .min(point_segment(p, a, b))
        .min(point_segment(q, a, b))
}

/// Whether `c` is inside the convex polygon `ring` (counter-clockwise).
fn inside_convex(ring: &[[f64; 2]], c: &[f64; 2]) -> bool {
    (0..ring.len()).all(|k| {
        let (p, q) = (ring[k], ring[(k + 1) % ring.len()]);
        (q[0] - p[0]) * (c[1] - p[1]) - (q[1] - p[1]) * (c[0] - p[0]) > 0.0
    })
}

#[test]
fn validate_names_the_frame_the_crs_and_the_area() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(dir.path(), &["validate", "christmas-geo"]);
    ok(&out, "validate");
    let s = text(&out.stdout);
    for needle in [
        "frame: geo (planned in metres east / north of lat -10.4830115, lon 105.5909865",
        "CRS EPSG:4326 (WGS 84)",
        "pixel 4.974 x 4.974 m",
        "planning area x [",
        "ground 0.0 .. ",
    ] {
        assert!(s.contains(needle), "`{needle}` not in:\n{s}");
    }
    // `geo` over a projected DEM: christmas-geo's mission over the UTM
    // original, warped from EPSG:28348 onto the same local frame.
    let mut s: Value =
        read_json(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/christmas-geo.json"));
    s["terrain"]["dem"] = json!("ChrismasTerrain2.tif");
    s.as_object_mut().unwrap().remove("no_fly");
    std::fs::write(dir.path().join("utm.json"), s.to_string()).unwrap();
    let out = run(dir.path(), &["validate", "utm.json"]);
    ok(&out, "validate geo over UTM");
    let s = text(&out.stdout);
    assert!(s.contains("CRS EPSG:28348 (GDA94 / MGA zone 48)"), "{s}");
    // The original's 5 m cells measured in the local frame.
    assert!(s.contains("pixel 5.00"), "{s}");
    std::fs::write(
        dir.path().join("mapped.json"),
        map_scenario(400.0).to_string(),
    )
    .unwrap();
    let out = run(dir.path(), &["validate", "mapped.json"]);
    ok(&out, "validate map");
    let s = text(&out.stdout);
    assert!(
        s.contains("frame: map (easting / northing in metres, EPSG:28348"),
        "{s}"
    );
    assert!(s.contains("pixel 5.000 x 5.000 m"), "{s}");
    assert!(
        s.contains("planning area x [562552.50, 566947.50], y [8838847.50, 8843242.50] m"),
        "{s}"
    );
}

/// `validate` on `scenario` fails with exit 2 and one line holding every
/// piece of `needles`.
fn refused(scenario: Value, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.json"), scenario.to_string()).unwrap();
    let out = run(dir.path(), &["validate", "s.json"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

#[test]
fn bad_frames_and_areas_are_one_line_errors() {
    // A geographic DEM in `map`.
    let mut s = map_scenario(100.0);
    s["terrain"]["dem"] = json!("ChristmasGeo.tif");
    refused(
        s,
        &[
            "terrain.dem",
            "geographic CRS (EPSG:4326",
            "use frame `geo`",
        ],
    );
    // A DEM without a CRS.
    let tmp = tempfile::tempdir().unwrap();
    let bare = tmp.path().join("bare.tif");
    stripped_tiff(&bare, 20, 20);
    let mut s = map_scenario(100.0);
    s["terrain"]["dem"] = json!(bare.display().to_string());
    refused(s, &["terrain.dem", "names no CRS", "frame `map` needs one"]);
    // Start outside the planning area (the DEM ends at 567165 east).
    let mut s = map_scenario(100.0);
    s["goal"] = json!([567_500.0, 8_839_247.5, 60.0]);
    refused(s, &["goal", "outside the planning area"]);
    // A threat outside it is accepted, with a warning that names the area
    // in the frame's eastings and northings.
    let mut s = map_scenario(100.0);
    s["threats"][0] = json!({"x": 500_000.0, "y": 8_842_097.5, "radius": 50.0});
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.json"), s.to_string()).unwrap();
    let out = run(dir.path(), &["validate", "s.json"]);
    ok(&out, "validate a threat off the area");
    let err = text(&out.stderr);
    assert!(
        err.starts_with("warning: ")
            && err.contains("threats[0]")
            && err.contains("does not touch the planning area [562697.50, "),
        "{err}"
    );
    // Latitude / longitude outside `geo`, and frame positions in `geo`.
    let mut s = map_scenario(100.0);
    s["start"] = json!({"lat": -10.47, "lon": 105.57, "agl": 60.0});
    refused(s, &["start", "frame `map` takes [x, y, agl]"]);
    let mut s = map_scenario(100.0);
    s["frame"] = json!("geo");
    s["terrain"]["dem"] = json!("ChristmasGeo.tif");
    refused(
        s,
        &["start", "frame `geo` takes {\"lat\", \"lon\", \"agl\"}"],
    );
    // Zones: only in map and geo; a start inside one; a bad zone file.
    let mut s = map_scenario(100.0);
    s["frame"] = json!("grid");
    s["area"] = Value::Null;
    s["no_fly"] = json!("zones.geojson");
    refused(s, &["no_fly", "for the `map` and `geo` frames"]);
    let dir = tempfile::tempdir().unwrap();
    // A 100 m circle at the map scenario's start (EPSG:28348 562797.5,
    // 8842997.5 is lat -10.4660864, lon 105.5738210 by GDAL's gdaltransform).
    std::fs::write(
        dir.path().join("zones.geojson"),
        r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"radius": 100},
            "geometry": {"type": "Point", "coordinates": [105.5738210, -10.4660864]}}]}"#,
    )
    .unwrap();
    let mut s = map_scenario(100.0);
    s["no_fly"] = json!("zones.geojson");
    std::fs::write(dir.path().join("s.json"), s.to_string()).unwrap();
    let out = run(dir.path(), &["validate", "s.json"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("field `start`") && err.contains("inside no-fly zone 0"),
        "{err}"
    );
    std::fs::write(
        dir.path().join("zones.geojson"),
        r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
            "geometry": {"type": "Polygon", "coordinates": [[[105.57, -10.47], [105.58, -10.47], [105.58, -10.48]]]}}]}"#,
    )
    .unwrap();
    let out = run(dir.path(), &["validate", "s.json"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("zones.geojson") && err.contains("features[0]"),
        "{err}"
    );
    // A negative margin, and an area in the grid frame.
    refused(map_scenario(-5.0), &["area.margin", "-5"]);
    let mut s = map_scenario(10.0);
    s["frame"] = json!("grid");
    refused(s, &["area", "for the `map` and `geo` frames"]);
}

/// The `geo` frame's ground is the source DEM's own interpolation: at 20,000
/// points of christmas-geo's area, the planner's height is this test's
/// bilinear read of ChristmasGeo.tif at the point's latitude / longitude
/// (converted exactly, one by one) to a centimetre.
#[test]
fn the_geo_ground_is_the_source_dems_interpolation() {
    let dem = DemSource::BuiltIn("ChristmasGeo.tif").read().unwrap();
    let ground = match nmopso::scenario::Source::load("christmas-geo")
        .unwrap()
        .problem(None, None)
        .unwrap()
        .terrain
    {
        Terrain::Raster(r) => r,
        other => panic!("christmas-geo's ground is not a raster: {other:?}"),
    };
    let frame = Geo::new(Georef::Geo {
        origin: Origin {
            lat: -10.4830115,
            lon: 105.5909865,
        },
        spacing: 5.0,
    })
    .unwrap();
    assert!(ground.warp().is_some(), "a geo ground is warped");
    let ([x0, x1], [y0, y1]) = ground.extent();
    let mut state = 2027u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst: f64 = 0.0;
    for _ in 0..20_000 {
        let (x, y) = (x0 + next() * (x1 - x0), y0 + next() * (y1 - y0));
        let [lat, lon] = frame.to_wgs84(x, y).unwrap();
        worst = worst.max((ground.height_at(x, y) - bilinear(&dem, lon, lat)).abs());
    }
    assert!(worst < 0.01, "{worst} m from the source's interpolation");
}
