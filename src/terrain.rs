//! Terrain: the digital elevation model (DEM) the paths fly over. This module
//! owns reading a single-band GeoTIFF into a [`Dem`] (heights, georeferencing,
//! EPSG code, NoData bookkeeping), the SPEC's grid frame (1-based raster
//! column `x`, 1-based raster row `y`, nearest-cell lookup in
//! [`Dem::height_at`]) and its mapping to model coordinates, and [`locate`],
//! the data-directory search that turns a DEM file name from a scenario into a
//! [`DemSource`]: a file, or one of the copies built into the binary
//! ([`BUILT_IN_DEMS`], the crate's `data/`). Heights are "sanitised" on the way
//! in: NoData, NaN and every value below 0 (the sea) become 0.0, so the
//! optimiser never sees a NaN or a -3.4e38 height.

use std::borrow::Cow;
use std::io::{BufReader, Cursor, Read, Seek};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::tags::Tag;
use tiff::{ColorType, TiffError, TiffFormatError};

use crate::clearance::{self, BandCheck, Cells, GroundStep, Pyramid, SegmentClearance};
use crate::{Error, Result};

mod sanitise;
pub mod write;
use sanitise::{Sanitised, sanitise_f32};

/// A single-band elevation raster with its georeferencing.
///
/// Invariant: `heights.len() == columns * rows`, row-major from the first
/// (northernmost) row, and every height is sanitised (never NaN, never below
/// 0). The fields are private so the invariant holds; read them through the
/// accessors.
#[derive(Debug, Clone)]
pub struct Dem {
    columns: usize,
    rows: usize,
    /// Borrowed from the binary for a built-in DEM read whole.
    heights: Cow<'static, [f32]>,
    pixel_scale: [f64; 2],
    tiepoint: [f64; 2],
    epsg: Option<u32>,
    /// Whether the CRS is geographic (degrees of latitude and longitude).
    geographic: bool,
    nodata: Option<f64>,
    nodata_cells: usize,
    min_height: f64,
    max_height: f64,
    path: PathBuf,
    name: String,
    /// Per-block height ranges for the segment checks, built on first use
    /// (a run checked at the nodes never needs it) and shared by clones.
    pyramid: Arc<OnceLock<Pyramid>>,
}

/// Sanitise `(raw value, is NoData)` pairs. Min and max are over the raw values
/// of cells that are neither NoData nor NaN; 0.0 for both if there are none.
fn sanitise(cells: impl ExactSizeIterator<Item = (f64, bool)>) -> Sanitised {
    let mut heights = Vec::with_capacity(cells.len());
    let mut nodata_cells = 0;
    let mut min = f64::INFINITY;
    let mut max = f64::NEG_INFINITY;
    for (value, is_nodata) in cells {
        if is_nodata || value.is_nan() {
            nodata_cells += 1;
            heights.push(0.0);
            continue;
        }
        min = min.min(value);
        max = max.max(value);
        heights.push(if value < 0.0 { 0.0 } else { value as f32 });
    }
    if min > max {
        (min, max) = (0.0, 0.0);
    }
    Sanitised {
        heights: Cow::Owned(heights),
        nodata_cells,
        min_height: min,
        max_height: max,
    }
}

/// Index 0..n of a 1-based grid coordinate: round half away from zero, clamp
/// into [1, n], subtract 1. `as usize` saturates (negative and NaN give 0), so
/// nothing here can panic, even for n == 0.
///
/// `(v + 0.5) as usize` stands in for `v.round()`, which is a libm call on
/// baseline x86_64 and made lookups about 1.5x slower in a tight loop. After
/// the clamp the two agree for every f64: they differ only below 0.5 (both
/// clamp to 1) and for odd integers at or above 2^52 (both clamp to n).
///
/// The clamp happens in f64 first (`max` and `min` map NaN to the bound), so
/// the conversion sees a value in [0.5, n + 0.5], finite and within i64: it
/// needs none of `as`'s saturating fix-ups, and takes none (`n` goes to f64
/// through i64 for the same reason, one instruction instead of usize's
/// five); the integer `max(1)` only guards n == 0. Same index as
/// `((v + 0.5) as usize).min(n).max(1) - 1` for every v (the argument above,
/// applied to the clamped value; a unit test holds them equal), in fewer
/// instructions (two per lookup were 5 % of a plan's before).
#[inline(always)]
fn grid_index(v: f64, n: usize) -> usize {
    let clamped = v.max(1.0).min(n as i64 as f64);
    // SAFETY: `clamped + 0.5` is in [0.5, n + 0.5] (see above): not NaN, not
    // infinite, and its whole part fits in i64.
    let whole: i64 = unsafe { (clamped + 0.5).to_int_unchecked() };
    (whole as usize).max(1) - 1
}

impl Dem {
    /// Read a single-band GeoTIFF DEM.
    ///
    /// Errors: [`Error::Read`] if the file cannot be read, [`Error::Dem`] if it
    /// is not a TIFF, is truncated or corrupt, has more than one band, or lacks
    /// the ModelPixelScale / ModelTiepoint georeferencing.
    pub fn read(path: &Path) -> Result<Dem> {
        let bytes = read_file(path)?;
        Dem::decode(&bytes, path.to_path_buf(), file_name(path))
    }

    /// Decode GeoTIFF `bytes`; `path` is what errors and [`Dem::path`] report,
    /// `name` what [`Dem::name`] does.
    fn decode(bytes: &[u8], path: PathBuf, name: String) -> Result<Dem> {
        // Bytes that are one of the built-in DEMs (a built-in copy, or its
        // file in a checkout's data/) have their samples decoded already.
        let same = |b: &&[u8]| std::ptr::eq(*b, bytes) || *b == bytes;
        if let Some(i) = BUILT_IN_BYTES.iter().position(same) {
            let (header, _) = built_in(i, &path)?;
            let sanitised = built_in_sanitised(i, &header, &path)?;
            return Dem::assemble(header, sanitised, path, name);
        }
        let raw = Raw::decode(bytes, &path)?;
        let sanitised =
            sanitise_image(raw.image, raw.header.nodata).map_err(|reason| Error::Dem {
                path: path.clone(),
                reason,
            })?;
        Dem::assemble(raw.header, sanitised, path, name)
    }

