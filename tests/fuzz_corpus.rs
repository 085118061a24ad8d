//! The fuzz corpus (fuzz/corpus/TARGET/*) and crash reproducers
//! (fuzz/artifacts/TARGET/*, if any are kept) replayed through each target's
//! `check` on stable, so what the fuzzer found stays fixed. Each target is
//! one file in fuzz/fuzz_targets/; a corpus directory without a target here
//! fails the test, so a new target is not forgotten.

// The targets' `cfg(fuzzing)` is set by cargo-fuzz, unknown here.
#![allow(unexpected_cfgs)]
// Each target is a crate of its own under cargo-fuzz and includes
// fuzz/src/scratch.rs itself; here the four targets share one crate.
#![allow(clippy::duplicate_mod)]

use std::path::Path;

#[path = "../fuzz/fuzz_targets/front.rs"]
mod front;
#[path = "../fuzz/fuzz_targets/geotiff.rs"]
mod geotiff;
#[path = "../fuzz/fuzz_targets/scenario.rs"]
mod scenario;
#[path = "../fuzz/fuzz_targets/sweep.rs"]
mod sweep;
#[path = "../fuzz/fuzz_targets/zones.rs"]
mod zones;

/// A target's name and its `check`.
type Target = (&'static str, fn(&[u8]));

const TARGETS: [Target; 5] = [
    ("front", front::check),
    ("geotiff", geotiff::check),
    ("scenario", scenario::check),
    ("sweep", sweep::check),
    ("zones", zones::check),
];

fn fuzz_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz"))
}

/// The files of `fuzz/<kind>/<target>`, sorted (none if it is absent).
fn inputs(kind: &str, target: &str) -> Vec<std::path::PathBuf> {
    let Ok(dir) = std::fs::read_dir(fuzz_dir().join(kind).join(target)) else {
        return Vec::new();
    };
    let mut files: Vec<_> = dir
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

fn replay(target: &str) {
    let (_, check) = TARGETS.iter().find(|(n, _)| *n == target).unwrap();
    let corpus = inputs("corpus", target);
    assert!(!corpus.is_empty(), "fuzz/corpus/{target} is empty");
    for file in corpus.iter().chain(&inputs("artifacts", target)) {
        let data = std::fs::read(file).unwrap();
        let result = std::panic::catch_unwind(|| check(&data));
        assert!(result.is_ok(), "{} panicked", file.display());
    }
}

#[test]
fn every_corpus_has_a_target_and_every_target_a_corpus() {
    let mut dirs: Vec<String> = std::fs::read_dir(fuzz_dir().join("corpus"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    dirs.sort();
    let mut targets: Vec<String> = std::fs::read_dir(fuzz_dir().join("fuzz_targets"))
        .unwrap()
        .map(|e| {
            let name = e.unwrap().file_name().to_string_lossy().to_string();
            name.trim_end_matches(".rs").to_string()
        })
        .collect();
    targets.sort();
    let known: Vec<String> = TARGETS.iter().map(|(n, _)| n.to_string()).collect();
    assert_eq!(dirs, known, "fuzz/corpus/* against TARGETS");
    assert_eq!(targets, known, "fuzz/fuzz_targets/*.rs against TARGETS");
}

#[test]
fn front_corpus() {
    replay("front");
}

#[test]
fn geotiff_corpus() {
    replay("geotiff");
}

#[test]
fn scenario_corpus() {
    replay("scenario");
}

#[test]
fn sweep_corpus() {
    replay("sweep");
}

#[test]
fn zones_corpus() {
    replay("zones");
}
