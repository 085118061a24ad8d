//! Criterion bench of reading a window of a large tiled DEM
//! (`DemSource::read_window`, what the `map` and `geo` frames load): a
//! 10,000 x 10,000 float32 DEM in 256 x 256 tiles, written once by the
//! crate's own writer (uncompressed) into a temporary directory, or the
//! file `$NMOPSO_BENCH_DEM` names (e.g. a deflate one from
//! scripts/make_big_dem.py). `cargo bench --bench dem` (`-- --noplot`
//! where criterion finds no font for its plots). Two windows: a mission's
//! 1,000 x 1,000 cells (16 tiles a side decoded) and the whole raster.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nmopso::terrain::write::{GeoTiff, write_tiled};
use nmopso::terrain::{DemSource, Window};
use std::hint::black_box;
use std::path::PathBuf;

const SIDE: usize = 10_000;

/// The DEM read: `$NMOPSO_BENCH_DEM`, or one written into `dir`.
fn dem(dir: &std::path::Path) -> PathBuf {
    if let Some(path) = std::env::var_os("NMOPSO_BENCH_DEM") {
        return PathBuf::from(path);
    }
    let sx: Vec<f32> = (0..SIDE).map(|i| (i as f32 / 57.0).sin()).collect();
    let cy: Vec<f32> = (0..SIDE).map(|j| (j as f32 / 77.0).cos()).collect();
    let tiff = GeoTiff {
        columns: SIDE,
        rows: SIDE,
        heights: &[],
        pixel_scale: [30.0, 30.0],
        tiepoint: [300_000.0, 5_300_000.0],
        epsg: 32633,
        citation: "WGS 84 / UTM zone 33N",
    };
    let path = dir.join("big.tif");
    let file = std::io::BufWriter::new(std::fs::File::create(&path).expect("create"));
    write_tiled(file, &tiff, 256, |i, j| 150.0 + 120.0 * sx[i] * cy[j]).expect("write");
    path
}

fn read_windows(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let source = DemSource::File(dem(dir.path()));
    let header = source.header().expect("header");
    let mission = Window {
        col0: 4_100,
        row0: 4_100,
        columns: 1_000,
        rows: 1_000,
    };
    let whole = Window {
        col0: 0,
        row0: 0,
        columns: header.columns,
        rows: header.rows,
    };
    let mut group = c.benchmark_group("dem window");
    group.sample_size(10);
    for (label, window) in [("1000 x 1000 cells", mission), ("whole raster", whole)] {
        group.throughput(Throughput::Elements((window.columns * window.rows) as u64));
        group.bench_function(label, |b| {
            b.iter(|| black_box(source.read_window(black_box(window)).expect("read")));
        });
    }
    group.finish();
}

criterion_group!(benches, read_windows);
criterion_main!(benches);
