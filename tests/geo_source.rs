//! The `geo` frame's band against the source DEM, read by another tool:
//! every path `plan christmas-geo` finds keeps 30..120 m above a bilinear
//! read of ChristmasGeo.tif (EPSG:4326) within 0.1 m, at points 0.25 m
//! apart along every segment, converted to latitude / longitude by pyproj
//! from the front's own frame definition and read by rasterio
//! (tests/geo_source.py writes the interpolation).
//!
//! Needs python3 with rasterio, pyproj and numpy (.ci/run installs them):
//! under CI (env CI) their absence fails, elsewhere it is a skip, said.

mod common;

use std::path::Path;
use std::process::Command;

/// Whether python3 can import what the script needs.
fn python_ready() -> bool {
    Command::new("python3")
        .args(["-c", "import rasterio, pyproj, numpy"])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Tolerance of the band against the source (issue 27's target).
const TOLERANCE: f64 = 0.1;

/// `geo_source.py` over the front at `front`: (samples, lowest, highest)
/// and each solution's `(lowest, highest)`.
fn source_agl(front: &Path, step: f64) -> (usize, f64, f64, Vec<(f64, f64)>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("python3")
        .arg(root.join("tests/geo_source.py"))
        .arg(front)
        .arg(root.join("data/ChristmasGeo.tif"))
        .arg(step.to_string())
        .output()
        .expect("python3");
    assert!(
        out.status.success(),
        "geo_source.py: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(' ').collect();
    let each = lines
        .map(|l| {
            let v: Vec<f64> = l.split(' ').skip(1).map(|x| x.parse().unwrap()).collect();
            (v[0], v[1])
        })
        .collect();
    (
        head[0].parse().unwrap(),
        head[1].parse().unwrap(),
        head[2].parse().unwrap(),
        each,
    )
}

#[test]
fn christmas_geo_keeps_its_band_over_the_source_dem() {
    if !python_ready() {
        assert!(
            std::env::var_os("CI").is_none(),
            "python3 with rasterio, pyproj and numpy is missing under CI"
        );
        eprintln!("skipped: python3 with rasterio, pyproj and numpy is not installed");
        return;
    }
    for seed in ["3", "11"] {
        let dir = tempfile::tempdir().unwrap();
        common::ok(&common::nmopso(
            dir.path(),
            &["plan", "christmas-geo", "--seed", seed, "--quiet"],
        ));
        let front_path = dir.path().join("christmas-geo.front.json");
        let front: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&front_path).unwrap()).unwrap();
        let solutions = front["solutions"].as_array().unwrap();
        assert!(!solutions.is_empty());
        let (samples, lo, hi, each) = source_agl(&front_path, 0.25);
        assert_eq!(each.len(), solutions.len());
        // Some 25 km of paths at 0.25 m: far more than the planner's cells.
        assert!(samples > 10_000, "{samples} samples");
        assert!(
            lo >= 30.0 - TOLERANCE && hi <= 120.0 + TOLERANCE,
            "seed {seed}: {lo:.3} .. {hi:.3} m above the source DEM"
        );
        // The front's recorded extremes (over every point, as the check
        // sees them) bound the source's at these samples, which cannot be
        // beyond the extremes between them.
        for (i, (s, (slo, shi))) in solutions.iter().zip(&each).enumerate() {
            let (min, max) = (
                s["min_clearance"].as_f64().unwrap(),
                s["max_agl"].as_f64().unwrap(),
            );
            assert!(
                *slo >= min - TOLERANCE && *shi <= max + TOLERANCE,
                "seed {seed} solution {i}: recorded {min:.3} .. {max:.3}, source {slo:.3} .. {shi:.3}"
            );
        }
    }
}
