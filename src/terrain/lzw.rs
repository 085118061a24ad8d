//! LZW-compressed strips and tiles, decoded here rather than by the tiff
//! crate. tiff 0.11.3's `LZWReader` turns weezl's (>= 0.1.10) `NoProgress`
//! status into "unexpected end of file" even when that call did hand out
//! bytes: it happens when the decoder holds more decoded bytes than the
//! caller's read asked for, which the crate's small reads (one row of a
//! predictor-2 chunk, one 16 x 16 tile) run into on files GDAL writes. Here
//! each chunk is decoded in one call into a buffer of its full size, as
//! libtiff does (stopping there, whether or not an end code follows), and
//! the predictor (2: horizontal differencing, 3: floating point) undone.

use std::io::{Read, Seek, SeekFrom};

use tiff::decoder::{ChunkType, Decoder, DecodingResult};
use tiff::tags::{ByteOrder, Tag};

const LZW: u16 = 5;

/// Whether the decoder's image is LZW-compressed.
pub(super) fn is_lzw<R: Read + Seek>(decoder: &mut Decoder<R>) -> bool {
    decoder
        .find_tag_unsigned::<u16>(Tag::Compression)
        .ok()
        .flatten()
        == Some(LZW)
}

/// The sample type: bytes a sample, and SampleFormat (1 unsigned, 2 signed,
/// 3 floating point).
pub(super) fn sample_type<R: Read + Seek>(
    decoder: &mut Decoder<R>,
) -> Result<(usize, u16), String> {
    let bits: u16 = decoder
        .find_tag_unsigned(Tag::BitsPerSample)
        .map_err(|e| e.to_string())?
        .unwrap_or(1);
    let format: u16 = decoder
        .find_tag_unsigned(Tag::SampleFormat)
        .map_err(|e| e.to_string())?
        .unwrap_or(1);
    match (bits, format) {
        (8 | 16 | 32 | 64, 1 | 2) | (32 | 64, 3) => Ok((usize::from(bits / 8), format)),
        _ => Err(format!(
            "{bits}-bit samples of SampleFormat {format} are not supported"
        )),
    }
}

/// Chunk `index`'s compressed bytes as stored, with the samples a decoded
/// row holds and its rows (a tile's full, padded size; a strip's rows) and
/// the bytes it decodes to, for samples of `bytes` bytes; `what` names the
/// compression in errors.
pub(super) fn compressed<R: Read + Seek>(
    decoder: &mut Decoder<R>,
    index: u32,
    bytes: usize,
    what: &str,
) -> Result<(Vec<u8>, usize, usize, usize), String> {
    let (width, data_rows) = match decoder.get_chunk_type() {
        ChunkType::Tile => decoder.chunk_dimensions(),
        ChunkType::Strip => {
            let (w, _) = decoder.dimensions().map_err(|e| e.to_string())?;
            (w, decoder.chunk_data_dimensions(index).1)
        }
    };
    let (width, rows) = (width as usize, data_rows as usize);
    let (offsets, counts) = match decoder.get_chunk_type() {
        ChunkType::Tile => (Tag::TileOffsets, Tag::TileByteCounts),
        ChunkType::Strip => (Tag::StripOffsets, Tag::StripByteCounts),
    };
    let at = |decoder: &mut Decoder<R>, tag: Tag| -> Result<u64, String> {
        decoder
            .get_tag(tag)
            .and_then(|v| v.into_u64_vec())
            .map_err(|e| e.to_string())?
            .get(index as usize)
            .copied()
            .ok_or_else(|| format!("no {tag:?} entry for chunk {index}"))
    };
    let (offset, count) = (at(decoder, offsets)?, at(decoder, counts)?);
    let want = width
        .checked_mul(rows)
        .and_then(|n| n.checked_mul(bytes))
        .ok_or("chunk too large")?;
    // The decoder's own cap on a buffer of samples (geotiff's limits).
    if want > 1 << 30 {
        return Err(format!(
            "{what} chunk {index} would decode to {want} bytes, more than the 1 GiB a chunk may"
        ));
    }
    // Compressed data is rarely more than a little larger than its output.
    let count = usize::try_from(count).map_err(|_| "chunk too large")?;
    if count > want.saturating_mul(2).saturating_add(1 << 16) {
        return Err(format!(
            "{what} chunk {index} claims {count} bytes for {want} decoded"
        ));
    }
    let mut compressed = vec![0; count];
    let reader = decoder.inner();
    reader
        .seek(SeekFrom::Start(offset))
        .and_then(|_| reader.read_exact(&mut compressed))
        .map_err(|_| format!("{what} chunk {index} runs past the end of the file"))?;
    Ok((compressed, width, rows, want))
}

/// Decoded LZW chunk `index`: a tile's full (padded) size, a strip's rows.
pub(super) fn read_chunk<R: Read + Seek>(
    decoder: &mut Decoder<R>,
    index: u32,
) -> Result<DecodingResult, String> {
    let (bytes, format) = sample_type(decoder)?;
    let predictor: u16 = decoder
        .find_tag_unsigned(Tag::Predictor)
        .map_err(|e| e.to_string())?
        .unwrap_or(1);
    let (compressed, width, _, want) = compressed(decoder, index, bytes, "LZW")?;
    let mut out = vec![0u8; want];
    let mut lzw = weezl::decode::Decoder::with_tiff_size_switch(weezl::BitOrder::Msb, 8);
    let (mut read, mut written) = (0, 0);
    while written < want {
        let r = lzw.decode_bytes(&compressed[read..], &mut out[written..]);
        read += r.consumed_in;
        written += r.consumed_out;
        match r.status {
            Ok(weezl::LzwStatus::Ok) if r.consumed_in + r.consumed_out > 0 => {}
            Ok(_) => break,
            Err(e) => return Err(format!("LZW chunk {index}: {e}")),
        }
    }
    if written < want {
        return Err(format!(
            "LZW chunk {index} decoded {written} of its {want} bytes"
        ));
    }
    let little = decoder.byte_order() == ByteOrder::LittleEndian;
    samples(out, width, bytes, format, predictor, little)
}

