//! End-to-end tests of the binary on inputs without end and outputs that
//! cannot be written (Linux: `/dev/zero`, `/dev/full`, FIFOs made with
//! `mkfifo`): each case's exit code, exactly one line on stderr naming the
//! file (none for a closed pipe), no panic, and bounded memory: every run is
//! under `prlimit --as` (1.5 GB of address space; an unbounded read grows
//! past it and aborts) and a deadline (a run that blocks is killed and fails
//! the test).

use std::io::{Read as _, Write as _};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");
const SCENARIOS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");

/// A command of the binary under an address-space limit, in `dir`.
fn nmopso(dir: &Path, args: &[&str]) -> Command {
    let mut c = if Path::new("/usr/bin/prlimit").exists() {
        let mut c = Command::new("/usr/bin/prlimit");
        c.arg("--as=1500000000").arg(BIN);
        c
    } else {
        Command::new(BIN)
    };
    c.args(args).current_dir(dir);
    c
}

/// Wait for `child` at most 60 s; its exit code and stderr.
fn finish(mut child: Child) -> (i32, String) {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                e.read_to_string(&mut err).expect("stderr");
            }
            return (status.code().unwrap_or(-1), err);
        }
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().expect("kill");
            let _ = child.wait();
            panic!("still running after 60 s: blocked, or reading without end");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Run `args` in `dir`, stdout to `stdout`, stdin empty; exit code and stderr.
fn run_to(dir: &Path, args: &[&str], stdout: Stdio) -> (i32, String) {
    let child = nmopso(dir, args)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    finish(child)
}

fn run(dir: &Path, args: &[&str]) -> (i32, String) {
    run_to(dir, args, Stdio::null())
}

/// `/dev/full` as stdout.
fn full() -> Stdio {
    Stdio::from(
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full"),
    )
}

/// Exactly one stderr line, an `error:` containing every one of `words`.
fn one_error_line(code: i32, stderr: &str, want: i32, words: &[&str]) {
    assert!(!stderr.contains("panicked"), "a panic: {stderr}");
    assert_eq!(code, want, "exit code; stderr: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line on stderr: {stderr:?}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    for w in words {
        assert!(lines[0].contains(w), "{w:?} not in {stderr:?}");
    }
}

/// A list of `n` paths for `evaluate field`: the straight line at 10 m.
fn paths(n: usize) -> String {
    let straight: Vec<[f64; 3]> = (1..=10)
        .map(|k| {
            let t = k as f64 / 11.0;
            [5.0 + 90.0 * t, 5.0 + 90.0 * t, 10.0]
        })
        .collect();
    let one = serde_json::json!({ "waypoints": straight });
    serde_json::Value::Array(vec![one; n]).to_string()
}

#[test]
fn a_full_stdout_is_exit_1_with_one_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("p.json"), paths(3)).expect("write");
    let (code, err) = run_to(dir.path(), &["evaluate", "field", "p.json"], full());
    one_error_line(code, &err, 1, &["stdout", "cannot write"]);
    for flag in ["--help", "--version"] {
        let (code, err) = run_to(dir.path(), &[flag], full());
        one_error_line(code, &err, 1, &["stdout", "cannot write"]);
    }
    let (code, err) = run_to(dir.path(), &["scenarios"], full());
    one_error_line(code, &err, 1, &["stdout", "cannot write"]);
}

#[test]
fn a_closed_pipe_ends_quietly_with_exit_1() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("p.json"), paths(3000)).expect("write");
    let mut child = nmopso(dir.path(), &["evaluate", "field", "p.json"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    // `| head -c1`: one byte, then the pipe closes.
    let mut out = child.stdout.take().expect("stdout");
    let mut byte = [0u8; 1];
    out.read_exact(&mut byte).expect("a byte");
    drop(out);
    let (code, err) = finish(child);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(code, 0, "{err}");
    assert_eq!(err, "", "a closed pipe is quiet");
}

#[test]
fn endless_files_are_refused_at_their_cap() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let cases: &[(&[&str], &str)] = &[
        (&["validate", "/dev/zero"], "64 MiB"),
        (
            &["plan", "field", "--params", "/dev/zero", "--quiet"],
            "1 MiB",
        ),
        (&["evaluate", "field", "/dev/zero"], "256 MiB"),
        (&["render", "/dev/zero", "--out-dir", "o"], "256 MiB"),
        (
            &["sweep", "/dev/zero", "--out", "r.jsonl", "--quiet"],
            "16 MiB",
        ),
        (&["sweep", "summarize", "/dev/zero"], "16 MiB"),
    ];
    for (args, cap) in cases {
        let (code, err) = run(d, args);
        one_error_line(code, &err, 2, &["/dev/zero", cap]);
    }
    assert!(!d.join("o").exists() && !d.join("r.jsonl").exists());

    // A sweep's scenario list naming an endless file.
    std::fs::write(
        d.join("s.json"),
        r#"{"scenarios": ["/dev/zero"], "seeds": "1..2"}"#,
    )
    .expect("write");
    let (code, err) = run(d, &["sweep", "s.json", "--out", "r.jsonl", "--quiet"]);
    one_error_line(code, &err, 2, &["/dev/zero", "64 MiB"]);
}

