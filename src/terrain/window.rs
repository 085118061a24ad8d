//! Reading a window of a GeoTIFF: only the strips or tiles that meet it are
//! decoded, each straight into the window's float32 heights and sanitised
//! there (no float64 copy of the cells, no second buffer), the NoData count
//! and the raw range kept as running statistics merged chunk by chunk. A
//! large window is decoded in bands of chunk rows on the rayon pool, each
//! band by a decoder of its own; the bands write disjoint rows and their
//! statistics merge exactly (a count, a minimum and a maximum), so the
//! result is the same whatever the thread count.

use std::io::{Read, Seek};
use std::ops::Range;
use std::path::Path;
use std::sync::Arc;

use rayon::prelude::*;
use tiff::decoder::{Decoder, DecodingResult};

use super::Dem;
use super::geotiff::{Header, Window, describe, open};
use super::{deflate, lzw};
use crate::{Error, Result};

/// Windows of fewer cells are decoded on the calling thread alone: a
/// second decoder would cost more than it saves.
const PARALLEL_CELLS: usize = 1 << 20;

/// The NoData count and the raw range (min, max over the cells that are
/// neither NoData nor NaN, below 0 included) of the cells sanitised so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Stats {
    pub(super) nodata_cells: usize,
    pub(super) min: f64,
    pub(super) max: f64,
}

impl Stats {
    /// No cell yet.
    pub(super) const EMPTY: Stats = Stats {
        nodata_cells: 0,
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
    };

