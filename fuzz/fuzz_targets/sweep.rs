//! Fuzz target: the sweep-file reader. The bytes are a sweep file; if it
//! is accepted, its first, middle and last runs are enumerated.
//! Errors are fine; a panic, a hang or a blow-up of memory is a crash.
#![cfg_attr(fuzzing, no_main)]

use std::path::PathBuf;

/// Run `data` through the reader (also called by tests/fuzz_corpus.rs).
pub fn check(data: &[u8]) {
    let path = scratch("sweep.json", data);
    let Ok(sweep) = nmopso::sweep::Sweep::from_file(&path) else {
        return;
    };
    let n = sweep.len().expect("a valid sweep counts its runs");
    assert!(n > 0);
    for i in [0, n / 2, n - 1] {
        let _ = sweep.run(i);
    }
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
