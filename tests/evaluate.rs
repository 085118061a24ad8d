//! `nmopso evaluate`: paths in, F1..F4 and feasibility out, on the built-in
//! `field` (flat ground at 0, start (5, 5, 10), goal (95, 95, 10), band
//! 5..30 m, UAV 0.5 m, danger distance 5 m, threats (30, 28, 8),
//! (58, 42, 10), (36, 70, 9), (76, 74, 7), 10 interior nodes). Expected
//! values are worked out here from the paper's formulas, not by the crate.

use serde_json::{Value, json};
use std::process::Command;

fn evaluate(paths: &Value) -> (i32, Value, String) {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("paths.json");
    std::fs::write(&file, paths.to_string()).expect("write");
    let o = Command::new(env!("CARGO_BIN_EXE_nmopso"))
        .args(["evaluate", "field"])
        .arg(&file)
        .output()
        .expect("runs");
    let out = serde_json::from_slice(&o.stdout).unwrap_or(Value::Null);
    (
        o.status.code().unwrap_or(-1),
        out,
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn objectives(v: &Value) -> Vec<Option<f64>> {
    v["objectives"]
        .as_array()
        .expect("a list")
        .iter()
        .map(Value::as_f64)
        .collect()
}

fn close(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() < 1e-12)
}

#[test]
fn waypoints_and_navigation_variables_score_by_the_papers_formulas() {
    // 1. The straight line at 10 m, nodes evenly spaced (11 segments of
    //    |d| / 11 = 11.57 m, above r_min = |d| / 30): F1 = 1 - |d| / |d| = 0,
    //    F4 = 0 (no turn), F3 = mean 2 |10 - 17.5| / 25 = 0.6, and it passes
    //    1.41 m from threat 1's axis (|30 - 28| / sqrt 2), inside D + R =
    //    8.5: F2 infinite, infeasible.
    let straight: Vec<[f64; 3]> = (1..=10)
        .map(|k| {
            let t = k as f64 / 11.0;
            [5.0 + 90.0 * t, 5.0 + 90.0 * t, 10.0]
        })
        .collect();
    // 2. The same line as navigation variables: the start frame looks at
    //    the goal (level: start and goal are both 10 m up), no turn, no
    //    climb, r = |d| / 11.
    let d = 90.0 * 2f64.sqrt();
    let nav: Vec<f64> = (0..10).flat_map(|_| [d / 11.0, 0.0, 0.0]).collect();
    // 3. Round the threats by the map's bottom and right edges at the
    //    band's middle, 17.5 m: start, (50, 5), (95, 5), (95, 50), goal.
    //    No node or segment within S + D + R of a threat (threat 1 is 23 m
    //    from y = 5 against 13.5, threat 4 19 m from x = 95 against 12.5):
    //    F2 = 0. F3 = 0. F1 and F4 from the segment vectors below.
    let around = [[50.0, 5.0, 17.5], [95.0, 5.0, 17.5], [95.0, 50.0, 17.5]];
    // Start and goal included: they are dropped.
    let mut with_ends = vec![[5.0, 5.0, 10.0]];
    with_ends.extend(around);
    with_ends.push([95.0, 95.0, 10.0]);
    let paths = json!([
        {"waypoints": straight},
        {"nav": nav},
        {"waypoints": around},
        {"waypoints": with_ends},
    ]);
    let (code, out, err) = evaluate(&paths);
    assert_eq!(code, 0, "{err}");
    let out = out.as_array().expect("a list").clone();
    assert_eq!(out.len(), 4);
    for o in &out[..2] {
        let f = objectives(o);
        assert_eq!(o["feasible"], false);
        assert!(f[0].is_some_and(|v| v.abs() < 1e-12), "{f:?}");
        assert_eq!(f[1], None);
        assert!(close(f[2], 0.6), "{f:?}");
        assert!(f[3].is_some_and(|v| v.abs() < 1e-6), "{f:?}");
    }
    let segments = [
        [45.0, 0.0, 7.5],
        [45.0, 0.0, 0.0],
        [0.0, 45.0, 0.0],
        [0.0, 45.0, -7.5],
    ];
    let norm = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let total: f64 = segments.iter().map(norm).sum();
    let f1 = 1.0 - d / total;
    let turns: f64 = segments
        .windows(2)
        .map(|w| {
            let dot = w[0][0] * w[1][0] + w[0][1] * w[1][1] + w[0][2] * w[1][2];
            (dot / (norm(&w[0]) * norm(&w[1]))).acos()
        })
        .sum();
    let f4 = turns / (3.0 * std::f64::consts::PI);
    for o in &out[2..] {
        let f = objectives(o);
        assert_eq!(o["feasible"], true, "{f:?}");
        assert!(
            close(f[0], f1) && close(f[1], 0.0) && close(f[2], 0.0),
            "{f:?}"
        );
        assert!(close(f[3], f4), "{f:?} against {f4}");
    }
    // The hand-worked numbers themselves: F1 = 1 - 127.28 / 181.24.
    assert!((f1 - 0.2977).abs() < 1e-4, "{f1}");
}

#[test]
fn a_vector_of_the_wrong_length_is_bad_input() {
    let (code, _, err) = evaluate(&json!([{"nav": [1.0, 0.0, 0.0]}]));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("[0].nav") && err.contains("30 numbers"),
        "{err}"
    );
    let (code, _, err) = evaluate(&json!([{"path": []}]));
    assert_eq!(code, 2, "{err}");
}
