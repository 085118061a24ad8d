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

/// Remove temporaries of `target` left by a process that no longer runs (a
/// `kill -9` mid-write): `.NAME.PID.XXXXXX.tmp` (or the older `.NAME.PID.tmp`)
/// whose PID has no `/proc` entry. Where there is no `/proc`, nothing is
/// removed.
fn remove_stale_temporaries(target: &Path) {
    let (Some(dir), Some(name)) = (target.parent(), target.file_name()) else {
        return;
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    if !Path::new("/proc/self").exists() {
        return;
    }
    let prefix = format!(".{}.", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().to_string();
        let Some(pid) = file
            .strip_prefix(&prefix)
            .and_then(|rest| rest.strip_suffix(".tmp"))
            .and_then(stale_pid)
        else {
            continue;
        };
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// The PID of a temporary's `PID.XXXXXX` (or older `PID`) middle part; None
/// for anything else, such as the temporary of a target whose name merely
/// starts with this one's (`.a.5.PID.XXXXXX.tmp` seen from `a`).
fn stale_pid(middle: &str) -> Option<u32> {
    let (pid, rand) = middle.split_once('.').unwrap_or((middle, ""));
    let rand_ok = rand.is_empty()
        || (rand.len() == TEMP_RAND && rand.bytes().all(|b| b.is_ascii_alphanumeric()));
    (rand_ok && pid.bytes().all(|b| b.is_ascii_digit()))
        .then(|| pid.parse().ok())
        .flatten()
}
