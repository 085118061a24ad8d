//! The binary under faults: a closed pipe, a full disk on stdout, usage
//! errors, names that would escape the working directory. Each ends as
//! documented: exit code, one line on stderr, no panic, no stray file.

use std::path::Path;
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

fn one_line_error(out: &Output, code: i32, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(
        err.starts_with("error: ") && err.contains(needle),
        "`{needle}` in: {err}"
    );
}

/// The reader is gone before the first byte: the write fails with EPIPE.
#[test]
fn a_closed_pipe_ends_quietly_with_exit_0() {
    for args in [&["scenarios"][..], &["validate", "field"][..]] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(BIN)
            .args(args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(
            out.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn a_full_disk_on_stdout_is_an_error_with_exit_1() {
    if !Path::new("/dev/full").exists() {
        eprintln!("skipped: no /dev/full here");
        return;
    }
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = Command::new(BIN)
        .arg("scenarios")
        .stdout(full)
        .output()
        .unwrap();
    one_line_error(&out, 1, "stdout: cannot write");
}

#[test]
fn usage_errors_are_one_line_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    for (args, needle) in [
        (&["plan", "--particles", "-1"][..], "'-1'"),
        (
            &["sweep", "s.json", "--out", "r", "--shard", "5/5"][..],
            "5/5",
        ),
        (&["plan", "--format", "xml"][..], "xml"),
        (&["frobnicate"][..], "frobnicate"),
    ] {
        let out = Command::new(BIN)
            .current_dir(dir.path())
            .args(args)
            .output()
            .unwrap();
        one_line_error(&out, 2, needle);
    }
}

/// A value with a newline is shown escaped, on the one line.
#[test]
fn control_characters_in_values_are_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(BIN)
        .current_dir(dir.path())
        .args(["plan", "a\nb.json"])
        .output()
        .unwrap();
    one_line_error(&out, 2, "a\\nb.json");
}

/// The name becomes the default output file: `/`, `..` or a separator would
/// write outside the working directory.
#[test]
fn scenario_names_must_be_plain_file_names() {
    let dir = tempfile::tempdir().unwrap();
    let work = dir.path().join("work");
    std::fs::create_dir(&work).unwrap();
    let field =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/field.json"))
            .unwrap();
    for name in ["/", "../escaped", "..", "a/b", ""] {
        let text = field.replace("\"name\": \"field\"", &format!("\"name\": {name:?}"));
        std::fs::write(work.join("s.json"), text).unwrap();
        let out = Command::new(BIN)
            .current_dir(&work)
            .args(["plan", "s.json", "--particles", "5", "--iterations", "2"])
            .output()
            .unwrap();
        one_line_error(&out, 2, "field `name`");
        let mut left: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        left.sort();
        assert_eq!(
            left,
            vec!["work"],
            "{name:?}: nothing written beside the working directory"
        );
        assert_eq!(
            std::fs::read_dir(&work).unwrap().count(),
            1,
            "{name:?}: only the scenario"
        );
    }
}

/// A tiny TIFF that claims 32768 x 32768 8-bit samples (a billion cells):
/// refused from its header, before anything is decoded.
#[test]
fn a_dem_claiming_a_billion_cells_is_refused_before_decoding() {
    let dir = tempfile::tempdir().unwrap();
    // Little-endian TIFF: header, one IFD of 9 entries, then 16 bytes of "strip".
    let mut t: Vec<u8> = b"II*\0".to_vec();
    t.extend(8u32.to_le_bytes());
    let entries: [(u16, u16, u32); 9] = [
        (256, 4, 32768),              // ImageWidth, LONG
        (257, 4, 32768),              // ImageLength
        (258, 3, 8),                  // BitsPerSample, SHORT
        (259, 3, 1),                  // Compression: none
        (262, 3, 1),                  // PhotometricInterpretation: BlackIsZero
        (273, 4, 8 + 2 + 9 * 12 + 4), // StripOffsets: just after the IFD
        (277, 3, 1),                  // SamplesPerPixel
        (278, 4, 32768),              // RowsPerStrip
        (279, 4, 16),                 // StripByteCounts: a lie
    ];
    t.extend((entries.len() as u16).to_le_bytes());
    for (tag, kind, value) in entries {
        t.extend(tag.to_le_bytes());
        t.extend(kind.to_le_bytes());
        t.extend(1u32.to_le_bytes());
        if kind == 3 {
            t.extend((value as u16).to_le_bytes());
            t.extend([0, 0]);
        } else {
            t.extend(value.to_le_bytes());
        }
    }
    t.extend(0u32.to_le_bytes());
    t.extend([0u8; 16]);
    std::fs::write(dir.path().join("huge.tif"), &t).unwrap();
    let scenario = r#"{"name": "h", "frame": "grid", "terrain": {"dem": "huge.tif"},
        "start": [3, 3, 150], "goal": [37, 37, 150], "altitude": {"min": 100, "max": 200},
        "uav": {"size": 1, "danger_distance": 10}, "threats": [], "nodes": 4}"#;
    std::fs::write(dir.path().join("h.json"), scenario).unwrap();
    let out = Command::new(BIN)
        .current_dir(dir.path())
        .args(["validate", "h.json"])
        .output()
        .unwrap();
    one_line_error(
        &out,
        2,
        "32768 x 32768 = 1073741824 cells, more than the 100000000",
    );
}

