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
//! The samples are uncompressed strips ([`geotiff`]) or square tiles
//! ([`geotiff_tiled`], the layout of large DEMs, which a window is read
//! from tile by tile), so the bytes depend on nothing but the heights, the
//! georeferencing and the tile size.

use std::io::{Cursor, Seek, Write};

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
    let (width, height) = check(tiff, true)?;
    let fail = |e: tiff::TiffError| format!("cannot encode the GeoTIFF: {e}");
    let mut bytes = Cursor::new(Vec::with_capacity(4 * tiff.heights.len() + 1024));
    {
        let mut encoder = TiffEncoder::new(&mut bytes).map_err(fail)?;
        let mut image = encoder
            .new_image::<Gray32Float>(width, height)
            .map_err(fail)?;
        georeference(image.encoder(), tiff).map_err(fail)?;
        image.write_data(tiff.heights).map_err(fail)?;
    }
    Ok(bytes.into_inner())
}

/// [`geotiff`] in `tile` x `tile` tiles (a multiple of 16, as TIFF wants;
/// the tiles at the east and south edges padded with 0.0), row by row of
/// tiles from the north-west.
///
/// Errors: those of [`geotiff`], and a tile size that is not a positive
/// multiple of 16.
pub fn geotiff_tiled(tiff: &GeoTiff, tile: usize) -> Result<Vec<u8>, String> {
    check(tiff, true)?;
    let tiles = tiff.columns.div_ceil(tile.max(1)) * tiff.rows.div_ceil(tile.max(1));
    let mut bytes = Cursor::new(Vec::with_capacity(4 * tiles * tile * tile + 1024));
    write_tiled(&mut bytes, tiff, tile, |x, y| {
        tiff.heights[y * tiff.columns + x]
    })?;
    Ok(bytes.into_inner())
}

/// [`geotiff_tiled`] written to `out` as it is made, `height(column, row)`
/// (0-based) giving each cell, so a raster of any size costs a tile of
/// memory; `tiff.heights` is not read (it may be empty).
pub fn write_tiled<W: Write + Seek>(
    out: W,
    tiff: &GeoTiff,
    tile: usize,
    mut height: impl FnMut(usize, usize) -> f32,
) -> Result<(), String> {
    let (width, rows) = check(tiff, false)?;
    let side = u32::try_from(tile)
        .ok()
        .filter(|t| *t > 0 && t.is_multiple_of(16))
        .ok_or_else(|| format!("tile size {tile} is not a positive multiple of 16"))?;
    let fail = |e: tiff::TiffError| format!("cannot encode the GeoTIFF: {e}");
    let (across, down) = (tiff.columns.div_ceil(tile), tiff.rows.div_ceil(tile));
    let mut encoder = TiffEncoder::new(out).map_err(fail)?;
    let mut dir = encoder.image_directory().map_err(fail)?;
    let mut offsets: Vec<u32> = Vec::with_capacity(across * down);
    let mut samples = vec![0.0f32; tile * tile];
    for ty in 0..down {
        for tx in 0..across {
            samples.fill(0.0);
            for (r, line) in samples.chunks_exact_mut(tile).enumerate() {
                let y = ty * tile + r;
                if y >= tiff.rows {
                    break;
                }
                let x0 = tx * tile;
                for (c, h) in line[..tile.min(tiff.columns - x0)].iter_mut().enumerate() {
                    *h = height(x0 + c, y);
                }
            }
            let at = dir.write_data(&samples[..]).map_err(fail)?;
            offsets.push(u32::try_from(at).map_err(|_| "too large for a TIFF (over 4 GB)")?);
        }
    }
    let counts = vec![4 * side * side; offsets.len()];
    for (tag, value) in [
        (Tag::ImageWidth, width),
        (Tag::ImageLength, rows),
        (Tag::TileWidth, side),
        (Tag::TileLength, side),
    ] {
        dir.write_tag(tag, value).map_err(fail)?;
    }
    // 32-bit IEEE floats, uncompressed, one band, BlackIsZero.
    for (tag, value) in [
        (Tag::BitsPerSample, 32u16),
        (Tag::Compression, 1),
        (Tag::PhotometricInterpretation, 1),
        (Tag::SamplesPerPixel, 1),
        (Tag::SampleFormat, 3),
    ] {
        dir.write_tag(tag, value).map_err(fail)?;
    }
    dir.write_tag(Tag::TileOffsets, &offsets[..])
        .map_err(fail)?;
    dir.write_tag(Tag::TileByteCounts, &counts[..])
        .map_err(fail)?;
    georeference(&mut dir, tiff).map_err(fail)?;
    dir.finish().map_err(fail)
}

/// The raster's size as TIFF stores it, once its size, cell size,
/// tiepoint and (if `heights`) its heights' count are checked.
fn check(tiff: &GeoTiff, heights: bool) -> Result<(u32, u32), String> {
    let cells = tiff.columns.checked_mul(tiff.rows);
    if tiff.columns == 0 || tiff.rows == 0 || (heights && cells != Some(tiff.heights.len())) {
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
    Ok((width, height))
}

/// Write the georeferencing tags of `tiff` into `dir`.
fn georeference<W: Write + Seek, K: tiff::encoder::TiffKind>(
    dir: &mut tiff::encoder::DirectoryEncoder<'_, W, K>,
    tiff: &GeoTiff,
) -> tiff::TiffResult<()> {
    let [sx, sy] = tiff.pixel_scale;
    let [e0, n0] = tiff.tiepoint;
    let (directory, ascii) = geokeys(tiff);
    dir.write_tag(Tag::ModelPixelScaleTag, &[sx, sy, 0.0][..])?;
    dir.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, e0, n0, 0.0][..])?;
    dir.write_tag(Tag::GeoKeyDirectoryTag, &directory[..])?;
    dir.write_tag(Tag::GeoAsciiParamsTag, ascii.as_str())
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

    /// A 37 x 21 raster in 16 x 16 tiles (edge tiles padded): read whole
    /// and through a window straddling four tiles, every cell is its own
    /// row-major index again.
    #[test]
    fn a_tiled_file_reads_back_cell_for_cell() {
        let (columns, rows) = (37, 21);
        let heights: Vec<f32> = (0..columns * rows).map(|i| i as f32).collect();
        let (_, tiff) = small();
        let tiff = GeoTiff {
            columns,
            rows,
            heights: &heights,
            ..tiff
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("tiled.tif");
        std::fs::write(&path, geotiff_tiled(&tiff, 16).unwrap()).unwrap();
        let source = DemSource::File(path);
        assert_eq!(source.read().unwrap().heights(), &heights[..]);
        let window = crate::terrain::Window {
            col0: 10,
            row0: 12,
            columns: 20,
            rows: 8,
        };
        let part = source.read_window(window).unwrap();
        for r in 0..8 {
            for c in 0..20 {
                let want = ((12 + r) * columns + 10 + c) as f32;
                assert_eq!(part.sample(c, r), Some(want), "({c}, {r})");
            }
        }
        assert_eq!(part.max_height(), f64::from(((19) * columns + 29) as f32));
        assert!(
            geotiff_tiled(&tiff, 20)
                .unwrap_err()
                .contains("multiple of 16")
        );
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
