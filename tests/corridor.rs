//! The corridor search (`nmopso::corridor`) and the inverse of the chain
//! (`NavEncoding::encode`): round trips against the chain itself, paths on
//! hand-made flat maps checked against distances computed here, the
//! binding constraint of a blocked map, and the binary's `--algorithm
//! lattice` and honest exit 3.

mod common;

use common::distance_to_segment as distance;
use nmopso::corridor::{Constraint, search};
use nmopso::params::Params;
use nmopso::path::{Bounds, Encoding, NavEncoding, Point};
use nmopso::problem::{Frame, Problem, Spec, Terrain, TerrainCheck, Threat};
use rand::{Rng, SeedableRng};
use std::process::Command;

/// Flat ground at 0, map 0..200 x 0..200, band 10..50, start (10, 10) and
/// goal (190, 190) at 30 m, 10 nodes; UAV size 1, danger 10.
fn flat(threats: Vec<Threat>, check: TerrainCheck) -> Problem {
    Problem::new(Spec {
        name: "flat".into(),
        frame: Frame::Local,
        terrain: Terrain::Flat(0.0),
        threats,
        start: [10.0, 10.0, 30.0],
        goal: [190.0, 190.0, 30.0],
        bounds: Bounds {
            x: [0.0, 200.0],
            y: [0.0, 200.0],
            h: [10.0, 50.0],
        },
        nodes: 10,
        uav_size: 1.0,
        danger_distance: 10.0,
    })
    .with_terrain_check(check)
}

#[test]
fn encoding_nodes_gives_back_the_variables_that_decode_to_them() {
    // Random variables within the bounds decode to nodes; encoding those
    // nodes gives the variables back, and they decode to the same nodes.
    let p = flat(Vec::new(), TerrainCheck::Nodes);
    let params = Params::default();
    let enc = NavEncoding::for_problem(&p, &params);
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let lo = enc.lower().to_vec();
    let mut checked = 0;
    for _ in 0..200 {
        // Where no clamp moves a node, the round trip is exact to rounding.
        let x: Vec<f64> = (0..lo.len())
            .map(|j| {
                // Short segments, small climbs and turns keep the chain
                // inside the map and the band.
                let (a, b) = match j % 3 {
                    0 => (lo[j], 1.5 * lo[j]),
                    1 => (-0.05, 0.05),
                    _ => (-0.5, 0.5),
                };
                a + (b - a) * rng.random::<f64>()
            })
            .collect();
        let mut nodes = vec![[0.0; 3]; enc.nodes()];
        enc.decode(&x, &mut nodes);
        let inside = nodes.iter().all(|n| {
            n[0] > 0.0 && n[0] < 200.0 && n[1] > 0.0 && n[1] < 200.0 && n[2] > 10.0 && n[2] < 50.0
        });
        if !inside {
            continue;
        }
        checked += 1;
        let back = enc.encode(&nodes);
        for (a, b) in x.iter().zip(&back) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        let mut again = vec![[0.0; 3]; enc.nodes()];
        enc.decode(&back, &mut again);
        for (a, b) in nodes.iter().zip(&again) {
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-9);
            }
        }
    }
    assert!(checked > 150, "only {checked} chains stayed inside the map");
}

#[test]
fn a_wall_with_one_gap_is_passed_through_the_gap_clear_of_every_threat() {
    // A wall of threats of radius 12 along the anti-diagonal x + y = 200,
    // 20 apart (they overlap), but none near its middle (100, 100): the
    // only way from (10, 10) to (190, 190) is through the gap.
    let mut threats = Vec::new();
    for k in -4..=4 {
        if k == 0 {
            continue;
        }
        let s = 100.0 + 20.0 * k as f64 / 2f64.sqrt();
        threats.push(Threat {
            x: s,
            y: 200.0 - s,
            radius: 12.0,
        });
    }
    // The gap spans 2 * (28.28 - 12) = 32.6 between the nearest threats.
    for check in [TerrainCheck::Nodes, TerrainCheck::Segments] {
        let p = flat(threats.clone(), check);
        let report = search(&p, &Params::default());
        assert!(report.found(), "{}", report.describe());
        assert!(report.feasible(), "{}", report.describe());
        let best = &report.seeds[0];
        assert_eq!(best.violation, 0.0);
        let enc = NavEncoding::for_problem(&p, &Params::default());
        let mut nodes = vec![[0.0; 3]; p.nodes];
        enc.decode(&best.nav, &mut nodes);
        let mut points: Vec<Point> = vec![p.start];
        points.extend(&nodes);
        points.push(p.goal);
        for w in points.windows(2) {
            for t in &p.threats {
                let d = distance(t.x, t.y, &w[0], &w[1]);
                assert!(d > t.radius + p.uav_size, "{d} from {t:?}");
            }
        }
        for n in &nodes {
            assert!((10.0..=50.0).contains(&n[2]), "{n:?}");
        }
        // Through the gap: the path crosses x + y = 200 between the two
        // nearest threats' centres.
        let crossing = points
            .windows(2)
            .find(|w| (w[0][0] + w[0][1] - 200.0) * (w[1][0] + w[1][1] - 200.0) <= 0.0)
            .expect("the path crosses the wall's line");
        let (a, b) = (crossing[0], crossing[1]);
        let (fa, fb) = (a[0] + a[1] - 200.0, b[0] + b[1] - 200.0);
        let t = if fa == fb { 0.0 } else { fa / (fa - fb) };
        let x = a[0] + t * (b[0] - a[0]);
        assert!((x - 100.0).abs() < 20.0 / 2f64.sqrt(), "crossed at x = {x}");
    }
}

