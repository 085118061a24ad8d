//! PX4 ULog (`.ulg`) positions, read with the `px4-ulog` crate (PX4's own
//! Rust reader: streaming, no `unsafe`, written not to panic on malformed
//! input). The track is the `vehicle_global_position` topic's first
//! instance: `timestamp` (µs since boot), `lat` / `lon` (degrees), `alt`
//! (m above mean sea level).

use super::{Fix, ReadStats};
use crate::{Error, Result};
use px4_ulog::stream_parser::{DataMessage, LogParser};

/// The topic the track is taken from.
pub const TOPIC: &str = "vehicle_global_position";

/// Every `vehicle_global_position` fix of instance 0, in file order. A
/// data section that ends early (a log cut off by a crash) keeps what was
/// read before it.
///
/// Errors: a file the crate refuses before any data, or a topic whose
/// fields are not those PX4 logs (named, with the field).
pub fn read(bytes: &[u8], origin: &str) -> Result<(Vec<Fix>, ReadStats)> {
    let mut fixes = Vec::new();
    let mut stats = ReadStats::default();
    let mut bad_field: Option<String> = None;
    let mut callback = |msg: &DataMessage| {
        stats.frames += 1;
        let f = msg.flattened_format;
        if f.message_name() != TOPIC || bad_field.is_some() {
            return;
        }
        if msg.multi_id.value() != 0 {
            stats.other_systems += 1;
            return;
        }
        match decode(msg) {
            Ok(fix) => fixes.push(fix),
            Err(field) => bad_field = Some(field.to_string()),
        }
    };
    let mut parser = LogParser::default();
    parser.set_data_message_callback(&mut callback);
    let outcome = parser.consume_bytes(bytes);
    let data_started = parser.in_data();
    drop(parser);
    if let Err(e) = outcome {
        if !data_started {
            return Err(Error::field(
                origin,
                "ulog",
                "(header)",
                format!("not a ULog the px4-ulog crate can read: {e:?}"),
            ));
        }
        stats.bad_frames += 1;
    }
    if let Some(field) = bad_field {
        return Err(Error::field(
            origin,
            format!("{TOPIC}.{field}"),
            "(missing)",
            "the topic lacks the field, or has it with another type than PX4 logs",
        ));
    }
    Ok((fixes, stats))
}

/// One fix from a `vehicle_global_position` message, or the field that
/// is missing or of another type.
fn decode(msg: &DataMessage) -> std::result::Result<Fix, &'static str> {
    let f = msg.flattened_format;
    let t = f
        .get_field_parser::<u64>("timestamp")
        .map_err(|_| "timestamp")?;
    let lat = f.get_field_parser::<f64>("lat").map_err(|_| "lat")?;
    let lon = f.get_field_parser::<f64>("lon").map_err(|_| "lon")?;
    let alt = f.get_field_parser::<f32>("alt").map_err(|_| "alt")?;
    // The parser hands over whole messages of the format's size.
    if msg.data.len() < usize::from(f.size()) {
        return Err("timestamp");
    }
    Ok(Fix {
        time_s: t.parse(msg.data) as f64 / 1e6,
        lat: lat.parse(msg.data),
        lon: lon.parse(msg.data),
        alt: f64::from(alt.parse(msg.data)),
        stamp_s: 0.0,
    })
}
