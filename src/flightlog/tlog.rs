//! MAVLink telemetry logs (`.tlog`, as QGroundControl and Mission Planner
//! write them): each packet preceded by an 8-byte big-endian stamp of
//! microseconds since the Unix epoch. Packets are MAVLink v1 (`0xFE`) or v2
//! (`0xFD`) frames; only GLOBAL_POSITION_INT (message 33) is decoded, after
//! its checksum (the X.25 CRC seeded with the message's CRC_EXTRA, 104) is
//! verified. A frame whose checksum fails, or that is cut off by the end of
//! the file, is skipped and the reader looks for the next stamp and start
//! byte. Frames of other messages are stepped over by their length (their
//! CRC_EXTRA is not known here, so they are not checked): such a frame is
//! believed when the next one starts where it ends, or the file does.

use super::{Fix, ReadStats};

/// GLOBAL_POSITION_INT's message id and CRC_EXTRA.
pub const GLOBAL_POSITION_INT: u32 = 33;
pub const GLOBAL_POSITION_INT_CRC_EXTRA: u8 = 104;
/// GLOBAL_POSITION_INT's full payload, bytes.
const POSITION_LEN: usize = 28;

const STAMP: usize = 8;
const V1: u8 = 0xFE;
const V2: u8 = 0xFD;
/// v2's incompat_flags bit for a signed frame (13 more bytes after the CRC).
const SIGNED: u8 = 0x01;
const SIGNATURE: usize = 13;

/// The MCRF4XX (X.25) CRC-16 that MAVLink uses, over `bytes` then `extra`.
pub fn crc_x25(bytes: &[u8], extra: u8) -> u16 {
    accumulate(
        bytes.iter().fold(0xFFFF, |crc, &b| accumulate(crc, b)),
        extra,
    )
}

/// One byte into the CRC (MAVLink's `crc_accumulate`).
fn accumulate(crc: u16, b: u8) -> u16 {
    let mut tmp = b ^ (crc & 0xFF) as u8;
    tmp ^= tmp << 4;
    let t = u16::from(tmp);
    (crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4)
}

/// One frame found at an offset: where it ends, and what it holds.
struct Frame<'a> {
    end: usize,
    system: u8,
    msgid: u32,
    payload: &'a [u8],
    /// The CRC over the frame's header and payload (without CRC_EXTRA's byte).
    crc_ok: Option<bool>,
}

/// The frame whose stamp starts at `at`, or None when there is none there
/// (no start byte, or cut off by the end of `bytes`).
fn frame_at(bytes: &[u8], at: usize) -> Option<Frame<'_>> {
    let s = at.checked_add(STAMP)?;
    let magic = *bytes.get(s)?;
    let (header, len, system, msgid, signed) = match magic {
        V1 => {
            let h = bytes.get(s..s + 6)?;
            (6, usize::from(h[1]), h[3], u32::from(h[5]), false)
        }
        V2 => {
            let h = bytes.get(s..s + 10)?;
            let id = u32::from(h[7]) | u32::from(h[8]) << 8 | u32::from(h[9]) << 16;
            (10, usize::from(h[1]), h[5], id, h[2] & SIGNED != 0)
        }
        _ => return None,
    };
    let crc_at = s + header + len;
    let end = crc_at + 2 + if signed { SIGNATURE } else { 0 };
    if end > bytes.len() {
        return None;
    }
    let crc_ok = (msgid == GLOBAL_POSITION_INT).then(|| {
        let want = u16::from_le_bytes([bytes[crc_at], bytes[crc_at + 1]]);
        crc_x25(&bytes[s + 1..crc_at], GLOBAL_POSITION_INT_CRC_EXTRA) == want
    });
    Some(Frame {
        end,
        system,
        msgid,
        payload: &bytes[s + header..crc_at],
        crc_ok,
    })
}

/// Whether a frame's stamp can start at `at`: the end of the file, or a
/// start byte after the stamp.
fn starts_frame(bytes: &[u8], at: usize) -> bool {
    at == bytes.len() || matches!(bytes.get(at + STAMP), Some(&(V1 | V2)))
}

/// GLOBAL_POSITION_INT's fields from a payload that v2 may have cut short
/// of its trailing zero bytes (they are put back).
fn position(payload: &[u8], stamp_us: u64) -> Fix {
    let mut full = [0u8; POSITION_LEN];
    let n = payload.len().min(POSITION_LEN);
    full[..n].copy_from_slice(&payload[..n]);
    let i32_at = |k: usize| i32::from_le_bytes([full[k], full[k + 1], full[k + 2], full[k + 3]]);
    Fix {
        time_s: f64::from(u32::from_le_bytes([full[0], full[1], full[2], full[3]])) / 1e3,
        lat: f64::from(i32_at(4)) / 1e7,
        lon: f64::from(i32_at(8)) / 1e7,
        alt: f64::from(i32_at(12)) / 1e3,
        stamp_s: stamp_us as f64 / 1e6,
    }
}

/// How far (µs) the stamp of a frame found by scanning past a bad one may
/// be from the last good frame's: an hour. Eight bytes that match the
/// high bytes of a real stamp rarely occur by chance in a payload, so an
/// unchecked frame found in the scan must also carry such a stamp.
const RESYNC_STAMP_US: u64 = 3_600_000_000;

fn stamp_at(bytes: &[u8], at: usize) -> u64 {
    bytes
        .get(at..at + STAMP)
        .and_then(|b| b.try_into().ok())
        .map_or(0, u64::from_be_bytes)
}