/// The swarm cap (30,000,000 variables) holds in every command, before any
/// allocation and before any output exists.
#[test]
fn the_swarm_cap_holds_in_sweep_and_compare_too() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = r#"{"scenarios": ["field"], "seeds": "1..2",
        "params": {"particles": [100000], "nodes": [1000]}}"#;
    std::fs::write(dir.path().join("s.json"), sweep).unwrap();
    let out = Command::new(BIN)
        .current_dir(dir.path())
        .args(["sweep", "s.json", "--out", "r.jsonl"])
        .output()
        .unwrap();
    one_line_error(
        &out,
        2,
        "100000 particles x 1000 nodes x 3 = 300000000 variables",
    );
    assert!(!dir.path().join("r.jsonl").exists(), "no results file");
    let out = Command::new(BIN)
        .current_dir(dir.path())
        .args([
            "compare",
            "field",
            "--particles",
            "1000000",
            "--nodes",
            "10000",
            "--out",
            "c",
        ])
        .output()
        .unwrap();
    one_line_error(&out, 2, "30000000000 variables");
    assert!(!dir.path().join("c").exists(), "no output directory");
}

fn plan_small(dir: &Path, out: &str) {
    let o = Command::new(BIN)
        .current_dir(dir)
        .args([
            "plan",
            "field",
            "--particles",
            "10",
            "--iterations",
            "5",
            "--quiet",
            "--out",
            out,
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    v.sort();
    v
}

/// A file-size limit of 8 KiB (`ulimit -f 8` in a child shell, SIGXFSZ
/// ignored so the write fails with EFBIG): the mission (about 5 KB) fits,
/// the GeoJSON (about 80 KB) does not, so neither may stay.
#[test]
fn export_on_a_full_disk_leaves_neither_output() {
    let dir = tempfile::tempdir().unwrap();
    plan_small(dir.path(), "f.json");
    let out = Command::new("bash")
        .current_dir(dir.path())
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f 8; exec {BIN} export f.json --mission m.plan --geojson g.geojson"
        ))
        .output()
        .unwrap();
    one_line_error(&out, 1, "g.geojson: cannot write");
    assert_eq!(
        names(dir.path()),
        vec!["f.json"],
        "no mission, no GeoJSON, no temporary"
    );
}

/// Temporaries left by writers killed with -9 (their PIDs gone) are removed
/// by the next command writing into their directory, whatever file they were
/// for (a killed `render --svg`'s SVGs, seen from a `plan`); a live
/// process's temporary and files of other patterns stay.
#[test]
fn stale_temporaries_of_killed_writers_are_cleaned_on_the_next_write() {
    let dir = tempfile::tempdir().unwrap();
    let dead = (4_000_000u32..)
        .find(|p| !Path::new(&format!("/proc/{p}")).exists())
        .unwrap();
    let live = std::process::id();
    for stale in [
        format!(".out.json.{dead}.tmp"),
        format!(".out.json.{dead}.Ab12Cd.tmp"),
        format!(".top-view.svg.{dead}.x9y8z7.tmp"),
        format!(".profile.svg.{live}.q1w2e3.tmp"),
        ".other.json.tmp".to_string(),
        format!("other.json.{dead}.tmp"),
    ] {
        std::fs::write(dir.path().join(&stale), b"half a file").unwrap();
    }
    // A zombie (exited, not yet reaped: here the test's own child) is as
    // dead as a missing PID.
    let mut zombie = Command::new("true").spawn().unwrap();
    let zpid = zombie.id();
    while !std::fs::read_to_string(format!("/proc/{zpid}/stat"))
        .unwrap()
        .contains(") Z")
    {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    std::fs::write(dir.path().join(format!(".z.json.{zpid}.Zz00Zz.tmp")), b"").unwrap();
    plan_small(dir.path(), "out.json");
    zombie.wait().unwrap();
    let mut kept = vec![
        ".other.json.tmp".to_string(),
        format!(".profile.svg.{live}.q1w2e3.tmp"),
        "out.json".to_string(),
        format!("other.json.{dead}.tmp"),
    ];
    kept.sort();
    assert_eq!(names(dir.path()), kept);
}

#[test]
fn a_params_file_must_be_an_object() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("p.json"), "[]").unwrap();
    let out = Command::new(BIN)
        .current_dir(dir.path())
        .args(["plan", "field", "--params", "p.json"])
        .output()
        .unwrap();
    one_line_error(&out, 2, "p.json: field `(top level)` = a list");
}

