//! DEMs read once per process by the commands that build many problems
//! (`sweep`, `compare`): while a [`Hold`] lives, each DEM's tags and each
//! window or whole raster read from it are kept, keyed by the file's
//! identity (device, inode, size and modification time, so a file replaced
//! under the same name is read again) and by what was read, and handed out
//! again as copies. A plan or validate holds none: it reads its DEM once
//! anyway, and a kept copy would only double its memory.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Mutex, MutexGuard, PoisonError};

use super::{Dem, DemSource, Header, Window};
use crate::Result;

/// What identifies a DEM's content: a file's place on its device and its
/// size and time, or a built-in copy's name.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum Identity {
    File {
        dev: u64,
        ino: u64,
        len: u64,
        modified: Option<std::time::SystemTime>,
    },
    BuiltIn(&'static str),
}

/// What was read of a DEM.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) enum Part {
    Header,
    Window(Window),
    /// Read whole, georeferenced ([`DemSource::read`]).
    Whole,
    /// Read whole for the `grid` frame ([`DemSource::read_grid`]).
    Grid,
}

enum Kept {
    Header(Header),
    Dem(Dem),
}

#[derive(Default)]
struct Cache {
    holds: usize,
    kept: HashMap<(Identity, Part), Kept>,
}

static CACHE: Mutex<Option<Cache>> = Mutex::new(None);

fn cache() -> MutexGuard<'static, Option<Cache>> {
    // A panic elsewhere while the lock was held leaves a map that is still
    // whole: every insert is a single call.
    CACHE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// While one lives, DEMs are kept (see the module's documentation); the
/// last one dropped frees them.
#[must_use = "the cache lives as long as the hold"]
pub struct Hold(());

/// Keep the DEMs read from now until the returned hold is dropped.
pub fn hold() -> Hold {
    cache().get_or_insert_with(Cache::default).holds += 1;
    Hold(())
}

impl Drop for Hold {
    fn drop(&mut self) {
        let mut cache = cache();
        if let Some(c) = cache.as_mut() {
            c.holds -= 1;
            if c.holds == 0 {
                *cache = None;
            }
        }
    }
}

/// The identity of `source`'s content; None if the file cannot be looked
/// at (reading it then reports why).
fn identity(source: &DemSource) -> Option<Identity> {
    match source {
        DemSource::BuiltIn(name) => Some(Identity::BuiltIn(name)),
        DemSource::File(path) => file_identity(path),
    }
}

#[cfg(unix)]
fn file_identity(path: &Path) -> Option<Identity> {
    use std::os::unix::fs::MetadataExt;
    let m = std::fs::metadata(path).ok()?;
    Some(Identity::File {
        dev: m.dev(),
        ino: m.ino(),
        len: m.len(),
        modified: m.modified().ok(),
    })
}

#[cfg(not(unix))]
fn file_identity(path: &Path) -> Option<Identity> {
    let _ = path;
    None
}

/// `source`'s tags: kept ones while a hold lives, else `read()`'s.
pub(super) fn header(source: &DemSource, read: impl FnOnce() -> Result<Header>) -> Result<Header> {
    let Some(key) = key(source, Part::Header) else {
        return read();
    };
    if let Some(Some(Kept::Header(h))) = cache().as_ref().map(|c| c.kept.get(&key)) {
        return Ok(h.clone());
    }
    let header = read()?;
    if let Some(c) = cache().as_mut() {
        c.kept.insert(key, Kept::Header(header.clone()));
    }
    Ok(header)
}

/// `part` of `source` as a DEM: a copy of a kept one while a hold lives
/// (with the path and name this `source` gives), else `read()`'s.
pub(super) fn dem(
    source: &DemSource,
    part: Part,
    read: impl FnOnce() -> Result<Dem>,
) -> Result<Dem> {
    let Some(key) = key(source, part) else {
        return read();
    };
    let kept = match cache().as_ref().map(|c| c.kept.get(&key)) {
        Some(Some(Kept::Dem(d))) => Some(d.clone()),
        _ => None,
    };
    if let Some(mut dem) = kept {
        dem.path = source.path();
        if let DemSource::File(p) = source {
            dem.name = super::file_name(p);
        }
        return Ok(dem);
    }
    let dem = read()?;
    if let Some(c) = cache().as_mut() {
        c.kept.insert(key, Kept::Dem(dem.clone()));
    }
    Ok(dem)
}

/// The cache's key for `part` of `source`, when a hold lives and the
/// source has an identity.
fn key(source: &DemSource, part: Part) -> Option<(Identity, Part)> {
    cache().as_ref()?;
    Some((identity(source)?, part))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::write::{GeoTiff, geotiff};

    fn write(path: &Path, heights: &[f32]) {
        let tiff = GeoTiff {
            columns: 3,
            rows: 2,
            heights,
            pixel_scale: [30.0, 30.0],
            tiepoint: [486_500.0, 5_013_500.0],
            epsg: 32633,
            citation: "WGS 84 / UTM zone 33N",
        };
        // A new file renamed over the old one, as an editor or a tool
        // rewriting a DEM does: another inode (and size or time).
        let tmp = path.with_extension("tmp");
        std::fs::write(&tmp, geotiff(&tiff).unwrap()).unwrap();
        std::fs::rename(&tmp, path).unwrap();
    }

    /// While a hold lives a window is read once and handed out again under
    /// the path it was asked for; a file replaced under the same name is
    /// read again.
    #[test]
    fn kept_windows_follow_the_file_and_the_hold() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.tif");
        write(&path, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let window = Window {
            col0: 1,
            row0: 0,
            columns: 2,
            rows: 2,
        };
        let kept = hold();
        let first = DemSource::File(path.clone()).read_window(window).unwrap();
        assert_eq!(first.heights(), &[2.0, 3.0, 5.0, 6.0]);
        // The same file by another name: the kept copy, with this name.
        let other = dir.path().join(".").join("d.tif");
        let again = DemSource::File(other.clone()).read_window(window).unwrap();
        assert_eq!(again.heights(), first.heights());
        assert_eq!(again.path(), other.as_path());
        write(&path, &[1.0, 20.0, 30.0, 4.0, 50.0, 60.0]);
        let replaced = DemSource::File(path.clone()).read_window(window).unwrap();
        assert_eq!(replaced.heights(), &[20.0, 30.0, 50.0, 60.0]);
        drop(kept);
    }
}
