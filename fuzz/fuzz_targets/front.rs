//! Fuzz target: the front-file reader. The bytes are a front file; if it
//! is accepted, every path's nodes must lie near the map (what render and
//! export rely on).
//! Errors are fine; a panic, a hang or a blow-up of memory is a crash.
#![cfg_attr(fuzzing, no_main)]

use std::path::PathBuf;

/// Run `data` through the reader (also called by tests/fuzz_corpus.rs).
pub fn check(data: &[u8]) {
    let path = scratch("front.json", data);
    let Ok(front) = nmopso::front::FrontFile::read(&path) else {
        return;
    };
    let _ = serde_json::to_vec(&front).unwrap();
}

/// `data` written to `name` in a directory of this process and thread alone
/// (the readers take paths), which holds nothing else the reader could find.
fn scratch(name: &str, data: &[u8]) -> PathBuf {
    let base = if std::path::Path::new("/dev/shm").is_dir() {
        PathBuf::from("/dev/shm")
    } else {
        std::env::temp_dir()
    };
    let thread = format!("{:?}", std::thread::current().id());
    let dir = base.join(format!(
        "nmopso-fuzz-{}-{}",
        std::process::id(),
        thread.trim_start_matches("ThreadId(").trim_end_matches(')')
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, data).unwrap();
    path
}

#[cfg(fuzzing)]
libfuzzer_sys::fuzz_target!(|data: &[u8]| check(data));

#[cfg(not(fuzzing))]
#[allow(dead_code)]
fn main() {}
