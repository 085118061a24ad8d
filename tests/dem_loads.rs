//! A sweep reads each DEM once, however many scenarios and node counts
//! use it: traced by strace, a sweep of two `geo` scenarios over
//! ChristmasGeo.tif at two node counts (four problems, twelve runs) opens
//! the DEM file as often as a sweep of one of them at one node count (one
//! problem, three runs) does, and no more often than one `validate`.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

/// How many times `args`, run in `dir` and traced by strace, opened a file
/// whose name ends in `name` (successful opens only).
fn opens(dir: &Path, name: &str, args: &[&str]) -> usize {
    let trace = dir.join(format!("trace-{}", args[0]));
    let out = Command::new("strace")
        .current_dir(dir)
        .arg("-f")
        .args(["-e", "trace=open,openat", "-o"])
        .arg(&trace)
        .arg(BIN)
        .args(args)
        .env_remove("NMOPSO_DATA_DIR")
        .output()
        .expect("strace");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&trace).unwrap();
    let quoted = format!("{name}\"");
    text.lines()
        .filter(|l| l.contains(&quoted) && !l.contains("= -1 "))
        .count()
}

#[test]
fn a_sweep_opens_each_dem_as_often_as_one_validate() {
    if Command::new("strace").arg("-V").output().is_err() {
        // .ci/run installs strace; elsewhere its absence is a skip, said.
        assert!(
            std::env::var_os("CI").is_none(),
            "strace is missing under CI"
        );
        eprintln!("skipped: strace is not installed");
        return;
    }
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    std::fs::create_dir_all(root.join("scenarios")).unwrap();
    std::fs::create_dir_all(root.join("data")).unwrap();
    for file in ["ChristmasGeo.tif", "christmas-geo-zones.geojson"] {
        std::fs::copy(repo.join("data").join(file), root.join("data").join(file)).unwrap();
    }
    let text = std::fs::read_to_string(repo.join("scenarios/christmas-geo.json")).unwrap();
    let mut b: serde_json::Value = serde_json::from_str(&text).unwrap();
    std::fs::write(root.join("scenarios/a.json"), &text).unwrap();
    // A second scenario over the same DEM and area: another name, one
    // threat fewer.
    b["name"] = "christmas-geo-b".into();
    b["threats"].as_array_mut().unwrap().pop();
    std::fs::write(root.join("scenarios/b.json"), b.to_string()).unwrap();
    std::fs::write(
        root.join("four.sweep.json"),
        r#"{"scenarios": ["scenarios/a.json", "scenarios/b.json"], "seeds": "1..3",
            "params": {"iterations": [2], "particles": [10], "nodes": [8, 10]}}"#,
    )
    .unwrap();
    std::fs::write(
        root.join("one.sweep.json"),
        r#"{"scenarios": ["scenarios/a.json"], "seeds": "1..3",
            "params": {"iterations": [2], "particles": [10]}}"#,
    )
    .unwrap();
    let sweep = |file: &str, out: &str, runs: usize| {
        let n = opens(
            root,
            "ChristmasGeo.tif",
            &["sweep", file, "--out", out, "--quiet"],
        );
        let lines = std::fs::read_to_string(root.join(out)).unwrap();
        assert_eq!(lines.lines().count(), runs, "{lines}");
        n
    };

    let validate = opens(root, "ChristmasGeo.tif", &["validate", "scenarios/a.json"]);
    let one = sweep("one.sweep.json", "one.jsonl", 3);
    assert!(
        (1..=validate).contains(&one),
        "a sweep of one problem opened the DEM {one} times, one validate {validate}"
    );
    let four = sweep("four.sweep.json", "four.jsonl", 12);
    assert_eq!(
        four, one,
        "a sweep of 4 problems opened the DEM {four} times, one of 1 problem {one}"
    );
}
