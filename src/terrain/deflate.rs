//! Deflate-compressed float32 strips and tiles (the layout of large DEMs:
//! GDAL's `COMPRESS=DEFLATE`, often with `PREDICTOR=3`), decoded here
//! rather than by the tiff crate, whose floating-point predictor undoes
//! byte by byte with a bounds check each, and cost more than the inflate
//! itself (38 % of a 10,000 x 10,000 `validate`). Here each chunk is
//! inflated in one call into a buffer of its full size (stopping there, as
//! libtiff does), and the predictor undone a row at a time: the bytes
//! summed along the row, then its byte planes (most significant first)
//! put back together into samples. Other sample types and predictor 2 are
//! left to the tiff crate.

use std::io::{Read, Seek};

use miniz_oxide::inflate::TINFLStatus;
use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::{ByteOrder, Tag};

use super::lzw;

const DEFLATE: u16 = 8;
const OLD_DEFLATE: u16 = 32946;

/// Whether the decoder's image is deflate-compressed float32 samples with
/// no predictor or the floating-point one: what [`read_chunk`] decodes.
pub(super) fn is_float_deflate<R: Read + Seek>(decoder: &mut Decoder<R>) -> bool {
    let tag = |decoder: &mut Decoder<R>, tag: Tag, default: u16| {
        decoder
            .find_tag_unsigned::<u16>(tag)
            .ok()
            .map(|v| v.unwrap_or(default))
    };
    matches!(
        tag(decoder, Tag::Compression, 1),
        Some(DEFLATE | OLD_DEFLATE)
    ) && matches!(lzw::sample_type(decoder), Ok((4, 3)))
        && matches!(tag(decoder, Tag::Predictor, 1), Some(1 | 3))
}

/// Decoded chunk `index` of an image [`is_float_deflate`] accepts: a
/// tile's full (padded) size, a strip's rows.
pub(super) fn read_chunk<R: Read + Seek>(
    decoder: &mut Decoder<R>,
    index: u32,
) -> Result<DecodingResult, String> {
    let predictor: u16 = decoder
        .find_tag_unsigned(Tag::Predictor)
        .map_err(|e| e.to_string())?
        .unwrap_or(1);
    let (compressed, width, _, want) = lzw::compressed(decoder, index, 4, "deflate")?;
    let mut out = vec![0u8; want];
    let written = match miniz_oxide::inflate::decompress_slice_iter_to_slice(
        &mut out,
        std::iter::once(&compressed[..]),
        true,
        false,
    ) {
        Ok(n) => n,
        // The chunk's bytes are all there; what follows is not a sample.
        Err(TINFLStatus::HasMoreOutput) => want,
        Err(e) => return Err(format!("deflate chunk {index}: {e:?}")),
    };
    if written < want {
        return Err(format!(
            "deflate chunk {index} decoded {written} of its {want} bytes"
        ));
    }
    let little = decoder.byte_order() == ByteOrder::LittleEndian;
    let mut samples = Vec::with_capacity(want / 4);
    if predictor == 3 {
        for row in out.chunks_exact_mut(4 * width) {
            let mut sum = 0u8;
            for b in row.iter_mut() {
                sum = sum.wrapping_add(*b);
                *b = sum;
            }
            let (p0, rest) = row.split_at(width);
            let (p1, rest) = rest.split_at(width);
            let (p2, p3) = rest.split_at(width);
            samples.extend(
                p0.iter()
                    .zip(p1)
                    .zip(p2)
                    .zip(p3)
                    .map(|(((&a, &b), &c), &d)| f32::from_bits(u32::from_be_bytes([a, b, c, d]))),
            );
        }
    } else {
        let from = if little {
            u32::from_le_bytes
        } else {
            u32::from_be_bytes
        };
        samples.extend(
            out.chunks_exact(4)
                .map(|b| f32::from_bits(from([b[0], b[1], b[2], b[3]]))),
        );
    }
    Ok(DecodingResult::F32(samples))
}
