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
fn in_wind_the_ground_speed_is_held_and_the_airspeed_sets_the_power() {
    let dir = tempfile::tempdir().unwrap();
    let front = flat_front(dir.path(), &[[10.0, 10.0, 20.0], [110.0, 10.0, 20.0]]);
    let hover = takeoff_and_land(20.0);
    let climb = 2.0 * 9.80665 * 20.0;
    // ArduPilot Copter holds WPNAV_SPEED over the ground: the time is the
    // calm one whatever the wind.
    let time = 100.0 / SPEED + hover;
    for (wind, air2) in [
        // 4 m/s from the west on an eastward leg: 6 m/s through the air.
        ("4,0", 6.0 * 6.0),
        // 3 m/s towards the north across it: (10, -3) through the air.
        ("0,3", 10.0 * 10.0 + 3.0 * 3.0),
    ] {
        let sim = simulate(dir.path(), &front, &["--wind", wind]);
        assert!(
            (num(&sim, "flight_time_s") - time).abs() < 1e-9,
            "{wind}: {}",
            sim["flight_time_s"]
        );
        let w2 = if wind == "4,0" { 16.0 } else { 9.0 };
        // Takeoff and landing hover in the wind: airspeed |w|; the leg
        // takes 10 s at airspeed sqrt(air2).
        let joules = (200.0 + 0.5 * w2) * hover + (200.0 + 0.5 * air2) * 10.0 + climb;
        assert!(
            (num(&sim, "energy_wh") - joules / 3600.0).abs() < 1e-9,
            "{wind}: {} vs {}",
            sim["energy_wh"],
            joules / 3600.0
        );
        assert_eq!(sim["model"]["hold"], "ground");
    }
}

