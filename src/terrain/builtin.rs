//! The DEMs built into the binary: the crate's `data/` GeoTIFFs and their
//! samples decoded and sanitised at build time by `build.rs`.

use std::borrow::Cow;
use std::io::Cursor;
use std::path::Path;

use super::geotiff::{Header, open};
use super::sanitise::Sanitised;
use crate::{Error, Result};

pub const DATA_DIR_ENV: &str = "NMOPSO_DATA_DIR";

/// File names of the DEMs built into the binary: the crate's `data/` (see
/// `data/README.md` for their provenance and licence), which the built-in
/// scenarios `christmas-1` .. `christmas-4` plan over.
pub const BUILT_IN_DEMS: [&str; 3] = [
    "ChrismasTerrain.tif",
    "ChrismasTerrain2.tif",
    "ChristmasGeo.tif",
];

/// The bytes of each of [`BUILT_IN_DEMS`], in the same order.
pub(super) const BUILT_IN_BYTES: [&[u8]; 3] = [
    include_bytes!("../../data/ChrismasTerrain.tif"),
    include_bytes!("../../data/ChrismasTerrain2.tif"),
    include_bytes!("../../data/ChristmasGeo.tif"),
];

/// The samples of each of [`BUILT_IN_DEMS`] as stored (little-endian
/// float32, row-major, before sanitising), decoded from the TIFF by
/// `build.rs` at build time: reading a window of a built-in DEM takes its
/// tags from the TIFF and its samples from here, without inflating them.
const BUILT_IN_SAMPLES: [&[u8]; 3] = [
    include_bytes!(concat!(env!("OUT_DIR"), "/ChrismasTerrain.f32")),
    include_bytes!(concat!(env!("OUT_DIR"), "/ChrismasTerrain2.f32")),
    include_bytes!(concat!(env!("OUT_DIR"), "/ChristmasGeo.f32")),
];

/// `include_bytes!` aligned as float32, so that its samples can be borrowed
/// in place as `&[f32]`.
#[repr(C)]
struct AlignedF32<B: ?Sized> {
    _align: [f32; 0],
    bytes: B,
}

/// The heights of each of [`BUILT_IN_DEMS`], sanitised by `build.rs` at
/// build time with `sanitise_f32` (little-endian float32, row-major): a
/// built-in DEM read whole borrows them from the binary, so a run starts
/// without copying or sanitising 3.7 MB (about 5 ms of a whole `plan`), and
/// only the pages its paths touch are ever read.
static BUILT_IN_SANITISED: [&AlignedF32<[u8]>; 3] = [
    &AlignedF32 {
        _align: [],
        bytes: *include_bytes!(concat!(env!("OUT_DIR"), "/ChrismasTerrain.sanitised.f32")),
    },
    &AlignedF32 {
        _align: [],
        bytes: *include_bytes!(concat!(env!("OUT_DIR"), "/ChrismasTerrain2.sanitised.f32")),
    },
    &AlignedF32 {
        _align: [],
        bytes: *include_bytes!(concat!(env!("OUT_DIR"), "/ChristmasGeo.sanitised.f32")),
    },
];

/// What `build.rs` found sanitising one of [`BUILT_IN_SANITISED`], with the
/// NoData value it used (the TIFF's GDAL_NODATA tag).
struct BuiltInSummary {
    nodata: Option<f64>,
    nodata_cells: usize,
    min_height: f64,
    max_height: f64,
}

/// The summary of each of [`BUILT_IN_SANITISED`], written by `build.rs`.
const BUILT_IN_SUMMARIES: [BuiltInSummary; 3] =
    include!(concat!(env!("OUT_DIR"), "/built_in_summaries.rs"));

/// The sanitised heights of built-in DEM `i`, whose tags are `header`,
/// borrowed from the binary where the target's byte order and the data's
/// alignment allow (always on x86_64), else copied.
pub(super) fn built_in_sanitised(i: usize, header: &Header, path: &Path) -> Result<Sanitised> {
    let summary = &BUILT_IN_SUMMARIES[i];
    let bytes = &BUILT_IN_SANITISED[i].bytes;
    // Both can only disagree if build.rs and this file went out of step.
    if summary.nodata.map(f64::to_bits) != header.nodata.map(f64::to_bits)
        || Some(bytes.len()) != (header.columns * header.rows).checked_mul(4)
    {
        return Err(Error::Dem {
            path: path.to_path_buf(),
            reason: "its heights were built for other tags; rebuild nmopso".into(),
        });
    }
    let heights =
        borrow_f32(bytes).map_or_else(|| Cow::Owned(f32_samples(bytes).collect()), Cow::Borrowed);
    Ok(Sanitised {
        heights,
        nodata_cells: summary.nodata_cells,
        min_height: summary.min_height,
        max_height: summary.max_height,
    })
}

/// Little-endian float32 `bytes` as the samples themselves, in place, where
/// the target's byte order and the bytes' alignment allow.
fn borrow_f32(bytes: &'static [u8]) -> Option<&'static [f32]> {
    if cfg!(target_endian = "big") {
        return None;
    }
    // SAFETY: every bit pattern is a valid f32, and on a little-endian
    // target the bytes are the samples' own representation.
    let (head, samples, tail) = unsafe { bytes.align_to::<f32>() };
    (head.is_empty() && tail.is_empty()).then_some(samples)
}

/// The GeoTIFF bytes of the DEM built into the binary under file name `name`.
pub fn built_in_dem(name: &str) -> Option<&'static [u8]> {
    built_in_index(name).map(|i| BUILT_IN_BYTES[i])
}

/// Which built-in DEM `bytes` are, byte for byte (a built-in copy itself,
/// or its file in a checkout's `data/`).
pub(super) fn built_in_of(bytes: &[u8]) -> Option<usize> {
    BUILT_IN_BYTES
        .iter()
        .position(|b| std::ptr::eq(*b, bytes) || *b == bytes)
}

pub(super) fn built_in_index(name: &str) -> Option<usize> {
    BUILT_IN_DEMS.iter().position(|&n| n == name)
}

/// The tags of built-in DEM `i` (read from its TIFF) and its samples,
/// checked to be one float32 per cell; `path` is what errors report.
pub(super) fn built_in(i: usize, path: &Path) -> Result<(Header, &'static [u8])> {
    let (_, header) = open(Cursor::new(BUILT_IN_BYTES[i]), path)?;
    let samples = BUILT_IN_SAMPLES[i];
    if Some(samples.len()) != (header.columns * header.rows).checked_mul(4) {
        return Err(Error::Dem {
            path: path.to_path_buf(),
            reason: format!(
                "{} bytes of built-in samples for a {} x {} float32 raster",
                samples.len(),
                header.columns,
                header.rows
            ),
        });
    }
    Ok((header, samples))
}

/// Float32 samples from their little-endian bytes.
pub(super) fn f32_samples(bytes: &[u8]) -> impl ExactSizeIterator<Item = f32> + '_ {
    bytes
        .as_chunks::<4>()
        .0
        .iter()
        .map(|&b| f32::from_le_bytes(b))
}
