//! Flight logs: the positions a vehicle reported, from a MAVLink telemetry
//! log (`.tlog`, [`tlog`]) or a PX4 ULog (`.ulg`, [`ulog`], read by the
//! `px4-ulog` crate). The file is read whole through [`crate::input`] with
//! the cap of [`Kind::FlightLog`], so `/dev/zero` or a runaway file is an
//! error line, not a process that grows until it is killed.
//!
//! What is kept of the positions, and why:
//! - fixes at latitude and longitude both 0 (what ArduPilot sends before
//!   it has a position) or outside -90..90 / -180..180 are dropped;
//! - times are the vehicle's own clock (GLOBAL_POSITION_INT's
//!   `time_boot_ms`, ULog's `timestamp`), counted from the first fix kept;
//!   a fix not later than the one before it (a repeat from a second link,
//!   or a reboot) is dropped;
//! - every other fix is kept, on the ground before takeoff and after
//!   landing included: the review says what the log holds, and the worst
//!   moments carry their times.

pub mod tlog;
pub mod ulog;

use crate::input::{self, Kind};
use crate::{Error, Result};
use std::path::Path;

/// One position as the log holds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fix {
    /// The vehicle's clock, s (since boot).
    pub time_s: f64,
    /// WGS84 degrees.
    pub lat: f64,
    pub lon: f64,
    /// Altitude above mean sea level, m.
    pub alt: f64,
    /// The logger's clock, s since the Unix epoch (0 when the format has none).
    pub stamp_s: f64,
}

/// What reading skipped.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct ReadStats {
    /// Frames read whole (of any message).
    pub frames: usize,
    /// Frames skipped: a failed checksum, a cut-off end, bytes that are no frame.
    pub bad_frames: usize,
    /// Bytes stepped over to find the next frame.
    pub skipped_bytes: usize,
    /// Positions from a second vehicle (another MAVLink system id), skipped.
    pub other_systems: usize,
    /// Positions without a fix (latitude and longitude 0, or out of range).
    pub no_fix: usize,
    /// Positions not later than the one before them.
    pub out_of_order: usize,
}

/// Which reader a log is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogFormat {
    Tlog,
    Ulog,
}

impl LogFormat {
    pub fn name(self) -> &'static str {
        match self {
            LogFormat::Tlog => "tlog",
            LogFormat::Ulog => "ulog",
        }
    }
}

/// A flight log's positions, ready to compare.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightLog {
    pub format: LogFormat,
    /// The fixes kept, in time order.
    pub fixes: Vec<Fix>,
    pub stats: ReadStats,
}

impl FlightLog {
    /// Seconds of fix `k` after the first fix.
    pub fn t(&self, k: usize) -> f64 {
        self.fixes[k].time_s - self.fixes[0].time_s
    }

    /// First to last fix, s.
    pub fn duration_s(&self) -> f64 {
        self.fixes
            .last()
            .map_or(0.0, |f| f.time_s - self.fixes[0].time_s)
    }
}

/// ULog's file magic ("ULog", then 0x01 0x12 0x35).
pub const ULOG_MAGIC: &[u8] = b"ULog\x01\x12\x35";

/// Read the flight log at `path`: a ULog when it starts with ULog's magic,
/// otherwise a telemetry log.
///
/// Errors: the file cannot be read or is past the cap; a ULog the crate
/// cannot parse; no position fix in it (one line naming the file and what
/// was looked for).
pub fn read(path: &Path) -> Result<FlightLog> {
    let bytes = input::read_bytes(path, Kind::FlightLog).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let origin = path.display().to_string();
    let (format, raw, mut stats) = if bytes.starts_with(ULOG_MAGIC) {
        let (fixes, stats) = ulog::read(&bytes, &origin)?;
        (LogFormat::Ulog, fixes, stats)
    } else {
        let (fixes, stats) = tlog::read(&bytes);
        (LogFormat::Tlog, fixes, stats)
    };
    let fixes = keep(raw, &mut stats);
    if fixes.is_empty() {
        let what = match format {
            LogFormat::Tlog => format!(
                "no GLOBAL_POSITION_INT with a position in {} bytes ({} MAVLink frames read, {} bad)",
                bytes.len(),
                stats.frames,
                stats.bad_frames
            ),
            LogFormat::Ulog => "no vehicle_global_position with a position".to_string(),
        };
        return Err(Error::field(
            origin,
            "positions",
            "(none)",
            format!("{what}: the log has no track to review"),
        ));
    }
    Ok(FlightLog {
        format,
        fixes,
        stats,
    })
}

/// The fixes with a position, each later than the one before (module docs).
fn keep(raw: Vec<Fix>, stats: &mut ReadStats) -> Vec<Fix> {
    let mut out: Vec<Fix> = Vec::with_capacity(raw.len());
    for f in raw {
        let fixed = !(f.lat == 0.0 && f.lon == 0.0)
            && (-90.0..=90.0).contains(&f.lat)
            && (-180.0..=180.0).contains(&f.lon)
            && f.alt.is_finite()
            && f.time_s.is_finite();
        if !fixed {
            stats.no_fix += 1;
        } else if out.last().is_some_and(|p| f.time_s <= p.time_s) {
            stats.out_of_order += 1;
        } else {
            out.push(f);
        }
    }
    out
}
