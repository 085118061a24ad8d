//! The generated scenario classes through the binary
//! (`nmopso scenarios generate --class ...`): the rugged class's DEM read
//! back by the crate and, independently, by GDAL (rasterio) with the same
//! samples, size and geotransform; its relief; threats, heights, band and
//! check as asked, checked from the written files' own numbers; the same
//! seed and options giving the same bytes; bad options as one line and exit
//! 2 with nothing written; the files validating; and the no-fly zones read
//! by shapely and GDAL, clear of start and goal; `--certify`'s one line.
//! The default output of `--seed K` is pinned to the bytes it had before
//! the classes existed.
//!
//! GDAL and shapely come from PyPI (`pip install rasterio shapely`, which
//! the tests try when they are missing); without them the tests that need
//! them pass with a "skipped" line, except under `CI=true`, where that is
//! a failure.

use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::Path;
use std::process::{Command, Output};
use std::sync::OnceLock;

mod common;
use common::{nmopso, ok};

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Run `scenarios generate` with `args` in `dir`, insisting on success.
fn generate(dir: &Path, args: &[&str]) -> String {
    let mut all = vec!["scenarios", "generate"];
    all.extend_from_slice(args);
    ok(&nmopso(dir, &all))
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn xyz(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("[x, y, h]");
    assert_eq!(a.len(), 3, "{v}");
    [num(&a[0]), num(&a[1]), num(&a[2])]
}

/// Exit code and the one line of stderr of a run that must fail.
fn fails(out: &Output) -> (i32, String) {
    assert!(!out.status.success(), "succeeded: {out:?}");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
    assert!(err.starts_with("error: "), "{err:?}");
    (out.status.code().unwrap_or(-1), err)
}

/// Whether python3 with rasterio and shapely is here, installing them from
/// PyPI when missing; None, with the reason printed, when they cannot be
/// had outside CI. Under `CI=true` that is a failure.
fn python() -> Option<&'static str> {
    static READY: OnceLock<Result<(), String>> = OnceLock::new();
    let ready = READY.get_or_init(|| {
        let import = || {
            Command::new("python3")
                .args(["-c", "import rasterio, shapely"])
                .output()
                .is_ok_and(|o| o.status.success())
        };
        if import() {
            return Ok(());
        }
        let install = Command::new("python3")
            .args(["-m", "pip", "install", "--quiet", "rasterio", "shapely"])
            .output();
        match install {
            Ok(_) if import() => Ok(()),
            Ok(o) => Err(format!(
                "pip install rasterio shapely failed: {}",
                String::from_utf8_lossy(&o.stderr).trim()
            )),
            Err(e) => Err(format!("no python3: {e}")),
        }
    });
    match ready {
        Ok(()) => Some("python3"),
        Err(reason) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("CI=true and GDAL (rasterio) or shapely cannot be had: {reason}")
        }
        Err(reason) => {
            eprintln!("skipped: {reason} (under CI=true this fails)");
            None
        }
    }
}

/// tests/data/generated_reference.py on `args`: GDAL's and shapely's view.
fn reference(args: &[&str]) -> Option<Value> {
    let python = python()?;
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/generated_reference.py");
    let out = Command::new(python)
        .arg(script)
        .args(args)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "generated_reference.py: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(serde_json::from_slice(&out.stdout).expect("the script prints JSON"))
}

/// Every file of `dir`, by name, with its bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut all: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().to_string(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    all.sort();
    all
}

