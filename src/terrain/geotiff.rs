//! Reading a single-band GeoTIFF: the header and its GeoKeys (EPSG code,
//! NoData, tiepoint, pixel scale), the whole raster or a window of its strips
//! or tiles, within the decoder's limits, every failure one line naming the
//! file.

use std::io::{Cursor, Read, Seek};
use std::path::Path;

use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::tags::Tag;
use tiff::{ColorType, TiffError, TiffFormatError};

use super::lzw;
use super::sanitise;
use super::sanitise::{Sanitised, sanitise_f32};
use crate::input::Kind;
use crate::{Error, Result};

/// What a GeoTIFF holds before sanitising: its tags and its samples as the
/// decoder returns them.
pub(super) struct Raw {
    pub(super) header: Header,
    pub(super) image: DecodingResult,
}

impl Raw {
    /// Decode GeoTIFF `bytes`, checking that they hold a georeferenced
    /// single-band raster; `path` is what errors report.
    pub(super) fn decode(bytes: &[u8], path: &Path, plain: Plain) -> Result<Raw> {
        let (mut decoder, header) = open_with(Cursor::new(bytes), path, plain)?;
        let fail = |reason: String| Error::Dem {
            path: path.to_path_buf(),
            reason,
        };
        let image = if lzw::is_lzw(&mut decoder) {
            lzw::read_image(&mut decoder, header.columns, header.rows).map_err(fail)?
        } else {
            decoder.read_image().map_err(|e| fail(describe(e)))?
        };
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
    /// False for a plain heightmap (no ModelPixelScaleTag nor
    /// ModelTiepointTag), read only where `Plain::Accept` allows it: its
    /// pixel scale is then 1 x 1 and its tiepoint (0, 0), pixel units.
    pub georeferenced: bool,
}

/// Whether a TIFF without georeferencing is read (as a heightmap in pixel
/// units: the `grid` frame) or refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plain {
    Accept,
    Refuse,
}

/// A rectangle of raster cells: 0-based first column and row, and its size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Window {
    pub col0: usize,
    pub row0: usize,
    pub columns: usize,
    pub rows: usize,
}

/// Open a GeoTIFF and read its tags, checking that it holds a georeferenced
/// single-band raster; `path` is what errors report.
pub(super) fn open<R: Read + Seek>(reader: R, path: &Path) -> Result<(Decoder<R>, Header)> {
    open_with(reader, path, Plain::Refuse)
}

/// [`open`], reading a TIFF without georeferencing as `plain` says.
pub(super) fn open_with<R: Read + Seek>(
    reader: R,
    path: &Path,
    plain: Plain,
) -> Result<(Decoder<R>, Header)> {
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
    check_layout(&mut decoder).map_err(fail)?;
    let (georeferenced, pixel_scale, tiepoint) =
        georeferencing(&mut decoder, plain).map_err(fail)?;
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
        georeferenced,
    };
    Ok((decoder, header))
}

/// One band of grey heights, BlackIsZero: what a DEM's samples must be.
fn check_layout<R: Read + Seek>(decoder: &mut Decoder<R>) -> Result<(), String> {
    let bands: u64 = decoder
        .find_tag_unsigned(Tag::SamplesPerPixel)
        .map_err(describe)?
        .unwrap_or(1);
    if bands != 1 {
        return Err(format!("has {bands} bands; a DEM must have exactly one"));
    }
    match decoder.colortype().map_err(describe)? {
        ColorType::Gray(_) => {}
        other => {
            return Err(format!(
                "colour type {other:?} is not a single band of heights"
            ));
        }
    }
    // The tiff crate inverts WhiteIsZero samples, which would turn heights
    // upside down.
    if decoder
        .find_tag_unsigned::<u16>(Tag::PhotometricInterpretation)
        .map_err(describe)?
        == Some(0)
    {
        return Err("PhotometricInterpretation is WhiteIsZero; a DEM must be BlackIsZero".into());
    }
    Ok(())
}

/// Whether the file is georeferenced, and its pixel scale and the corner's
/// coordinates (a plain heightmap accepted in pixel units: scale 1, corner
/// at the origin).
fn georeferencing<R: Read + Seek>(
    decoder: &mut Decoder<R>,
    plain: Plain,
) -> Result<(bool, [f64; 2], [f64; 2]), String> {
    let absent = |decoder: &mut Decoder<R>, tag: Tag| matches!(decoder.find_tag(tag), Ok(None));
    let georeferenced = !(absent(decoder, Tag::ModelPixelScaleTag)
        && absent(decoder, Tag::ModelTiepointTag)
        && absent(decoder, Tag::ModelTransformationTag));
    let (pixel_scale, tiepoint) = match (georeferenced, plain) {
        (true, _) => {
            let pixel_scale = read_pixel_scale(decoder)?;
            (pixel_scale, read_tiepoint(decoder, pixel_scale)?)
        }
        (false, Plain::Accept) => ([1.0, 1.0], [0.0, 0.0]),
        (false, Plain::Refuse) => {
            return Err(
                "is not georeferenced (no ModelPixelScaleTag nor ModelTiepointTag): a plain \
                 heightmap is read only in the `grid` frame, in pixel units; the `map` and \
                 `geo` frames need its cells in metres"
                    .into(),
            );
        }
    };
    Ok((georeferenced, pixel_scale, tiepoint))
}

/// The whole of file `path`, at most [`Kind::Dem`]'s cap, once its header
/// has been read (so `/dev/zero` or a file that is not a TIFF is refused
/// before it is read whole). Reading it all first separates "cannot read"
/// ([`Error::Read`]) from "read but malformed": afterwards any I/O error
/// from the decoder can only mean the bytes ran out.
pub(super) fn read_file(path: &Path) -> Result<Vec<u8>> {
    open_with(
        std::io::BufReader::new(open_file(path)?),
        path,
        Plain::Accept,
    )?;
    crate::input::read_bytes(path, Kind::Dem).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Open file `path` for reading (a FIFO is refused: it would block).
pub(super) fn open_file(path: &Path) -> Result<std::fs::File> {
    crate::input::open(path, Kind::Dem).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// The last component of `path`, as text.
pub(super) fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Little-endian bytes of decoded samples, in their own type, and how many
/// samples there are.
pub(super) fn le_bytes(image: DecodingResult) -> Result<(Vec<u8>, usize), String> {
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
pub(super) fn describe(err: TiffError) -> String {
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
pub(super) fn sanitise_image(
    image: DecodingResult,
    nodata: Option<f64>,
) -> Result<Sanitised, String> {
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
pub(super) const PROJECTED_CS_TYPE: u16 = 3072;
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