    /// The DEM of `header`'s tags and its `sanitised` samples.
    fn assemble(header: Header, sanitised: Sanitised, path: PathBuf, name: String) -> Result<Dem> {
        let (columns, rows) = (header.columns, header.rows);
        if Some(sanitised.heights.len()) != columns.checked_mul(rows) {
            return Err(Error::Dem {
                path,
                reason: format!(
                    "decoded {} samples for a {columns} x {rows} raster",
                    sanitised.heights.len()
                ),
            });
        }
        Ok(Dem {
            columns,
            rows,
            heights: sanitised.heights,
            pixel_scale: header.pixel_scale,
            tiepoint: header.tiepoint,
            epsg: header.epsg,
            geographic: header.geographic,
            nodata: header.nodata,
            nodata_cells: sanitised.nodata_cells,
            min_height: sanitised.min_height,
            max_height: sanitised.max_height,
            path,
            name,
            pyramid: Arc::default(),
        })
    }

    /// A DEM from heights in memory (row-major, first row northernmost), for
    /// tests and synthetic maps. Heights are sanitised as in [`Dem::read`]
    /// (NaN counts as NoData); there is no EPSG code, NoData value or path.
    ///
    /// # Panics
    /// If `columns` or `rows` is 0 or `heights.len() != columns * rows`;
    /// callers building maps from input must check those first.
    pub fn from_heights(
        columns: usize,
        rows: usize,
        heights: Vec<f32>,
        pixel_scale: [f64; 2],
        tiepoint: [f64; 2],
    ) -> Dem {
        assert!(
            columns > 0 && rows > 0 && Some(heights.len()) == columns.checked_mul(rows),
            "Dem::from_heights: {} heights for a {columns} x {rows} raster",
            heights.len()
        );
        let sanitised = sanitise(heights.iter().map(|&h| (f64::from(h), false)));
        Dem {
            columns,
            rows,
            heights: sanitised.heights,
            pixel_scale,
            tiepoint,
            epsg: None,
            geographic: false,
            nodata: None,
            nodata_cells: sanitised.nodata_cells,
            min_height: sanitised.min_height,
            max_height: sanitised.max_height,
            path: PathBuf::new(),
            name: String::new(),
            pyramid: Arc::default(),
        }
    }

