//! Writing a DEM: a single-band float32 GeoTIFF in a projected CRS, the
//! shape [`crate::terrain`] reads and GDAL (rasterio) reads the same way.
//! The generated scenario classes ([`crate::compare::classes`]) write their
//! fractal terrain with it.
//!
//! The georeferencing is the three GeoTIFF tags GDAL needs and no more:
//! ModelPixelScaleTag (cell size), ModelTiepointTag (raster point (0, 0),
//! the outer corner of the first cell, at model point (E0, N0)) and a
//! GeoKeyDirectoryTag naming the CRS by its EPSG code
//! (ProjectedCSTypeGeoKey), area pixels (GTRasterTypeGeoKey
//! RasterPixelIsArea) and metres; its citation goes in GeoAsciiParamsTag.
//! The samples are uncompressed strips, so the bytes depend on nothing but
//! the heights and the georeferencing.

use std::io::Cursor;

use tiff::encoder::{TiffEncoder, colortype::Gray32Float};
use tiff::tags::Tag;

/// A raster to write: `heights` row-major from the first (northernmost)
/// row, `columns * rows` of them.
#[derive(Debug, Clone, Copy)]
pub struct GeoTiff<'a> {
    pub columns: usize,
    pub rows: usize,
    pub heights: &'a [f32],
    /// Cell size (sx, sy), metres.
    pub pixel_scale: [f64; 2],
    /// Model coordinates (E0, N0) of the outer corner of the first cell.
    pub tiepoint: [f64; 2],
    /// EPSG code of a projected CRS in metres (a UTM zone, say).
    pub epsg: u16,
    /// The CRS's name, for the GTCitationGeoKey (e.g. "WGS 84 / UTM zone 33N").
    pub citation: &'a str,
}

// GeoKey ids and values (GeoTIFF 1.1, OGC 19-008r4).
const GT_MODEL_TYPE: u16 = 1024;
const GT_RASTER_TYPE: u16 = 1025;
const GT_CITATION: u16 = 1026;
const PROJECTED_CS_TYPE: u16 = 3072;
const PROJ_LINEAR_UNITS: u16 = 3076;
const MODEL_PROJECTED: u16 = 1;
const RASTER_PIXEL_IS_AREA: u16 = 1;
const LINEAR_METER: u16 = 9001;
const GEO_ASCII_PARAMS: u16 = 34737;

/// The GeoKeyDirectoryTag of `tiff` and its GeoAsciiParamsTag text: keys
/// in ascending order, the citation's `|`-terminated text in the ASCII tag.
fn geokeys(tiff: &GeoTiff) -> (Vec<u16>, String) {
    let ascii = format!("{}|", tiff.citation);
    let citation_len = u16::try_from(ascii.len()).unwrap_or(u16::MAX);
    let keys: [[u16; 4]; 5] = [
        [GT_MODEL_TYPE, 0, 1, MODEL_PROJECTED],
        [GT_RASTER_TYPE, 0, 1, RASTER_PIXEL_IS_AREA],
        [GT_CITATION, GEO_ASCII_PARAMS, citation_len, 0],
        [PROJECTED_CS_TYPE, 0, 1, tiff.epsg],
        [PROJ_LINEAR_UNITS, 0, 1, LINEAR_METER],
    ];
    // Header: directory version 1, revision 1.0, then the key count.
    let mut directory = vec![1, 1, 0, keys.len() as u16];
    directory.extend(keys.iter().flatten());
    (directory, ascii)
}