#[test]
fn the_rugged_dem_reads_the_same_in_the_crate_and_in_gdal_with_the_relief_asked() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    generate(d, &["--seed", "3", "--class", "rugged", "--out", "r.json"]);
    generate(
        d,
        &[
            "--seed",
            "3",
            "--class",
            "rugged",
            "--relief",
            "800",
            "--out",
            "r800.json",
        ],
    );
    for (scenario, dem, relief) in [
        ("r.json", "generated-rugged-3.tif", 1200.0),
        ("r800.json", "generated-rugged-3-r800.tif", 800.0),
    ] {
        assert_eq!(read_json(&d.join(scenario))["terrain"]["dem"], dem);
        let path = d.join(dem);
        let source = nmopso::terrain::DemSource::File(path.clone());
        let header = source.header().unwrap();
        assert_eq!((header.columns, header.rows), (900, 900));
        assert_eq!(header.pixel_scale, [30.0, 30.0]);
        assert_eq!(header.tiepoint, [486_500.0, 5_013_500.0]);
        assert_eq!(header.epsg, Some(32633));
        assert!(!header.geographic);
        let ours = source.read().unwrap();
        let bytes: Vec<u8> = ours
            .heights()
            .iter()
            .flat_map(|h| h.to_le_bytes())
            .collect();
        // No cell was below 0 or NoData: the crate read the file's own values.
        assert_eq!(ours.nodata_cells(), 0);
        let (lo, hi) = (ours.min_height(), ours.max_height());
        assert_eq!(lo, 0.0, "{dem}");
        assert!(hi <= relief && hi >= 0.99 * relief, "{dem}: relief {hi}");
        let Some(gdal) = reference(&[path.to_str().unwrap()]) else {
            continue;
        };
        assert_eq!(gdal["width"], 900);
        assert_eq!(gdal["height"], 900);
        assert_eq!(gdal["count"], 1);
        assert_eq!(gdal["dtype"], "float32");
        assert_eq!(gdal["epsg"], 32633);
        assert!(gdal["nodata"].is_null());
        let transform: Vec<f64> = gdal["transform"]
            .as_array()
            .unwrap()
            .iter()
            .map(num)
            .collect();
        assert_eq!(transform, [30.0, 0.0, 486_500.0, 0.0, -30.0, 5_013_500.0]);
        assert_eq!(gdal["sha256"], sha256_hex(&bytes), "{dem}: samples");
        assert_eq!((num(&gdal["min"]), num(&gdal["max"])), (lo, hi));
    }
    // The relief scales one terrain: the same cells, 800 / 1200 as high.
    let a = nmopso::terrain::DemSource::File(d.join("generated-rugged-3.tif"))
        .read()
        .unwrap();
    let b = nmopso::terrain::DemSource::File(d.join("generated-rugged-3-r800.tif"))
        .read()
        .unwrap();
    for (x, y) in a.heights().iter().zip(b.heights()).step_by(997) {
        assert!((f64::from(*x) * 800.0 / 1200.0 - f64::from(*y)).abs() < 1e-3);
    }
}

/// What the class promises of a written scenario, from its numbers:
/// `cell` is 1 in the grid frame, 30 m in the map frame.
fn check_rugged(s: &Value, threats: usize, band: [f64; 2], cell: f64) {
    assert_eq!(num(&s["altitude"]["min"]), band[0]);
    assert_eq!(num(&s["altitude"]["max"]), band[1]);
    assert_eq!(num(&s["uav"]["size"]), cell);
    assert_eq!(num(&s["uav"]["danger_distance"]), 10.0 * cell);
    let (start, goal) = (xyz(&s["start"]), xyz(&s["goal"]));
    let list = s["threats"].as_array().unwrap();
    assert_eq!(list.len(), threats);
    // The grid point (1-based column, row) of a frame point: itself, or
    // in the map frame from easting E0 + (x - 0.5) 30, northing
    // N0 - (y - 0.5) 30 (SPEC section 1) with the DEM's tiepoint.
    let grid = |x: f64, y: f64| -> [f64; 2] {
        if cell == 1.0 {
            [x, y]
        } else {
            [(x - 486_500.0) / cell + 0.5, (5_013_500.0 - y) / cell + 0.5]
        }
    };
    for p in [start, goal] {
        let [x, y] = grid(p[0], p[1]);
        let near = |v: f64| (20.0..120.0).contains(&v) || (780.0..=880.0).contains(&v);
        assert!(near(x) && near(y), "{p:?} is not near a corner");
    }
    for t in list {
        let (x, y, r) = (num(&t["x"]), num(&t["y"]), num(&t["radius"]));
        assert!((60.0 * cell..90.0 * cell).contains(&r), "{t}");
        let [gx, gy] = grid(x, y);
        assert!(
            (150.0..750.0).contains(&gx) && (150.0..750.0).contains(&gy),
            "{t}"
        );
        for p in [start, goal] {
            // Outside D + R + S, with the generator's 20 cells to spare.
            let d = (p[0] - x).hypot(p[1] - y);
            assert!(d > r + cell + 10.0 * cell + 20.0 * cell, "{t} {p:?}: {d}");
        }
    }
}

