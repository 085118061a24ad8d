//! Criterion bench of a sweep's start-up with many scenario files
//! (`Sweep::from_file`: read, parse and check every scenario against the
//! others): `cargo bench --bench sweep` (`-- --noplot` where criterion
//! finds no font for its plots). Linear means the time per
//! scenario is the same at 500 and at 4,000 files; the duplicate check
//! that compared each scenario with all before it made it grow with the
//! number of files (1,000 files 5 s, 8,000 files 240 s). Measured: 14.4 ms
//! for 500 files, 126 ms for 4,000 (35 and 32 thousand files a second).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nmopso::sweep::Sweep;
use std::hint::black_box;
use std::path::{Path, PathBuf};

/// A sweep file naming `n` distinct scenario files of `field`'s shape in
/// `dir`.
fn sweep_of(dir: &Path, n: usize) -> PathBuf {
    let mut names = Vec::with_capacity(n);
    for i in 0..n {
        let name = format!("s{i}.json");
        let scenario = serde_json::json!({
            "name": "s", "frame": "local",
            "terrain": {"flat": {"height": 0, "width": 100, "length": 100}},
            "start": [5, 5, 10], "goal": [95, 95, 10],
            "altitude": {"min": 5, "max": 30},
            "uav": {"size": 0.5, "danger_distance": 5},
            "threats": [{"x": 30.0 + i as f64 * 0.001, "y": 28, "radius": 8}],
            "nodes": 10
        });
        std::fs::write(dir.join(&name), scenario.to_string()).expect("write");
        names.push(name);
    }
    let sweep = serde_json::json!({"scenarios": names, "seeds": [1]});
    let path = dir.join("sweep.json");
    std::fs::write(&path, sweep.to_string()).expect("write");
    path
}

fn start_up(c: &mut Criterion) {
    let mut group = c.benchmark_group("sweep start-up");
    group.sample_size(10);
    for n in [500, 4000] {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = sweep_of(dir.path(), n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(format!("{n} scenario files"), |b| {
            b.iter(|| black_box(Sweep::from_file(&path).expect("valid sweep")))
        });
    }
    group.finish();
}

criterion_group!(benches, start_up);
criterion_main!(benches);
