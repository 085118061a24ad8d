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

/// The front target's promise can fail: the corpus holds fronts the reader
/// accepts (so the promise is checked on real files, not never), each keeps
/// it, and the same front with one node moved just beyond the map's size
/// from the map (worked out here from the file's `problem.map`) breaks it.
#[test]
fn the_front_target_checks_the_nodes_of_the_fronts_it_accepts() {
    let mut accepted = 0;
    for file in inputs("corpus", "front") {
        let Ok(mut f) = nmopso::front::FrontFile::read(&file) else {
            continue;
        };
        accepted += 1;
        assert_eq!(front::nodes_near_map(&f), Ok(()), "{}", file.display());
        let [[x0, x1], [y0, y1]] = f.problem.map;
        let last = f.solutions.len() - 1;
        let k = f.solutions[last].waypoints.len() - 1;
        for p in [
            [x1 + (x1 - x0) * 1.001, y0, 0.0],
            [x0, y0 - (y1 - y0) * 1.001, 0.0],
            [x0, y0, f64::NAN],
        ] {
            let mut g = f.clone();
            g.solutions[last].waypoints[k] = p;
            let e = front::nodes_near_map(&g).unwrap_err();
            assert!(
                e.contains(&format!("solutions[{last}].waypoints[{k}]")),
                "{e}"
            );
        }
        // Exactly the map's size beyond the map is still near.
        f.solutions[last].waypoints[k] = [x1 + (x1 - x0), y0 - (y1 - y0), 0.0];
        assert_eq!(front::nodes_near_map(&f), Ok(()));
    }
    assert!(
        accepted >= 3,
        "only {accepted} front corpus files are accepted"
    );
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
