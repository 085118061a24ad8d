//! The DEM layouts GDAL writes, read by the crate sample for sample as GDAL
//! (rasterio) reads them: strips and tiles (16, 32, 48 — dividing neither
//! side of the 100 x 70 window — and 256), no compression, LZW, DEFLATE,
//! ZSTD and PackBits, predictors 1-3 where GDAL allows them, int16 / uint16
//! / int32 / float32 / float64 samples, BigTIFF and COG; the fixtures are
//! written in the test by tests/data/dem_layouts.py from a window of
//! data/ChrismasTerrain.tif. Each file is read whole ([`Dem::read`]), as
//! stored ([`DemSource::raw_sample_bytes`]) and through a window that
//! straddles chunks ([`DemSource::read_window`]).
//!
//! And a plain heightmap TIFF (no georeferencing), through the binary:
//! planned in the `grid` frame with a warning, refused in the `map` frame
//! with an error naming the file.
//!
//! GDAL comes from PyPI (`pip install rasterio`, which the test tries when
//! it is missing); without it the tests pass with a "skipped" line, except
//! under `CI=true`, where that is a failure.

use nmopso::terrain::{Dem, DemSource, Window};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

mod common;
use common::{nmopso, ok};

/// Whether python3 with rasterio is here, installing it from PyPI when
/// missing; false, with the reason printed, when it cannot be had outside
/// CI. Under `CI=true` that is a failure.
fn python() -> bool {
    static READY: OnceLock<Result<(), String>> = OnceLock::new();
    let ready = READY.get_or_init(|| {
        let import = || {
            Command::new("python3")
                .args(["-c", "import rasterio"])
                .output()
                .is_ok_and(|o| o.status.success())
        };
        if import() {
            return Ok(());
        }
        let install = Command::new("python3")
            .args(["-m", "pip", "install", "--quiet", "rasterio"])
            .output();
        match install {
            Ok(_) if import() => Ok(()),
            Ok(o) => Err(format!(
                "pip install rasterio failed: {}",
                String::from_utf8_lossy(&o.stderr).trim()
            )),
            Err(e) => Err(format!("no python3: {e}")),
        }
    });
    match ready {
        Ok(()) => true,
        Err(reason) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("CI=true and GDAL (rasterio) cannot be had: {reason}")
        }
        Err(reason) => {
            eprintln!("skipped: {reason} (under CI=true this fails)");
            false
        }
    }
}

/// One fixture: its path, sample type and the samples GDAL reads.
struct Fixture {
    path: PathBuf,
    dtype: String,
    samples: Vec<f64>,
}

const COLUMNS: usize = 100;
const ROWS: usize = 70;

/// The fixtures, written once into a directory that lives as long as the
/// test binary; None when GDAL cannot be had.
fn fixtures() -> Option<&'static [Fixture]> {
    static FIXTURES: OnceLock<(tempfile::TempDir, Vec<Fixture>)> = OnceLock::new();
    if !python() {
        return None;
    }
    let (_, all) = FIXTURES.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let out = Command::new("python3")
            .arg(root.join("tests/data/dem_layouts.py"))
            .arg(root.join("data/ChrismasTerrain.tif"))
            .arg(dir.path())
            .output()
            .expect("python3 runs");
        assert!(
            out.status.success(),
            "dem_layouts.py: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let list: Vec<Value> = serde_json::from_slice(&out.stdout).expect("the script prints JSON");
        let all = list
            .iter()
            .map(|f| Fixture {
                path: dir.path().join(f["file"].as_str().unwrap()),
                dtype: f["dtype"].as_str().unwrap().to_string(),
                samples: f["samples"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| f64::from_bits(v.as_u64().unwrap()))
                    .collect(),
            })
            .collect();
        (dir, all)
    });
    Some(all)
}

/// Samples of the little-endian bytes of `dtype` values, as f64.
fn decode_le(bytes: &[u8], dtype: &str) -> Vec<f64> {
    match dtype {
        "int16" => bytes
            .chunks_exact(2)
            .map(|b| f64::from(i16::from_le_bytes([b[0], b[1]])))
            .collect(),
        "uint16" => bytes
            .chunks_exact(2)
            .map(|b| f64::from(u16::from_le_bytes([b[0], b[1]])))
            .collect(),
        "int32" => bytes
            .chunks_exact(4)
            .map(|b| f64::from(i32::from_le_bytes(b.try_into().unwrap())))
            .collect(),
        "float32" => bytes
            .chunks_exact(4)
            .map(|b| f64::from(f32::from_le_bytes(b.try_into().unwrap())))
            .collect(),
        "float64" => bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
            .collect(),
        other => panic!("unknown sample type {other}"),
    }
}

/// What the planner keeps of a GDAL sample: float32, negatives as 0.
fn kept(v: f64) -> f32 {
    if v < 0.0 { 0.0 } else { v as f32 }
}

