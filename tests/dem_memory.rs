//! The documented memory of a large DEM holds (docs/parameters.md, "Memory
//! of a large DEM"): on a 10,000 x 10,000 float32 DEM in 256 x 256 tiles,
//! written here by the crate's own GeoTIFF writer,
//!
//! - `validate` with a planning area decodes only the tiles the area meets
//!   and peaks at the process's base;
//! - `validate` of the whole DEM holds its raster once, as float32 (4
//!   bytes a cell), and nothing else of that size;
//! - `plan` adds the segment check's span pyramid: 8 bytes a block of
//!   2 x 2 spans at its base (a span between 2 x 2 samples, about one a
//!   cell, so 2 bytes a cell) and a third of that again in the levels
//!   above.
//!
//! The DEM is written tile by tile ([`write_tiled`]): a child spawned from
//! the test starts its peak at the test process's own, so that must stay
//! small.
//!
//! Each peak is also at least 90 % of its figure, so the figures say what
//! the memory is, not only what it stays under. Alone in its test binary: the peak of `getrusage(RUSAGE_CHILDREN)` is
//! that of the largest child waited for, so the children run in the order
//! of their expected peaks, and no other test's child runs beside them.

use std::path::Path;
use std::process::Command;

use nmopso::terrain::write::{GeoTiff, write_tiled};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

/// What the process holds whatever the DEM (a 10,000-particle run of
/// `field` peaks at about 30 MB; tests/memory.rs).
const BASE: u64 = 40 << 20;

const SIDE: usize = 10_000;
const CELLS: u64 = (SIDE * SIDE) as u64;

/// The peak resident memory of the largest child waited for so far.
fn children_peak() -> u64 {
    // SAFETY: getrusage only writes the struct it is given.
    unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        assert_eq!(libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage), 0);
        usage.ru_maxrss as u64 * 1024 // kB on Linux
    }
}

/// Run `nmopso args` in `dir`, insisting that it succeeds; its peak.
fn run(dir: &Path, args: &[&str]) -> u64 {
    let out = Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .env_remove("NMOPSO_DATA_DIR")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    children_peak()
}

/// A smooth 10,000 x 10,000 DEM at 30 m in UTM zone 33N, 30 .. 270 m
/// high, written tile by tile: the test process stays small, which it must,
/// since a child spawned from it starts its peak at the parent's.
fn write_dem(path: &Path) {
    let sx: Vec<f32> = (0..SIDE)
        .map(|i| (i as f32 * 30.0 / 1700.0).sin())
        .collect();
    let cy: Vec<f32> = (0..SIDE)
        .map(|j| (j as f32 * 30.0 / 2300.0).cos())
        .collect();
    let tiff = GeoTiff {
        columns: SIDE,
        rows: SIDE,
        heights: &[],
        pixel_scale: [30.0, 30.0],
        tiepoint: [300_000.0, 5_300_000.0],
        epsg: 32633,
        citation: "WGS 84 / UTM zone 33N",
    };
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    write_tiled(file, &tiff, 256, |i, j| 150.0 + 120.0 * sx[i] * cy[j]).unwrap();
}

#[test]
fn a_large_dem_takes_the_documented_memory() {
    let dir = tempfile::tempdir().unwrap();
    write_dem(&dir.path().join("big.tif"));
    let scenario = |area: &str| {
        format!(
            r#"{{"name": "big", "frame": "map", "terrain": {{"dem": "big.tif"}},
            "start": [310000, 5290000, 60], "goal": [315000, 5285000, 60],
            "altitude": {{"min": 30, "max": 300}}, "uav": {{"size": 5, "danger_distance": 50}},
            "threats": [], "nodes": 10{area}}}"#
        )
    };
    std::fs::write(
        dir.path().join("area.json"),
        scenario(r#", "area": {"margin": 500}"#),
    )
    .unwrap();
    std::fs::write(dir.path().join("whole.json"), scenario("")).unwrap();
    let mb = |b: u64| b >> 20;

    // A 6 km square is 201 x 201 cells: a few tiles, not the raster.
    let peak = run(dir.path(), &["validate", "area.json"]);
    assert!(
        peak <= BASE,
        "validate with an area: peak {} MB, documented at most {} MB",
        mb(peak),
        mb(BASE)
    );

    let raster = 4 * CELLS;
    let peak = run(dir.path(), &["validate", "whole.json"]);
    assert!(
        (raster * 9 / 10..=raster + BASE).contains(&peak),
        "validate of the whole DEM: peak {} MB, documented {} MB (its float32 raster) + at most {} MB",
        mb(peak),
        mb(raster),
        mb(BASE)
    );

    let pyramid = 8 * (CELLS / 4) * 4 / 3;
    let peak = run(
        dir.path(),
        &[
            "plan",
            "whole.json",
            "--iterations",
            "5",
            "--particles",
            "20",
            "--quiet",
            "--out",
            "f.json",
        ],
    );
    assert!(
        ((raster + pyramid) * 9 / 10..=raster + pyramid + BASE).contains(&peak),
        "plan of the whole DEM: peak {} MB, documented {} MB (raster and span pyramid) + at most {} MB",
        mb(peak),
        mb(raster + pyramid),
        mb(BASE)
    );
}