    fn merge(self, other: Stats) -> Stats {
        Stats {
            nodata_cells: self.nodata_cells + other.nodata_cells,
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The raw range; 0.0 for both when no cell had a height.
    pub(super) fn range(self) -> (f64, f64) {
        if self.min > self.max {
            (0.0, 0.0)
        } else {
            (self.min, self.max)
        }
    }
}

/// Sanitise float32 samples `src` into `dst` (same length): NoData
/// (compared in float32, the samples' own type) and NaN count as NoData and
/// become 0.0, as does every height below 0; the range is over the raw
/// values, compared in float32 (exact: widening keeps the order).
pub(super) fn put_f32(src: &[f32], dst: &mut [f32], nodata: Option<f32>, stats: &mut Stats) {
    // In eight lanes, without branches: a cell is NoData when NaN or equal
    // to `nodata` (NaN when there is none, equal to nothing); the count
    // fits u32 (at most MAX_CELLS cells).
    const LANES: usize = 8;
    let nd = nodata.unwrap_or(f32::NAN);
    let n = src.len().min(dst.len());
    let (src, dst) = (&src[..n], &mut dst[..n]);
    let (mut min, mut max) = ([f32::INFINITY; LANES], [f32::NEG_INFINITY; LANES]);
    let mut missing = [0u32; LANES];
    #[inline(always)]
    fn one(v: f32, nd: f32, d: &mut f32, min: &mut f32, max: &mut f32, missing: &mut u32) {
        let gap = v.is_nan() | (v == nd);
        *missing += u32::from(gap);
        *min = if !gap & (v < *min) { v } else { *min };
        *max = if !gap & (v > *max) { v } else { *max };
        *d = if gap | (v < 0.0) { 0.0 } else { v };
    }
    let mut s = src.chunks_exact(LANES);
    let mut d = dst.chunks_exact_mut(LANES);
    for (s, d) in s.by_ref().zip(d.by_ref()) {
        for k in 0..LANES {
            one(
                s[k],
                nd,
                &mut d[k],
                &mut min[k],
                &mut max[k],
                &mut missing[k],
            );
        }
    }
    for (&v, d) in s.remainder().iter().zip(d.into_remainder()) {
        one(v, nd, d, &mut min[0], &mut max[0], &mut missing[0]);
    }
    *stats = stats.merge(Stats {
        nodata_cells: missing.iter().map(|&m| m as usize).sum(),
        min: f64::from(min.into_iter().fold(f32::INFINITY, f32::min)),
        max: f64::from(max.into_iter().fold(f32::NEG_INFINITY, f32::max)),
    });
}

/// [`put_f32`] for samples of another type, seen as float64 (exact for
/// every integer type a DEM stores), NoData compared in float64.
fn put_f64(
    src: impl Iterator<Item = f64>,
    dst: &mut [f32],
    nodata: Option<f64>,
    stats: &mut Stats,
) {
    let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut missing = 0;
    for (d, value) in dst.iter_mut().zip(src) {
        if value.is_nan() || Some(value) == nodata {
            missing += 1;
            *d = 0.0;
            continue;
        }
        min = min.min(value);
        max = max.max(value);
        *d = if value < 0.0 { 0.0 } else { value as f32 };
    }
    *stats = stats.merge(Stats {
        nodata_cells: missing,
        min,
        max,
    });
}

/// How one decoded chunk lies over a band of the window.
struct Place {
    /// The chunk's index, and its first column and row in the raster.
    index: u32,
    x0: usize,
    y0: usize,
    /// Its cells (edge chunks are smaller) and samples a decoded row.
    data_w: usize,
    data_h: usize,
    stride: usize,
    /// The window, and the raster rows of the band being filled.
    window: Window,
    band: Range<usize>,
}

impl Place {
    /// Copy the chunk's `values` that fall in the window into `out` (the
    /// band's heights, row-major), each row through `put`.
    fn rows<T>(
        &self,
        values: &[T],
        out: &mut [f32],
        mut put: impl FnMut(&[T], &mut [f32]),
    ) -> std::result::Result<(), String> {
        let w = self.window;
        if values.len() < self.stride * self.data_h {
            return Err(format!(
                "chunk {} decoded {} samples for {} x {} cells",
                self.index,
                values.len(),
                self.data_w,
                self.data_h
            ));
        }
        let from = self.x0.max(w.col0);
        let to = (self.x0 + self.data_w).min(w.col0 + w.columns);
        for y in self.y0.max(self.band.start)..(self.y0 + self.data_h).min(self.band.end) {
            let src = &values[(y - self.y0) * self.stride + (from - self.x0)..][..to - from];
            let start = (y - self.band.start) * w.columns + (from - w.col0);
            put(src, &mut out[start..start + src.len()]);
        }
        Ok(())
    }
}

/// Sanitise decoded chunk `image` into `out` as `place` lays it.
fn put_chunk(
    image: DecodingResult,
    place: &Place,
    nodata: Option<f64>,
    out: &mut [f32],
    stats: &mut Stats,
) -> std::result::Result<(), String> {
    macro_rules! wide {
        ($v:expr) => {
            place.rows(&$v, out, |s, d| {
                put_f64(s.iter().map(|&x| f64::from(x)), d, nodata, stats)
            })
        };
    }
    match image {
        DecodingResult::F32(v) => {
            let nd = nodata.map(|n| n as f32);
            place.rows(&v, out, |s, d| put_f32(s, d, nd, stats))
        }
        DecodingResult::F64(v) => {
            place.rows(&v, out, |s, d| put_f64(s.iter().copied(), d, nodata, stats))
        }
        DecodingResult::I16(v) => wide!(v),
        DecodingResult::U16(v) => wide!(v),
        DecodingResult::I8(v) => wide!(v),
        DecodingResult::U8(v) => wide!(v),
        DecodingResult::I32(v) => wide!(v),
        DecodingResult::U32(v) => wide!(v),
        // Beyond 2^53 these could alias; no DEM stores such heights.
        DecodingResult::I64(v) => place.rows(&v, out, |s, d| {
            put_f64(s.iter().map(|&x| x as f64), d, nodata, stats)
        }),
        DecodingResult::U64(v) => place.rows(&v, out, |s, d| {
            put_f64(s.iter().map(|&x| x as f64), d, nodata, stats)
        }),
        DecodingResult::F16(_) => Err("16-bit float samples are not supported".into()),
    }
}

/// The decoder's chunk layout: chunk size, chunks across, LZW or not.
struct Chunks {
    width: usize,
    height: usize,
    across: usize,
    lzw: bool,
    /// Float32 deflate, decoded by [`deflate`].
    deflate: bool,
}

impl Chunks {
    fn of<R: Read + Seek>(
        decoder: &mut Decoder<R>,
        header: &Header,
    ) -> std::result::Result<Chunks, String> {
        let (cw, ch) = decoder.chunk_dimensions();
        let (width, height) = (cw as usize, ch as usize);
        if width == 0 || height == 0 {
            return Err("has chunks of zero size".into());
        }
        Ok(Chunks {
            width,
            height,
            across: header.columns.div_ceil(width),
            lzw: lzw::is_lzw(decoder),
            deflate: deflate::is_float_deflate(decoder),
        })
    }
}

/// Decode the chunks over raster rows `band` of `window` into `out` (the
/// band's heights), returning their statistics.
fn decode_band<R: Read + Seek>(
    decoder: &mut Decoder<R>,
    header: &Header,
    chunks: &Chunks,
    window: Window,
    band: Range<usize>,
    out: &mut [f32],
) -> std::result::Result<Stats, String> {
    let (cw, ch) = (chunks.width, chunks.height);
    let mut stats = Stats::EMPTY;
    for cy in band.start / ch..=(band.end - 1) / ch {
        for cx in window.col0 / cw..=(window.col0 + window.columns - 1) / cw {
            let index = u32::try_from(cy * chunks.across + cx)
                .map_err(|_| "has too many chunks".to_string())?;
            let image = if chunks.lzw {
                lzw::read_chunk(decoder, index)?
            } else if chunks.deflate {
                deflate::read_chunk(decoder, index)?
            } else {
                decoder.read_chunk(index).map_err(describe)?
            };
            let (x0, y0) = (cx * cw, cy * ch);
            let data_w = cw.min(header.columns - x0);
            let data_h = ch.min(header.rows - y0);
            // The chunk's row length: edge tiles may be decoded padded or not.
            let len = image_len(&image);
            let stride = if len >= cw * data_h && len.is_multiple_of(cw) {
                cw
            } else {
                data_w
            };
            let place = Place {
                index,
                x0,
                y0,
                data_w,
                data_h,
                stride,
                window,
                band: band.clone(),
            };
            put_chunk(image, &place, header.nodata, out, &mut stats)?;
        }
    }
    Ok(stats)
}

/// Samples in a decoded chunk.
fn image_len(image: &DecodingResult) -> usize {
    match image {
        DecodingResult::F32(v) => v.len(),
        DecodingResult::F64(v) => v.len(),
        DecodingResult::I16(v) => v.len(),
        DecodingResult::U16(v) => v.len(),
        DecodingResult::I8(v) => v.len(),
        DecodingResult::U8(v) => v.len(),
        DecodingResult::I32(v) => v.len(),
        DecodingResult::U32(v) => v.len(),
        DecodingResult::I64(v) => v.len(),
        DecodingResult::U64(v) => v.len(),
        DecodingResult::F16(v) => v.len(),
    }
}

/// The window's rows cut into at most `parts` bands at chunk-row
/// boundaries, in order: raster rows and the band's slice of `heights`.
fn bands(
    window: Window,
    chunk_rows: usize,
    parts: usize,
    heights: &mut [f32],
) -> Vec<(Range<usize>, &mut [f32])> {
    let end = window.row0 + window.rows;
    let first = window.row0 / chunk_rows;
    let count = (end - 1) / chunk_rows - first + 1;
    let per = count.div_ceil(parts.max(1));
    let mut out = Vec::with_capacity(parts);
    let mut rest = heights;
    let mut row = window.row0;
    while row < end {
        let next = ((row / chunk_rows + per) * chunk_rows).min(end);
        let (band, tail) = rest.split_at_mut((next - row) * window.columns);
        out.push((row..next, band));
        rest = tail;
        row = next;
    }
    out
}

/// The cells of `window` (inside the raster) as a [`Dem`] of their own,
/// decoding only the strips or tiles that meet it: a window of a large
/// tiled DEM costs memory for the window and a chunk a thread, not for the
/// raster. `reader` opens the file (once more for each band decoded on
/// another thread); `path` is what errors report.
pub(super) fn read_window<R, F>(reader: F, path: &Path, name: String, window: Window) -> Result<Dem>
where
    R: Read + Seek,
    F: Fn() -> Result<R> + Sync,
{
    let fail = |reason: String| Error::Dem {
        path: path.to_path_buf(),
        reason,
    };
    let (mut decoder, header) = open(reader()?, path)?;
    check_window(&header, window, path)?;
    let chunks = Chunks::of(&mut decoder, &header).map_err(fail)?;
    let mut heights = vec![0.0f32; window.columns * window.rows];
    let parts = if window.columns * window.rows >= PARALLEL_CELLS {
        4 * rayon::current_num_threads()
    } else {
        1
    };
    let stats = {
        let mut bands = bands(window, chunks.height, parts, &mut heights);
        if let [(band, out)] = bands.as_mut_slice() {
            decode_band(&mut decoder, &header, &chunks, window, band.clone(), out).map_err(fail)?
        } else {
            drop(decoder);
            let results: Vec<Result<Stats>> = bands
                .into_par_iter()
                .map(|(band, out)| {
                    let (mut decoder, _) = open(reader()?, path)?;
                    decode_band(&mut decoder, &header, &chunks, window, band, out).map_err(fail)
                })
                .collect();
            // The first failing band's error, as a sequential read reports it.
            let mut stats = Stats::EMPTY;
            for r in results {
                stats = stats.merge(r?);
            }
            stats
        }
    };
    Ok(window_dem(&header, window, heights, stats, path, name))
}

/// An error unless `window` is a non-empty rectangle inside `header`'s raster.
pub(super) fn check_window(header: &Header, window: Window, path: &Path) -> Result<()> {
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

/// The DEM of `window`'s sanitised `heights` (row-major) and their
/// `stats`, its tiepoint moved to the window's corner.
pub(super) fn window_dem(
    header: &Header,
    window: Window,
    heights: Vec<f32>,
    stats: Stats,
    path: &Path,
    name: String,
) -> Dem {
    let [sx, sy] = header.pixel_scale;
    let [e0, n0] = header.tiepoint;
    let (min_height, max_height) = stats.range();
    Dem {
        columns: window.columns,
        rows: window.rows,
        heights: heights.into(),
        pixel_scale: header.pixel_scale,
        tiepoint: [e0 + window.col0 as f64 * sx, n0 - window.row0 as f64 * sy],
        epsg: header.epsg,
        geographic: header.geographic,
        nodata: header.nodata,
        georeferenced: header.georeferenced,
        nodata_cells: stats.nodata_cells,
        min_height,
        max_height,
        path: path.to_path_buf(),
        name,
        pyramid: Arc::default(),
    }
}
