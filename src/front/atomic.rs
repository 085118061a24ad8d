//! Writing outputs whole or not at all: a hidden temporary beside the
//! target (`tempfile`), synced and renamed into place; symbolic links
//! written through, devices in place, FIFOs refused; the leftovers of a
//! killed run removed.

use crate::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A fresh hidden temporary beside `target`, `.NAME.PID.XXXXXX.tmp`, that
/// [`write_atomic`] persists (renames) into place. `tempfile` picks a name no
/// other file has (`O_EXCL`, retried on a clash) and removes the file when
/// the handle drops, so an error or a panic leaves nothing behind; the PID
/// in the name lets [`remove_stale_temporaries`] clean up after a `kill -9`.
/// The file is opened as `File::create` would (mode 0666 less the umask,
/// not tempfile's 0600), and its open error is the bare OS error, without
/// tempfile's path decoration, so a message names the target only.
fn temporary(target: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let dir = match target.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    tempfile::Builder::new()
        .prefix(&format!(".{name}.{}.", std::process::id()))
        .suffix(".tmp")
        .rand_bytes(TEMP_RAND)
        .make_in(dir, |path| {
            std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(path)
        })
}

/// How many random characters a temporary's name carries after the PID.
const TEMP_RAND: usize = 6;

pub(super) fn write_error(target: &Path, source: std::io::Error) -> Error {
    Error::Write {
        path: target.to_path_buf(),
        source,
    }
}

/// Where a write to `target` lands. A symbolic link is followed to the file
/// it names (the link stays a link and its file gets the new content, as an
/// editor does); a target that exists and is not a regular file is refused,
/// except a character device (`/dev/null`), which is written in place. A
/// FIFO is refused without being opened, so it never blocks, and nothing is
/// ever renamed over a device or a FIFO.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Landing {
    /// A regular file, or nothing yet: written atomically at this path.
    File(PathBuf),
    /// A character device: written in place.
    Device(PathBuf),
}

fn landing(target: &Path) -> Result<Landing> {
    let mut path = target.to_path_buf();
    // Linux's own limit on links followed in one lookup.
    for _ in 0..40 {
        let meta = match std::fs::symlink_metadata(&path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Landing::File(path)),
            Err(e) => return Err(write_error(target, e)),
            Ok(meta) => meta,
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let link = std::fs::read_link(&path).map_err(|e| write_error(target, e))?;
            // A relative link is relative to the link's directory; join keeps
            // an absolute one as it is.
            path = path.parent().map_or(link.clone(), |dir| dir.join(&link));
            continue;
        }
        if kind.is_file() {
            return Ok(Landing::File(path));
        }
        use std::os::unix::fs::FileTypeExt as _;
        if kind.is_char_device() {
            return Ok(Landing::Device(path));
        }
        let what = if kind.is_dir() {
            "a directory"
        } else if kind.is_fifo() {
            "a FIFO"
        } else if kind.is_socket() {
            "a socket"
        } else if kind.is_block_device() {
            "a block device"
        } else {
            "not a regular file"
        };
        return Err(write_error(
            target,
            std::io::Error::other(format!("is {what}; outputs are regular files")),
        ));
    }
    Err(write_error(
        target,
        std::io::Error::other("too many levels of symbolic links"),
    ))
}

/// Fail now, before any long work, if `target` cannot be written: creates
/// and removes the temporary that [`write_atomic`] will use (a device is
/// opened for writing and closed).
pub fn check_writable(target: &Path) -> Result<()> {
    match landing(target)? {
        Landing::Device(path) => std::fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .map(drop)
            .map_err(|e| write_error(target, e)),
        Landing::File(path) => temporary(&path)
            .and_then(|temp| temp.close())
            .map_err(|e| write_error(target, e)),
    }
}

/// Write `bytes` to a hidden temporary beside `target`, sync it and rename it
/// over `target`, so a reader sees the old file or the whole new one, never a
/// part. The temporary is removed if anything fails. See `landing` for
/// symbolic links, devices and FIFOs.
pub fn write_atomic(target: &Path, bytes: &[u8]) -> Result<()> {
    write_all_atomic(&[(target, bytes)])
}