#[test]
fn a_start_ringed_by_threats_is_not_found_and_the_threats_bind() {
    // Twelve threats of radius 8 on a circle of radius 25 round the start:
    // neighbours 2 * 25 * sin(15 deg) = 12.9 apart, less than 2 (8 + 1),
    // so the ring is closed; the start is 25 - 8 = 17 from each edge.
    let threats = (0..12)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 6.0;
            Threat {
                x: 40.0 + 25.0 * a.cos(),
                y: 40.0 + 25.0 * a.sin(),
                radius: 8.0,
            }
        })
        .collect();
    let mut p = flat(threats, TerrainCheck::Nodes);
    p.start = [40.0, 40.0, 30.0];
    let report = search(&p, &Params::default());
    assert!(!report.found());
    assert_eq!(report.binding, vec![Constraint::Threats]);
    let line = report.describe();
    assert!(
        line.starts_with("not found") && line.contains("threats"),
        "{line}"
    );
}

fn nmopso() -> Command {
    Command::new(env!("CARGO_BIN_EXE_nmopso"))
}

#[test]
fn plan_with_the_lattice_writes_one_feasible_path_clear_of_the_fields_threats() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f.json");
    let o = nmopso()
        .args([
            "plan",
            "field",
            "--algorithm",
            "lattice",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let front: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(front["algorithm"], "lattice");
    let solutions = front["solutions"].as_array().unwrap();
    assert_eq!(solutions.len(), 1);
    // The field's threats (SPEC section 4), UAV size 0.5, band 5..30 m.
    let threats = [
        (30.0, 28.0, 8.0),
        (58.0, 42.0, 10.0),
        (36.0, 70.0, 9.0),
        (76.0, 74.0, 7.0),
    ];
    let points: Vec<[f64; 3]> = solutions[0]["waypoints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            [
                p[0].as_f64().unwrap(),
                p[1].as_f64().unwrap(),
                p[2].as_f64().unwrap(),
            ]
        })
        .collect();
    assert_eq!(points.len(), 12);
    for w in points.windows(2) {
        for (x, y, r) in threats {
            assert!(distance(x, y, &w[0], &w[1]) > r + 0.5);
        }
        // Flat ground at 0: the band along the segment is the ends'.
        for p in w {
            assert!((5.0..=30.0).contains(&p[2]), "{p:?}");
        }
    }
    assert!(front["evaluations"].as_u64().unwrap() > 0);
}

#[test]
fn a_ringed_start_exits_3_naming_the_threats_as_binding() {
    let dir = tempfile::tempdir().unwrap();
    let threats: Vec<serde_json::Value> = (0..12)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 6.0;
            serde_json::json!({"x": 40.0 + 25.0 * a.cos(), "y": 40.0 + 25.0 * a.sin(), "radius": 8.0})
        })
        .collect();
    let scenario = serde_json::json!({
        "name": "ringed", "frame": "local",
        "origin": {"lat": -33.876399, "lon": 151.192293},
        "terrain": {"flat": {"height": 0, "width": 200, "length": 200}},
        "start": [40, 40, 30], "goal": [190, 190, 30],
        "altitude": {"min": 10, "max": 50}, "uav": {"size": 1, "danger_distance": 5},
        "threats": threats, "nodes": 10, "terrain_check": "nodes"
    });
    let file = dir.path().join("ringed.json");
    std::fs::write(&file, scenario.to_string()).unwrap();
    let out = dir.path().join("ringed.front.json");
    let o = nmopso()
        .args([
            "plan",
            "--quiet",
            "--iterations",
            "5",
            "--init-attempts",
            "3",
        ])
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("in 3 attempts"), "{err}");
    assert!(
        err.contains("the binding constraint is the threats"),
        "{err}"
    );
    assert!(!out.exists());
}