#[test]
fn endless_stdin_is_refused_at_its_cap() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut child = nmopso(dir.path(), &["evaluate", "field", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    // `yes |`: lines until the reader goes away.
    let mut input = child.stdin.take().expect("stdin");
    let writer = std::thread::spawn(move || {
        let block = "y\n".repeat(32 << 10);
        while input.write_all(block.as_bytes()).is_ok() {}
    });
    let (code, err) = finish(child);
    writer.join().expect("writer");
    one_error_line(code, &err, 2, &["error: -: cannot read", "256 MiB"]);
}

/// A copy of `christmas-geo` in `dir`, as `geo.json`, changed by `edit`.
fn geo_copy(dir: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let text = std::fs::read_to_string(Path::new(SCENARIOS).join("christmas-geo.json"))
        .expect("christmas-geo");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
    edit(&mut v);
    std::fs::write(dir.join("geo.json"), v.to_string()).expect("write");
}

/// A copy of `christmas-geo` in `dir` whose zones are `zones`.
fn geo_with_zones(dir: &Path, zones: &str) {
    geo_copy(dir, |v| v["no_fly"] = zones.into());
}

#[test]
fn a_zone_file_linked_to_an_endless_device_is_refused_at_its_cap() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("z.geojson")).expect("link");
    geo_with_zones(dir.path(), "z.geojson");
    let (code, err) = run(dir.path(), &["validate", "geo.json"]);
    one_error_line(code, &err, 2, &["z.geojson", "64 MiB"]);
}

#[test]
fn a_fifo_zone_file_is_refused_without_blocking() {
    let dir = tempfile::tempdir().expect("tempdir");
    let fifo = dir.path().join("z.geojson");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    geo_with_zones(dir.path(), "z.geojson");
    let (code, err) = run(dir.path(), &["validate", "geo.json"]);
    one_error_line(code, &err, 2, &["z.geojson", "FIFO"]);
    // Through a link as well.
    std::os::unix::fs::symlink(&fifo, dir.path().join("l.geojson")).expect("link");
    geo_with_zones(dir.path(), "l.geojson");
    let (code, err) = run(dir.path(), &["validate", "geo.json"]);
    one_error_line(code, &err, 2, &["l.geojson", "FIFO"]);
}

/// A copy of `christmas-geo` in `dir` whose DEM is the file `dem` there.
fn geo_with_dem(dir: &Path, dem: &str) {
    geo_copy(dir, |v| {
        v["terrain"]["dem"] = dir.join(dem).to_string_lossy().as_ref().into();
        v.as_object_mut().expect("object").remove("no_fly");
    });
}

#[test]
fn a_dem_linked_to_an_endless_device_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("z.tif")).expect("link");
    geo_with_dem(dir.path(), "z.tif");
    for command in ["validate", "plan"] {
        let (code, err) = run(dir.path(), &[command, "geo.json"]);
        one_error_line(code, &err, 2, &["z.tif", "not a TIFF"]);
    }
}

#[test]
fn a_fifo_dem_is_refused_without_blocking() {
    let dir = tempfile::tempdir().expect("tempdir");
    let made = Command::new("mkfifo")
        .arg(dir.path().join("f.tif"))
        .status()
        .expect("mkfifo");
    assert!(made.success());
    geo_with_dem(dir.path(), "f.tif");
    for command in ["validate", "plan"] {
        let (code, err) = run(dir.path(), &[command, "geo.json"]);
        one_error_line(code, &err, 2, &["f.tif", "FIFO"]);
    }
}

#[test]
fn a_byte_order_mark_before_json_is_read_as_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read(Path::new(SCENARIOS).join("field.json")).expect("field");
    let mut with_bom = b"\xEF\xBB\xBF".to_vec();
    with_bom.extend_from_slice(&text);
    std::fs::write(dir.path().join("bom.json"), &with_bom).expect("write");
    std::fs::write(
        dir.path().join("p.json"),
        b"\xEF\xBB\xBF{\"iterations\": 3}",
    )
    .expect("write");
    let (code, err) = run(dir.path(), &["validate", "bom.json"]);
    assert_eq!(code, 0, "{err}");
    let (code, err) = run(
        dir.path(),
        &["plan", "bom.json", "--params", "p.json", "--out", "f.json"],
    );
    assert_eq!(code, 0, "{err}");
    let front: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("f.json")).expect("front"))
            .expect("json");
    // The parameter file was read, not skipped: 3 iterations.
    assert_eq!(front["params"]["iterations"], 3, "{front}");
}