#[test]
fn threats_heights_band_and_check_are_as_asked() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for k in 1..=4u64 {
        let seed = k.to_string();
        let base = ["--seed", seed.as_str(), "--class", "rugged"];
        let run = |extra: &[&str], out: &str| -> Value {
            let mut args = base.to_vec();
            args.extend_from_slice(extra);
            args.extend(["--out", out]);
            generate(d, &args);
            read_json(&d.join(out))
        };
        let s = run(&[], "a.json");
        assert_eq!(s["name"], format!("generated-rugged-{k}"));
        assert_eq!(s["frame"], "grid");
        assert_eq!(s["terrain_check"], "nodes");
        check_rugged(&s, 15, [100.0, 200.0], 1.0);
        assert_eq!((xyz(&s["start"])[2], xyz(&s["goal"])[2]), (150.0, 150.0));

        let s = run(
            &[
                "--threats",
                "30",
                "--band",
                "30,120",
                "--heights",
                "40,110.5",
            ],
            "b.json",
        );
        assert_eq!(
            s["name"],
            format!("generated-rugged-{k}-t30-b30_120-h40_110.5")
        );
        check_rugged(&s, 30, [30.0, 120.0], 1.0);
        assert_eq!((xyz(&s["start"])[2], xyz(&s["goal"])[2]), (40.0, 110.5));
        // The same start and goal whatever the count: one stream.
        let a = read_json(&d.join("a.json"));
        assert_eq!(xyz(&a["start"])[..2], xyz(&s["start"])[..2]);

        let s = run(
            &[
                "--heights",
                "random",
                "--band",
                "30,120",
                "--check",
                "segments",
            ],
            "c.json",
        );
        // Segments is the scenario files' default, which they leave out.
        assert!(s.get("terrain_check").is_none(), "{s}");
        for h in [xyz(&s["start"])[2], xyz(&s["goal"])[2]] {
            // 5 % of the band's 90 m in from either edge.
            assert!((34.5..=115.5).contains(&h), "{h}");
        }

        let s = run(&["--frame", "map"], "d.json");
        assert_eq!(s["frame"], "map");
        assert_eq!(s["name"], format!("generated-rugged-{k}-map"));
        check_rugged(&s, 15, [100.0, 200.0], 30.0);
    }
}

#[test]
fn christmas_takes_the_options_that_fit_it_and_keeps_its_default_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The bytes of generated-7 and generated-0 before the classes existed.
    let text = generate(d, &["--seed", "7"]);
    assert_eq!(
        sha256_hex(text.as_bytes()),
        "b37eb4b6a01080704d702d52af70646cf487e5655089b38263c2186734c5118a"
    );
    let text = generate(d, &["--seed", "0", "--class", "christmas"]);
    assert_eq!(
        sha256_hex(text.as_bytes()),
        "d3e50f7604711fc01b28892dd7274b63d0eeb0efc2ca23d585210e54e221fff0"
    );
    let plain: Value = serde_json::from_str(&generate(d, &["--seed", "7"])).unwrap();
    let s: Value = serde_json::from_str(&generate(
        d,
        &[
            "--seed",
            "7",
            "--threats",
            "12",
            "--band",
            "30,120",
            "--heights",
            "35,115",
            "--check",
            "segments",
        ],
    ))
    .unwrap();
    assert_eq!(s["name"], "generated-7-t12-b30_120-h35_115-segments");
    assert_eq!(s["terrain"], plain["terrain"]);
    assert_eq!(s["threats"].as_array().unwrap().len(), 12);
    assert_eq!(num(&s["altitude"]["min"]), 30.0);
    assert_eq!(num(&s["altitude"]["max"]), 120.0);
    let (a, b) = (xyz(&s["start"]), xyz(&plain["start"]));
    assert_eq!((a[..2].to_vec(), a[2]), (b[..2].to_vec(), 35.0));
    assert_eq!(xyz(&s["goal"])[2], 115.0);
    // A christmas scenario writes no DEM: stdout or --out alone.
    generate(d, &["--seed", "7", "--threats", "12", "--out", "c.json"]);
    assert_eq!(
        files(d).iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
        ["c.json"]
    );
}

