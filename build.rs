//! Decodes the DEMs built into the binary (`data/*.tif`, deflate with the
//! floating-point predictor) once, at build time, into their samples as
//! stored: little-endian float32, row-major, in `OUT_DIR/<name>.f32`.
//! `src/terrain.rs` builds those in beside the TIFFs (whose tags it still
//! reads), so a run over a built-in DEM starts without inflating 3.7 MB: that
//! was about 35 ms, a third of a whole `plan christmas-3`. `tests/data.rs`
//! checks the samples against GDAL's checksums.

use std::path::Path;

use tiff::decoder::{Decoder, DecodingResult};

/// The names of `terrain::BUILT_IN_DEMS`, in the same order.
const BUILT_IN_DEMS: [&str; 3] = [
    "ChrismasTerrain.tif",
    "ChrismasTerrain2.tif",
    "ChristmasGeo.tif",
];

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let out = std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR");
    for name in BUILT_IN_DEMS {
        let path = Path::new("data").join(name);
        println!("cargo:rerun-if-changed={}", path.display());
        let fail = |what: String| -> ! { panic!("{}: {what}", path.display()) };
        let file = std::fs::File::open(&path).unwrap_or_else(|e| fail(e.to_string()));
        let mut decoder =
            Decoder::new(std::io::BufReader::new(file)).unwrap_or_else(|e| fail(e.to_string()));
        let samples = match decoder.read_image() {
            Ok(DecodingResult::F32(samples)) => samples,
            Ok(_) => fail("the built-in DEMs are float32".into()),
            Err(e) => fail(e.to_string()),
        };
        let bytes: Vec<u8> = samples.iter().flat_map(|s| s.to_le_bytes()).collect();
        let target = Path::new(&out).join(name).with_extension("f32");
        std::fs::write(&target, bytes).unwrap_or_else(|e| fail(e.to_string()));
    }
}