    /// Terrain height at grid point (x, y): x is the 1-based raster column,
    /// y the 1-based raster row (row 1 is the first, northernmost row). Takes
    /// the cell at (round(x), round(y)), rounding half away from zero, with
    /// indices clamped into the raster (NaN clamps to 1).
    #[inline]
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        // `get` rather than indexing: the invariant makes it always Some, and
        // this keeps a panic off the optimiser's hot path regardless.
        self.heights
            .get(self.cell_index(x, y))
            .map_or(0.0, |&h| f64::from(h))
    }

    /// Start loading the cell of [`Dem::height_at`] `(x, y)` into cache.
    #[inline]
    pub fn prefetch(&self, x: f64, y: f64) {
        crate::fastmath::prefetch(self.heights.get(self.cell_index(x, y)));
    }

    /// The row-major index of [`Dem::height_at`]'s cell.
    #[inline(always)]
    fn cell_index(&self, x: f64, y: f64) -> usize {
        grid_index(y, self.rows) * self.columns + grid_index(x, self.columns)
    }

    fn pyramid(&self) -> &Pyramid {
        self.pyramid
            .get_or_init(|| Pyramid::new(&self.heights, self.columns, self.rows))
    }

    /// Whether the straight segment `a`-`b` (`[x, y, z_abs]`, grid
    /// coordinates, altitude linear along it) stays between `h_min` and
    /// `h_max` above the ground of every cell it crosses (the cells of
    /// [`Dem::height_at`], taken closed; see [`crate::clearance`]). Exact,
    /// and decided mostly from the min/max pyramid.
    #[inline]
    pub fn segment_in_band(&self, a: [f64; 3], b: [f64; 3], h_min: f64, h_max: f64) -> bool {
        clearance::walk(
            self.ground(),
            Some(self.pyramid()),
            a,
            b,
            &mut BandCheck { h_min, h_max },
        )
    }

    /// The lowest and highest height above ground along the segment `a`-`b`
    /// (over the cells of [`Dem::segment_in_band`]) and where they are.
    /// Cell by cell, without the pyramid: this is for reports, a few paths
    /// at a time, and needs no pyramid built for a run checked at the nodes.
    pub fn segment_clearance(&self, a: [f64; 3], b: [f64; 3]) -> SegmentClearance {
        let mut c = SegmentClearance::default();
        clearance::walk(self.ground(), None, a, b, &mut c);
        c
    }

    /// Every cell under the segment `a`-`b`, ordered along it.
    pub fn cells_under(&self, a: [f64; 3], b: [f64; 3]) -> Vec<GroundStep> {
        let mut cells = Cells(Vec::new());
        clearance::walk(self.ground(), None, a, b, &mut cells);
        let mut steps = cells.0;
        steps.sort_by(|p, q| p.ta.total_cmp(&q.ta).then(p.tb.total_cmp(&q.tb)));
        steps
    }

    /// The sanitised height of the cell at 0-based (`col`, `row`), if inside.
    pub fn sample(&self, col: usize, row: usize) -> Option<f32> {
        if col < self.columns && row < self.rows {
            self.heights.get(row * self.columns + col).copied()
        } else {
            None
        }
    }

    /// Model coordinates (easting, northing) of grid point (x, y), taking
    /// integer grid points to cell centres.
    pub fn grid_to_model(&self, x: f64, y: f64) -> (f64, f64) {
        let [sx, sy] = self.pixel_scale;
        let [e0, n0] = self.tiepoint;
        (e0 + (x - 0.5) * sx, n0 - (y - 0.5) * sy)
    }

    /// All sanitised heights, row-major, first row northernmost.
    pub fn heights(&self) -> &[f32] {
        &self.heights
    }

    /// The cells as the segment walks of [`crate::clearance`] read them.
    pub fn ground(&self) -> clearance::Heights<'_> {
        clearance::Heights {
            values: &self.heights,
            columns: self.columns,
            rows: self.rows,
        }
    }

    /// Number of raster columns (the grid's x extent).
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Number of raster rows (the grid's y extent).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Cell size (sx, sy) in model units, from ModelPixelScaleTag.
    pub fn pixel_scale(&self) -> [f64; 2] {
        self.pixel_scale
    }

    /// Model coordinates (E0, N0) of raster point (0, 0), the outer corner of
    /// the first cell.
    pub fn tiepoint(&self) -> [f64; 2] {
        self.tiepoint
    }

    /// EPSG code of the projected CRS, if the GeoKeys determine one.
    pub fn epsg(&self) -> Option<u32> {
        self.epsg
    }

    /// Whether the DEM's CRS is geographic (GTModelTypeGeoKey 2: pixels in
    /// degrees of longitude and latitude, not metres).
    pub fn geographic(&self) -> bool {
        self.geographic
    }

    /// The GDAL_NODATA value, if the file has one.
    pub fn nodata(&self) -> Option<f64> {
        self.nodata
    }

    /// Number of cells that were NoData or NaN (now 0.0).
    pub fn nodata_cells(&self) -> usize {
        self.nodata_cells
    }

    /// Lowest raw height over cells that are neither NoData nor NaN (may be
    /// below 0); 0.0 if there are no such cells.
    pub fn min_height(&self) -> f64 {
        self.min_height
    }

    /// Highest raw height over cells that are neither NoData nor NaN; 0.0 if
    /// there are no such cells.
    pub fn max_height(&self) -> f64 {
        self.max_height
    }

    /// Where the DEM was read from, as messages show it: the file's path,
    /// `built-in:<name>` for a copy built into the binary (see
    /// [`DemSource::path`]), empty for [`Dem::from_heights`].
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The DEM's file name, as scenario and front files record it (the name
    /// [`locate`] finds it by again); empty for [`Dem::from_heights`].
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// What a GeoTIFF holds before sanitising: its tags and its samples as the
/// decoder returns them.
struct Raw {
    header: Header,
    image: DecodingResult,
}

impl Raw {
    /// Decode GeoTIFF `bytes`, checking that they hold a georeferenced
    /// single-band raster; `path` is what errors report.
    fn decode(bytes: &[u8], path: &Path) -> Result<Raw> {
        let (mut decoder, header) = open(Cursor::new(bytes), path)?;
        let image = decoder.read_image().map_err(|e| Error::Dem {
            path: path.to_path_buf(),
            reason: describe(e),
        })?;
        Ok(Raw { header, image })
    }
}

/// An error unless a `columns` x `rows` raster is within [`MAX_CELLS`].
fn check_cells(columns: usize, rows: usize, path: &Path) -> Result<()> {
    if columns.saturating_mul(rows) > MAX_CELLS {
        return Err(Error::Dem {
            path: path.to_path_buf(),
            reason: format!(
                "raster is {columns} x {rows} = {} cells, more than the {MAX_CELLS} a DEM may have",
                columns.saturating_mul(rows)
            ),
        });
    }
    Ok(())
}

/// What a GeoTIFF's tags say, read before any sample is decoded.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub columns: usize,
    pub rows: usize,
    /// Cell size (sx, sy), model units.
    pub pixel_scale: [f64; 2],
    /// Model coordinates (E0, N0) of the outer corner of the first cell.
    pub tiepoint: [f64; 2],
    pub epsg: Option<u32>,
    /// Whether the CRS is geographic (degrees of latitude and longitude).
    pub geographic: bool,
    pub nodata: Option<f64>,
}

/// A rectangle of raster cells: 0-based first column and row, and its size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    pub col0: usize,
    pub row0: usize,
    pub columns: usize,
    pub rows: usize,
}