/// What `plan` accepts, `render` and `export` accept: so a map without
/// width, or a length larger than the map, is refused at the entrance.
#[test]
fn a_map_without_width_and_lengths_beyond_the_map_are_refused_at_the_entrance() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/one-by-two.tif"),
        dir.path().join("thin.tif"),
    )
    .unwrap();
    let thin = r#"{"name": "t", "frame": "grid", "terrain": {"dem": "thin.tif"},
        "start": [1, 1, 150], "goal": [1, 2, 150], "altitude": {"min": 100, "max": 200},
        "uav": {"size": 0.1, "danger_distance": 0.5}, "threats": [], "nodes": 2}"#;
    std::fs::write(dir.path().join("t.json"), thin).unwrap();
    let out = Command::new(BIN)
        .current_dir(dir.path())
        .args(["plan", "t.json"])
        .output()
        .unwrap();
    one_line_error(&out, 2, "map [1, 1] x [1, 2]");
    let field =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/field.json"))
            .unwrap();
    std::fs::write(
        dir.path().join("d.json"),
        field.replace("\"danger_distance\": 5", "\"danger_distance\": 1e308"),
    )
    .unwrap();
    let out = Command::new(BIN)
        .current_dir(dir.path())
        .args(["plan", "d.json"])
        .output()
        .unwrap();
    one_line_error(
        &out,
        2,
        "field `uav.danger_distance` = 1e308: must be at most the map's size, 100",
    );
    assert_eq!(
        names(dir.path()),
        vec!["d.json", "t.json", "thin.tif"],
        "no front written"
    );
}

// ---------------------------------------------------------------------------
// Helpers for the tests below: a run with a deadline, a small sweep.

/// Run `cmd` to its end, or kill it after `secs` and fail: a hang is a bug.
fn run_with_deadline(cmd: &mut Command, secs: u64) -> Output {
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            child.kill().unwrap();
            let _ = child.wait();
            panic!("{cmd:?} still running after {secs} s: a hang");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn nmopso(dir: &Path, args: &[&str]) -> Output {
    run_with_deadline(Command::new(BIN).current_dir(dir).args(args), 120)
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

const SMALL_SWEEP: &str = r#"{"scenarios": ["field"], "seeds": "1..2",
    "params": {"particles": [6, 8], "iterations": [3], "repository": [4]}}"#;

/// Result lines without their volatile wall time, sorted.
fn results_without_time(path: &Path) -> Vec<String> {
    let mut lines: Vec<String> = std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("wall_seconds");
            v.to_string()
        })
        .collect();
    lines.sort();
    lines
}

// ---------------------------------------------------------------------------
// Results our own tools must accept, and results files that are not ours.

/// `field` and a file with the same content are one scenario with one run
/// id per run: listed twice, the sweep would write every run under two
/// labels and `summarize` would reject the result. The sweep refuses it.
#[test]
fn one_scenario_under_two_labels_is_refused_by_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/field.json"),
        dir.path().join("copy.json"),
    )
    .unwrap();
    let sweep = r#"{"scenarios": ["field", "copy.json"], "seeds": "1..2",
        "params": {"particles": [5], "iterations": [2]}}"#;
    std::fs::write(dir.path().join("s.json"), sweep).unwrap();
    let out = nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    );
    one_line_error(
        &out,
        2,
        "field `scenarios[1]` = copy.json: the same scenario as \"field\"",
    );
    assert!(!dir.path().join("r.jsonl").exists());
}

/// A value listed twice would make the same runs twice under one id: it is
/// refused. What the sweep writes, `summarize` reads.
#[test]
fn what_a_sweep_writes_summarize_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let twice = r#"{"scenarios": ["field"], "seeds": [1], "params": {"kappa": [1, 1.0]}}"#;
    std::fs::write(dir.path().join("t.json"), twice).unwrap();
    let out = nmopso(
        dir.path(),
        &["sweep", "t.json", "--out", "r.jsonl", "--quiet"],
    );
    one_line_error(
        &out,
        2,
        "field `params.kappa[1]` = 1.0: the value is given twice",
    );
    let sweep = r#"{"algorithms": ["nmopso", "de"], "scenarios": ["field", "christmas-1"],
        "seeds": [1, 2], "params": {"particles": [5], "iterations": [2], "nodes": [3]}}"#;
    std::fs::write(dir.path().join("s.json"), sweep).unwrap();
    ok(&nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    ));
    let lines = results_without_time(&dir.path().join("r.jsonl"));
    assert_eq!(lines.len(), 2 * 2 * 2, "one line per run");
    let out = nmopso(
        dir.path(),
        &[
            "sweep",
            "summarize",
            "r.jsonl",
            "--by",
            "algorithm,scenario",
            "--quiet",
        ],
    );
    ok(&out);
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 1 + 4);
}