/// Write every `(target, bytes)` or none: each goes to its temporary first,
/// and only when all of them are written and synced are they renamed into
/// place. A failure removes every temporary, and no target is touched. A
/// symbolic link is written through, a character device in place (after
/// every file is ready), and anything else that is not a regular file is
/// refused before anything is written.
pub fn write_all_atomic(outputs: &[(&Path, &[u8])]) -> Result<()> {
    let landings = outputs
        .iter()
        .map(|(target, _)| landing(target))
        .collect::<Result<Vec<_>>>()?;
    // Every temporary is removed when `temps` drops, unless persisted first.
    let mut temps = Vec::with_capacity(outputs.len());
    for ((target, bytes), landing) in outputs.iter().zip(&landings) {
        let Landing::File(path) = landing else {
            continue;
        };
        remove_stale_temporaries(path);
        let written = temporary(path).and_then(|mut temp| {
            let file = temp.as_file_mut();
            file.write_all(bytes)?;
            file.sync_all()?;
            Ok(temp)
        });
        temps.push((*target, path, written.map_err(|e| write_error(target, e))?));
    }
    for ((target, bytes), landing) in outputs.iter().zip(&landings) {
        let Landing::Device(path) = landing else {
            continue;
        };
        std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|mut device| device.write_all(bytes).and_then(|()| device.flush()))
            .map_err(|e| write_error(target, e))?;
    }
    for (target, path, temp) in temps {
        temp.persist(path)
            .map_err(|e| write_error(target, e.error))?;
    }
    Ok(())
}

/// Remove the temporaries left in `target`'s directory by processes that no
/// longer run (a `kill -9` mid-write): every `.NAME.PID.XXXXXX.tmp` (or the
/// older `.NAME.PID.tmp`), whatever its NAME, whose PID has no `/proc`
/// entry or is a zombie, so the `.svg` temporaries of a killed `render --svg` go with the
/// next command writing there even when it writes no SVG. The directory is
/// listed once per process, not once per file written (30 fronts into a
/// 100,000-entry directory list it once). Where there is no `/proc`,
/// nothing is removed.
fn remove_stale_temporaries(target: &Path) {
    static LISTED: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());
    let dir = match target.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    if !Path::new("/proc/self").exists() {
        return;
    }
    {
        let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
        let mut listed = LISTED
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if listed.contains(&dir) {
            return;
        }
        listed.push(dir);
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let Some(pid) = temporary_pid(&entry.file_name().to_string_lossy()) else {
            continue;
        };
        if pid != std::process::id() && !running(pid) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Whether process `pid` runs: it has a `/proc` entry and is not a zombie
/// (killed, its parent gone, not yet reaped by an init that reaps late).
fn running(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        // `PID (COMM) STATE ...`; COMM may hold spaces and parentheses.
        Ok(stat) => stat
            .rsplit_once(')')
            .is_none_or(|(_, rest)| !rest.trim_start().starts_with('Z')),
        Err(_) => Path::new(&format!("/proc/{pid}")).exists(),
    }
}

/// The PID in a file name of our temporaries' pattern,
/// `.NAME.PID.XXXXXX.tmp` (XXXXXX: [`TEMP_RAND`] letters and digits) or
/// the older `.NAME.PID.tmp`, NAME not empty; None for any other name.
fn temporary_pid(file: &str) -> Option<u32> {
    let rest = file.strip_prefix('.')?.strip_suffix(".tmp")?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let (head, last) = rest.rsplit_once('.')?;
    let (name, pid) = match head.rsplit_once('.') {
        Some((name, pid))
            if digits(pid)
                && last.len() == TEMP_RAND
                && last.bytes().all(|b| b.is_ascii_alphanumeric()) =>
        {
            (name, pid)
        }
        _ => (head, last),
    };
    (!name.is_empty() && digits(pid))
        .then(|| pid.parse().ok())
        .flatten()
}

#[cfg(test)]
mod tests {
    use super::temporary_pid;

    #[test]
    fn our_temporaries_are_told_by_their_pattern() {
        assert_eq!(temporary_pid(".f.json.123.aB3xY9.tmp"), Some(123));
        assert_eq!(temporary_pid(".top.svg.77.000000.tmp"), Some(77));
        assert_eq!(temporary_pid(".f.json.123.tmp"), Some(123));
        assert_eq!(temporary_pid(".a.5.tmp"), Some(5));
        // Not ours: no name, no PID, a random part of the wrong length or
        // characters, no leading dot or no suffix.
        assert_eq!(temporary_pid("..123.aB3xY9.tmp"), None);
        assert_eq!(temporary_pid(".f.json.tmp"), None);
        assert_eq!(temporary_pid(".f.json.x1.aB3xY9.tmp"), None);
        assert_eq!(temporary_pid(".f.json.123.aB3-Y9.tmp"), None);
        assert_eq!(temporary_pid("f.json.123.aB3xY9.tmp"), None);
        assert_eq!(temporary_pid(".f.json.123.aB3xY9"), None);
        assert_eq!(temporary_pid(".tmp"), None);
    }
}