/// Why `fixture` does not read as GDAL reads it, or None when it does.
fn mismatch(fixture: &Fixture) -> Option<String> {
    let want = &fixture.samples;
    assert_eq!(want.len(), COLUMNS * ROWS, "{}", fixture.path.display());
    let source = DemSource::File(fixture.path.clone());

    let raw = match source.raw_sample_bytes() {
        Ok(bytes) => decode_le(&bytes, &fixture.dtype),
        Err(e) => return Some(format!("raw samples: {e}")),
    };
    if let Some(i) = (0..want.len()).find(|&i| raw.get(i) != Some(&want[i])) {
        return Some(format!(
            "raw sample {i} is {:?}, GDAL reads {} ({} samples)",
            raw.get(i),
            want[i],
            raw.len()
        ));
    }

    let dem = match Dem::read(&fixture.path) {
        Ok(dem) => dem,
        Err(e) => return Some(format!("read: {e}")),
    };
    if (dem.columns(), dem.rows()) != (COLUMNS, ROWS) {
        return Some(format!("read {} x {}", dem.columns(), dem.rows()));
    }
    if let Some(i) = (0..want.len()).find(|&i| dem.heights()[i] != kept(want[i])) {
        return Some(format!(
            "height {i} is {}, GDAL reads {}",
            dem.heights()[i],
            want[i]
        ));
    }
    let lowest = want.iter().copied().fold(f64::INFINITY, f64::min);
    if dem.min_height() != lowest {
        return Some(format!("lowest {} , GDAL {lowest}", dem.min_height()));
    }

    // A window across chunk boundaries, through the chunk reader.
    let window = Window {
        col0: 7,
        row0: 5,
        columns: 83,
        rows: 61,
    };
    let part = match source.read_window(window) {
        Ok(dem) => dem,
        Err(e) => return Some(format!("window: {e}")),
    };
    for r in 0..window.rows {
        for c in 0..window.columns {
            let expected = kept(want[(window.row0 + r) * COLUMNS + window.col0 + c]);
            let got = part.heights()[r * window.columns + c];
            if got != expected {
                return Some(format!(
                    "window cell ({c}, {r}) is {got}, GDAL reads {expected}"
                ));
            }
        }
    }
    None
}

#[test]
fn every_layout_gdal_writes_reads_as_gdal_reads_it() {
    let Some(fixtures) = fixtures() else { return };
    assert!(fixtures.len() > 250, "{} fixtures", fixtures.len());
    let failures: Vec<String> = fixtures
        .iter()
        .filter_map(|f| {
            mismatch(f).map(|why| format!("{}: {why}", f.path.file_name().unwrap().display()))
        })
        .collect();
    eprintln!(
        "{} of {} layouts read as GDAL reads them",
        fixtures.len() - failures.len(),
        fixtures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {} layouts fail:\n{}",
        failures.len(),
        fixtures.len(),
        failures.join("\n")
    );
}

/// A scenario over DEM `dem` in `frame`, in `dir`.
fn scenario(dir: &Path, frame: &str, dem: &str) -> PathBuf {
    let path = dir.join(format!("{frame}.json"));
    let json = serde_json::json!({
        "name": format!("heightmap-{frame}"),
        "frame": frame,
        "terrain": {"dem": dem},
        "start": [10, 10, 300],
        "goal": [90, 60, 300],
        "altitude": {"min": 250, "max": 350},
        "uav": {"size": 1, "danger_distance": 2},
        "threats": [],
        "nodes": 5,
        "terrain_check": "nodes"
    });
    std::fs::write(&path, serde_json::to_string_pretty(&json).unwrap()).unwrap();
    path
}

#[test]
fn a_plain_heightmap_plans_in_grid_with_a_warning_and_is_refused_in_map() {
    if !python() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // The same window as the layouts, written with no CRS nor transform:
    // GDAL then writes no GeoTIFF tags at all.
    let script = r#"
import sys, warnings, rasterio
from rasterio.windows import Window
warnings.simplefilter("ignore")
with rasterio.open(sys.argv[1]) as src:
    a = src.read(1, window=Window(200, 150, 100, 70))
with rasterio.open(sys.argv[2], "w", driver="GTiff", width=100, height=70,
                   count=1, dtype="float32") as dst:
    dst.write(a, 1)
"#;
    let heightmap = dir.path().join("heightmap.tif");
    let out = Command::new("python3")
        .args(["-c", script])
        .arg(root.join("data/ChrismasTerrain.tif"))
        .arg(&heightmap)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let grid = scenario(dir.path(), "grid", "heightmap.tif");
    let front = dir.path().join("front.json");
    let run = nmopso(
        dir.path(),
        &[
            "plan",
            grid.to_str().unwrap(),
            "--particles",
            "5",
            "--iterations",
            "2",
            "--out",
            front.to_str().unwrap(),
        ],
    );
    ok(&run);
    assert!(front.exists());
    let err = String::from_utf8_lossy(&run.stderr);
    let warning = err
        .lines()
        .find(|l| l.starts_with("warning: ") && l.contains("not georeferenced"))
        .unwrap_or_else(|| panic!("no warning in {err:?}"));
    assert!(warning.contains("heightmap.tif"), "{warning}");

    // Not in metres: the map frame refuses it, naming the file.
    let map = scenario(dir.path(), "map", "heightmap.tif");
    let refused = nmopso(dir.path(), &["validate", map.to_str().unwrap()]);
    assert!(!refused.status.success(), "{refused:?}");
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
    assert!(err.starts_with("error: "), "{err:?}");
    assert!(err.contains("heightmap.tif"), "{err:?}");
    assert!(err.contains("not georeferenced"), "{err:?}");
    assert!(err.contains("grid"), "{err:?}");
}
