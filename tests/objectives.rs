//! The objective set through the binary: a scenario that plans the flight
//! time F5 as well as F1..F4, its front, picks, pictures and comparisons,
//! and the bad inputs of the `objectives` and `uav.speeds` fields. F5 is
//! recomputed here from each member's waypoints by its definition (SPEC
//! objective F5 in docs/scenarios.md), not by the crate's code.

mod common;

use common::{nmopso, ok};
use serde_json::Value;
use std::path::Path;

const SCENARIOS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");

/// A copy of the scenario `name` in `dir` as `s.json`, edited by `edit`.
fn copy(dir: &Path, name: &str, edit: impl FnOnce(&mut Value)) {
    let text = std::fs::read_to_string(Path::new(SCENARIOS).join(format!("{name}.json")))
        .expect("scenario");
    let mut v: Value = serde_json::from_str(&text).expect("json");
    if let Some(zones) = v["no_fly"].as_str() {
        v["no_fly"] = format!("{SCENARIOS}/{zones}").into();
    }
    edit(&mut v);
    std::fs::write(dir.join("s.json"), v.to_string()).expect("write");
}

fn five(v: &mut Value) {
    v["objectives"] = serde_json::json!(["F1", "F2", "F3", "F4", "F5"]);
    v["uav"]["speeds"] = serde_json::json!({"cruise": 8.0, "climb": 2.0, "descent": 1.0});
}

/// Seconds from `a` to `b` at 8 m/s across, 2 m/s up and 1 m/s down: the
/// longest of the three that apply.
fn seconds(a: &[f64], b: &[f64]) -> f64 {
    let run = (b[0] - a[0]).hypot(b[1] - a[1]) / 8.0;
    let dz = b[2] - a[2];
    run.max(if dz > 0.0 { dz / 2.0 } else { -dz / 1.0 })
}

