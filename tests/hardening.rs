//! Real-world inputs and hardening: outputs that name one file, a front's
//! georeferencing checked on read, sweep ranges of integers stepping
//! exactly. Each through the binary.

use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env("NMOPSO_DATA_DIR", data_dir())
        .output()
        .expect("run nmopso")
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "nmopso failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Exit 2, nothing on stdout, one `error:` line naming every needle.
fn bad(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    assert!(err.starts_with("error: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
}

fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    names
}

fn plan(dir: &Path, out: &str) -> Value {
    ok(&run(
        dir,
        &[
            "plan",
            "field",
            "--particles",
            "30",
            "--iterations",
            "15",
            "--quiet",
            "--out",
            out,
        ],
    ));
    serde_json::from_slice(&std::fs::read(dir.join(out)).unwrap()).unwrap()
}

#[test]
fn two_outputs_naming_one_file_are_refused_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plan(dir, "f.json");
    std::os::unix::fs::symlink("x.plan", dir.join("link.plan")).unwrap();
    let before = files(dir);
    for (mission, geojson) in [
        ("x.plan", "x.plan"),
        ("./x.plan", "x.plan"),
        ("x.plan", "link.plan"),
        ("sub/../x.plan", "x.plan"),
    ] {
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        for force in [false, true] {
            let mut args = vec![
                "export",
                "f.json",
                "--geojson",
                geojson,
                "--mission",
                mission,
            ];
            if force {
                args.push("--force");
            }
            bad(
                &run(dir, &args),
                &["--mission", "--geojson", mission, geojson],
            );
        }
        std::fs::remove_dir(dir.join("sub")).unwrap();
        assert_eq!(
            files(dir),
            before,
            "nothing written for {mission} / {geojson}"
        );
    }
    // Nor over the front the outputs are made from.
    bad(
        &run(dir, &["export", "f.json", "--geojson", "./f.json"]),
        &["front file", "--geojson", "f.json"],
    );
    let front: Value = serde_json::from_slice(&std::fs::read(dir.join("f.json")).unwrap()).unwrap();
    assert_eq!(front["problem"]["georef"]["kind"], "local");
    // Two files of their own are written.
    ok(&run(
        dir,
        &[
            "export",
            "f.json",
            "--geojson",
            "x.geojson",
            "--mission",
            "x.plan",
        ],
    ));
}

#[test]
fn an_integer_range_steps_in_exact_integers() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // 1 + 22 * (15 / 22) is 15.999999999999998.
    let sweep = json!({
        "scenarios": ["field"],
        "seeds": "1..1",
        "params": {
            "particles": [8],
            "iterations": {"from": 1, "to": 23, "steps": 23}
        }
    });
    std::fs::write(dir.join("s.json"), sweep.to_string()).unwrap();
    ok(&run(
        dir,
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    ));
    let text = std::fs::read_to_string(dir.join("r.jsonl")).unwrap();
    assert_eq!(text.lines().count(), 23);
    // The large range of the issue expands (one shard of it is run).
    let sweep = json!({
        "scenarios": ["field"],
        "seeds": "1..1",
        "params": {
            "particles": [8],
            "iterations": {"from": 1, "to": 1000, "steps": 1000}
        }
    });
    std::fs::write(dir.join("big.json"), sweep.to_string()).unwrap();
    ok(&run(
        dir,
        &[
            "sweep",
            "big.json",
            "--out",
            "big.jsonl",
            "--shard",
            "0/1000",
            "--quiet",
        ],
    ));
}

type Edit = Box<dyn Fn(&mut Value)>;

#[test]
fn a_front_with_bad_georeferencing_is_refused_on_read() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let front = plan(dir, "f.json");
    let cases: Vec<(&str, Edit, Vec<&str>)> = vec![
        (
            "lat.json",
            Box::new(|f| f["problem"]["georef"]["origin"]["lat"] = json!(1e308)),
            vec!["problem.georef.origin.lat", "[-90, 90]"],
        ),
        (
            "lon.json",
            Box::new(|f| f["problem"]["georef"]["origin"]["lon"] = json!(200.0)),
            vec!["problem.georef.origin.lon", "200", "[-180, 180]"],
        ),
        (
            "def.json",
            Box::new(|f| f["problem"]["georef"]["origin"]["lat"] = json!(10.0)),
            vec!["problem.frame_definition", "lat_0=-33.876399", "lat_0=10"],
        ),
        (
            "geo.json",
            Box::new(|f| {
                let o = f["problem"]["georef"]["origin"].clone();
                f["problem"]["georef"] = json!({"kind": "geo", "origin": o, "spacing": 0.0});
            }),
            vec!["problem.georef.spacing", "> 0"],
        ),
        (
            "epsg.json",
            Box::new(|f| {
                f["problem"]["georef"] = json!({"kind": "map", "epsg": 99999});
                f["problem"]
                    .as_object_mut()
                    .unwrap()
                    .remove("frame_definition");
            }),
            vec!["problem.georef.epsg", "99999"],
        ),
    ];
    for (name, edit, needles) in &cases {
        let mut f = front.clone();
        edit(&mut f);
        std::fs::write(dir.join(name), f.to_string()).unwrap();
        let mut needles = needles.clone();
        needles.push(name);
        bad(
            &run(
                dir,
                &[
                    "export",
                    name,
                    "--mission",
                    "o.plan",
                    "--geojson",
                    "o.geojson",
                ],
            ),
            &needles,
        );
        assert!(!dir.join("o.plan").exists() && !dir.join("o.geojson").exists());
    }
    // The same definition spelled otherwise is the same.
    let mut f = front.clone();
    let def = f["problem"]["frame_definition"]
        .as_str()
        .unwrap()
        .to_string();
    let mut terms: Vec<&str> = def.split_whitespace().collect();
    terms.reverse();
    f["problem"]["frame_definition"] = json!(terms.join(" "));
    std::fs::write(dir.join("spelled.json"), f.to_string()).unwrap();
    ok(&run(
        dir,
        &["export", "spelled.json", "--mission", "o.plan", "--quiet"],
    ));
}