/// The means are sums made in run-id order: the lines in any order (and a
/// rerun's duplicate with another wall time) give the same bytes. The f1
/// means 0.1, 0.2 and 0.3 sum to 0.6000000000000001 one way and 0.6 the
/// other, so a sum in line order would differ.
#[test]
fn summaries_are_the_same_bytes_whatever_the_order_of_the_lines() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.json"), SMALL_SWEEP).unwrap();
    ok(&nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    ));
    let text = std::fs::read_to_string(dir.path().join("r.jsonl")).unwrap();
    let mut lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    lines.sort_by_key(|l| l["run_id"].as_str().unwrap().to_string());
    for (line, f1) in lines.iter_mut().zip([0.1, 0.2, 0.3, 0.4]) {
        line["f1_mean"] = f1.into();
    }
    let mut again = lines[1].clone();
    again["wall_seconds"] = 1e6.into();
    lines.push(again);
    let write = |name: &str, order: &[usize]| {
        let text: String = order.iter().map(|&i| format!("{}\n", lines[i])).collect();
        std::fs::write(dir.path().join(name), text).unwrap();
    };
    write("a.jsonl", &[0, 1, 2, 3, 4]);
    write("b.jsonl", &[4, 3, 2, 1, 0]);
    write("c.jsonl", &[2, 0, 4, 3, 1]);
    let summary = |name: &str| {
        let out = nmopso(
            dir.path(),
            &["sweep", "summarize", name, "--by", "iterations", "--quiet"],
        );
        ok(&out);
        out.stdout
    };
    let a = summary("a.jsonl");
    assert_eq!(a, summary("b.jsonl"));
    assert_eq!(a, summary("c.jsonl"));
    // Split over two files in either order, too.
    write("d1.jsonl", &[3, 1]);
    write("d2.jsonl", &[0, 4, 2]);
    for files in [["d1.jsonl", "d2.jsonl"], ["d2.jsonl", "d1.jsonl"]] {
        let out = nmopso(
            dir.path(),
            &[
                "sweep",
                "summarize",
                files[0],
                files[1],
                "--by",
                "iterations",
                "--quiet",
            ],
        );
        ok(&out);
        assert_eq!(out.stdout, a);
    }
}

/// 100 NUL bytes are not a torn line of ours: the sweep refuses the file
/// and leaves it as it was.
#[test]
fn a_results_file_that_is_not_ours_is_an_error_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.json"), SMALL_SWEEP).unwrap();
    for junk in [
        vec![0u8; 100],
        b"hello".to_vec(),
        b"{\"run_id\":\"ab\0".to_vec(),
    ] {
        std::fs::write(dir.path().join("r.jsonl"), &junk).unwrap();
        let out = nmopso(
            dir.path(),
            &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
        );
        one_line_error(
            &out,
            2,
            "r.jsonl: line 1, column 1: not a sweep result line",
        );
        assert_eq!(std::fs::read(dir.path().join("r.jsonl")).unwrap(), junk);
    }
    // The start of a line of ours, cut short, is still dropped and rerun.
    std::fs::write(dir.path().join("r.jsonl"), b"{\"run_id\":\"0123").unwrap();
    ok(&nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    ));
    assert_eq!(results_without_time(&dir.path().join("r.jsonl")).len(), 4);
}

// ---------------------------------------------------------------------------
// Outputs that are not regular files.

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().unwrap();
    assert!(status.success());
}

fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path)
        .unwrap()
        .file_type()
        .is_fifo()
}

/// A FIFO is refused, never opened (so nothing blocks on a reader) and
/// never replaced, by every command that writes a file.
#[test]
fn a_fifo_as_output_is_refused_without_blocking_or_being_replaced() {
    let dir = tempfile::tempdir().unwrap();
    plan_small(dir.path(), "f.json");
    std::fs::write(dir.path().join("s.json"), SMALL_SWEEP).unwrap();
    mkfifo(&dir.path().join("p"));
    mkfifo(&dir.path().join("p.plan"));
    std::fs::create_dir(dir.path().join("pics")).unwrap();
    mkfifo(&dir.path().join("pics/field-top.png"));
    for (args, path) in [
        (&["plan", "field", "--quiet", "--out", "p"][..], "p"),
        (
            &["export", "f.json", "--mission", "p.plan", "--quiet"][..],
            "p.plan",
        ),
        (
            &[
                "export",
                "f.json",
                "--mission",
                "m.plan",
                "--geojson",
                "p",
                "--quiet",
            ][..],
            "p",
        ),
        (
            &["render", "f.json", "--out-dir", "pics", "--quiet"][..],
            "pics/field-top.png",
        ),
        (&["sweep", "s.json", "--out", "p", "--quiet"][..], "p"),
        (
            &["sweep", "summarize", "f.json", "--out", "p", "--quiet"][..],
            "p",
        ),
    ] {
        let out = run_with_deadline(Command::new(BIN).current_dir(dir.path()).args(args), 60);
        one_line_error(&out, 1, &format!("{path}: cannot write"));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("is a FIFO"), "{args:?}: {err}");
        assert!(
            is_fifo(&dir.path().join(path)),
            "{args:?} replaced the FIFO"
        );
    }
    let mut left = names(dir.path());
    left.retain(|n| n.starts_with('.') || n == "m.plan");
    assert!(left.is_empty(), "nothing else written: {left:?}");
}

