//! Decodes the DEMs built into the binary (`data/*.tif`, deflate with the
//! floating-point predictor) once, at build time, into `OUT_DIR`:
//! - `<name>.f32`: their samples as stored, little-endian float32,
//!   row-major, for windows of them;
//! - `<name>.sanitised.f32`: the same sanitised by `src/terrain/sanitise.rs`
//!   (this very code, included below) with the TIFF's NoData value, which a
//!   run over a whole built-in DEM borrows in place;
//! - `built_in_summaries.rs`: that NoData value and what sanitising found.
//!
//! `src/terrain.rs` builds those in beside the TIFFs (whose tags it still
//! reads), so a run over a built-in DEM starts without inflating 3.7 MB
//! (about 35 ms, a third of a whole `plan christmas-3`, when it did) nor
//! copying and sanitising it (about 5 ms). `tests/data.rs` checks the
//! samples against GDAL's checksums, and the sanitised heights against those
//! of the same TIFF decoded at run time.

use std::path::Path;

use std::fmt::Write;

use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::Tag;

#[path = "src/terrain/sanitise.rs"]
mod sanitise;

/// The names of `terrain::BUILT_IN_DEMS`, in the same order.
const BUILT_IN_DEMS: [&str; 3] = [
    "ChrismasTerrain.tif",
    "ChrismasTerrain2.tif",
    "ChristmasGeo.tif",
];

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/terrain/sanitise.rs");
    let out = std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR");
    let write = |name: &str, bytes: &[u8]| {
        let target = Path::new(&out).join(name);
        std::fs::write(&target, bytes).unwrap_or_else(|e| panic!("{}: {e}", target.display()));
    };
    let mut summaries = String::from("[\n");
    for name in BUILT_IN_DEMS {
        let path = Path::new("data").join(name);
        println!("cargo:rerun-if-changed={}", path.display());
        let fail = |what: String| -> ! { panic!("{}: {what}", path.display()) };
        let file = std::fs::File::open(&path).unwrap_or_else(|e| fail(e.to_string()));
        let mut decoder =
            Decoder::new(std::io::BufReader::new(file)).unwrap_or_else(|e| fail(e.to_string()));
        // GDAL writes NoData as ASCII text; src/terrain.rs reads it the same way.
        let nodata = match decoder.find_tag(Tag::GdalNodata) {
            Ok(Some(value)) => {
                let text = value.into_string().unwrap_or_else(|e| fail(e.to_string()));
                let value = text.trim().parse::<f64>();
                Some(value.unwrap_or_else(|e| fail(format!("GDAL_NODATA `{text}`: {e}"))))
            }
            Ok(None) => None,
            Err(e) => fail(e.to_string()),
        };
        let samples = match decoder.read_image() {
            Ok(DecodingResult::F32(samples)) => samples,
            Ok(_) => fail("the built-in DEMs are float32".into()),
            Err(e) => fail(e.to_string()),
        };
        let le_bytes =
            |samples: &[f32]| -> Vec<u8> { samples.iter().flat_map(|s| s.to_le_bytes()).collect() };
        let stem = name.trim_end_matches(".tif");
        write(&format!("{stem}.f32"), &le_bytes(&samples));
        let sanitised = sanitise::sanitise_f32(samples, nodata.map(|n| n as f32));
        write(
            &format!("{stem}.sanitised.f32"),
            &le_bytes(&sanitised.heights),
        );
        let bits = |v: f64| format!("f64::from_bits({:#018x})", v.to_bits());
        let _ = writeln!(
            summaries,
            "    BuiltInSummary {{ nodata: {}, nodata_cells: {}, min_height: {}, max_height: {} }},",
            nodata.map_or("None".into(), |n| format!("Some({})", bits(n))),
            sanitised.nodata_cells,
            bits(sanitised.min_height),
            bits(sanitised.max_height),
        );
    }
    summaries.push(']');
    write("built_in_summaries.rs", summaries.as_bytes());
}
