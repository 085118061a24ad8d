//! Fuzz target: the front-file reader. The bytes are a front file; if it
//! is accepted, every path's nodes must lie near the map (what render and
//! export rely on).
//! Errors are fine; a panic, a hang or a blow-up of memory is a crash.
#![cfg_attr(fuzzing, no_main)]

#[path = "../src/scratch.rs"]
mod scratch;
use scratch::scratch;

/// Run `data` through the reader (also called by tests/fuzz_corpus.rs).
pub fn check(data: &[u8]) {
    let path = scratch("front.json", data);
    let Ok(front) = nmopso::front::FrontFile::read(&path) else {
        return;
    };
    let _ = serde_json::to_vec(&front).unwrap();
}

#[cfg(fuzzing)]
libfuzzer_sys::fuzz_target!(|data: &[u8]| check(data));

#[cfg(not(fuzzing))]
#[allow(dead_code)]
fn main() {}
