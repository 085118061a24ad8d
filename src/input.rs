//! The one way input is read: a path or stdin, through [`Read::take`] with a
//! cap per kind of input, so `/dev/zero`, `yes |` or a runaway file is an
//! error line naming the file and the cap instead of a process that grows
//! until it is killed. Devices and FIFOs are read like files (their size
//! says nothing, so only the cap bounds them), except where a file named
//! inside another file is expected ([`Kind::refuses_fifo`]): a FIFO nobody
//! writes to would block the run forever, so it is refused before it is
//! opened.

use std::io::Read;
use std::path::Path;

const MIB: u64 = 1 << 20;

/// What is being read; each kind has its cap ([`Kind::cap`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A scenario file (a command's argument, or named by a sweep file).
    Scenario,
    /// A `--params` file.
    Params,
    /// A front file (`render`, `export`, `pick`, ...).
    Front,
    /// `evaluate`'s list of paths (a file or stdin).
    Paths,
    /// A GeoJSON no-fly zone file named by a scenario.
    Zones,
    /// A sweep file.
    Sweep,
    /// One line of a sweep's results file (read line by line).
    ResultLine,
    /// A GeoTIFF DEM (bytes, not text).
    Dem,
    /// A flight log (`review --flight`: a MAVLink `.tlog` or a PX4 `.ulg`).
    FlightLog,
}

impl Kind {
    /// The most bytes an input of this kind may hold.
    pub const fn cap(self) -> u64 {
        match self {
            Kind::Scenario => 64 * MIB,
            Kind::Params => MIB,
            Kind::Front => 256 * MIB,
            Kind::Paths => 256 * MIB,
            Kind::Zones => 64 * MIB,
            Kind::Sweep => 16 * MIB,
            Kind::ResultLine => 16 * MIB,
            // A 10,000 x 10,000 float64 raster stored plain is 800 MB;
            // overviews, BigTIFF offsets and tags fit in the rest.
            Kind::Dem => 2048 * MIB,
            // Hours of telemetry at full rate; the positions kept are a
            // small part of it.
            Kind::FlightLog => 512 * MIB,
        }
    }

    /// How the kind is named in an error.
    pub const fn name(self) -> &'static str {
        match self {
            Kind::Scenario => "a scenario file",
            Kind::Params => "a parameter file",
            Kind::Front => "a front file",
            Kind::Paths => "a list of paths",
            Kind::Zones => "a zone file",
            Kind::Sweep => "a sweep file",
            Kind::ResultLine => "a line of a results file",
            Kind::Dem => "a DEM",
            Kind::FlightLog => "a flight log",
        }
    }

    /// Whether a FIFO is refused: a file named inside another file (a
    /// scenario's `zones` or `dem`) is expected to be a file, and a FIFO with
    /// no writer would block its open forever. A DEM is also read by seeking,
    /// which a FIFO cannot do.
    pub const fn refuses_fifo(self) -> bool {
        matches!(self, Kind::Zones | Kind::Dem)
    }

    /// The error for an input past the cap.
    pub fn too_large(self) -> std::io::Error {
        let cap = self.cap();
        std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!(
                "more than {} ({cap} bytes), the most {} may hold",
                shown_size(cap),
                self.name()
            ),
        )
    }
}

/// `bytes` as MiB when it is a whole number of them.
fn shown_size(bytes: u64) -> String {
    if bytes >= MIB && bytes.is_multiple_of(MIB) {
        format!("{} MiB", bytes / MIB)
    } else {
        format!("{bytes} bytes")
    }
}

/// All of `reader`, at most `kind.cap()` bytes.
pub fn read_bytes_from(reader: impl Read, kind: Kind) -> std::io::Result<Vec<u8>> {
    read_capped(reader, kind, 0)
}

/// [`read_bytes_from`] into a buffer of `expected` bytes to start with (a
/// regular file's size, so a large one is not copied as the buffer grows).
fn read_capped(reader: impl Read, kind: Kind, expected: u64) -> std::io::Result<Vec<u8>> {
    let cap = kind.cap();
    let mut bytes = Vec::with_capacity(usize::try_from(expected.min(cap)).unwrap_or(0));
    reader.take(cap + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(kind.too_large());
    }
    Ok(bytes)
}

/// All of `reader` as UTF-8 text, at most `kind.cap()` bytes. A leading
/// byte-order mark (which Windows editors write) is dropped: JSON forbids
/// it, and a user cannot see it.
pub fn read_from(reader: impl Read, kind: Kind) -> std::io::Result<String> {
    let mut bytes = read_bytes_from(reader, kind)?;
    if bytes.starts_with(BOM) {
        bytes.drain(..BOM.len());
    }
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// UTF-8's byte-order mark, U+FEFF.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// Open `path` for reading, refusing a FIFO first where `kind` does
/// ([`Kind::refuses_fifo`]); the caller names the file in its error.
pub fn open(path: &Path, kind: Kind) -> std::io::Result<std::fs::File> {
    if kind.refuses_fifo() {
        use std::os::unix::fs::FileTypeExt as _;
        // Following links: a link to a FIFO blocks as well.
        if let Ok(meta) = std::fs::metadata(path)
            && meta.file_type().is_fifo()
        {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("a FIFO, not a file; {} must be a file", kind.name()),
            ));
        }
    }
    std::fs::File::open(path)
}

/// The file at `path` as text, at most `kind.cap()` bytes; the caller names
/// the file in its error ([`crate::Error::Read`]).
pub fn read(path: &Path, kind: Kind) -> std::io::Result<String> {
    read_from(open(path, kind)?, kind)
}

/// The file at `path` as bytes, at most `kind.cap()` of them.
pub fn read_bytes(path: &Path, kind: Kind) -> std::io::Result<Vec<u8>> {
    let file = open(path, kind)?;
    // A device or FIFO reports 0 (or nonsense): only a file's size is a hint.
    let expected = file
        .metadata()
        .ok()
        .filter(std::fs::Metadata::is_file)
        .map_or(0, |m| m.len());
    read_capped(file, kind, expected)
}

/// Standard input as text, at most `kind.cap()` bytes.
pub fn read_stdin(kind: Kind) -> std::io::Result<String> {
    read_from(std::io::stdin().lock(), kind)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cap_is_inclusive() {
        let cap = Kind::Params.cap() as usize;
        let at = " ".repeat(cap);
        assert_eq!(read_from(at.as_bytes(), Kind::Params).unwrap().len(), cap);
        let past = " ".repeat(cap + 1);
        let err = read_from(past.as_bytes(), Kind::Params).unwrap_err();
        assert_eq!(err.kind(), std::io::ErrorKind::FileTooLarge);
        assert_eq!(
            err.to_string(),
            "more than 1 MiB (1048576 bytes), the most a parameter file may hold"
        );
    }

    #[test]
    fn a_leading_byte_order_mark_is_dropped() {
        let text = read_from(&b"\xEF\xBB\xBF{}"[..], Kind::Scenario).unwrap();
        assert_eq!(text, "{}");
        // Only a leading one: inside the text it is the text's own.
        let inner = read_from(&b"{\xEF\xBB\xBF}"[..], Kind::Scenario).unwrap();
        assert_eq!(inner, "{\u{feff}}");
    }

    #[test]
    fn text_must_be_utf8() {
        let err = read_from(&[0xffu8, 0xfe][..], Kind::Scenario).unwrap_err();
        assert_eq!(err.kind(), std::io::ErrorKind::InvalidData);
    }
}