/// A symbolic link is written through: the link stays, its file gets the
/// output; a sweep appends through it and resumes from it.
#[test]
fn a_symlink_as_output_is_written_through_and_stays_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("real")).unwrap();
    std::fs::write(d.join("real/front.json"), b"old").unwrap();
    std::os::unix::fs::symlink("real/front.json", d.join("link.json")).unwrap();
    // A link to a link to a file not there yet.
    std::os::unix::fs::symlink("real/m.plan", d.join("m1.plan")).unwrap();
    std::os::unix::fs::symlink("m1.plan", d.join("m2.plan")).unwrap();
    std::os::unix::fs::symlink("real/r.jsonl", d.join("r.jsonl")).unwrap();
    plan_small(d, "link.json");
    ok(&nmopso(
        d,
        &["export", "link.json", "--mission", "m2.plan", "--quiet"],
    ));
    std::fs::write(d.join("s.json"), SMALL_SWEEP).unwrap();
    ok(&nmopso(
        d,
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    ));
    ok(&nmopso(
        d,
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    ));
    for link in ["link.json", "m1.plan", "m2.plan", "r.jsonl"] {
        let meta = std::fs::symlink_metadata(d.join(link)).unwrap();
        assert!(meta.file_type().is_symlink(), "{link} is still a link");
    }
    let front = std::fs::read_to_string(d.join("real/front.json")).unwrap();
    assert!(
        front.contains("nmopso-front/1"),
        "the front went to the link's file"
    );
    assert!(
        std::fs::read_to_string(d.join("real/m.plan"))
            .unwrap()
            .contains("mission")
    );
    assert_eq!(
        results_without_time(&d.join("real/r.jsonl")).len(),
        4,
        "resumed, not rerun"
    );
    assert_eq!(
        names(&d.join("real")),
        vec!["front.json", "m.plan", "r.jsonl"]
    );
}

/// A character device is written in place: `--out /dev/null` discards the
/// front and /dev/null stays a device (a rename would replace it).
#[test]
fn dev_null_as_output_discards_and_stays_a_device() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    plan_small(dir.path(), "/dev/null");
    let meta = std::fs::symlink_metadata("/dev/null").unwrap();
    assert!(meta.file_type().is_char_device());
    assert!(names(dir.path()).is_empty());
    // A results file is read back: a device is no place for one.
    std::fs::write(dir.path().join("s.json"), SMALL_SWEEP).unwrap();
    let out = nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "/dev/null", "--quiet"],
    );
    one_line_error(&out, 1, "not a regular file");
}

// ---------------------------------------------------------------------------
// Inputs that passed the entrance and failed later, or took too long.

/// A 2 x 2 float32 GeoTIFF of the given heights, in the grid frame.
fn tiny_tiff(heights: [f32; 4]) -> Vec<u8> {
    use tiff::encoder::{TiffEncoder, colortype};
    use tiff::tags::Tag;
    let mut bytes = std::io::Cursor::new(Vec::new());
    {
        let mut tiff = TiffEncoder::new(&mut bytes).unwrap();
        let mut image = tiff.new_image::<colortype::Gray32Float>(2, 2).unwrap();
        let e = image.encoder();
        e.write_tag(Tag::Unknown(33550), &[1.0f64, 1.0, 0.0][..])
            .unwrap();
        e.write_tag(Tag::Unknown(33922), &[0.0f64, 0.0, 0.0, 0.0, 2.0, 0.0][..])
            .unwrap();
        image.write_data(&heights).unwrap();
    }
    bytes.into_inner()
}

/// A DEM of +-inf is refused when it is read, by `validate` as by `plan`,
/// with its span of heights; a finite one of the same shape is not.
#[test]
fn a_dem_without_finite_heights_is_refused_at_load() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = r#"{"name": "i", "frame": "grid", "terrain": {"dem": "inf.tif"},
        "start": [1, 1, 150], "goal": [2, 2, 150], "altitude": {"min": 100, "max": 200},
        "uav": {"size": 0.01, "danger_distance": 0.1}, "threats": [], "nodes": 2}"#;
    std::fs::write(dir.path().join("i.json"), scenario).unwrap();
    let inf = f32::INFINITY;
    for heights in [[inf, -inf, inf, -inf], [inf; 4], [1.0, 2.0, inf, 3.0]] {
        std::fs::write(dir.path().join("inf.tif"), tiny_tiff(heights)).unwrap();
        for args in [
            &["validate", "i.json"][..],
            &["plan", "i.json", "--quiet"][..],
        ] {
            let out = nmopso(dir.path(), args);
            one_line_error(&out, 2, "inf.tif");
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(err.contains("every height must be finite"), "{err}");
        }
    }
    std::fs::write(dir.path().join("inf.tif"), tiny_tiff([1.0, 2.0, 3.0, 4.0])).unwrap();
    ok(&nmopso(dir.path(), &["validate", "i.json"]));
}

