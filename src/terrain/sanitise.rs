//! Sanitising float32 heights: NoData, NaN and every value below 0 become
//! 0.0. Its own file, with nothing but `std`, because `build.rs` includes it
//! too: the built-in DEMs are sanitised there, at build time, by this same
//! code.

use std::borrow::Cow;

/// What sanitising a raster produced.
pub struct Sanitised {
    /// Borrowed only for a built-in DEM, whose heights are sanitised at
    /// build time and read in place from the binary.
    pub heights: Cow<'static, [f32]>,
    pub nodata_cells: usize,
    pub min_height: f64,
    pub max_height: f64,
}

/// The general `sanitise` of float32 samples, in place: the same heights,
/// NoData count and range (min and max of float32 values are exact in
/// either type), in one pass without a second buffer; the common case.
pub fn sanitise_f32(mut heights: Vec<f32>, nodata: Option<f32>) -> Sanitised {
    let mut nodata_cells = 0;
    let (mut min, mut max) = (f32::INFINITY, f32::NEG_INFINITY);
    for h in &mut heights {
        let value = *h;
        if value.is_nan() || Some(value) == nodata {
            nodata_cells += 1;
            *h = 0.0;
            continue;
        }
        // Not NaN here: plain comparisons, as `min` and `max` would give.
        if value < min {
            min = value;
        }
        if value > max {
            max = value;
        }
        if value < 0.0 {
            *h = 0.0;
        }
    }
    if min > max {
        (min, max) = (0.0, 0.0);
    }
    Sanitised {
        heights: Cow::Owned(heights),
        nodata_cells,
        min_height: f64::from(min),
        max_height: f64::from(max),
    }
}