#[test]
fn the_same_seed_and_options_give_the_same_bytes_and_another_seed_others() {
    let dirs: Vec<_> = (0..3).map(|_| tempfile::tempdir().unwrap()).collect();
    for (dir, seed) in dirs.iter().zip(["5", "5", "6"]) {
        generate(
            dir.path(),
            &[
                "--seed",
                seed,
                "--class",
                "rugged",
                "--zones",
                "3",
                "--heights",
                "random",
                "--threats",
                "20",
                "--out",
                "s.json",
            ],
        );
    }
    let [a, b, c] = [0, 1, 2].map(|i| files(dirs[i].path()));
    assert_eq!(a.len(), 3, "scenario, DEM and zones");
    assert_eq!(a, b, "the same seed twice");
    for ((na, ba), (nc, bc)) in a.iter().zip(&c) {
        assert_eq!(na.replace("-5", "-6"), *nc);
        assert_ne!(ba, bc, "{na} and {nc} are the same");
    }
}

#[test]
fn bad_options_are_one_line_naming_the_option_and_value_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Each after `scenarios generate --seed 1`.
    let cases: &[(&[&str], &str)] = &[
        (&["--class", "alpine"], "alpine"),
        (&["--class", "rugged"], "`--out` = (none)"),
        (
            &["--class", "rugged", "--zones", "2"],
            "writes its DEM and zones",
        ),
        (&["--band", "120,30"], "'120,30' for '--band"),
        (&["--band", "30"], "'30' for '--band"),
        (&["--heights", "high"], "'high' for '--heights"),
        (
            &["--band", "30,120", "--heights", "20,60"],
            "`--heights` = 20,60",
        ),
        (&["--threats", "many"], "'many' for '--threats"),
        (
            &["--threats", "5000", "--class", "rugged"],
            "`--threats` = 5000",
        ),
        (&["--zones", "2"], "`--zones` = 2: is for --class rugged"),
        (
            &["--relief", "500"],
            "`--relief` = 500: is for --class rugged",
        ),
        (
            &["--class", "rugged", "--relief=-5", "--out", "s.json"],
            "`--relief` = -5",
        ),
        (
            &["--class", "rugged", "--relief", "-5", "--out", "s.json"],
            "`--relief` = -5",
        ),
        (&["--band", "-5,30"], "'-5,30' for '--band"),
        (&["--threats", "-3"], "'-3' for '--threats"),
        (
            &["--class", "rugged", "--relief", "nan", "--out", "s.json"],
            "`--relief` = NaN",
        ),
        (
            &[
                "--class", "rugged", "--zones", "2", "--frame", "grid", "--out", "s.json",
            ],
            "`--zones` = 2: no-fly zones are for the map frame",
        ),
        (&["--check", "edges"], "'edges' for '--check"),
        (
            &["--frame", "utm", "--class", "rugged"],
            "'utm' for '--frame",
        ),
        (
            &["--class", "rugged", "--out", "generated-rugged-1.tif"],
            "`--out` = generated-rugged-1.tif",
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["scenarios", "generate", "--seed", "1"];
        args.extend_from_slice(extra);
        let (code, err) = fails(&nmopso(d, &args));
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err} lacks {want}");
        assert!(files(d).is_empty(), "{args:?} left {:?}", files(d));
    }
    // An output that cannot be written: exit 1, and no DEM left behind.
    let out = nmopso(
        d,
        &[
            "scenarios",
            "generate",
            "--seed",
            "1",
            "--class",
            "rugged",
            "--out",
            "no/such/s.json",
        ],
    );
    let (code, err) = fails(&out);
    assert_eq!(code, 1, "{err}");
    assert!(files(d).is_empty());
}

#[test]
fn written_scenarios_validate_from_another_directory() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("gen")).unwrap();
    generate(
        d,
        &["--seed", "8", "--class", "rugged", "--out", "gen/grid.json"],
    );
    generate(
        d,
        &[
            "--seed",
            "8",
            "--class",
            "rugged",
            "--zones",
            "5",
            "--band",
            "30,120",
            "--check",
            "segments",
            "--out",
            "gen/map.json",
        ],
    );
    let elsewhere = tempfile::tempdir().unwrap();
    for name in ["grid.json", "map.json"] {
        let path = d.join("gen").join(name);
        let text = ok(&nmopso(
            elsewhere.path(),
            &["validate", path.to_str().unwrap()],
        ));
        assert!(text.contains(": valid"), "{text}");
        assert!(text.contains("generated-rugged-8.tif"), "{text}");
    }
    // One DEM serves both; the zones are named from the scenario.
    let names: Vec<String> = files(&d.join("gen")).into_iter().map(|(n, _)| n).collect();
    assert_eq!(
        names,
        [
            "generated-rugged-8-b30_120-z5-segments.zones.geojson",
            "generated-rugged-8.tif",
            "grid.json",
            "map.json"
        ]
    );
}