/// More threats than MAX_THREATS (10,000) are refused before any run, in a
/// scenario and in a front file; a million are refused within seconds.
#[test]
fn too_many_threats_are_refused_quickly() {
    let dir = tempfile::tempdir().unwrap();
    let field: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/field.json"),
        )
        .unwrap(),
    )
    .unwrap();
    for n in [10_001usize, 1_000_000] {
        let mut s = field.clone();
        s["threats"] = (0..n)
            .map(|i| serde_json::json!({"x": 20 + i % 60, "y": 90, "radius": 1}))
            .collect();
        std::fs::write(dir.path().join("many.json"), s.to_string()).unwrap();
        let clock = std::time::Instant::now();
        let out = run_with_deadline(
            Command::new(BIN)
                .current_dir(dir.path())
                .args(["plan", "many.json", "--quiet"]),
            30,
        );
        one_line_error(
            &out,
            2,
            &format!("field `threats` = {n} threats: at most 10000 threats are allowed"),
        );
        assert!(
            clock.elapsed().as_secs() < 20,
            "{n} threats took {:?}",
            clock.elapsed()
        );
    }
    plan_small(dir.path(), "f.json");
    let mut front: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("f.json")).unwrap()).unwrap();
    front["problem"]["threats"] = (0..10_001)
        .map(|_| serde_json::json!({"x": 50, "y": 50, "radius": 1}))
        .collect();
    std::fs::write(dir.path().join("f.json"), front.to_string()).unwrap();
    let out = nmopso(dir.path(), &["render", "f.json", "--quiet"]);
    one_line_error(&out, 2, "field `problem.threats` = 10001 threats");
}

/// The render hangs of plotters' key-point search: a waypoint at 1e308, a
/// map of +-1e308. Refused by the reader, at once.
#[test]
fn fronts_that_hung_render_are_refused_within_seconds() {
    let dir = tempfile::tempdir().unwrap();
    plan_small(dir.path(), "f.json");
    let front: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("f.json")).unwrap()).unwrap();
    let mut far = front.clone();
    far["solutions"][0]["waypoints"][1] = serde_json::json!([1e308, 50, 10]);
    let mut huge = front.clone();
    huge["problem"]["map"] = serde_json::json!([[-1e308, 1e308], [-1e308, 1e308]]);
    for (name, f, needle) in [
        ("far.json", far, "solutions[0]"),
        ("huge.json", huge, "problem.map"),
    ] {
        std::fs::write(dir.path().join(name), f.to_string()).unwrap();
        for args in [
            vec!["render", name, "--quiet"],
            vec!["export", name, "--geojson", "g.geojson", "--quiet"],
        ] {
            let out = run_with_deadline(Command::new(BIN).current_dir(dir.path()).args(&args), 20);
            one_line_error(&out, 2, needle);
        }
    }
    assert!(
        !names(dir.path())
            .iter()
            .any(|n| n.ends_with(".png") || n.ends_with(".geojson"))
    );
}

// ---------------------------------------------------------------------------
// kill -9 at any moment: whole files or none, nothing visible left behind,
// and a sweep that resumes to the same results.

/// Spawn `args` in `dir`, SIGKILL it after `after`, reap it; true if it had
/// already finished.
fn kill_after(dir: &Path, args: &[&str], after: std::time::Duration) -> bool {
    let mut child = Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    let done = child.try_wait().unwrap().is_some();
    let _ = child.kill();
    child.wait().unwrap();
    done
}

/// How long `args` takes to run to its end in `dir`.
fn duration(dir: &Path, args: &[&str]) -> std::time::Duration {
    let clock = std::time::Instant::now();
    ok(&nmopso(dir, args));
    clock.elapsed()
}

fn visible(dir: &Path) -> Vec<String> {
    names(dir)
        .into_iter()
        .filter(|n| !n.starts_with('.'))
        .collect()
}

fn whole_json(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    serde_json::from_str::<serde_json::Value>(&text)
        .unwrap_or_else(|e| panic!("{} is not whole: {e}", path.display()));
}