/// The GeoTIFF file of `tiff`, whole, in memory.
///
/// Errors: heights that do not fill the raster, a non-finite or
/// non-positive cell size, a non-finite tiepoint, or the encoder's own
/// error, as a reason to put after the file's name.
pub fn geotiff(tiff: &GeoTiff) -> Result<Vec<u8>, String> {
    if tiff.columns == 0
        || tiff.rows == 0
        || tiff.columns.checked_mul(tiff.rows) != Some(tiff.heights.len())
    {
        return Err(format!(
            "{} heights for a {} x {} raster",
            tiff.heights.len(),
            tiff.columns,
            tiff.rows
        ));
    }
    let [sx, sy] = tiff.pixel_scale;
    if !(sx.is_finite() && sy.is_finite() && sx > 0.0 && sy > 0.0) {
        return Err(format!(
            "pixel scale {:?} is not two positive numbers",
            tiff.pixel_scale
        ));
    }
    let [e0, n0] = tiff.tiepoint;
    if !(e0.is_finite() && n0.is_finite()) {
        return Err(format!("tiepoint {:?} is not finite", tiff.tiepoint));
    }
    let width = u32::try_from(tiff.columns).map_err(|_| "too many columns".to_string())?;
    let height = u32::try_from(tiff.rows).map_err(|_| "too many rows".to_string())?;
    let (directory, ascii) = geokeys(tiff);
    let fail = |e: tiff::TiffError| format!("cannot encode the GeoTIFF: {e}");
    let mut bytes = Cursor::new(Vec::with_capacity(4 * tiff.heights.len() + 1024));
    {
        let mut encoder = TiffEncoder::new(&mut bytes).map_err(fail)?;
        let mut image = encoder
            .new_image::<Gray32Float>(width, height)
            .map_err(fail)?;
        let dir = image.encoder();
        dir.write_tag(Tag::ModelPixelScaleTag, &[sx, sy, 0.0][..])
            .map_err(fail)?;
        dir.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, e0, n0, 0.0][..])
            .map_err(fail)?;
        dir.write_tag(Tag::GeoKeyDirectoryTag, &directory[..])
            .map_err(fail)?;
        dir.write_tag(Tag::GeoAsciiParamsTag, ascii.as_str())
            .map_err(fail)?;
        image.write_data(tiff.heights).map_err(fail)?;
    }
    Ok(bytes.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::DemSource;

    /// A 3 x 2 raster whose heights are their own row-major index, so any
    /// transposition or row flip shows.
    fn small() -> (Vec<f32>, GeoTiff<'static>) {
        let heights: Vec<f32> = vec![0.0, 1.0, 2.0, 3.0, 4.5, 5.25];
        let tiff = GeoTiff {
            columns: 3,
            rows: 2,
            heights: &[],
            pixel_scale: [30.0, 30.0],
            tiepoint: [486_500.0, 5_013_500.0],
            epsg: 32633,
            citation: "WGS 84 / UTM zone 33N",
        };
        (heights, tiff)
    }

    #[test]
    fn the_crates_reader_reads_back_what_was_written() {
        let (heights, tiff) = small();
        let tiff = GeoTiff {
            heights: &heights,
            ..tiff
        };
        let bytes = geotiff(&tiff).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("small.tif");
        std::fs::write(&path, &bytes).unwrap();
        let source = DemSource::File(path);
        let header = source.header().unwrap();
        assert_eq!((header.columns, header.rows), (3, 2));
        assert_eq!(header.pixel_scale, [30.0, 30.0]);
        assert_eq!(header.tiepoint, [486_500.0, 5_013_500.0]);
        assert_eq!(header.epsg, Some(32633));
        assert!(!header.geographic);
        assert_eq!(header.nodata, None);
        let dem = source.read().unwrap();
        assert_eq!(dem.heights(), &heights[..]);
        // Column 3, row 2 (1-based) is the last sample.
        assert_eq!(dem.height_at(3.0, 2.0), 5.25);
    }

    #[test]
    fn the_geokeys_are_sorted_and_counted() {
        let (_, tiff) = small();
        let (directory, ascii) = geokeys(&tiff);
        assert_eq!(&directory[..4], &[1, 1, 0, 5]);
        let ids: Vec<u16> = directory[4..].chunks(4).map(|k| k[0]).collect();
        assert_eq!(ids, [1024, 1025, 1026, 3072, 3076]);
        assert_eq!(ascii, "WGS 84 / UTM zone 33N|");
        // The citation's count is its length with the terminating `|`.
        assert_eq!(directory[4 + 8 + 2], 22);
    }

    #[test]
    fn bad_rasters_are_refused() {
        let (heights, tiff) = small();
        let short = GeoTiff {
            heights: &heights[..5],
            ..tiff
        };
        assert!(
            geotiff(&short)
                .unwrap_err()
                .contains("5 heights for a 3 x 2")
        );
        let zero = GeoTiff {
            heights: &heights,
            pixel_scale: [0.0, 30.0],
            ..tiff
        };
        assert!(geotiff(&zero).unwrap_err().contains("pixel scale"));
    }
}