#[test]
fn the_zones_are_valid_geojson_clear_of_start_and_goal_by_gdal_and_shapely() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut kinds = std::collections::BTreeMap::new();
    for k in 1..=5u64 {
        let seed = k.to_string();
        generate(
            d,
            &[
                "--seed", &seed, "--class", "rugged", "--zones", "6", "--out", "z.json",
            ],
        );
        let s = read_json(&d.join("z.json"));
        assert_eq!(s["frame"], "map");
        let zones = format!("generated-rugged-{k}-z6.zones.geojson");
        assert_eq!(s["no_fly"], zones.as_str());
        let (start, goal) = (xyz(&s["start"]), xyz(&s["goal"]));
        let points = [start, goal].map(|p| format!("{},{}", p[0], p[1]));
        let dem = d.join(format!("generated-rugged-{k}.tif"));
        let Some(v) = reference(&[
            dem.to_str().unwrap(),
            d.join(&zones).to_str().unwrap(),
            &points[0],
            &points[1],
        ]) else {
            return;
        };
        assert_eq!(v["collection_type"], "FeatureCollection");
        let list = v["zones"].as_array().unwrap();
        assert_eq!(list.len(), 6);
        for z in list {
            assert_eq!(z["valid"], true, "{z}");
            *kinds
                .entry(z["type"].as_str().unwrap().to_string())
                .or_insert(0) += 1;
            for dist in z["distances"].as_array().unwrap() {
                // D + S (30 + 300 m) and the generator's 20 cells (600 m).
                assert!(num(dist) > 930.0 - 0.01, "{k}: {z}");
            }
            // Inside the DEM, 27 km a side from (486500, 5013500).
            let text = z["projected"]["coordinates"].to_string();
            let numbers: Vec<f64> = text
                .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
                .filter(|t| !t.is_empty())
                .map(|t| t.parse().unwrap())
                .collect();
            let radius = z["radius"].as_f64().unwrap_or(0.0);
            for p in numbers.chunks(2) {
                assert!(
                    p[0] - radius > 486_500.0 && p[0] + radius < 513_500.0,
                    "{z}"
                );
                assert!(
                    p[1] - radius > 4_986_500.0 && p[1] + radius < 5_013_500.0,
                    "{z}"
                );
            }
        }
    }
    assert_eq!(
        kinds.keys().collect::<Vec<_>>(),
        ["Point", "Polygon"],
        "{kinds:?}"
    );
}

#[test]
fn certify_prints_one_line_solvable_or_not_found_and_exits_0() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // generated-7 plans (tests/generate.rs): the search finds its corridor,
    // and certifying does not change the file.
    let text = generate(d, &["--seed", "7", "--out", "c.json", "--certify"]);
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(text.starts_with("solvable: "), "{text}");
    let certified = std::fs::read(d.join("c.json")).unwrap();
    generate(d, &["--seed", "7", "--out", "plain.json"]);
    assert_eq!(certified, std::fs::read(d.join("plain.json")).unwrap());

    // A 1 m band checked along the segments over terrain whose adjacent
    // cells differ by more than that, in the median: no straight segment
    // of the lattice can follow the ground so closely.
    let text = generate(
        d,
        &[
            "--seed",
            "1",
            "--class",
            "rugged",
            "--band",
            "0,1",
            "--check",
            "segments",
            "--out",
            "flat.json",
            "--certify",
        ],
    );
    let dem = nmopso::terrain::DemSource::File(d.join("generated-rugged-1.tif"))
        .read()
        .unwrap();
    let h = dem.heights();
    let mut steps: Vec<f32> = (0..899 * 900)
        .filter(|i| i % 900 != 899)
        .map(|i| (h[i + 1] - h[i]).abs())
        .collect();
    steps.sort_by(f32::total_cmp);
    assert!(
        steps[steps.len() / 2] > 1.0,
        "median step {}",
        steps[steps.len() / 2]
    );
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(text.starts_with("not found: "), "{text}");
    assert!(text.contains("altitude band"), "{text}");

    let (code, err) = fails(&nmopso(
        d,
        &["scenarios", "generate", "--seed", "2", "--certify"],
    ));
    assert_eq!(code, 2);
    assert!(err.contains("`--out` = (none): --certify"), "{err}");
}