#[test]
fn hold_air_keeps_the_airspeed_and_the_wind_changes_the_time() {
    let dir = tempfile::tempdir().unwrap();
    let front = flat_front(dir.path(), &[[10.0, 10.0, 20.0], [110.0, 10.0, 20.0]]);
    let calm = num(&simulate(dir.path(), &front, &[]), "flight_time_s");
    // 4 m/s from the west: 14 m/s over the ground eastwards.
    let tail = simulate(dir.path(), &front, &["--wind", "4,0", "--hold", "air"]);
    assert!(
        (calm - num(&tail, "flight_time_s") - (100.0 / 10.0 - 100.0 / 14.0)).abs() < 1e-9,
        "{calm} {}",
        tail["flight_time_s"]
    );
    // The leg at 10 m/s airspeed for 100 / 14 s.
    let joules = 208.0 * takeoff_and_land(20.0) + 250.0 * 100.0 / 14.0 + 2.0 * 9.80665 * 20.0;
    assert!((num(&tail, "energy_wh") - joules / 3600.0).abs() < 1e-9);
    // 3 m/s across (north): the crab leaves sqrt(10² - 3²) along.
    let cross = num(
        &simulate(dir.path(), &front, &["--wind", "0,3", "--hold", "air"]),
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
        (vec!["--vehicle", "fixed-wing", "--bank", "90"], "--bank"),
        (
            vec!["--vehicle", "fixed-wing", "--wind", "13,0"],
            "--airspeed",
        ),
        (vec!["--hold", "sideways"], "--hold"),
        (vec!["--pick", "everything"], "--pick"),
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

/// The sampler's lowest and highest height above the ground of `wps`'s
/// flown cruise (frame units), and its largest cross-track, m.
fn sampled(wps: &[[f64; 3]], dem: &nmopso::terrain::Dem) -> (f64, f64, f64) {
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
    (lowest, highest, cross)
}

/// The target of issue 26: christmas-3 in a 30..120 m band (a scenario of
/// the tests' own, `tests/data/christmas-3-low.json`: christmas-3 with the
/// band of christmas-geo, start and goal 60 m up, the band held along the
/// segments), every member flown with the multirotor defaults, and the
/// members whose flown path leaves the band that the planned one keeps
/// found by the sampler above.
#[test]
fn christmas_3_in_a_30_to_120_band_reports_the_members_flown_out_of_it() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/christmas-3-low.json");
    ok(&nmopso(
        dir,
        &[
            "plan",
            scenario.to_str().unwrap(),
            "--particles",
            "30",
            "--iterations",
            "30",
            "--quiet",
            "--out",
            "low.json",
        ],
    ));
    let front = read_json(&dir.join("low.json"));
    assert_eq!(front["problem"]["altitude_min"], 30.0);
    assert_eq!(front["problem"]["altitude_max"], 120.0);
    let stdout = ok(&nmopso(
        dir,
        &[
            "simulate", "low.json", "--pick", "all", "--json", "all.json",
        ],
    ));
    let all = read_json(&dir.join("all.json"));
    assert_eq!(all["format"], "nmopso-simulate-all/1");
    let dem = nmopso::terrain::Dem::read(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("data/ChrismasTerrain2.tif"),
    )
    .unwrap();
    let solutions = front["solutions"].as_array().unwrap();
    let members = all["members"].as_array().unwrap();
    assert_eq!(members.len(), solutions.len());
    let reported: Vec<usize> = serde_json::from_value(all["leaves_band"].clone()).unwrap();
    let mut expected = Vec::new();
    for (i, (s, m)) in solutions.iter().zip(members).enumerate() {
        assert_eq!(m["pick"], i);
        let wps: Vec<[f64; 3]> = serde_json::from_value(s["waypoints"].clone()).unwrap();
        let (lowest, highest, cross) = sampled(&wps, &dem);
        let (got_low, got_cross) = (num(m, "min_clearance_m"), num(m, "max_cross_track_m"));
        assert!(
            (got_low - lowest).abs() <= 0.5,
            "{i}: {got_low} vs {lowest}"
        );
        assert!(
            (got_cross - cross).abs() <= 0.5,
            "{i}: {got_cross} vs {cross}"
        );
        let planned_keeps = num(s, "min_clearance") >= 30.0 && num(s, "max_agl") <= 120.0;
        assert_eq!(m["planned_in_band"], planned_keeps, "{i}");
        // Out of the band by more than the 0.5 m the two may differ by:
        // reported; in it by more: not reported.
        let (out_by, in_by) = (
            (30.0 - lowest).max(highest - 120.0),
            (lowest - 30.0).min(120.0 - highest),
        );
        if planned_keeps && out_by > 0.5 {
            assert!(reported.contains(&i), "{i}: flown {lowest}..{highest}");
            expected.push(i);
        }
        if in_by > 0.5 || !planned_keeps {
            assert!(!reported.contains(&i), "{i}: flown {lowest}..{highest}");
        }
    }
    let last = stdout
        .lines()
        .find(|l| l.contains("members leave the altitude band"))
        .unwrap();
    assert!(
        last.starts_with(&format!(
            "{} of {} members leave the altitude band flown that keep it planned",
            reported.len(),
            solutions.len()
        )),
        "{last}"
    );
    eprintln!(
        "christmas-3 30..120: {} of {} members leave the band flown ({expected:?} by the sampler, {reported:?} reported)",
        reported.len(),
        solutions.len()
    );
}

/// ArduPlane's defaults, as the docs state them.
const AIRSPEED: f64 = 12.0; // AIRSPEED_CRUISE
const CLIMB: f64 = 5.0; // TECS_CLMB_MAX
const SINK: f64 = 5.0; // TECS_SINK_MAX
const PLANE_POWER: f64 = 100.0;

/// v² / (g tan 45°).
fn turn_radius() -> f64 {
    AIRSPEED * AIRSPEED / 9.80665
}

fn trajectory(sim: &Value) -> Vec<[f64; 4]> {
    serde_json::from_value(sim["trajectory"].clone()).unwrap()
}

#[test]
fn fixed_wing_straight_leg_takeoff_climb_and_landing_run() {
    let dir = tempfile::tempdir().unwrap();
    let front = flat_front(dir.path(), &[[10.0, 10.0, 20.0], [110.0, 10.0, 20.0]]);
    let sim = simulate(dir.path(), &front, &["--vehicle", "fixed-wing"]);
    assert_eq!(sim["vehicle"], "fixed-wing");
    assert_eq!(sim["model"]["corner"], "arc");
    // 20 m at 5 m/s: 4 s of climb-out, 48 m along the leg at 12 m/s; the
    // leg's 100 m take 100 / 12 s; 20 m at 5 m/s down, 48 m beyond the goal.
    let time = 100.0 / AIRSPEED + 20.0 / SINK;
    let close = |key: &str, want: f64| {
        let got = num(&sim, key);
        assert!((got - want).abs() < 1e-6, "{key}: {got} vs {want}");
    };
    close("flight_time_s", time);
    close("takeoff_s", 20.0 / CLIMB);
    close("cruise_s", (100.0 - 20.0 / CLIMB * AIRSPEED) / AIRSPEED);
    close("land_s", 20.0 / SINK);
    close("min_clearance_m", 20.0);
    close("max_cross_track_m", 0.0);
    // Cruise power all along, plus m g h.
    close(
        "energy_wh",
        (PLANE_POWER * time + 2.0 * 9.80665 * 20.0) / 3600.0,
    );
    let traj = trajectory(&sim);
    let last = traj.last().unwrap();
    assert!(
        (last[1] - (110.0 + 20.0 / SINK * AIRSPEED)).abs() < 1e-6 && last[3].abs() < 1e-9,
        "{last:?}"
    );
    // Half-way up the climb-out after 2 s, 24 m along.
    let at2 = traj.iter().find(|s| (s[0] - 2.0).abs() < 1e-9).unwrap();
    assert!(
        (at2[1] - 34.0).abs() < 1e-6 && (at2[3] - 10.0).abs() < 1e-6,
        "{at2:?}"
    );
    assert!(sim["ground_strike_at"].is_null());
}

#[test]
fn fixed_wing_right_angle_turn_is_the_tangent_arc_of_the_bank_limit() {
    let dir = tempfile::tempdir().unwrap();
    let wps = [
        [10.0, 10.0, 50.0],
        [210.0, 10.0, 50.0],
        [210.0, 210.0, 50.0],
    ];
    let front = flat_front(dir.path(), &wps);
    let sim = simulate(
        dir.path(),
        &front,
        &["--vehicle", "fixed-wing", "--rate", "1000"],
    );
    let r = turn_radius();
    assert!((num(&sim["model"], "turn_radius_m") - r).abs() < 1e-9);
    // The arc's middle is r (sqrt 2 - 1) from the corner and r (1 - cos 45°)
    // from either leg.
    let corner = traj_min_distance(&trajectory(&sim), [210.0, 10.0, 50.0]);
    assert!(
        (corner - r * (2f64.sqrt() - 1.0)).abs() < 0.02,
        "{corner} vs {}",
        r * (2f64.sqrt() - 1.0)
    );
    let cross = num(&sim, "max_cross_track_m");
    assert!(
        (cross - r * (1.0 - 0.5f64.sqrt())).abs() < 0.02,
        "{cross} vs {}",
        r * (1.0 - 0.5f64.sqrt())
    );
    assert_eq!(sim["tight_turns"], 0);
    // 200 - r, a quarter circle, 200 - r; then 50 m down at 5 m/s.
    let time = (400.0 - 2.0 * r + std::f64::consts::FRAC_PI_2 * r) / AIRSPEED + 50.0 / SINK;
    assert!(
        (num(&sim, "flight_time_s") - time).abs() < 1e-3,
        "{} vs {time}",
        sim["flight_time_s"]
    );
    // A 10° bank makes a 81.7 m radius: tangent points 81.7 m from the
    // corner fit in the 200 m legs; a 2° bank's 412 m do not.
    let wide = simulate(
        dir.path(),
        &front,
        &["--vehicle", "fixed-wing", "--bank", "2"],
    );
    assert_eq!(wide["tight_turns"], 1);
    let ten = simulate(
        dir.path(),
        &front,
        &["--vehicle", "fixed-wing", "--bank", "10"],
    );
    assert_eq!(ten["tight_turns"], 0);
}

fn traj_min_distance(traj: &[[f64; 4]], p: [f64; 3]) -> f64 {
    traj.iter()
        .map(|s| ((s[1] - p[0]).powi(2) + (s[2] - p[1]).powi(2) + (s[3] - p[2]).powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn fixed_wing_climbs_at_tecs_clmb_max_and_lags_a_steeper_plan() {
    let dir = tempfile::tempdir().unwrap();
    // A 0.6 climb (60 m over 100 m) needs 7.2 m/s at 12 m/s; the plane
    // climbs 5 / 12 m a metre.
    let wps = [
        [10.0, 10.0, 20.0],
        [60.0, 10.0, 20.0],
        [160.0, 10.0, 80.0],
        [260.0, 10.0, 80.0],
    ];
    let front = flat_front(dir.path(), &wps);
    let sim = simulate(dir.path(), &front, &["--vehicle", "fixed-wing"]);
    let traj = trajectory(&sim);
    let slope = CLIMB / AIRSPEED;
    // At the waypoint at x 160: 20 + 100 * 5 / 12 m.
    let at = |x: f64| {
        traj.iter()
            .min_by(|a, b| (a[1] - x).abs().total_cmp(&(b[1] - x).abs()))
            .map(|s| (s[1], s[3]))
            .unwrap()
    };
    let (x, z) = at(160.0);
    assert!((z - (20.0 + slope * (x - 60.0))).abs() < 1e-6, "{x} {z}");
    // It meets 80 m where 20 + (x - 60) 5 / 12 = 80: x = 204.
    let (x, z) = at(230.0);
    assert!((z - 80.0).abs() < 1e-9, "{x} {z}");
    let (x, z) = at(200.0);
    assert!((z - (20.0 + slope * (x - 60.0))).abs() < 1e-6, "{x} {z}");
    // Calm: 250 m at 12 m/s, then 80 m down at 5 m/s.
    let time = 250.0 / AIRSPEED + 80.0 / SINK;
    assert!((num(&sim, "flight_time_s") - time).abs() < 1e-6);
    // A 4 m/s tail wind: 16 m/s over the ground, the climb 5 / 16 a metre,
    // so the plane is still climbing at the last waypoint, 250 m out, at
    // 250 * 5 / 16 = 78.1 m, and lands from there.
    let tail = simulate(
        dir.path(),
        &front,
        &["--vehicle", "fixed-wing", "--wind", "4,0"],
    );
    let time = 250.0 / 16.0 + 250.0 * 5.0 / 16.0 / SINK;
    assert!(
        (num(&tail, "flight_time_s") - time).abs() < 1e-6,
        "{} vs {time}",
        tail["flight_time_s"]
    );
}