/// Kills spread over a run's whole time, the write at its end included:
/// the front is always the old one or the whole new one, and the hidden
/// temporaries of the killed writers are gone after the next write.
#[test]
fn kill_9_during_plan_leaves_the_old_front_or_the_new_one() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let args = [
        "plan",
        "field",
        "--particles",
        "40",
        "--iterations",
        "60",
        "--repository",
        "200",
        "--quiet",
        "--out",
        "f.json",
    ];
    let full = duration(d, &args);
    for k in 0..=24u32 {
        kill_after(d, &args, full * k / 20);
        assert_eq!(visible(d), vec!["f.json"], "after a kill at {k}/20");
        whole_json(&d.join("f.json"));
    }
    ok(&nmopso(d, &args));
    assert_eq!(names(d), vec!["f.json"], "no temporary left");
}

/// The same for export's two outputs: each is whole or absent.
#[test]
fn kill_9_during_export_leaves_whole_outputs_or_none() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    plan_small(d, "f.json");
    let args = [
        "export",
        "f.json",
        "--mission",
        "m.plan",
        "--geojson",
        "g.geojson",
        "--quiet",
    ];
    let full = duration(d, &args);
    for name in ["m.plan", "g.geojson"] {
        std::fs::remove_file(d.join(name)).unwrap();
    }
    for k in 0..=24u32 {
        kill_after(d, &args, full * k / 20);
        for name in visible(d) {
            assert!(
                ["f.json", "m.plan", "g.geojson"].contains(&name.as_str()),
                "{name}"
            );
            whole_json(&d.join(name));
        }
    }
    ok(&nmopso(d, &args));
    assert_eq!(
        names(d),
        vec!["f.json", "g.geojson", "m.plan"],
        "no temporary left"
    );
}

/// A sweep killed over and over, resumed each time, ends with the results
/// of an uninterrupted one (wall times aside), whole fronts, and no visible
/// temporary.
#[test]
fn kill_9_during_sweep_resumes_to_identical_results() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sweep = r#"{"scenarios": ["field"], "seeds": "1..6",
        "params": {"particles": [10, 20], "iterations": [20]}}"#;
    std::fs::write(d.join("s.json"), sweep).unwrap();
    let reference = ["sweep", "s.json", "--out", "ref.jsonl", "--quiet"];
    let full = duration(d, &reference);
    let args = [
        "sweep",
        "s.json",
        "--out",
        "r.jsonl",
        "--keep-fronts",
        "fronts",
        "--quiet",
    ];
    let mut kills = 0;
    for k in 1..=60u32 {
        if kill_after(d, &args, full * (k % 7 + 1) / 8) {
            break;
        }
        kills += 1;
    }
    assert!(kills > 0, "the sweep was never interrupted");
    ok(&nmopso(d, &args));
    assert_eq!(
        results_without_time(&d.join("r.jsonl")),
        results_without_time(&d.join("ref.jsonl"))
    );
    let fronts = visible(&d.join("fronts"));
    assert_eq!(fronts.len(), 12, "{fronts:?}");
    // Every run a kill cut short ran again and wrote its front again, which
    // removed the temporary of the killed writer.
    assert_eq!(names(&d.join("fronts")), fronts, "no temporary left");
    for f in &fronts {
        assert!(f.ends_with(".front.json"), "{f}");
        whole_json(&d.join("fronts").join(f));
    }
    assert_eq!(visible(d), vec!["fronts", "r.jsonl", "ref.jsonl", "s.json"]);
}

// ---------------------------------------------------------------------------
// Memory that grew with a count.

/// `--iterations 10000000 --particles 1` kept one history entry per
/// iteration (640 MB, and the MCAP's convergence topic with it). The
/// history keeps at most MAX_HISTORY entries, evenly spaced, first and last
/// iteration included.
#[test]
fn the_history_of_a_long_run_is_bounded() {
    use nmopso::optim::{Algorithm, Evaluator, run_algorithm};
    use nmopso::params::Params;
    use nmopso::path::NavEncoding;
    use nmopso::run::{Budget, MAX_HISTORY};
    let problem = nmopso::scenario::Source::load("field")
        .unwrap()
        .problem(None, Some(3))
        .unwrap();
    let params = Params {
        particles: 1,
        iterations: 300_000,
        repository: 2,
        ..Params::default()
    };
    let encoding = NavEncoding::for_problem(&problem, &params);
    let eval = Evaluator {
        problem: &problem,
        encoding: &encoding,
    };
    let done = run_algorithm(
        Algorithm::Nmopso,
        eval,
        &params,
        1,
        Budget::Iterations,
        |_, _| {},
    )
    .unwrap();
    let history = &done.run.history;
    assert!(history.len() <= MAX_HISTORY, "{} entries", history.len());
    assert!(history.len() > MAX_HISTORY / 4, "{} entries", history.len());
    assert_eq!(history[0].iteration, 0);
    assert_eq!(history.last().unwrap().iteration, 299_999);
    let stride = history[1].iteration;
    assert!(stride.is_power_of_two());
    for pair in history[..history.len() - 1].windows(2) {
        assert_eq!(pair[1].iteration - pair[0].iteration, stride);
    }
}