fn points(solution: &Value) -> Vec<Vec<f64>> {
    solution["waypoints"]
        .as_array()
        .expect("waypoints")
        .iter()
        .map(|p| {
            p.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn objectives(solution: &Value) -> Vec<f64> {
    solution["objectives"]
        .as_array()
        .expect("objectives")
        .iter()
        .map(|v| v.as_f64().expect("finite"))
        .collect()
}

fn error_line(out: &std::process::Output, code: i32, words: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    for w in words {
        assert!(err.contains(w), "`{w}` not in {err}");
    }
}

/// Plans the five-objective copy of christmas-geo into `dir/f.json`.
fn plan_five(dir: &Path) -> Value {
    copy(dir, "christmas-geo", five);
    let out = nmopso(
        dir,
        &[
            "plan",
            "s.json",
            "--iterations",
            "40",
            "--seed",
            "2",
            "--out",
            "f.json",
        ],
    );
    let stdout = ok(&out);
    assert!(stdout.contains("F5 time"), "{stdout}");
    serde_json::from_str(&std::fs::read_to_string(dir.join("f.json")).unwrap()).unwrap()
}

#[test]
fn a_five_objective_front_holds_each_members_flight_time_and_no_member_dominates_another() {
    let dir = tempfile::tempdir().unwrap();
    let front = plan_five(dir.path());
    let solutions = front["solutions"].as_array().unwrap();
    assert!(solutions.len() > 1);
    let mut spread = (f64::INFINITY, 0.0f64);
    for s in solutions {
        let f = objectives(s);
        assert_eq!(f.len(), 5, "{f:?}");
        let p = points(s);
        let path: f64 = p.windows(2).map(|w| seconds(&w[0], &w[1])).sum();
        let straight = seconds(&p[0], &p[p.len() - 1]);
        let f5 = 1.0 - straight / path;
        assert!((f[4] - f5).abs() < 1e-9, "F5 {} against {f5}", f[4]);
        spread = (spread.0.min(f[4]), spread.1.max(f[4]));
    }
    assert!(
        spread.1 > spread.0,
        "every member has the same F5: {spread:?}"
    );
    let all: Vec<Vec<f64>> = solutions.iter().map(objectives).collect();
    for a in &all {
        for b in &all {
            let dominates =
                a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y);
            assert!(!dominates, "{a:?} dominates {b:?}");
        }
    }
    assert_eq!(front["metrics"]["objectives"].as_array().unwrap().len(), 5);
}

#[test]
fn min_f5_picks_the_fastest_member_and_the_pictures_draw_five_objectives() {
    let dir = tempfile::tempdir().unwrap();
    let front = plan_five(dir.path());
    let f5: Vec<f64> = front["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| objectives(s)[4])
        .collect();
    let fastest = f5
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    // Ties go to the knee; with distinct values the argmin is the pick.
    assert_eq!(f5.iter().filter(|&&v| v == *fastest.1).count(), 1);
    let out = nmopso(
        dir.path(),
        &[
            "export",
            "f.json",
            "--pick",
            "min-f5",
            "--geojson",
            "f.geojson",
        ],
    );
    let stdout = ok(&out);
    assert!(
        stdout.contains(&format!("picked index:{} (min-f5)", fastest.0)),
        "{stdout}"
    );
    let geojson: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("f.geojson")).unwrap())
            .unwrap();
    let props = &geojson["features"][0]["properties"];
    assert!(props["f5"].is_number(), "{props}");
    let out = nmopso(dir.path(), &["render", "f.json", "--out-dir", "pics"]);
    ok(&out);
    assert!(dir.path().join("pics").read_dir().unwrap().count() > 0);
    // Weights need one per objective: four are refused on a five-objective front.
    let out = nmopso(
        dir.path(),
        &[
            "export",
            "f.json",
            "--pick",
            "weights:1,1,1,1",
            "--geojson",
            "g.geojson",
        ],
    );
    error_line(&out, 2, &["--pick", "5 objectives"]);
    assert!(!dir.path().join("g.geojson").exists());
}

/// A scenario to copy, its edit, and the words its error line must hold.
type Case = (&'static str, fn(&mut Value), &'static [&'static str]);

#[test]
fn a_bad_objective_set_or_speed_is_one_line_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases: [Case; 4] = [
        (
            "christmas-geo",
            |v| v["objectives"] = serde_json::json!(["F1", "F2", "F3"]),
            &["s.json", "objectives", "F5"],
        ),
        (
            "christmas-3",
            five,
            &["s.json", "objectives", "metric frame"],
        ),
        (
            "christmas-geo",
            |v| v["uav"]["speeds"] = serde_json::json!({"cruise": 8.0}),
            &["s.json", "uav.speeds", "F5"],
        ),
        (
            "christmas-geo",
            |v| {
                five(v);
                v["uav"]["speeds"]["climb"] = serde_json::json!(0.0);
            },
            &["s.json", "uav.speeds.climb", "> 0"],
        ),
    ];
    for (name, edit, words) in cases {
        copy(d, name, edit);
        let out = nmopso(
            d,
            &["plan", "s.json", "--iterations", "2", "--out", "f.json"],
        );
        error_line(&out, 2, words);
        assert!(!d.join("f.json").exists());
    }
}

#[test]
fn min_f5_on_a_four_objective_front_and_a_mixed_comparison_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(&nmopso(
        d,
        &["plan", "field", "--iterations", "5", "--out", "f.json"],
    ));
    let out = nmopso(
        d,
        &[
            "export",
            "f.json",
            "--pick",
            "min-f5",
            "--geojson",
            "g.geojson",
        ],
    );
    error_line(&out, 2, &["--pick", "min-f5", "4 objectives"]);
    copy(d, "field", |v| {
        five(v);
        v["name"] = "field-timed".into();
    });
    let out = nmopso(
        d,
        &[
            "compare",
            "field",
            "s.json",
            "--seeds",
            "1",
            "--iterations",
            "2",
            "--out",
            "cmp",
        ],
    );
    error_line(&out, 2, &["field-timed", "one objective set"]);
    assert!(!d.join("cmp").exists());
}