/// Open a GeoTIFF and read its tags, checking that it holds a georeferenced
/// single-band raster; `path` is what errors report.
fn open<R: Read + Seek>(reader: R, path: &Path) -> Result<(Decoder<R>, Header)> {
    let fail = |reason: String| Error::Dem {
        path: path.to_path_buf(),
        reason,
    };
    let mut decoder = Decoder::new(reader)
        // The default 256 MiB cap would reject an 8k x 8k float32 DEM.
        .map(|d| d.with_limits(decoder_limits()))
        .map_err(|e| fail(describe(e)))?;

    let (width, height) = decoder.dimensions().map_err(|e| fail(describe(e)))?;
    let (columns, rows) = (width as usize, height as usize);
    if columns == 0 || rows == 0 {
        return Err(fail(format!(
            "raster is {columns} x {rows}; it has no cells"
        )));
    }
    // Checked first, before any other tag or sample is read: the planner
    // keeps 4 bytes a cell, whatever the file's sample type or compression
    // claims.
    check_cells(columns, rows, path)?;
    let bands: u64 = decoder
        .find_tag_unsigned(Tag::SamplesPerPixel)
        .map_err(|e| fail(describe(e)))?
        .unwrap_or(1);
    if bands != 1 {
        return Err(fail(format!(
            "has {bands} bands; a DEM must have exactly one"
        )));
    }
    match decoder.colortype().map_err(|e| fail(describe(e)))? {
        ColorType::Gray(_) => {}
        other => {
            return Err(fail(format!(
                "colour type {other:?} is not a single band of heights"
            )));
        }
    }
    // The tiff crate inverts WhiteIsZero samples, which would turn heights
    // upside down.
    if decoder
        .find_tag_unsigned::<u16>(Tag::PhotometricInterpretation)
        .map_err(|e| fail(describe(e)))?
        == Some(0)
    {
        return Err(fail(
            "PhotometricInterpretation is WhiteIsZero; a DEM must be BlackIsZero".into(),
        ));
    }

    let pixel_scale = read_pixel_scale(&mut decoder).map_err(fail)?;
    let tiepoint = read_tiepoint(&mut decoder, pixel_scale).map_err(fail)?;
    let nodata = read_nodata(&mut decoder).map_err(fail)?;
    // A missing or malformed GeoKeyDirectory only means the CRS is unknown.
    let keys = decoder
        .find_tag(Tag::GeoKeyDirectoryTag)
        .ok()
        .flatten()
        .and_then(|v| v.into_u16_vec().ok())
        .unwrap_or_default();
    let header = Header {
        columns,
        rows,
        pixel_scale,
        tiepoint,
        epsg: epsg_from_geokeys(&keys),
        geographic: geokey(&keys, MODEL_TYPE) == Some(MODEL_GEOGRAPHIC),
        nodata,
    };
    Ok((decoder, header))
}

/// The cells of `window` (inside the raster) as a [`Dem`] of its own,
/// decoding only the strips or tiles that meet it: a window of a large tiled
/// DEM costs memory for the window and one chunk, not for the raster.
fn read_window<R: Read + Seek>(
    reader: R,
    path: &Path,
    name: String,
    window: Window,
) -> Result<Dem> {
    let fail = |reason: String| Error::Dem {
        path: path.to_path_buf(),
        reason,
    };
    let (mut decoder, header) = open(reader, path)?;
    check_window(&header, window, path)?;
    let Window {
        col0,
        row0,
        columns,
        rows,
    } = window;
    let (cw, ch) = decoder.chunk_dimensions();
    let (cw, ch) = (cw as usize, ch as usize);
    if cw == 0 || ch == 0 {
        return Err(fail("has chunks of zero size".into()));
    }
    let across = header.columns.div_ceil(cw);
    // NaN marks NoData until the window is sanitised as a whole.
    let mut raw = vec![f64::NAN; columns * rows];
    for cy in row0 / ch..=(row0 + rows - 1) / ch {
        for cx in col0 / cw..=(col0 + columns - 1) / cw {
            let index =
                u32::try_from(cy * across + cx).map_err(|_| fail("has too many chunks".into()))?;
            let chunk = decoder.read_chunk(index).map_err(|e| fail(describe(e)))?;
            let values = chunk_values(chunk, header.nodata).map_err(fail)?;
            // The chunk's data width: edge tiles may be decoded padded or not.
            let (x0, y0) = (cx * cw, cy * ch);
            let data_w = cw.min(header.columns - x0);
            let data_h = ch.min(header.rows - y0);
            let stride = if values.len() >= cw * data_h && values.len() % cw == 0 {
                cw
            } else {
                data_w
            };
            if values.len() < stride * data_h {
                return Err(fail(format!(
                    "chunk {index} decoded {} samples for {data_w} x {data_h} cells",
                    values.len()
                )));
            }
            for y in y0.max(row0)..(y0 + data_h).min(row0 + rows) {
                let from = x0.max(col0);
                let to = (x0 + data_w).min(col0 + columns);
                let src = &values[(y - y0) * stride + (from - x0)..(y - y0) * stride + (to - x0)];
                let start = (y - row0) * columns + (from - col0);
                raw[start..start + src.len()].copy_from_slice(src);
            }
        }
    }
    Ok(window_dem(&header, window, &raw, path, name))
}

/// An error unless `window` is a non-empty rectangle inside `header`'s raster.
fn check_window(header: &Header, window: Window, path: &Path) -> Result<()> {
    let Window {
        col0,
        row0,
        columns,
        rows,
    } = window;
    if columns == 0 || rows == 0 || col0 + columns > header.columns || row0 + rows > header.rows {
        return Err(Error::Dem {
            path: path.to_path_buf(),
            reason: format!(
                "window of {columns} x {rows} cells at column {col0}, row {row0} is not inside the {} x {} raster",
                header.columns, header.rows
            ),
        });
    }
    Ok(())
}

/// The DEM of `window`'s `raw` samples (row-major, NoData as NaN), sanitised
/// as a whole, its tiepoint moved to the window's corner.
fn window_dem(header: &Header, window: Window, raw: &[f64], path: &Path, name: String) -> Dem {
    let sanitised = sanitise(raw.iter().map(|&v| (v, v.is_nan())));
    let [sx, sy] = header.pixel_scale;
    let [e0, n0] = header.tiepoint;
    Dem {
        columns: window.columns,
        rows: window.rows,
        heights: sanitised.heights,
        pixel_scale: header.pixel_scale,
        tiepoint: [e0 + window.col0 as f64 * sx, n0 - window.row0 as f64 * sy],
        epsg: header.epsg,
        geographic: header.geographic,
        nodata: header.nodata,
        nodata_cells: sanitised.nodata_cells,
        min_height: sanitised.min_height,
        max_height: sanitised.max_height,
        path: path.to_path_buf(),
        name,
        pyramid: Arc::default(),
    }
}