/// A sweep of a million seeds starts its first run at once, in little
/// memory: the runs are enumerated, never listed (a list of their ids took
/// 70 MB and half a minute before the first run).
#[test]
fn a_million_seeds_start_at_once_in_flat_memory() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = r#"{"scenarios": ["field"], "seeds": "0..999999",
        "params": {"particles": [5], "iterations": [2]}}"#;
    std::fs::write(dir.path().join("s.json"), sweep).unwrap();
    let mut child = Command::new(BIN)
        .current_dir(dir.path())
        .args(["sweep", "s.json", "--out", "r.jsonl", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let status = format!("/proc/{}/status", child.id());
    let clock = std::time::Instant::now();
    let lines = || {
        std::fs::read_to_string(dir.path().join("r.jsonl"))
            .map(|t| t.lines().count())
            .unwrap_or(0)
    };
    while lines() < 100 && clock.elapsed().as_secs() < 15 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let peak_kb: u64 = std::fs::read_to_string(&status)
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0);
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        lines() >= 100,
        "{} lines after {:?}",
        lines(),
        clock.elapsed()
    );
    assert!(peak_kb < 100_000, "peak {peak_kb} kB");
}

/// A float64 DEM with a height beyond float32's range (found by the geotiff
/// fuzz target): the heights are kept as float32, where it is infinite.
#[test]
fn a_dem_height_beyond_float32_is_refused_at_load() {
    use tiff::encoder::{TiffEncoder, colortype};
    use tiff::tags::Tag;
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = std::io::Cursor::new(Vec::new());
    {
        let mut tiff = TiffEncoder::new(&mut bytes).unwrap();
        let mut image = tiff.new_image::<colortype::Gray64Float>(2, 2).unwrap();
        let e = image.encoder();
        e.write_tag(Tag::Unknown(33550), &[1.0f64, 1.0, 0.0][..])
            .unwrap();
        e.write_tag(Tag::Unknown(33922), &[0.0f64, 0.0, 0.0, 0.0, 2.0, 0.0][..])
            .unwrap();
        image.write_data(&[1.0f64, 2.0, 1e290, 3.0]).unwrap();
    }
    std::fs::write(dir.path().join("big.tif"), bytes.into_inner()).unwrap();
    let scenario = r#"{"name": "b", "frame": "grid", "terrain": {"dem": "big.tif"},
        "start": [1, 1, 150], "goal": [2, 2, 150], "altitude": {"min": 100, "max": 200},
        "uav": {"size": 0.01, "danger_distance": 0.1}, "threats": [], "nodes": 2}"#;
    std::fs::write(dir.path().join("b.json"), scenario).unwrap();
    let out = nmopso(dir.path(), &["validate", "b.json"]);
    one_line_error(&out, 2, "big.tif");
    assert!(String::from_utf8_lossy(&out.stderr).contains("within float32's range"));
}

/// How many `getdents64` calls (directory listings, in 32 KiB batches)
/// `args` makes in `dir`, traced by strace.
fn listings(dir: &Path, args: &[&str]) -> usize {
    let trace = dir.join("..").join(format!("trace-{}", args[0]));
    let out = Command::new("strace")
        .current_dir(dir)
        .arg("-f")
        .args(["-e", "trace=getdents64", "-o"])
        .arg(&trace)
        .arg(BIN)
        .args(args)
        .output()
        .expect("strace");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&trace).unwrap();
    text.lines().filter(|l| l.contains("getdents64(")).count()
}

/// A write lists its directory once per command, not once per file: in a
/// directory of 20,000 entries, `render` writing eight pictures (with SVGs)
/// lists it no more often than `plan` writing one front.
#[test]
fn a_command_lists_its_output_directory_once_however_many_files_it_writes() {
    if Command::new("strace").arg("-V").output().is_err() {
        // .ci/run installs strace; elsewhere its absence is a skip, said.
        assert!(
            std::env::var_os("CI").is_none(),
            "strace is missing under CI"
        );
        eprintln!("skipped: strace is not installed");
        return;
    }
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    std::fs::create_dir(&dir).unwrap();
    for i in 0..20_000 {
        std::fs::write(dir.join(format!("entry-{i:05}")), b"").unwrap();
    }
    let one = listings(
        &dir,
        &[
            "plan",
            "field",
            "--particles",
            "10",
            "--iterations",
            "5",
            "--quiet",
            "--out",
            "f.json",
        ],
    );
    // 20,000 names need several 32 KiB batches: the count sees a listing.
    assert!(one >= 3, "plan listed the directory in {one} calls");
    let before = std::fs::read_dir(&dir).unwrap().count();
    let many = listings(&dir, &["render", "f.json", "--svg", "--quiet"]);
    let written = std::fs::read_dir(&dir).unwrap().count() - before;
    assert!(written >= 6, "render wrote {written} files");
    assert!(
        many <= one,
        "render: {many} getdents64 calls for {written} files, plan: {one} for one"
    );
}