/// Whether the frame `f` at `at` is believed: a checked one by its CRC;
/// an unchecked one when the next frame starts where it ends, and, while
/// scanning after a bad frame, its stamp is near the last good one's.
fn believed(bytes: &[u8], at: usize, f: &Frame, scanning: Option<u64>) -> bool {
    match f.crc_ok {
        Some(ok) => ok,
        None => {
            starts_frame(bytes, f.end)
                && scanning.is_none_or(|last| stamp_at(bytes, at).abs_diff(last) <= RESYNC_STAMP_US)
        }
    }
}

/// Every GLOBAL_POSITION_INT fix of the first system that sends one, in
/// file order, and what was skipped.
pub fn read(bytes: &[u8]) -> (Vec<Fix>, ReadStats) {
    let mut stats = ReadStats::default();
    let mut fixes = Vec::new();
    let mut system = None;
    let mut at = 0;
    // Whether the last frame was good: a bad one after a good one counts
    // as one bad frame, the bytes scanned past it until the next frame as
    // skipped bytes.
    let mut in_sync = true;
    let mut last_stamp: Option<u64> = None;
    while at < bytes.len() {
        let scanning = if in_sync { None } else { last_stamp };
        let frame = frame_at(bytes, at).filter(|f| believed(bytes, at, f, scanning));
        let Some(f) = frame else {
            if in_sync {
                stats.bad_frames += 1;
                in_sync = false;
            }
            stats.skipped_bytes += 1;
            at += 1;
            continue;
        };
        in_sync = true;
        stats.frames += 1;
        let stamp = stamp_at(bytes, at);
        last_stamp = Some(stamp);
        if f.msgid == GLOBAL_POSITION_INT {
            let v1_short = bytes[at + STAMP] == V1 && f.payload.len() != POSITION_LEN;
            if v1_short {
                stats.bad_frames += 1;
            } else if *system.get_or_insert(f.system) != f.system {
                stats.other_systems += 1;
            } else {
                fixes.push(position(f.payload, stamp));
            }
        }
        at = f.end;
    }
    (fixes, stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The CRC catalogue's check value of CRC-16/MCRF4XX (the CRC of
    /// "123456789") is 0x6F91.
    #[test]
    fn the_crc_is_mcrf4xx() {
        let crc = b"123456789".iter().fold(0xFFFF, |c, &b| accumulate(c, b));
        assert_eq!(crc, 0x6F91);
    }

    fn hex(s: &str) -> Vec<u8> {
        (0..s.len())
            .step_by(2)
            .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
            .collect()
    }

    /// Frames pymavlink 2.4.50 packed (system 7): GLOBAL_POSITION_INT
    /// time_boot_ms 123456, lat -104680000, lon 1055900000, alt 250500,
    /// relative_alt 60000 as v2 (its payload cut to 18 bytes) and as v1;
    /// then 123457, -104680001, 1055900001, 250501 as a signed v2 frame.
    const V2_FRAME: &str = "fd12000000070121000040e20100c0b5c2f960c1ef3e84d2030060ea456f";
    const V1_FRAME: &str =
        "fe1c0007012140e20100c0b5c2f960c1ef3e84d2030060ea00000000000000000000ce15";
    const SIGNED_FRAME: &str =
        "fd12010000070121000041e20100bfb5c2f961c1ef3e85d2030060ea3ab101e803000000008e4ce01df99b";

    fn log_of(frames: &[&str]) -> Vec<u8> {
        let mut out = Vec::new();
        for (k, f) in frames.iter().enumerate() {
            out.extend_from_slice(&(1_766_000_000_000_000u64 + k as u64).to_be_bytes());
            out.extend(hex(f));
        }
        out
    }

    #[test]
    fn pymavlinks_frames_decode_truncated_v1_and_signed() {
        let (fixes, stats) = read(&log_of(&[V2_FRAME, V1_FRAME, SIGNED_FRAME]));
        assert_eq!(stats.bad_frames, 0, "{stats:?}");
        assert_eq!(fixes.len(), 3);
        for f in &fixes[..2] {
            assert_eq!(
                (f.time_s, f.lat, f.lon, f.alt),
                (123.456, -10.468, 105.59, 250.5)
            );
        }
        let f = fixes[2];
        assert_eq!((f.time_s, f.alt), (123.457, 250.501));
        assert!((f.lat + 10.4680001).abs() < 1e-12 && (f.lon - 105.5900001).abs() < 1e-12);
        assert_eq!(fixes[1].stamp_s, 1_766_000_000.000_001);
    }

    #[test]
    fn a_flipped_bit_fails_the_crc_and_the_next_frame_is_found() {
        let mut bytes = log_of(&[V2_FRAME, V1_FRAME, V2_FRAME]);
        // A bit of the first frame's latitude.
        bytes[8 + 10 + 5] ^= 0x01;
        let (fixes, stats) = read(&bytes);
        assert_eq!(fixes.len(), 2);
        assert_eq!(stats.bad_frames, 1);
        assert_eq!(stats.skipped_bytes, 8 + hex(V2_FRAME).len());
    }

    #[test]
    fn a_cut_off_frame_and_garbage_are_skipped_without_a_panic() {
        for bytes in [
            &b""[..],
            &[0xFD; 7],
            &[0; 9],
            &[0, 0, 0, 0, 0, 0, 0, 0, 0xFD, 255, 1],
        ] {
            let (fixes, _) = read(bytes);
            assert!(fixes.is_empty());
        }
    }
}