/// Rows of `width` samples of `bytes` bytes each, with the predictor
/// undone, as the decoder's sample type.
fn samples(
    mut out: Vec<u8>,
    width: usize,
    bytes: usize,
    format: u16,
    predictor: u16,
    little: bool,
) -> Result<DecodingResult, String> {
    let row_len = width * bytes;
    match predictor {
        1 | 2 => {}
        3 => {
            // Floating point: bytes differenced along the row, then the
            // row stored as byte planes, most significant first.
            let mut plain = vec![0u8; row_len];
            for row in out.chunks_exact_mut(row_len) {
                for i in 1..row_len {
                    row[i] = row[i].wrapping_add(row[i - 1]);
                }
                for (i, value) in plain.chunks_exact_mut(bytes).enumerate() {
                    for (b, byte) in value.iter_mut().enumerate() {
                        // Most significant byte first: big-endian order,
                        // put into the file's order below.
                        let k = if little { bytes - 1 - b } else { b };
                        *byte = row[k * width + i];
                    }
                }
                row.copy_from_slice(&plain);
            }
        }
        other => return Err(format!("Predictor {other} is not supported")),
    }
    macro_rules! typed {
        ($t:ty, $variant:ident) => {{
            let mut v: Vec<$t> = out
                .chunks_exact(bytes)
                .map(|b| {
                    let b = b.try_into().expect("sample size");
                    if little {
                        <$t>::from_le_bytes(b)
                    } else {
                        <$t>::from_be_bytes(b)
                    }
                })
                .collect();
            if predictor == 2 {
                undo_horizontal(&mut v, width);
            }
            DecodingResult::$variant(v)
        }};
    }
    macro_rules! float {
        ($t:ty, $bits:ty, $raw:ident, $variant:ident) => {{
            let DecodingResult::$raw(v) = typed!($bits, $raw) else {
                unreachable!()
            };
            DecodingResult::$variant(v.into_iter().map(<$t>::from_bits).collect())
        }};
    }
    Ok(match (bytes, format) {
        (1, 1) => typed!(u8, U8),
        (1, _) => typed!(i8, I8),
        (2, 1) => typed!(u16, U16),
        (2, _) => typed!(i16, I16),
        (4, 1) => typed!(u32, U32),
        (4, 2) => typed!(i32, I32),
        (4, _) => float!(f32, u32, U32, F32),
        (8, 1) => typed!(u64, U64),
        (8, 2) => typed!(i64, I64),
        _ => float!(f64, u64, U64, F64),
    })
}

/// Undo horizontal differencing (predictor 2) along each row of `width`,
/// with the integer wrap libtiff's encoder used.
fn undo_horizontal<T: Wrapping>(values: &mut [T], width: usize) {
    for row in values.chunks_exact_mut(width) {
        for i in 1..row.len() {
            row[i] = row[i].wrapping_plus(row[i - 1]);
        }
    }
}

trait Wrapping: Copy {
    fn wrapping_plus(self, other: Self) -> Self;
}

macro_rules! wrapping {
    ($($t:ty),*) => {$(
        impl Wrapping for $t {
            fn wrapping_plus(self, other: Self) -> Self {
                self.wrapping_add(other)
            }
        }
    )*};
}
wrapping!(u8, i8, u16, i16, u32, i32, u64, i64);

/// The whole LZW-compressed image, chunk by chunk.
pub(super) fn read_image<R: Read + Seek>(
    decoder: &mut Decoder<R>,
    columns: usize,
    rows: usize,
) -> Result<DecodingResult, String> {
    let (bytes, format) = sample_type(decoder)?;
    let (cw, ch) = decoder.chunk_dimensions();
    let (cw, ch) = (cw as usize, ch as usize);
    let tiled = matches!(decoder.get_chunk_type(), ChunkType::Tile);
    let (cw, stride) = if tiled { (cw, cw) } else { (columns, columns) };
    if cw == 0 || ch == 0 {
        return Err("has chunks of zero size".into());
    }
    let across = columns.div_ceil(cw);
    let mut all = vec![0u8; columns * rows * bytes];
    for cy in 0..rows.div_ceil(ch) {
        for cx in 0..across {
            let index = u32::try_from(cy * across + cx).map_err(|_| "has too many chunks")?;
            let (le, n) = super::geotiff::le_bytes(read_chunk(decoder, index)?)?;
            let (x0, y0) = (cx * cw, cy * ch);
            let data_w = cw.min(columns - x0);
            let data_h = ch.min(rows - y0);
            if n < stride * data_h {
                return Err(format!(
                    "chunk {index} decoded {n} samples for {data_w} x {data_h} cells"
                ));
            }
            for y in 0..data_h {
                let src = &le[y * stride * bytes..(y * stride + data_w) * bytes];
                let at = ((y0 + y) * columns + x0) * bytes;
                all[at..at + src.len()].copy_from_slice(src);
            }
        }
    }
    samples(all, columns, bytes, format, 1, true)
}
