//! `nmopso scenarios generate --seed K [--out FILE]` through the binary:
//! the file it writes plans and validates from any directory, is the same
//! for the same K and differs between Ks, keeps what `compare::generate`
//! promises (checked here from the file's own numbers), and the command's
//! errors are one line with the crate's exit codes. `nmopso scenarios`
//! still lists the built-ins.

use serde_json::Value;
use std::path::Path;
use std::process::Output;

mod common;
use common::{nmopso, ok};

/// Exit code and stderr of a run that must fail with one line.
fn fails(out: &Output) -> (i32, String) {
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
    assert!(err.starts_with("error: "), "{err:?}");
    (out.status.code().unwrap_or(-1), err)
}

fn generated(dir: &Path, seed: u64) -> String {
    ok(&nmopso(
        dir,
        &["scenarios", "generate", "--seed", &seed.to_string()],
    ))
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

fn xyz(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("[x, y, h]");
    assert_eq!(a.len(), 3, "{v}");
    [num(&a[0]), num(&a[1]), num(&a[2])]
}

/// What `compare::generate` promises of scenario `k`, from the file alone.
fn check_promises(k: u64, s: &Value) {
    assert_eq!(s["name"], format!("generated-{k}"));
    assert_eq!(s["frame"], "grid");
    // The DEM of christmas-1 for even k, of christmas-3 for odd, by the
    // name the built-in scenarios give it.
    let dem = if k.is_multiple_of(2) {
        "ChrismasTerrain.tif"
    } else {
        "ChrismasTerrain2.tif"
    };
    assert_eq!(s["terrain"]["dem"], dem, "{k}");
    assert_eq!(s["terrain_check"], "nodes", "{k}");
    assert_eq!(num(&s["altitude"]["min"]), 100.0);
    assert_eq!(num(&s["altitude"]["max"]), 200.0);
    let (start, goal) = (xyz(&s["start"]), xyz(&s["goal"]));
    assert_eq!((start[2], goal[2]), (150.0, 150.0), "{k}");
    // Each within 20..120 cells of a corner of the 900-cell square, in
    // both coordinates, the two corners opposite.
    let corner = |p: [f64; 3]| -> [bool; 2] {
        [0, 1].map(|i| {
            let near_low = (20.0..120.0).contains(&p[i]);
            let near_high = (780.0..=880.0).contains(&p[i]);
            assert!(near_low || near_high, "{k}: {p:?}");
            near_high
        })
    };
    let (a, b) = (corner(start), corner(goal));
    assert!(a[0] != b[0] && a[1] != b[1], "{k}: {start:?} {goal:?}");
    let apart = (goal[0] - start[0]).hypot(goal[1] - start[1]);
    assert!(apart >= 0.7 * 900.0 * 2f64.sqrt(), "{k}: {apart}");
    // 6 to 9 threats, radius 40..80, centres in 150..750, each danger zone
    // (R + S + D, S = 1, D = 10) plus 20 cells clear of start and goal.
    assert_eq!(num(&s["uav"]["size"]), 1.0);
    assert_eq!(num(&s["uav"]["danger_distance"]), 10.0);
    let threats = s["threats"].as_array().expect("threats");
    assert!((6..=9).contains(&threats.len()), "{k}: {}", threats.len());
    for t in threats {
        let (x, y, r) = (num(&t["x"]), num(&t["y"]), num(&t["radius"]));
        assert!((40.0..80.0).contains(&r), "{k}: {t}");
        assert!(
            (150.0..750.0).contains(&x) && (150.0..750.0).contains(&y),
            "{k}: {t}"
        );
        for p in [start, goal] {
            assert!(
                (p[0] - x).hypot(p[1] - y) > r + 1.0 + 10.0 + 20.0,
                "{k}: {t} {p:?}"
            );
        }
    }
}

#[test]
fn generated_scenarios_keep_the_generators_promises_and_differ_by_seed() {
    let dir = tempfile::tempdir().unwrap();
    let mut seen = std::collections::HashSet::new();
    for k in 0..24 {
        let text = generated(dir.path(), k);
        let s: Value = serde_json::from_str(&text).expect("JSON");
        check_promises(k, &s);
        // Different threats (not only a different name) for each seed.
        assert!(
            seen.insert(s["threats"].to_string()),
            "{k} repeats a scenario"
        );
    }
    // Large seeds too.
    let s: Value = serde_json::from_str(&generated(dir.path(), u64::MAX)).unwrap();
    check_promises(u64::MAX, &s);
}

#[test]
fn the_file_is_deterministic_written_whole_and_plans_and_validates_from_any_directory() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(&nmopso(
        d,
        &["scenarios", "generate", "--seed", "7", "--out", "g7.json"],
    ));
    let file = std::fs::read_to_string(d.join("g7.json")).unwrap();
    // The same bytes as on stdout, and as a second run; seed 8 differs.
    assert_eq!(file, generated(d, 7));
    assert_eq!(file, generated(d, 7));
    assert_ne!(file, generated(d, 8));
    // Written over an existing file, nothing left beside it.
    std::fs::write(d.join("g8.json"), "old").unwrap();
    ok(&nmopso(
        d,
        &["scenarios", "generate", "--seed", "8", "--out", "g8.json"],
    ));
    assert_eq!(
        std::fs::read_to_string(d.join("g8.json")).unwrap(),
        generated(d, 8)
    );
    let names: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    // No data/ here: the DEM is the built-in copy.
    let v = ok(&nmopso(d, &["validate", "g7.json"]));
    assert!(v.contains("scenario generated-7 (g7.json): valid"), "{v}");
    assert!(v.contains("threats: "), "{v}");
    ok(&nmopso(
        d,
        &[
            "plan",
            "g7.json",
            "--particles",
            "20",
            "--iterations",
            "20",
            "--quiet",
            "--out",
            "g7.front.json",
        ],
    ));
    let front: Value =
        serde_json::from_slice(&std::fs::read(d.join("g7.front.json")).unwrap()).unwrap();
    assert_eq!(front["scenario"], "generated-7");
    assert!(!front["solutions"].as_array().unwrap().is_empty());
    // The front's problem is the file's: its threats, start and goal.
    let s: Value = serde_json::from_str(&file).unwrap();
    let threats = |v: &Value| -> Vec<[f64; 3]> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|t| [num(&t["x"]), num(&t["y"]), num(&t["radius"])])
            .collect()
    };
    assert_eq!(
        threats(&front["problem"]["threats"]),
        threats(&s["threats"])
    );
    let (start, fs) = (xyz(&s["start"]), xyz(&front["problem"]["start"]));
    assert_eq!(start[..2], fs[..2]);
    // And `evaluate` takes it: the front's first path, its nodes at their
    // heights above ground, scores as the front says.
    let first = &front["solutions"][0];
    let nodes: Vec<[f64; 3]> = first["waypoints"]
        .as_array()
        .unwrap()
        .iter()
        .zip(first["agl"].as_array().unwrap())
        .map(|(w, h)| {
            let w = xyz(w);
            [w[0], w[1], num(h)]
        })
        .collect();
    std::fs::write(
        d.join("paths.json"),
        serde_json::json!([{ "waypoints": nodes }]).to_string(),
    )
    .unwrap();
    let e: Value =
        serde_json::from_str(&ok(&nmopso(d, &["evaluate", "g7.json", "paths.json"]))).unwrap();
    assert_eq!(e[0]["feasible"], true, "{e}");
    for (a, b) in e[0]["objectives"]
        .as_array()
        .unwrap()
        .iter()
        .zip(first["objectives"].as_array().unwrap())
    {
        assert!((num(a) - num(b)).abs() < 1e-9, "{e} against {first}");
    }
}