/// The samples of a decoded chunk as f64, NoData (compared in the sample's
/// own type, as [`sanitise_image`] does) as NaN.
fn chunk_values(image: DecodingResult, nodata: Option<f64>) -> Result<Vec<f64>, String> {
    fn via_f64(samples: impl Iterator<Item = f64>, nodata: Option<f64>) -> Vec<f64> {
        samples
            .map(|s| if Some(s) == nodata { f64::NAN } else { s })
            .collect()
    }
    Ok(match image {
        DecodingResult::F32(v) => {
            let nd = nodata.map(|n| n as f32);
            v.into_iter()
                .map(|s| {
                    if Some(s) == nd {
                        f64::NAN
                    } else {
                        f64::from(s)
                    }
                })
                .collect()
        }
        DecodingResult::F64(v) => via_f64(v.into_iter(), nodata),
        DecodingResult::I16(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::U16(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::I8(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::U8(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::I32(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::U32(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::I64(v) => via_f64(v.into_iter().map(|s| s as f64), nodata),
        DecodingResult::U64(v) => via_f64(v.into_iter().map(|s| s as f64), nodata),
        DecodingResult::F16(_) => return Err("16-bit float samples are not supported".into()),
    })
}

/// The whole of file `path`. Reading it all first separates "cannot read"
/// ([`Error::Read`]) from "read but malformed": afterwards any I/O error from
/// the decoder can only mean the bytes ran out.
fn read_file(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Open file `path` for reading.
fn open_file(path: &Path) -> Result<std::fs::File> {
    std::fs::File::open(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// The last component of `path`, as text.
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Little-endian bytes of decoded samples, in their own type, and how many
/// samples there are.
fn le_bytes(image: DecodingResult) -> Result<(Vec<u8>, usize), String> {
    fn flat<T, const N: usize>(v: Vec<T>, bytes: fn(T) -> [u8; N]) -> (Vec<u8>, usize) {
        let n = v.len();
        (v.into_iter().flat_map(bytes).collect(), n)
    }
    Ok(match image {
        DecodingResult::F32(v) => flat(v, f32::to_le_bytes),
        DecodingResult::F64(v) => flat(v, f64::to_le_bytes),
        DecodingResult::I16(v) => flat(v, i16::to_le_bytes),
        DecodingResult::U16(v) => flat(v, u16::to_le_bytes),
        DecodingResult::I8(v) => flat(v, i8::to_le_bytes),
        DecodingResult::U8(v) => flat(v, u8::to_le_bytes),
        DecodingResult::I32(v) => flat(v, i32::to_le_bytes),
        DecodingResult::U32(v) => flat(v, u32::to_le_bytes),
        DecodingResult::I64(v) => flat(v, i64::to_le_bytes),
        DecodingResult::U64(v) => flat(v, u64::to_le_bytes),
        DecodingResult::F16(_) => return Err("16-bit float samples are not supported".into()),
    })
}

/// Most cells a DEM may have: 10,000 x 10,000, 400 MB as the planner's
/// float32 heights.
pub const MAX_CELLS: usize = 100_000_000;

fn decoder_limits() -> Limits {
    let mut limits = Limits::default();
    limits.decoding_buffer_size = 1 << 30;
    limits.intermediate_buffer_size = 1 << 30;
    limits
}

/// A reason for [`Error::Dem`] from a decoder error.
fn describe(err: TiffError) -> String {
    match err {
        TiffError::FormatError(
            TiffFormatError::TiffSignatureNotFound | TiffFormatError::TiffSignatureInvalid,
        ) => "not a TIFF file".into(),
        TiffError::IoError(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => {
            "truncated or corrupt TIFF: unexpected end of file".into()
        }
        TiffError::UnsupportedError(e) => format!("unsupported TIFF: {}", shorten(e.to_string())),
        TiffError::LimitsExceeded => {
            "too large for the decoder's limits (1 GiB of samples, 1 MiB per tag)".into()
        }
        other => format!("truncated or corrupt TIFF: {}", shorten(other.to_string())),
    }
}

/// Corrupt files can make the tiff crate list thousands of bogus values in a
/// message; keep the first few hundred characters.
fn shorten(mut text: String) -> String {
    const MAX: usize = 300;
    if let Some((cut, _)) = text.char_indices().nth(MAX) {
        text.truncate(cut);
        text.push_str("...");
    }
    text
}

fn read_pixel_scale<R: Read + Seek>(decoder: &mut Decoder<R>) -> Result<[f64; 2], String> {
    let values = read_f64_tag(
        decoder,
        Tag::ModelPixelScaleTag,
        "ModelPixelScaleTag (33550)",
    )?;
    match values.as_slice() {
        [sx, sy, ..] if sx.is_finite() && sy.is_finite() && *sx > 0.0 && *sy > 0.0 => {
            Ok([*sx, *sy])
        }
        _ => Err(format!(
            "ModelPixelScaleTag (33550) = {values:?}; need two positive, finite scales"
        )),
    }
}

fn read_tiepoint<R: Read + Seek>(
    decoder: &mut Decoder<R>,
    [sx, sy]: [f64; 2],
) -> Result<[f64; 2], String> {
    let values = read_f64_tag(decoder, Tag::ModelTiepointTag, "ModelTiepointTag (33922)")?;
    // Only the first tiepoint [i, j, k, X, Y, Z] counts; work back from raster
    // point (i, j) to the corner (0, 0).
    match values.as_slice() {
        [i, j, _k, x, y, _z, ..] => {
            let corner = [x - i * sx, y + j * sy];
            if corner.iter().all(|c| c.is_finite()) {
                Ok(corner)
            } else {
                Err(format!(
                    "ModelTiepointTag (33922) = {values:?} is not finite"
                ))
            }
        }
        _ => Err(format!(
            "ModelTiepointTag (33922) has {} values; need 6",
            values.len()
        )),
    }
}

fn read_f64_tag<R: Read + Seek>(
    decoder: &mut Decoder<R>,
    tag: Tag,
    name: &str,
) -> Result<Vec<f64>, String> {
    match decoder.find_tag(tag) {
        Ok(Some(value)) => value
            .into_f64_vec()
            .map_err(|_| format!("{name} does not hold numbers")),
        Ok(None) => Err(format!("no {name}; the DEM must be georeferenced")),
        Err(e) => Err(format!("cannot read {name}: {}", describe(e))),
    }
}

/// GDAL writes NoData as ASCII text, e.g. "-3.40282299999999995e+38".
fn read_nodata<R: Read + Seek>(decoder: &mut Decoder<R>) -> Result<Option<f64>, String> {
    let text = match decoder.find_tag(Tag::GdalNodata) {
        Ok(Some(value)) => value
            .into_string()
            .map_err(|_| "GDAL_NODATA tag (42113) is not ASCII text".to_string())?,
        Ok(None) => return Ok(None),
        Err(e) => {
            return Err(format!(
                "cannot read GDAL_NODATA tag (42113): {}",
                describe(e)
            ));
        }
    };
    let trimmed = text.trim();
    trimmed
        .parse::<f64>()
        .map(Some)
        .map_err(|_| format!("GDAL_NODATA tag (42113) = `{trimmed}` is not a number"))
}

/// Sanitise a decoded image. NoData is compared in the sample's own type, as
/// GDAL does: the f32 samples of the shared DEMs hold -3.402823e38, which is the
/// tag's -3.40282299999999995e+38 rounded to f32, not that f64 value.
fn sanitise_image(image: DecodingResult, nodata: Option<f64>) -> Result<Sanitised, String> {
    // Integer samples convert to f64 exactly, so there the f64 comparison is
    // the native one (u64/i64 beyond 2^53 could alias; no DEM stores those).
    fn via_f64(samples: impl ExactSizeIterator<Item = f64>, nodata: Option<f64>) -> Sanitised {
        sanitise(samples.map(|s| (s, Some(s) == nodata)))
    }
    let sanitised = match image {
        DecodingResult::F32(v) => sanitise_f32(v, nodata.map(|n| n as f32)),
        DecodingResult::F64(v) => via_f64(v.into_iter(), nodata),
        DecodingResult::I16(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::U16(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::I8(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::U8(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::I32(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::U32(v) => via_f64(v.into_iter().map(f64::from), nodata),
        DecodingResult::I64(v) => via_f64(v.into_iter().map(|s| s as f64), nodata),
        DecodingResult::U64(v) => via_f64(v.into_iter().map(|s| s as f64), nodata),
        DecodingResult::F16(_) => return Err("16-bit float samples are not supported".into()),
    };
    // An infinite height is no height: a DEM of +-inf would pass and then
    // make every path infeasible for a reason nobody could see. Heights are
    // kept as float32, so a float64 beyond its range is infinite too.
    let f32_range = |h: f64| h.abs() <= f64::from(f32::MAX);
    if !(f32_range(sanitised.min_height) && f32_range(sanitised.max_height)) {
        return Err(format!(
            "heights span {} .. {}: every height must be finite, within float32's range (NaN or the NoData value marks a missing cell)",
            sanitised.min_height, sanitised.max_height
        ));
    }
    Ok(sanitised)
}

const MODEL_TYPE: u16 = 1024;
const MODEL_GEOGRAPHIC: u16 = 2;
const PROJECTED_CS_TYPE: u16 = 3072;
const PROJECTION: u16 = 3074;
const GEODETIC_DATUM: u16 = 2050;
const GEOGRAPHIC_TYPE: u16 = 2048;
const USER_DEFINED: u16 = 32767;

/// The inline value of GeoKey `wanted` in a GeoKeyDirectoryTag. Each entry
/// is [key, location, count, value]; location 0 means the value is inline,
/// which is how all the short keys used here are stored.
fn geokey(directory: &[u16], wanted: u16) -> Option<u16> {
    let (header, entries) = directory.split_at_checked(4)?;
    let count = usize::from(*header.get(3)?);
    entries
        .chunks_exact(4)
        .take(count)
        .find(|e| e[0] == wanted && e[1] == 0)
        .map(|e| e[3])
}

/// EPSG code of the CRS described by a GeoKeyDirectoryTag: the geographic
/// type of a geographic model, else the
/// ProjectedCSTypeGeoKey if it names one, else a UTM ProjectionGeoKey combined
/// with a GDA94 or WGS84 datum. None when the keys do not determine it.
fn epsg_from_geokeys(directory: &[u16]) -> Option<u32> {
    let key = |wanted: u16| geokey(directory, wanted);
    // A geographic model names its CRS in the GeographicTypeGeoKey (EPSG:4326
    // for WGS84 latitude / longitude, as Copernicus GLO-30 and SRTM are).
    if key(MODEL_TYPE) == Some(MODEL_GEOGRAPHIC) {
        return key(GEOGRAPHIC_TYPE)
            .filter(|&c| c != 0 && c != USER_DEFINED)
            .map(u32::from);
    }

    if let Some(code) = key(PROJECTED_CS_TYPE)
        && code != 0
        && code != USER_DEFINED
    {
        return Some(u32::from(code));
    }

    let (zone, south) = match key(PROJECTION)? {
        p @ 16001..=16060 => (u32::from(p - 16000), false),
        p @ 16101..=16160 => (u32::from(p - 16100), true),
        _ => return None,
    };
    let datum = match (key(GEODETIC_DATUM), key(GEOGRAPHIC_TYPE)) {
        (Some(6283), _) | (_, Some(4283)) => Datum::Gda94,
        (Some(6326), _) | (_, Some(4326)) => Datum::Wgs84,
        _ => return None,
    };
    match (datum, south) {
        // MGA zones are GDA94's UTM south zones; GDA94 has no north zones.
        (Datum::Gda94, true) => Some(28300 + zone),
        (Datum::Gda94, false) => None,
        (Datum::Wgs84, false) => Some(32600 + zone),
        (Datum::Wgs84, true) => Some(32700 + zone),
    }
}

enum Datum {
    Gda94,
    Wgs84,
}

/// Environment variable naming a DEM directory, searched after `--data-dir`.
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
const BUILT_IN_BYTES: [&[u8]; 3] = [
    include_bytes!("../data/ChrismasTerrain.tif"),
    include_bytes!("../data/ChrismasTerrain2.tif"),
    include_bytes!("../data/ChristmasGeo.tif"),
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
fn built_in_sanitised(i: usize, header: &Header, path: &Path) -> Result<Sanitised> {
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

fn built_in_index(name: &str) -> Option<usize> {
    BUILT_IN_DEMS.iter().position(|&n| n == name)
}

/// The tags of built-in DEM `i` (read from its TIFF) and its samples,
/// checked to be one float32 per cell; `path` is what errors report.
fn built_in(i: usize, path: &Path) -> Result<(Header, &'static [u8])> {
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
fn f32_samples(bytes: &[u8]) -> impl ExactSizeIterator<Item = f32> + '_ {
    bytes
        .as_chunks::<4>()
        .0
        .iter()
        .map(|&b| f32::from_le_bytes(b))
}

/// Where [`locate`] found a DEM.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DemSource {
    /// A file in one of the searched directories, or named by absolute path.
    File(PathBuf),
    /// The copy built into the binary under this name, one of
    /// [`BUILT_IN_DEMS`] (any other name fails to read).
    BuiltIn(&'static str),
}

impl DemSource {
    /// The path messages show for the DEM: the file's, or
    /// `built-in:<name>` for a built-in copy.
    pub fn path(&self) -> PathBuf {
        match self {
            DemSource::File(path) => path.clone(),
            DemSource::BuiltIn(name) => PathBuf::from(format!("built-in:{name}")),
        }
    }

    /// Read the DEM, as [`Dem::read`] does for a file; [`Dem::path`] is
    /// [`DemSource::path`].
    pub fn read(&self) -> Result<Dem> {
        match self {
            DemSource::File(path) => Dem::read(path),
            DemSource::BuiltIn(name) => {
                Dem::decode(self.built_in_bytes(name)?, self.path(), (*name).to_string())
            }
        }
    }

    /// The DEM's tags (size, georeferencing, CRS, NoData), without decoding
    /// its samples.
    pub fn header(&self) -> Result<Header> {
        let path = self.path();
        match self {
            DemSource::File(p) => open(BufReader::new(open_file(p)?), &path).map(|(_, h)| h),
            DemSource::BuiltIn(name) => {
                open(Cursor::new(self.built_in_bytes(name)?), &path).map(|(_, h)| h)
            }
        }
    }

    /// The cells of `window` as a DEM of their own (its tiepoint moved to
    /// the window's corner), decoding only the strips or tiles that meet it.
    pub fn read_window(&self, window: Window) -> Result<Dem> {
        let path = self.path();
        match self {
            DemSource::File(p) => {
                read_window(BufReader::new(open_file(p)?), &path, file_name(p), window)
            }
            DemSource::BuiltIn(name) => {
                let (header, samples) = self.built_in(name)?;
                check_window(&header, window, &path)?;
                let nodata = header.nodata.map(|n| n as f32);
                let mut raw = Vec::with_capacity(window.columns * window.rows);
                for row in window.row0..window.row0 + window.rows {
                    let first = row * header.columns + window.col0;
                    let line = &samples[4 * first..4 * (first + window.columns)];
                    raw.extend(f32_samples(line).map(|s| {
                        if Some(s) == nodata {
                            f64::NAN
                        } else {
                            f64::from(s)
                        }
                    }));
                }
                Ok(window_dem(
                    &header,
                    window,
                    &raw,
                    &path,
                    (*name).to_string(),
                ))
            }
        }
    }

    /// The DEM's samples as stored, before sanitising (NoData and negative
    /// heights as they are): little-endian bytes of the file's sample type,
    /// row-major from the first row. The same decoding and checks as
    /// [`DemSource::read`]; for comparing a DEM's content with a recorded
    /// checksum.
    pub fn raw_sample_bytes(&self) -> Result<Vec<u8>> {
        let path = self.path();
        let raw = match self {
            DemSource::File(p) => Raw::decode(&read_file(p)?, &path)?,
            // The samples build.rs decoded: what tests/data.rs checks against
            // GDAL's checksums.
            DemSource::BuiltIn(name) => return Ok(self.built_in(name)?.1.to_vec()),
        };
        let cells = raw.header.columns.checked_mul(raw.header.rows);
        let fail = |reason: String| Error::Dem {
            path: path.clone(),
            reason,
        };
        let (bytes, samples) = le_bytes(raw.image).map_err(fail)?;
        if Some(samples) != cells {
            return Err(fail(format!(
                "decoded {samples} samples for a {} x {} raster",
                raw.header.columns, raw.header.rows
            )));
        }
        Ok(bytes)
    }

    /// The tags of built-in copy `name` and its samples.
    fn built_in(&self, name: &str) -> Result<(Header, &'static [u8])> {
        built_in(self.built_in_index(name)?, &self.path())
    }

    /// The bytes of built-in copy `name`; an error for a name that is not
    /// one of [`BUILT_IN_DEMS`] (which [`locate`] never returns).
    fn built_in_bytes(&self, name: &str) -> Result<&'static [u8]> {
        Ok(BUILT_IN_BYTES[self.built_in_index(name)?])
    }

    /// The index of built-in copy `name` in [`BUILT_IN_DEMS`].
    fn built_in_index(&self, name: &str) -> Result<usize> {
        built_in_index(name).ok_or_else(|| Error::Dem {
            path: self.path(),
            reason: format!(
                "no DEM of that name is built into the binary (only {})",
                BUILT_IN_DEMS.join(", ")
            ),
        })
    }
}

/// Find DEM file `name`: in `data_dir` (the `--data-dir` flag), then
/// `$NMOPSO_DATA_DIR`, then `scenario_dir` (the scenario file's directory),
/// then `./data`; the first directory holding a file of that name wins. If none
/// does and `name` is one of [`BUILT_IN_DEMS`], the copy built into the binary.
/// An absolute `name` is used as is if it exists (no directory and no built-in
/// copy is tried).
///
/// Errors: [`Error::DemNotFound`] listing every path tried and, for a relative
/// name, the built-in copies.
pub fn locate(
    name: &str,
    data_dir: Option<&Path>,
    scenario_dir: Option<&Path>,
) -> Result<DemSource> {
    let env_dir = std::env::var_os(DATA_DIR_ENV).filter(|v| !v.is_empty());
    locate_with_env(
        name,
        data_dir,
        env_dir.as_deref().map(Path::new),
        scenario_dir,
    )
}

/// [`locate`] with the `$NMOPSO_DATA_DIR` value passed in, so it can be tested
/// without touching the process environment.
pub fn locate_with_env(
    name: &str,
    data_dir: Option<&Path>,
    env_dir: Option<&Path>,
    scenario_dir: Option<&Path>,
) -> Result<DemSource> {
    let file = Path::new(name);
    if file.is_absolute() {
        return if file.is_file() {
            Ok(DemSource::File(file.to_path_buf()))
        } else {
            Err(Error::DemNotFound {
                name: name.to_string(),
                searched: vec![file.to_path_buf()],
                built_in: Vec::new(),
            })
        };
    }
    let candidates: Vec<PathBuf> = [data_dir, env_dir, scenario_dir, Some(Path::new("./data"))]
        .into_iter()
        .flatten()
        .map(|dir| dir.join(file))
        .collect();
    if let Some(found) = candidates.iter().find(|p| p.is_file()) {
        return Ok(DemSource::File(found.clone()));
    }
    if let Some(&built_in) = BUILT_IN_DEMS.iter().find(|&&n| n == name) {
        return Ok(DemSource::BuiltIn(built_in));
    }
    Err(Error::DemNotFound {
        name: name.to_string(),
        searched: candidates,
        built_in: BUILT_IN_DEMS.to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_float32_loop_sanitises_as_the_general_one() {
        let nodata = -3.402_823e38_f32;
        let samples = [
            12.5,
            nodata,
            f32::NAN,
            -2.25,
            -0.0,
            0.0,
            358.45,
            1e-40,
            48.92,
            -1.0e30,
        ];
        let fast = sanitise_f32(samples.to_vec(), Some(nodata));
        let general = sanitise(samples.iter().map(|&s| (f64::from(s), s == nodata)));
        let bits = |h: &[f32]| h.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&fast.heights), bits(&general.heights));
        // By hand: NoData and NaN are 2 cells; the range is over the rest,
        // the negatives included; they become 0 like the missing cells.
        assert_eq!((fast.nodata_cells, general.nodata_cells), (2, 2));
        assert_eq!(
            (fast.min_height, fast.max_height),
            (-1.0e30_f32 as f64, 358.45_f32 as f64)
        );
        assert_eq!(
            (fast.min_height, fast.max_height),
            (general.min_height, general.max_height)
        );
        assert_eq!(bits(&fast.heights[..4]), bits(&[12.5, 0.0, 0.0, 0.0]));
        // Nothing valid: a range of 0 .. 0 in both.
        let empty = sanitise_f32(vec![f32::NAN, nodata], Some(nodata));
        assert_eq!(
            (empty.min_height, empty.max_height, empty.nodata_cells),
            (0.0, 0.0, 2)
        );
    }

    /// A built-in DEM read whole borrows its heights from the binary (no
    /// copy), on x86_64 where the alignment is always right. That they
    /// equal the TIFF's decoded at run time is `tests/data.rs`'s check.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn a_built_in_dem_read_whole_borrows_its_heights() {
        for name in BUILT_IN_DEMS {
            let dem = DemSource::BuiltIn(name).read().unwrap();
            assert!(matches!(dem.heights, Cow::Borrowed(_)), "{name}");
            let window = Window {
                col0: 1,
                row0: 2,
                columns: 3,
                rows: 4,
            };
            let part = DemSource::BuiltIn(name).read_window(window).unwrap();
            assert!(matches!(part.heights, Cow::Owned(_)), "{name}");
        }
    }

    /// `grid_index` is the plain formula its doc gives, for every kind of
    /// coordinate: in range, outside, halves, huge, infinite and NaN.
    #[test]
    fn grid_index_is_round_clamp_subtract() {
        let reference = |v: f64, n: usize| ((v + 0.5) as usize).min(n).max(1) - 1;
        let mut values = vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            -0.0,
            0.0,
            0.49999999999999994,
            0.5,
            1.5,
            2.5,
            4503599627370497.0,
            1e300,
        ];
        let mut rng = crate::optim::stream(7, 0, 0);
        for _ in 0..20_000 {
            // Values over -10..1100, halves included.
            let v: f64 = rand::Rng::random_range(&mut rng, -10.0..1100.0);
            values.extend([v, (2.0 * v).round() / 2.0]);
        }
        for n in [0, 1, 2, 879, 1045] {
            for &v in &values {
                assert_eq!(grid_index(v, n), reference(v, n), "{v} {n}");
            }
        }
    }
}
