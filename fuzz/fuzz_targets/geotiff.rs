//! Fuzz target: the GeoTIFF reader. The bytes are a DEM file; it is read
//! and sanitised, and if it is accepted, heights are sampled across it.
//! Errors are fine; a panic, a hang or a blow-up of memory is a crash.
#![cfg_attr(fuzzing, no_main)]

#[path = "../src/scratch.rs"]
mod scratch;
use scratch::scratch;

/// Run `data` through the reader (also called by tests/fuzz_corpus.rs).
pub fn check(data: &[u8]) {
    let path = scratch("dem.tif", data);
    let Ok(dem) = nmopso::terrain::Dem::read(&path) else {
        return;
    };
    let (c, r) = (dem.columns() as f64, dem.rows() as f64);
    assert!(dem.min_height().is_finite() && dem.max_height().is_finite());
    for (x, y) in [(1.0, 1.0), (c, r), (c / 2.0, r / 2.0), (-1.0, f64::NAN)] {
        assert!(dem.height_at(x, y).is_finite());
    }
    let _ = dem.segment_clearance([1.0, 1.0, 0.0], [c, r, 100.0]);
}

#[cfg(fuzzing)]
libfuzzer_sys::fuzz_target!(|data: &[u8]| check(data));

#[cfg(not(fuzzing))]
#[allow(dead_code)]
fn main() {}
