//! Fuzz target: the sweep-file reader. The bytes are a sweep file; if it
//! is accepted, its first, middle and last runs are enumerated.
//! Errors are fine; a panic, a hang or a blow-up of memory is a crash.
#![cfg_attr(fuzzing, no_main)]

#[path = "../src/scratch.rs"]
mod scratch;
use scratch::scratch;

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

#[cfg(fuzzing)]
libfuzzer_sys::fuzz_target!(|data: &[u8]| check(data));

#[cfg(not(fuzzing))]
#[allow(dead_code)]
fn main() {}