#[test]
fn errors_are_one_line_and_the_listing_still_works() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let list = ok(&nmopso(d, &["scenarios"]));
    for name in ["field", "christmas-1", "christmas-4", "christmas-geo"] {
        assert!(list.lines().any(|l| l.starts_with(name)), "{list}");
    }
    // Bad input: exit 2.
    for args in [
        &["scenarios", "generate"][..],
        &["scenarios", "generate", "--seed", "x"],
        &["scenarios", "generate", "--seed", "-1"],
        &["scenarios", "generate", "--seed", "18446744073709551616"],
        &["scenarios", "generate", "--seed", "1", "--nodes", "5"],
        &["scenarios", "--seed", "1"],
        &["scenarios", "make"],
    ] {
        let (code, err) = fails(&nmopso(d, args));
        assert_eq!(code, 2, "{args:?}: {err}");
    }
    // An output that cannot be written: exit 1 (the crate's code for it),
    // the file named, nothing written.
    for out in ["missing/g.json", "."] {
        let (code, err) = fails(&nmopso(
            d,
            &["scenarios", "generate", "--seed", "1", "--out", out],
        ));
        assert_eq!(code, 1, "{out}: {err}");
        assert!(err.contains(out), "{err}");
    }
    assert_eq!(std::fs::read_dir(d).unwrap().count(), 0);
}
