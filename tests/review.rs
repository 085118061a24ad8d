//! `nmopso review` through the binary (issue 26). The flight logs are
//! written by tests/data/write_log.py: the .tlog with pymavlink (an
//! independent MAVLink implementation), the .ulg from the ULog format's
//! specification. Each log walks a planned path at a known speed and rate,
//! offset a known distance; the script works out each fix's cross-track in
//! its own local frame, which the review must match.

mod common;

use common::{nmopso, ok};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A `geo` scenario over christmas-geo's DEM whose start and goal share a
/// meridian: its paths run north-south, so a track 5 m east of one is
/// about 5 m from it.
const NORTH_SOUTH: &str = r#"{
  "name": "north-south", "frame": "geo",
  "terrain": { "dem": "ChristmasGeo.tif" },
  "start": { "lat": -10.468, "lon": 105.590, "agl": 60 },
  "goal": { "lat": -10.492, "lon": 105.590, "agl": 60 },
  "altitude": { "min": 30, "max": 120 },
  "uav": { "size": 5, "danger_distance": 50 },
  "threats": [],
  "area": { "margin": 300 },
  "nodes": 3
}"#;

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/write_log.py")
}

/// Whether pymavlink can be imported: .ci/run installs it; elsewhere its
/// absence is a skip, said.
fn have_pymavlink() -> bool {
    let found = Command::new("python3")
        .args(["-c", "import pymavlink"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var_os("CI").is_none(),
            "pymavlink is missing under CI"
        );
        eprintln!("skipped: pymavlink is not installed (python3 -m pip install pymavlink)");
    }
    found
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Plan the north-south scenario in `dir`; the index and geo points of its
/// shortest path (the straightest).
fn plan(dir: &Path) -> (usize, Value, Value) {
    std::fs::write(dir.join("ns.json"), NORTH_SOUTH).unwrap();
    ok(&nmopso(
        dir,
        &[
            "plan",
            "ns.json",
            "--particles",
            "20",
            "--iterations",
            "20",
            "--quiet",
            "--out",
            "ns.front.json",
        ],
    ));
    let front = read_json(&dir.join("ns.front.json"));
    let sols = front["solutions"].as_array().unwrap();
    let f1 = |s: &Value| s["objectives"][0].as_f64().unwrap();
    let k = (0..sols.len())
        .min_by(|&a, &b| f1(&sols[a]).total_cmp(&f1(&sols[b])))
        .unwrap();
    (k, sols[k]["geo"].clone(), sols[k].clone())
}

/// Write a log with the script; what the script says of it.
fn write_log(dir: &Path, name: &str, points: &Value, spec: Value) -> Value {
    let mut spec = spec;
    spec["points"] = points.clone();
    let spec_path = dir.join(format!("{name}.spec.json"));
    std::fs::write(&spec_path, spec.to_string()).unwrap();
    let out = Command::new("python3")
        .arg(script())
        .arg(&spec_path)
        .arg(dir.join(name))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn review(dir: &Path, k: usize, log: &str, json_out: &str, extra: &[&str]) -> Value {
    let pick = format!("index:{k}");
    let mut args = vec![
        "review",
        "ns.front.json",
        "--flight",
        log,
        "--pick",
        &pick,
        "--json",
        json_out,
    ];
    args.extend_from_slice(extra);
    let stdout = ok(&nmopso(dir, &args));
    assert!(stdout.contains("cross-track mean"), "{stdout}");
    read_json(&dir.join(json_out))
}

fn mean(v: &Value) -> f64 {
    let xs = v.as_array().unwrap();
    xs.iter().map(|x| x.as_f64().unwrap()).sum::<f64>() / xs.len() as f64
}

fn max(v: &Value) -> f64 {
    let xs = v.as_array().unwrap();
    xs.iter().map(|x| x.as_f64().unwrap()).fold(0.0, f64::max)
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v}"))
}

const EAST_5: fn() -> Value = || json!({ "east_m": 5.0, "rate_hz": 5.0, "speed_m_s": 8.0 });

/// The issue's target: a log flown 5 m east of the plan reports a mean
/// cross-track of 5 +- 0.5 m and the log's duration within 5 %; both match
/// the script's own figures closely, and the pictures are written.
#[test]
fn a_log_flown_5_m_east_reports_5_m_of_cross_track_and_its_duration() {
    if !have_pymavlink() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (k, geo, _) = plan(dir.path());
    let truth = write_log(dir.path(), "east.tlog", &geo, EAST_5());
    let r = review(
        dir.path(),
        k,
        "east.tlog",
        "east.json",
        &["--out-dir", "pics"],
    );
    assert_eq!(r["format"], "nmopso-review/1");
    assert_eq!(r["log_format"], "tlog");
    assert_eq!(r["samples"], truth["samples"], "{}", r["read"]);
    assert_eq!(r["read"]["no_fix"], 2);
    let m = f(&r, "cross_track_mean_m");
    assert!((m - 5.0).abs() <= 0.5, "mean cross-track {m}");
    let want = mean(&truth["cross_track_m"]);
    assert!(
        (m - want).abs() < 0.02,
        "mean cross-track {m}, the script's {want}"
    );
    let worst = f(&r, "cross_track_max_m");
    let want_max = max(&truth["cross_track_m"]);
    assert!((worst - want_max).abs() < 0.02, "{worst} vs {want_max}");
    let d = f(&r, "duration_s");
    let want_d = f(&truth, "duration_s");
    assert!(
        (d - want_d).abs() <= 0.05 * want_d,
        "duration {d} vs {want_d}"
    );
    assert!((d - want_d).abs() < 1e-6, "duration {d} vs {want_d}");
    // The worst moment's time is a fix's time.
    let t = f(&r["worst"]["cross_track"], "t_s");
    assert!(
        (0.0..=d).contains(&t) && (t * 5.0 - (t * 5.0).round()).abs() < 1e-6,
        "{t}"
    );
    for name in ["review-top", "review-profile"] {
        let png = std::fs::read(dir.path().join(format!("pics/north-south-{name}.png"))).unwrap();
        assert!(png.starts_with(b"\x89PNG"), "{name}");
        let svg = std::fs::read_to_string(dir.path().join(format!("pics/north-south-{name}.svg")));
        assert!(svg.unwrap().contains("<svg"), "{name}");
    }
}

/// A log on the plan itself stays in the plan's band: never lower above
/// the ground than the front's own lowest clearance (every fix is on the
/// polyline), and no higher than its start's (the first fix is the start);
/// the same log 20 m up is exactly 20 m higher above the same ground.
#[test]
fn height_above_ground_follows_the_plans_clearance_and_an_offset_up() {
    if !have_pymavlink() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (k, geo, sol) = plan(dir.path());
    let on = json!({ "east_m": 0.0, "rate_hz": 4.0, "speed_m_s": 10.0 });
    write_log(dir.path(), "on.tlog", &geo, on);
    let up = json!({ "east_m": 0.0, "up_m": 20.0, "rate_hz": 4.0, "speed_m_s": 10.0 });
    write_log(dir.path(), "up.tlog", &geo, up);
    let r_on = review(dir.path(), k, "on.tlog", "on.json", &[]);
    let r_up = review(dir.path(), k, "up.tlog", "up.json", &[]);
    let low = f(&r_on, "min_agl_m");
    let clearance = f(&sol, "min_clearance");
    let start_agl = sol["agl"][0].as_f64().unwrap();
    assert!(
        low >= clearance - 0.05,
        "{low} below the plan's {clearance}"
    );
    assert!(
        low <= start_agl + 0.01,
        "{low} above the start's {start_agl}"
    );
    assert!(f(&r_on, "cross_track_max_m") < 0.05, "{r_on}");
    let higher = f(&r_up, "min_agl_m");
    assert!(
        (higher - low - 20.0).abs() < 0.002,
        "{higher} vs {low} + 20"
    );
}

/// Frames whose checksum fails (a latitude bit flipped: 46 km off if it
/// were believed) are skipped and counted, and so are a second vehicle's
/// positions 300 km away: the cross-track is the clean log's.
#[test]
fn corrupt_frames_and_a_second_vehicle_are_skipped() {
    if !have_pymavlink() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (k, geo, _) = plan(dir.path());
    let mut spec = EAST_5();
    spec["corrupt_every"] = json!(10);
    spec["intruder"] = json!(true);
    let truth = write_log(dir.path(), "noisy.tlog", &geo, spec);
    let corrupted = truth["corrupted"].as_u64().unwrap();
    assert!(corrupted > 5);
    let r = review(dir.path(), k, "noisy.tlog", "noisy.json", &[]);
    assert_eq!(r["samples"], truth["samples"]);
    assert_eq!(r["read"]["bad_frames"].as_u64(), Some(corrupted));
    assert!(r["read"]["other_systems"].as_u64().unwrap() > 0);
    let worst = f(&r, "cross_track_max_m");
    assert!(
        (worst - max(&truth["cross_track_m"])).abs() < 0.02,
        "{worst}"
    );
}

/// The same track as a PX4 ULog, read by the px4-ulog crate.
#[test]
fn a_ulog_flown_5_m_east_reports_5_m_of_cross_track() {
    let dir = tempfile::tempdir().unwrap();
    let (k, geo, _) = plan(dir.path());
    let truth = write_log(dir.path(), "east.ulg", &geo, EAST_5());
    let r = review(dir.path(), k, "east.ulg", "east.json", &[]);
    assert_eq!(r["log_format"], "ulog");
    assert_eq!(r["samples"], truth["samples"]);
    let m = f(&r, "cross_track_mean_m");
    assert!(
        (m - 5.0).abs() <= 0.5 && (m - mean(&truth["cross_track_m"])).abs() < 0.02,
        "{m}"
    );
    let d = f(&r, "duration_s");
    assert!((d - f(&truth, "duration_s")).abs() < 1e-6, "{d}");
}

/// Run review on `log` (in `dir`) and insist on one error line naming it
/// and `what`, exit 2, and no JSON written.
fn refused(dir: &Path, log: &str, what: &str) {
    let out = nmopso(
        dir,
        &[
            "review",
            "ns.front.json",
            "--flight",
            log,
            "--json",
            "bad.json",
        ],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{log}: {err}");
    assert_eq!(err.lines().count(), 1, "{log}: {err}");
    assert!(err.contains(log) && err.contains(what), "{log}: {err}");
    assert!(!dir.join("bad.json").exists(), "{log}");
}

/// An empty log, a log of heartbeats, a log of noise and a cut-off ULog
/// each get one line naming the file; a missing file too.
#[test]
fn logs_with_no_track_get_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let (_, geo, _) = plan(dir.path());
    std::fs::write(dir.path().join("empty.tlog"), b"").unwrap();
    refused(dir.path(), "empty.tlog", "no GLOBAL_POSITION_INT");
    let noise: Vec<u8> = (0..100_000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    std::fs::write(dir.path().join("noise.tlog"), noise).unwrap();
    refused(dir.path(), "noise.tlog", "no GLOBAL_POSITION_INT");
    refused(dir.path(), "missing.tlog", "cannot read");
    let ulog = dir.path().join("cut.ulg");
    write_log(dir.path(), "cut.ulg", &geo, EAST_5());
    let bytes = std::fs::read(&ulog).unwrap();
    std::fs::write(&ulog, &bytes[..20]).unwrap();
    refused(dir.path(), "cut.ulg", "vehicle_global_position");
    if have_pymavlink() {
        let beats = json!({ "east_m": 0.0, "rate_hz": 5.0, "speed_m_s": 8.0, "positions": false });
        write_log(dir.path(), "beats.tlog", &geo, beats);
        refused(dir.path(), "beats.tlog", "no GLOBAL_POSITION_INT");
    }
}

/// A `grid` front (christmas-3, pixels of 5 m in UTM 48S): a log on its
/// path is on it (under 5 cm off), every fix is over the map (a path may
/// run along the map's edge), and none is lower above the ground than the
/// plan's lowest clearance.
#[test]
fn a_log_on_a_grid_fronts_path_is_on_it() {
    if !have_pymavlink() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    ok(&nmopso(
        dir.path(),
        &[
            "plan",
            "christmas-3",
            "--particles",
            "20",
            "--iterations",
            "10",
            "--quiet",
            "--out",
            "c3.front.json",
        ],
    ));
    let front = read_json(&dir.path().join("c3.front.json"));
    let sol = &front["solutions"][0];
    let on = json!({ "east_m": 0.0, "rate_hz": 2.0, "speed_m_s": 10.0 });
    let truth = write_log(dir.path(), "c3.tlog", &sol["geo"], on);
    let out = ok(&nmopso(
        dir.path(),
        &[
            "review",
            "c3.front.json",
            "--flight",
            "c3.tlog",
            "--pick",
            "index:0",
            "--json",
            "c3.json",
        ],
    ));
    let r = read_json(&dir.path().join("c3.json"));
    assert_eq!(r["samples"], truth["samples"], "{out}");
    assert_eq!(r["outside_map"], 0, "{out}");
    assert!(f(&r, "cross_track_max_m") < 0.05, "{out}");
    let low = f(&r, "min_agl_m");
    assert!(
        low >= f(sol, "min_clearance") - 0.05,
        "{low} {}",
        sol["min_clearance"]
    );
}
