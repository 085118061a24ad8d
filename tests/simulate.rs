//! `nmopso simulate` through the binary (issue 26): flight times worked by
//! hand on straight and right-angle paths over flat ground, the corner
//! chord's analytic cross-track, a tail wind's saving, and christmas-3's
//! flown clearance and cross-track against a sampler written here.

mod common;

use common::{nmopso, ok};
use serde_json::Value;
use std::path::Path;

/// ArduPilot Copter's defaults, as the docs state them.
const SPEED: f64 = 10.0; // WPNAV_SPEED
const UP: f64 = 2.5; // WPNAV_SPEED_UP
const DN: f64 = 1.5; // WPNAV_SPEED_DN
const LAND: f64 = 0.5; // LAND_SPEED
const LAND_LOW: f64 = 10.0; // LAND_ALT_LOW
const RADIUS: f64 = 2.0; // WPNAV_RADIUS

/// A flat `local` scenario (ground at 0 m) to plan once and rewrite.
const FLAT: &str = r#"{
  "name": "flat", "frame": "local",
  "origin": { "lat": -33.876399, "lon": 151.192293 },
  "terrain": { "flat": { "height": 0, "width": 400, "length": 400 } },
  "start": [10, 10, 20], "goal": [110, 110, 20],
  "altitude": { "min": 5, "max": 100 },
  "uav": { "size": 0.5, "danger_distance": 5 },
  "threats": [ { "x": 300, "y": 300, "radius": 10 } ],
  "nodes": 3
}"#;

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A front over flat ground whose one solution has `waypoints` (heights
/// above the ground = z, the ground being at 0).
fn flat_front(dir: &Path, waypoints: &[[f64; 3]]) -> std::path::PathBuf {
    std::fs::write(dir.join("flat.json"), FLAT).unwrap();
    ok(&nmopso(
        dir,
        &[
            "plan",
            "flat.json",
            "--particles",
            "10",
            "--iterations",
            "3",
            "--quiet",
            "--out",
            "planned.json",
        ],
    ));
    let mut front = read_json(&dir.join("planned.json"));
    let mut s = front["solutions"][0].clone();
    let obj = s.as_object_mut().unwrap();
    for key in [
        "geo",
        "min_clearance",
        "lowest",
        "max_agl",
        "highest",
        "nav",
    ] {
        obj.remove(key);
    }
    obj.insert("waypoints".into(), serde_json::json!(waypoints));
    let agl: Vec<f64> = waypoints.iter().map(|w| w[2]).collect();
    obj.insert("agl".into(), serde_json::json!(agl));
    front["solutions"] = serde_json::json!([s]);
    let path = dir.join("edited.json");
    std::fs::write(&path, front.to_string()).unwrap();
    path
}

fn simulate(dir: &Path, front: &Path, extra: &[&str]) -> Value {
    let front = front.to_str().unwrap();
    let mut args = vec!["simulate", front, "--json", "sim.json"];
    args.extend_from_slice(extra);
    ok(&nmopso(dir, &args));
    read_json(&dir.join("sim.json"))
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {v}"))
}

/// Takeoff from the ground to `h` and landing from `h`, by hand.
fn takeoff_and_land(h: f64) -> f64 {
    h / UP + (h - LAND_LOW) / DN + LAND_LOW / LAND
}

#[test]
fn straight_leg_time_energy_and_no_cross_track() {
    let dir = tempfile::tempdir().unwrap();
    let front = flat_front(dir.path(), &[[10.0, 10.0, 20.0], [110.0, 10.0, 20.0]]);
    let sim = simulate(dir.path(), &front, &[]);
    // 8 s up, 10 s along, 6.67 s down to 10 m, 20 s at LAND_SPEED.
    let time = 100.0 / SPEED + takeoff_and_land(20.0);
    assert!(
        (num(&sim, "flight_time_s") - time).abs() < 1e-9,
        "{}",
        sim["flight_time_s"]
    );
    assert!(num(&sim, "max_cross_track_m") < 1e-9);
    assert!((num(&sim, "min_clearance_m") - 20.0).abs() < 1e-9);
    // 200 W in the hover, 200 + 0.5 * 10² W along, m g h of the climb.
    let joules = 200.0 * takeoff_and_land(20.0) + 250.0 * 10.0 + 2.0 * 9.80665 * 20.0;
    assert!((num(&sim, "energy_wh") - joules / 3600.0).abs() < 1e-9);
    // 10 Hz from 0 to the end, the end included; first on the ground at
    // the start, last on the ground at the goal.
    let traj = sim["trajectory"].as_array().unwrap();
    assert_eq!(traj.len(), (time * 10.0).floor() as usize + 2);
    let first: Vec<f64> = traj[0]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let last: Vec<f64> = traj
        .last()
        .unwrap()
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(first, vec![0.0, 10.0, 10.0, 0.0]);
    assert!((last[0] - time).abs() < 1e-9 && last[1..] == [110.0, 10.0, 0.0]);
    assert_eq!(traj[1][0].as_f64().unwrap(), 0.1);
    assert_eq!(sim["flown_in_band"], true);
}

#[test]
fn a_climb_steeper_than_wpnav_speed_up_is_flown_slower() {
    let dir = tempfile::tempdir().unwrap();
    // 40 m up over 100 m: 4 m/s at 10 m/s, so the leg takes 40 / 2.5 = 16 s.
    let front = flat_front(dir.path(), &[[10.0, 10.0, 20.0], [110.0, 10.0, 60.0]]);
    let sim = simulate(dir.path(), &front, &[]);
    let time = 20.0 / UP + 40.0 / UP + (60.0 - LAND_LOW) / DN + LAND_LOW / LAND;
    assert!(
        (num(&sim, "flight_time_s") - time).abs() < 1e-9,
        "{}",
        sim["flight_time_s"]
    );
}

#[test]
fn a_right_angle_corner_is_cut_by_the_chord() {
    let dir = tempfile::tempdir().unwrap();
    let wps = [
        [10.0, 10.0, 20.0],
        [110.0, 10.0, 20.0],
        [110.0, 110.0, 20.0],
    ];
    let front = flat_front(dir.path(), &wps);
    // At 1000 Hz a sample falls within 5 mm of the chord's middle, whose
    // distance from either leg is (R / 2) sin 90° = 1 m.
    let sim = simulate(dir.path(), &front, &["--rate", "1000"]);
    let cross = num(&sim, "max_cross_track_m");
    assert!((cross - RADIUS / 2.0).abs() < 0.01, "{cross}");
    let at = &sim["max_cross_track_at"];
    assert!(
        (num(at, "x") - 109.0).abs() < 0.01 && (num(at, "y") - 11.0).abs() < 0.01,
        "{at}"
    );
    // 98 m, the chord sqrt 2 R = 2.83 m, 98 m.
    let time = (196.0 + 2f64.sqrt() * RADIUS) / SPEED + takeoff_and_land(20.0);
    assert!(
        (num(&sim, "flight_time_s") - time).abs() < 1e-9,
        "{}",
        sim["flight_time_s"]
    );
    // At 10 Hz the samples miss the middle by up to half of 1 m.
    let sim = simulate(dir.path(), &front, &[]);
    let cross = num(&sim, "max_cross_track_m");
    assert!(
        cross <= 1.0 + 1e-9 && cross >= 1.0 - 0.5 * 0.5f64.sqrt(),
        "{cross}"
    );
}

#[test]
fn a_tail_wind_shortens_the_leg() {
    let dir = tempfile::tempdir().unwrap();
    let front = flat_front(dir.path(), &[[10.0, 10.0, 20.0], [110.0, 10.0, 20.0]]);
    let calm = num(&simulate(dir.path(), &front, &[]), "flight_time_s");
    // 4 m/s from the west: 14 m/s over the ground eastwards.
    let tail = num(
        &simulate(dir.path(), &front, &["--wind", "4,0"]),
        "flight_time_s",
    );
    assert!(
        (calm - tail - (100.0 / 10.0 - 100.0 / 14.0)).abs() < 1e-9,
        "{calm} {tail}"
    );
    // 3 m/s across (north): the crab leaves sqrt(10² - 3²) along.
    let cross = num(
        &simulate(dir.path(), &front, &["--wind", "0,3"]),
        "flight_time_s",
    );
    assert!(
        (cross - calm - (100.0 / 91f64.sqrt() - 10.0)).abs() < 1e-9,
        "{calm} {cross}"
    );
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let front = flat_front(dir.path(), &[[10.0, 10.0, 20.0], [110.0, 10.0, 20.0]]);
    let front = front.to_str().unwrap();
    for (args, needle) in [
        (vec!["--pick", "index:5"], "--pick"),
        (vec!["--speed", "-3"], "--speed"),
        (vec!["--wind", "12,0"], "--wind"),
        (vec!["--wind", "4"], "--wind"),
        (vec!["--vehicle", "fixed-wing"], "not implemented yet"),
        // 100 000 s at 1000 Hz: more samples than a simulation takes.
        (vec!["--speed", "0.001", "--rate", "1000"], "--rate"),
    ] {
        let mut all = vec!["simulate", front, "--json", "bad.json"];
        all.extend_from_slice(&args);
        let out = nmopso(dir.path(), &all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert!(!dir.path().join("bad.json").exists(), "{args:?}");
    }
}

/// christmas-3's pixels are 5 m; its rows count southwards (which does
/// not change a distance).
const PIXEL: f64 = 5.0;

fn metres(p: [f64; 3]) -> [f64; 3] {
    [p[0] * PIXEL, p[1] * PIXEL, p[2]]
}

fn dist_to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let d: Vec<f64> = (0..3).map(|i| b[i] - a[i]).collect();
    let w: Vec<f64> = (0..3).map(|i| p[i] - a[i]).collect();
    let dd: f64 = d.iter().map(|x| x * x).sum();
    let t = if dd > 0.0 {
        (w.iter().zip(&d).map(|(x, y)| x * y).sum::<f64>() / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (0..3)
        .map(|i| (w[i] - t * d[i]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The flown cruise of `wps` (metres) sampled every 5 cm along its length:
/// for each interior waypoint the chord between the points `r` (R, or half
/// the shorter neighbouring leg) before and after it, horizontally.
fn sample_cruise(wps: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let h = |a: [f64; 3], b: [f64; 3]| (b[0] - a[0]).hypot(b[1] - a[1]);
    let at = |a: [f64; 3], b: [f64; 3], f: f64| {
        [
            a[0] + f * (b[0] - a[0]),
            a[1] + f * (b[1] - a[1]),
            a[2] + f * (b[2] - a[2]),
        ]
    };
    let mut corners = vec![wps[0]];
    for i in 1..wps.len() - 1 {
        let (p, q, n) = (wps[i - 1], wps[i], wps[i + 1]);
        let r = RADIUS.min(h(p, q) / 2.0).min(h(q, n) / 2.0);
        corners.push(at(q, p, r / h(p, q)));
        corners.push(at(q, n, r / h(q, n)));
    }
    corners.push(wps[wps.len() - 1]);
    let mut out = Vec::new();
    for pair in corners.windows(2) {
        let len = h(pair[0], pair[1]).hypot(pair[1][2] - pair[0][2]);
        let steps = (len / 0.05).ceil().max(1.0) as usize;
        out.extend((0..=steps).map(|k| at(pair[0], pair[1], k as f64 / steps as f64)));
    }
    out
}

#[test]
fn christmas_3_flown_clearance_and_cross_track_match_a_sampler() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    ok(&nmopso(
        dir,
        &[
            "plan",
            "christmas-3",
            "--particles",
            "30",
            "--iterations",
            "30",
            "--quiet",
            "--out",
            "c3.json",
        ],
    ));
    let front = read_json(&dir.join("c3.json"));
    let dem = nmopso::terrain::Dem::read(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("data/ChrismasTerrain2.tif"),
    )
    .unwrap();
    let (band_min, band_max) = (
        num(&front["problem"], "altitude_min"),
        num(&front["problem"], "altitude_max"),
    );
    let n = front["solutions"].as_array().unwrap().len();
    let mut leaves = 0;
    for i in 0..n {
        let s = &front["solutions"][i];
        let wps: Vec<[f64; 3]> = serde_json::from_value(s["waypoints"].clone()).unwrap();
        let sim = simulate(
            dir,
            Path::new("c3.json"),
            &["--pick", &format!("index:{i}")],
        );
        let plan: Vec<[f64; 3]> = wps.iter().map(|&p| metres(p)).collect();
        let flown = sample_cruise(&plan);
        let agl = |p: [f64; 3]| p[2] - dem.height_at(p[0] / PIXEL, p[1] / PIXEL);
        let lowest = flown.iter().map(|&p| agl(p)).fold(f64::INFINITY, f64::min);
        let highest = flown
            .iter()
            .map(|&p| agl(p))
            .fold(f64::NEG_INFINITY, f64::max);
        let cross = flown
            .iter()
            .map(|&p| {
                plan.windows(2)
                    .map(|s| dist_to_segment(p, s[0], s[1]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max);
        let (got_low, got_cross) = (num(&sim, "min_clearance_m"), num(&sim, "max_cross_track_m"));
        assert!(
            (got_low - lowest).abs() <= 0.5,
            "solution {i}: {got_low} vs {lowest}"
        );
        assert!(
            (got_cross - cross).abs() <= 0.5,
            "solution {i}: {got_cross} vs {cross}"
        );
        // The chord never strays more than R / 2 horizontally; a sloping
        // leg adds little at 5 m pixels.
        assert!(got_cross <= RADIUS, "solution {i}: {got_cross}");
        let planned_keeps = num(s, "min_clearance") >= band_min && num(s, "max_agl") <= band_max;
        let flown_keeps = lowest >= band_min && highest <= band_max;
        assert_eq!(sim["planned_in_band"], planned_keeps, "solution {i}");
        if planned_keeps
            && !flown_keeps
            && (lowest - band_min).abs() > 0.5
            && (highest - band_max).abs() > 0.5
        {
            assert_eq!(sim["leaves_band"], true, "solution {i}");
        }
        leaves += usize::from(sim["leaves_band"] == true);
    }
    eprintln!("{leaves} of {n} solutions leave the band flown that keep it planned");
}
