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
use std::io::{BufReader, Cursor};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use crate::clearance::{self, BandCheck, Cells, GroundStep, Pyramid, SegmentClearance};
use crate::{Error, Result};

mod builtin;
pub mod cache;
mod deflate;
mod geotiff;
mod lzw;
mod sanitise;
mod window;
pub mod write;
use builtin::{
    BUILT_IN_BYTES, built_in, built_in_index, built_in_of, built_in_sanitised, f32_samples,
};
pub use builtin::{BUILT_IN_DEMS, DATA_DIR_ENV, built_in_dem};
pub use geotiff::{Header, MAX_CELLS, Window};
use geotiff::{Plain, Raw, file_name, le_bytes, open, open_file, read_file, sanitise_image};
use sanitise::Sanitised;
use window::{Stats, check_window, put_f32, read_window, window_dem};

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
    /// False for a plain heightmap (read only by [`DemSource::read_grid`]):
    /// pixel scale 1 x 1, pixel units.
    georeferenced: bool,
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
        Dem::decode(&bytes, path.to_path_buf(), file_name(path), Plain::Refuse)
    }

    /// Decode GeoTIFF `bytes`; `path` is what errors and [`Dem::path`] report,
    /// `name` what [`Dem::name`] does.
    fn decode(bytes: &[u8], path: PathBuf, name: String, plain: Plain) -> Result<Dem> {
        // Bytes that are one of the built-in DEMs (a built-in copy, or its
        // file in a checkout's data/) have their samples decoded already.
        if let Some(i) = built_in_of(bytes) {
            let (header, _) = built_in(i, &path)?;
            let sanitised = built_in_sanitised(i, &header, &path)?;
            return Dem::assemble(header, sanitised, path, name);
        }
        let raw = Raw::decode(bytes, &path, plain)?;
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
            georeferenced: header.georeferenced,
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
            georeferenced: true,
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

    /// The sanitised heights, taken out of the DEM: no copy for a DEM read
    /// from a file (a built-in DEM read whole lends its heights from the
    /// binary, and gives a copy).
    pub fn into_heights(self) -> Vec<f32> {
        self.heights.into_owned()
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

    /// Whether the file had georeferencing (ModelPixelScaleTag and
    /// ModelTiepointTag); false only for a plain heightmap read by
    /// [`DemSource::read_grid`], whose cells are pixels, not metres.
    pub fn georeferenced(&self) -> bool {
        self.georeferenced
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

/// Environment variable naming a DEM directory, searched after `--data-dir`.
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
        cache::dem(self, cache::Part::Whole, || self.read_uncached())
    }

    fn read_uncached(&self) -> Result<Dem> {
        match self {
            DemSource::File(path) => Dem::read(path),
            DemSource::BuiltIn(name) => Dem::decode(
                self.built_in_bytes(name)?,
                self.path(),
                (*name).to_string(),
                Plain::Refuse,
            ),
        }
    }

    /// [`DemSource::read`] for the `grid` frame, which also reads a plain
    /// heightmap TIFF (no georeferencing) in pixel units: see
    /// [`Dem::georeferenced`].
    pub fn read_grid(&self) -> Result<Dem> {
        cache::dem(self, cache::Part::Grid, || self.read_grid_uncached())
    }

    fn read_grid_uncached(&self) -> Result<Dem> {
        match self {
            DemSource::File(path) => Dem::decode(
                &read_file(path)?,
                path.clone(),
                file_name(path),
                Plain::Accept,
            ),
            DemSource::BuiltIn(_) => self.read_uncached(),
        }
    }

    /// The DEM's tags (size, georeferencing, CRS, NoData), without decoding
    /// its samples.
    pub fn header(&self) -> Result<Header> {
        cache::header(self, || self.header_uncached())
    }

    fn header_uncached(&self) -> Result<Header> {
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
        cache::dem(self, cache::Part::Window(window), || {
            self.read_window_uncached(window)
        })
    }

    fn read_window_uncached(&self, window: Window) -> Result<Dem> {
        let path = self.path();
        match self {
            DemSource::File(p) => match same_as_built_in(p)? {
                Some(i) => built_in_window(i, window, path, file_name(p)),
                None => read_window(
                    || Ok(BufReader::new(open_file(p)?)),
                    &path,
                    file_name(p),
                    window,
                ),
            },
            DemSource::BuiltIn(name) => built_in_window(
                self.built_in_index(name)?,
                window,
                path,
                (*name).to_string(),
            ),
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
            DemSource::File(p) => Raw::decode(&read_file(p)?, &path, Plain::Refuse)?,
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

/// Which built-in DEM file `path` is byte for byte (the copies in a
/// checkout's `data/`), if any: only a file of a built-in's exact length is
/// read and compared, so any other DEM, however large, is not read here.
fn same_as_built_in(path: &Path) -> Result<Option<usize>> {
    let len = std::fs::metadata(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if !BUILT_IN_BYTES
        .iter()
        .any(|b| u64::try_from(b.len()) == Ok(len.len()))
    {
        return Ok(None);
    }
    Ok(built_in_of(&read_file(path)?))
}

/// The cells of `window` of built-in DEM `i`, from the samples `build.rs`
/// decoded (sanitised here, as a file's window is); `path` and `name` are
/// what the DEM reports.
fn built_in_window(i: usize, window: Window, path: PathBuf, name: String) -> Result<Dem> {
    let (header, samples) = built_in(i, &path)?;
    check_window(&header, window, &path)?;
    let nodata = header.nodata.map(|n| n as f32);
    let mut heights = vec![0.0f32; window.columns * window.rows];
    let mut stats = Stats::EMPTY;
    let mut line = vec![0.0f32; window.columns];
    for (k, out) in heights.chunks_exact_mut(window.columns).enumerate() {
        let first = (window.row0 + k) * header.columns + window.col0;
        let bytes = &samples[4 * first..4 * (first + window.columns)];
        for (l, s) in line.iter_mut().zip(f32_samples(bytes)) {
            *l = s;
        }
        put_f32(&line, out, nodata, &mut stats);
    }
    Ok(window_dem(&header, window, heights, stats, &path, name))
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
    // Anything there but a directory is the DEM: a device or FIFO is then
    // refused by name when it is read, not reported as missing.
    let found = |p: &Path| std::fs::metadata(p).is_ok_and(|m| !m.is_dir());
    if file.is_absolute() {
        return if found(file) {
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
    if let Some(found) = candidates.iter().find(|p| found(p)) {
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
mod tests;
