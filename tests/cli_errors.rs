//! End-to-end tests of the `nmopso` binary's handling of bad input (SPEC
//! section 5, "Errors"): every bad scenario, parameter, DEM or output path must
//! give exit code 2, exactly one line on stderr starting with `error:` that
//! names the file and the field or value at fault, no panic, and no output
//! file (nor a leftover `.<name>.<pid>.<random>.tmp`) behind. A few success cases
//! (`plan` on the built-in `field`, `validate christmas-1`, `scenarios`) are
//! here for contrast.
//!
//! Every run happens in a fresh sandbox:
//!
//! ```text
//! <tmp>/            scenario, params and DEM files written by the test
//! <tmp>/work/       the current directory (so `./data` resolves inside the
//!                   sandbox, never to the real data)
//! <tmp>/out/        the directory of `--out`; must be empty after a failure
//! ```

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::{Value, json};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

/// The Christmas Island DEMs the crate ships.
const DATA_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data");

/// Flags that keep a run that actually starts fast.
const FAST: [&str; 5] = ["--particles", "5", "--iterations", "2", "--quiet"];

/// SPEC section 4's `field` scenario, laid out one field per line so tests
/// that corrupt the text know where the damage is (line numbers are 1-based).
const FIELD_TEXT: &str = r#"{
  "name": "field",
  "frame": "local",
  "origin": { "lat": -33.876399, "lon": 151.192293 },
  "terrain": { "flat": { "height": 0, "width": 100, "length": 100 } },
  "start": [5, 5, 10],
  "goal": [95, 95, 10],
  "altitude": { "min": 5, "max": 30 },
  "uav": { "size": 0.5, "danger_distance": 5 },
  "threats": [
    { "x": 30, "y": 28, "radius": 8 },
    { "x": 58, "y": 42, "radius": 10 },
    { "x": 36, "y": 70, "radius": 9 },
    { "x": 76, "y": 74, "radius": 7 }
  ],
  "nodes": 10
}
"#;

/// The `field` scenario as a JSON value, to mutate one thing at a time.
fn field() -> Value {
    serde_json::from_str(FIELD_TEXT).expect("FIELD_TEXT is valid JSON")
}

/// A grid-frame scenario over DEM file `dem`, shaped like `christmas-1`.
fn grid(dem: &str) -> Value {
    json!({
        "name": "grid-test",
        "frame": "grid",
        "terrain": { "dem": dem },
        "start": [200, 100, 150],
        "goal": [800, 800, 150],
        "altitude": { "min": 100, "max": 200 },
        "uav": { "size": 1, "danger_distance": 10 },
        "threats": [ { "x": 400, "y": 500, "radius": 80 } ],
        "nodes": 10
    })
}

/// Set the value at JSON pointer `pointer`: its parent must exist; an object
/// key is added if absent, an array element must exist.
fn set(mut v: Value, pointer: &str, new: Value) -> Value {
    let (parent, key) = pointer.rsplit_once('/').expect("a JSON pointer");
    let shown = v.to_string();
    match v.pointer_mut(parent) {
        Some(Value::Object(map)) => {
            map.insert(key.to_string(), new);
        }
        Some(Value::Array(list)) => {
            let i: usize = key.parse().expect("an array index");
            list[i] = new;
        }
        _ => panic!("no {parent} in {shown}"),
    }
    v
}

/// A temporary directory laid out as the module documentation says.
struct Sandbox {
    dir: tempfile::TempDir,
}

impl Sandbox {
    fn new() -> Sandbox {
        let dir = tempfile::tempdir().expect("create a temporary directory");
        std::fs::create_dir(dir.path().join("work")).unwrap();
        std::fs::create_dir(dir.path().join("out")).unwrap();
        Sandbox { dir }
    }

    fn root(&self) -> &Path {
        self.dir.path()
    }

    fn work(&self) -> PathBuf {
        self.root().join("work")
    }

    fn out_dir(&self) -> PathBuf {
        self.root().join("out")
    }

    /// The `--out` path of every failing run.
    fn out(&self) -> PathBuf {
        self.out_dir().join("front.json")
    }

    /// Write `bytes` to `<root>/<name>` and return its (absolute) path.
    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let path = self.root().join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    }

    /// Write a scenario file.
    fn scenario(&self, value: &Value) -> PathBuf {
        self.write(
            "scenario.json",
            serde_json::to_string_pretty(value).unwrap(),
        )
    }

    /// `nmopso <args>` in `<root>/work`, with `NMOPSO_DATA_DIR` at the crate's `data/`.
    fn command<I, S>(&self, args: I) -> Command
    where
        I: IntoIterator<Item = S>,
        S: AsRef<OsStr>,
    {
        let mut cmd = Command::new(BIN);
        cmd.args(args)
            .current_dir(self.work())
            .env("NMOPSO_DATA_DIR", DATA_DIR)
            .env_remove("RUST_BACKTRACE");
        cmd
    }

    fn run<I, S>(&self, args: I) -> Output
    where
        I: IntoIterator<Item = S>,
        S: AsRef<OsStr>,
    {
        self.command(args).output().expect("run the nmopso binary")
    }

    /// `nmopso plan SCENARIO --out <out> <FAST>`.
    fn plan(&self, scenario: &Path) -> Output {
        self.plan_with(scenario, &FAST)
    }

    /// `nmopso plan SCENARIO --out <out> <extra>`.
    fn plan_with(&self, scenario: &Path, extra: &[&str]) -> Output {
        let mut args: Vec<&OsStr> = vec![OsStr::new("plan"), scenario.as_os_str()];
        let out = self.out();
        args.push(OsStr::new("--out"));
        args.push(out.as_os_str());
        args.extend(extra.iter().map(OsStr::new));
        self.run(args)
    }

    /// Plan the (valid) built-in `field` with `extra` flags instead of `FAST`.
    fn plan_field_with(&self, extra: &[&str]) -> Output {
        let out = self.out();
        let mut args: Vec<&OsStr> = vec![OsStr::new("plan"), OsStr::new("field")];
        args.push(OsStr::new("--out"));
        args.push(out.as_os_str());
        args.extend(extra.iter().map(OsStr::new));
        self.run(args)
    }

    /// The failed run left nothing in the output directory: neither `--out`
    /// nor a temporary.
    fn assert_no_output(&self) {
        assert!(
            !self.out().exists(),
            "{} exists after a failed run",
            self.out().display()
        );
        assert_no_temp_files(&self.out_dir(), "front.json");
        let left: Vec<_> = std::fs::read_dir(self.out_dir())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert!(
            left.is_empty(),
            "output directory not empty after a failed run: {left:?}"
        );
    }
}

/// No `.<name>.*.tmp` in `dir`.
fn assert_no_temp_files(dir: &Path, name: &str) {
    let prefix = format!(".{name}.");
    let temps: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("list {}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f.starts_with(&prefix) && f.ends_with(".tmp"))
        .collect();
    assert!(
        temps.is_empty(),
        "temporary files left in {}: {temps:?}",
        dir.display()
    );
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The run failed as bad input: exit code 2, no panic, nothing on stdout, and
/// exactly one line on stderr, starting with `error:` and containing every
/// one of `needles`. Returns that line.
#[track_caller]
fn assert_bad_input(out: &Output, needles: &[&str]) -> String {
    assert_fails(out, 2, needles)
}

/// The documented failure: exit `code`, one `error: ` line holding every
/// needle, nothing on stdout, no panic.
fn assert_fails(out: &Output, code: i32, needles: &[&str]) -> String {
    let stderr = text(&out.stderr);
    let stdout = text(&out.stdout);
    let context = format!(
        "exit status {:?}\n--- stderr\n{stderr}--- stdout\n{stdout}---",
        out.status
    );
    assert!(
        !stderr.contains("panicked"),
        "the program panicked\n{context}"
    );
    assert_eq!(
        out.status.code(),
        Some(code),
        "exit code must be {code} (0 ok, 2 bad input, 3 no feasible path, 1 other)\n{context}"
    );
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "stderr must be exactly one line\n{context}");
    let line = lines[0];
    assert!(
        line.starts_with("error: "),
        "the line must start with `error: `\n{context}"
    );
    for needle in needles {
        assert!(
            line.contains(needle),
            "the message must contain `{needle}`\n{context}"
        );
    }
    assert!(
        stdout.trim().is_empty(),
        "a failed run must print nothing on stdout\n{context}"
    );
    line.to_string()
}

fn display(path: &Path) -> String {
    path.display().to_string()
}

// ---------------------------------------------------------------------------
// 1-2. The scenario file cannot be read

#[test]
fn missing_scenario_file_is_reported() {
    let sb = Sandbox::new();
    let path = sb.root().join("no-such-scenario.json");
    let out = sb.plan(&path);
    let line = assert_bad_input(&out, &[&display(&path)]);
    // It also says why: neither a file nor a built-in name.
    assert!(line.contains("built-in"), "{line}");
    sb.assert_no_output();
}

#[test]
fn missing_scenario_that_looks_like_a_builtin_name_is_reported() {
    let sb = Sandbox::new();
    let out = sb.plan(Path::new("christmas-9"));
    assert_bad_input(&out, &["christmas-9"]);
    sb.assert_no_output();
}

#[test]
fn directory_as_scenario_is_reported_as_unreadable() {
    let sb = Sandbox::new();
    let dir = sb.root().join("a-directory.json");
    std::fs::create_dir(&dir).unwrap();
    let out = sb.plan(&dir);
    assert_bad_input(&out, &[&display(&dir), "cannot read"]);
    sb.assert_no_output();
}

#[test]
fn non_utf8_scenario_file_is_reported() {
    let sb = Sandbox::new();
    let path = sb.write("latin1.json", b"{\"name\": \"caf\xe9\"}");
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path)]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 3-5. The scenario file does not parse or has the wrong shape

#[test]
fn invalid_json_scenario_reports_line_and_column() {
    let sb = Sandbox::new();
    // Line 3 is `  "frame": "local",`; dropping the colon leaves the second
    // string at column 11 where a `:` was expected.
    let broken = FIELD_TEXT.replacen(r#""frame": "local""#, r#""frame" "local""#, 1);
    assert_ne!(broken, FIELD_TEXT);
    let path = sb.write("scenario.json", broken);
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "line 3, column 11"]);
    sb.assert_no_output();
}

#[test]
fn truncated_json_scenario_reports_line_and_column() {
    let sb = Sandbox::new();
    let path = sb.write(
        "scenario.json",
        &FIELD_TEXT[..FIELD_TEXT.find("\"goal\"").unwrap()],
    );
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "line ", ", column "]);
    sb.assert_no_output();
}

#[test]
fn empty_scenario_file_is_reported() {
    let sb = Sandbox::new();
    let path = sb.write("scenario.json", "");
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "line 1"]);
    sb.assert_no_output();
}

#[test]
fn unknown_scenario_field_is_named() {
    let sb = Sandbox::new();
    let mut v = field();
    v["colour"] = json!(1);
    let path = sb.scenario(&v);
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "unknown field", "colour"]);
    sb.assert_no_output();
}

#[test]
fn unknown_nested_field_in_terrain_is_named() {
    let sb = Sandbox::new();
    let v = set(field(), "/terrain/flat/colour", json!(1));
    let path = sb.scenario(&v);
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "unknown field", "colour"]);
    sb.assert_no_output();
}

#[test]
fn unknown_field_in_a_threat_is_named() {
    let sb = Sandbox::new();
    let v = set(field(), "/threats/0/height", json!(40));
    let path = sb.scenario(&v);
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "unknown field", "height"]);
    sb.assert_no_output();
}

#[test]
fn missing_goal_field_is_named() {
    let sb = Sandbox::new();
    let mut v = field();
    v.as_object_mut().unwrap().remove("goal");
    let path = sb.scenario(&v);
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "missing field", "goal"]);
    sb.assert_no_output();
}

#[test]
fn unknown_frame_value_is_named() {
    let sb = Sandbox::new();
    let v = set(field(), "/frame", json!("polar"));
    let path = sb.scenario(&v);
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "polar"]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 6. Numbers that are not finite

#[test]
fn out_of_range_number_in_scenario_is_rejected() {
    let sb = Sandbox::new();
    // Line 6 is `  "start": [5, 5, 10],`.
    let huge = FIELD_TEXT.replacen(r#""start": [5, 5, 10]"#, r#""start": [1e999, 5, 10]"#, 1);
    assert_ne!(huge, FIELD_TEXT);
    let path = sb.write("scenario.json", huge);
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "out of range", "line 6, column "]);
    sb.assert_no_output();
}

#[test]
fn out_of_range_number_in_params_file_is_rejected() {
    let sb = Sandbox::new();
    let params = sb.write("params.json", "{\n  \"w\": 1e999\n}\n");
    let out =
        sb.plan_field_with(&[&["--params", params.to_str().unwrap()][..], &FAST[..]].concat());
    assert_bad_input(
        &out,
        &[&display(&params), "out of range", "line 2, column "],
    );
    sb.assert_no_output();
}

#[test]
fn infinite_inertia_flag_is_rejected_by_validation() {
    let sb = Sandbox::new();
    let out = sb.plan_field_with(&[
        "--w",
        "inf",
        "--particles",
        "5",
        "--iterations",
        "2",
        "--quiet",
    ]);
    assert_bad_input(&out, &["command line", "`w`", "inf"]);
    sb.assert_no_output();
}

#[test]
fn nan_cognitive_flag_is_rejected_by_validation() {
    let sb = Sandbox::new();
    let out = sb.plan_field_with(&[
        "--c1",
        "NaN",
        "--particles",
        "5",
        "--iterations",
        "2",
        "--quiet",
    ]);
    assert_bad_input(&out, &["command line", "`c1`", "NaN"]);
    sb.assert_no_output();
}

#[test]
fn every_float_flag_rejects_nan_and_infinity() {
    // (flag, the parameter name the message must use)
    let flags = [
        ("--w", "w"),
        ("--w-damp", "w_damp"),
        ("--c1", "c1"),
        ("--c2", "c2"),
        ("--kappa", "kappa"),
        ("--gamma", "gamma"),
        ("--delta", "delta"),
        ("--mu", "mu"),
        ("--velocity-limit", "velocity_limit"),
        ("--theta-max-deg", "--theta-max-deg"),
        ("--psi-max-deg", "--psi-max-deg"),
    ];
    for (flag, name) in flags {
        for value in ["NaN", "inf"] {
            let sb = Sandbox::new();
            let out = sb.plan_field_with(&[
                flag,
                value,
                "--particles",
                "5",
                "--iterations",
                "2",
                "--quiet",
            ]);
            let field = format!("`{name}`");
            let line = assert_bad_input(&out, &["command line", &field]);
            assert!(
                line.contains("NaN") || line.contains("inf"),
                "{flag} {value}: the value must be named: {line}"
            );
            sb.assert_no_output();
        }
    }
}

// ---------------------------------------------------------------------------
// 7. Threat radius

#[test]
fn zero_threat_radius_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/threats/0/radius", json!(0)));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "threats[0].radius", "= 0"]);
    sb.assert_no_output();
}

#[test]
fn negative_threat_radius_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/threats/0/radius", json!(-5)));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "threats[0].radius", "-5"]);
    sb.assert_no_output();
}

#[test]
fn negative_radius_of_a_later_threat_names_its_index() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/threats/2/radius", json!(-5)));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "threats[2].radius", "-5"]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 8. Points outside the map

#[test]
fn start_outside_the_map_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/start", json!([150, 5, 10])));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "start", "150", "outside the map"]);
    sb.assert_no_output();
}

#[test]
fn start_at_negative_coordinate_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/start", json!([-1, 5, 10])));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "start", "-1", "outside the map"]);
    sb.assert_no_output();
}

#[test]
fn goal_outside_the_map_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/goal", json!([95, 105, 10])));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "goal", "105", "outside the map"]);
    sb.assert_no_output();
}

/// A threat off the map is accepted with a warning (tests/commands.rs);
/// one beyond the coordinates a front file may hold is not.
#[test]
fn threat_centre_beyond_a_front_files_coordinates_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/threats/1/y", json!(-3e9)));
    let out = sb.plan(&path);
    assert_bad_input(
        &out,
        &[
            &display(&path),
            "threats[1].y",
            "-3000000000",
            "within +-1e9",
        ],
    );
    sb.assert_no_output();
}

#[test]
fn grid_start_outside_the_dem_is_rejected() {
    let sb = Sandbox::new();
    // ChrismasTerrain.tif is 1045 x 879 cells, so y = 900 is off the map.
    let path = sb.scenario(&set(
        grid("ChrismasTerrain.tif"),
        "/start",
        json!([200, 900, 150]),
    ));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "start", "900", "outside the map"]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 9. Start or goal inside a threat

#[test]
fn start_inside_a_threat_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(
        field(),
        "/threats/0",
        json!({ "x": 8, "y": 8, "radius": 5 }),
    ));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "start", "threats[0]"]);
    sb.assert_no_output();
}

#[test]
fn goal_inside_a_threat_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(
        field(),
        "/threats/3",
        json!({ "x": 92, "y": 92, "radius": 6 }),
    ));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "goal", "threats[3]"]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 10. Altitude band

#[test]
fn empty_altitude_band_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/altitude", json!({ "min": 10, "max": 10 })));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "altitude", "min: 10", "max: 10"]);
    sb.assert_no_output();
}

#[test]
fn inverted_altitude_band_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/altitude", json!({ "min": 30, "max": 5 })));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "altitude", "min: 30", "max: 5"]);
    sb.assert_no_output();
}

#[test]
fn start_height_above_the_band_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/start", json!([5, 5, 40])));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "start", "40", "altitude band"]);
    sb.assert_no_output();
}

#[test]
fn goal_height_below_the_band_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/goal", json!([95, 95, 1])));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "goal", "altitude band"]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 11. Zero counts

#[test]
fn zero_nodes_in_scenario_is_rejected() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/nodes", json!(0)));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&path), "nodes", "= 0"]);
    sb.assert_no_output();
}

#[test]
fn zero_particles_flag_is_rejected() {
    let sb = Sandbox::new();
    let out = sb.plan_field_with(&["--particles", "0", "--iterations", "2", "--quiet"]);
    assert_bad_input(&out, &["command line", "`particles`", "= 0"]);
    sb.assert_no_output();
}

#[test]
fn zero_iterations_flag_is_rejected() {
    let sb = Sandbox::new();
    let out = sb.plan_field_with(&["--particles", "5", "--iterations", "0", "--quiet"]);
    assert_bad_input(&out, &["command line", "`iterations`", "= 0"]);
    sb.assert_no_output();
}

#[test]
fn zero_nodes_flag_is_rejected() {
    let sb = Sandbox::new();
    let out = sb.plan_field_with(&[
        "--nodes",
        "0",
        "--particles",
        "5",
        "--iterations",
        "2",
        "--quiet",
    ]);
    assert_bad_input(&out, &["command line", "`nodes`", "= 0"]);
    sb.assert_no_output();
}

/// `nmopso <args>` like [`Sandbox::run`], but under a 16 GB address-space limit
/// (`ulimit -v`), so a run that tries to allocate terabytes fails at once
/// instead of swapping the machine to death.
#[cfg(unix)]
fn run_memory_limited(sb: &Sandbox, args: &[&OsStr]) -> Output {
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(r#"ulimit -v 16000000 && exec "$0" "$@""#)
        .arg(BIN)
        .args(args)
        .current_dir(sb.work())
        .env("NMOPSO_DATA_DIR", DATA_DIR)
        .env_remove("RUST_BACKTRACE");
    cmd.output().expect("run the nmopso binary under sh")
}

#[cfg(unix)]
#[test]
fn absurd_node_count_in_scenario_is_rejected_not_aborted() {
    // 1e11 nodes would need 2.4 TB for the encoding's bounds alone.
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/nodes", json!(100_000_000_000u64)));
    let out_path = sb.out();
    let mut args: Vec<&OsStr> = vec![
        OsStr::new("plan"),
        path.as_os_str(),
        OsStr::new("--out"),
        out_path.as_os_str(),
    ];
    args.extend(FAST.iter().map(OsStr::new));
    let out = run_memory_limited(&sb, &args);
    assert_bad_input(&out, &[&display(&path), "nodes", "100000000000"]);
    sb.assert_no_output();
}

#[cfg(unix)]
#[test]
fn absurd_nodes_flag_is_rejected_not_aborted() {
    let sb = Sandbox::new();
    let out_path = sb.out();
    let mut args: Vec<&OsStr> = ["plan", "field", "--nodes", "100000000000"]
        .iter()
        .map(OsStr::new)
        .collect();
    args.extend([OsStr::new("--out"), out_path.as_os_str()]);
    args.extend(FAST.iter().map(OsStr::new));
    let out = run_memory_limited(&sb, &args);
    assert_bad_input(&out, &["nodes", "100000000000"]);
    sb.assert_no_output();
}

#[cfg(unix)]
#[test]
fn absurd_particles_flag_is_rejected_not_aborted() {
    // 1e12 particles would need about 200 TB for the swarm.
    let sb = Sandbox::new();
    let out_path = sb.out();
    let mut args: Vec<&OsStr> = [
        "plan",
        "field",
        "--particles",
        "1000000000000",
        "--iterations",
        "2",
        "--quiet",
    ]
    .iter()
    .map(OsStr::new)
    .collect();
    args.extend([OsStr::new("--out"), out_path.as_os_str()]);
    let out = run_memory_limited(&sb, &args);
    assert_bad_input(&out, &["command line", "`particles`", "1000000000000"]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 12-13. DEM problems

#[test]
fn dem_not_found_lists_every_place_searched() {
    let sb = Sandbox::new();
    let env_dir = sb.root().join("empty-env");
    let flag_dir = sb.root().join("empty-flag");
    std::fs::create_dir(&env_dir).unwrap();
    std::fs::create_dir(&flag_dir).unwrap();
    let path = sb.scenario(&grid("nope.tif"));
    let out_path = sb.out();
    let out = sb
        .command([
            OsStr::new("plan"),
            path.as_os_str(),
            OsStr::new("--data-dir"),
            flag_dir.as_os_str(),
            OsStr::new("--out"),
            out_path.as_os_str(),
        ])
        .args(FAST)
        .env("NMOPSO_DATA_DIR", &env_dir)
        .output()
        .unwrap();
    let line = assert_bad_input(&out, &["nope.tif", "not found"]);
    for place in [
        display(&flag_dir.join("nope.tif")),
        display(&env_dir.join("nope.tif")),
        display(&sb.root().join("nope.tif")),
        "./data/nope.tif".to_string(),
        "built into the binary: ChrismasTerrain.tif, ChrismasTerrain2.tif".to_string(),
    ] {
        assert!(
            line.contains(&place),
            "the places searched must include {place}: {line}"
        );
    }
    assert!(
        !line.contains("shared"),
        "no place beyond the searched ones (the old sibling data directory): {line}"
    );
    sb.assert_no_output();
}

#[test]
fn dem_not_found_without_data_dir_flag_lists_the_environment_directory() {
    let sb = Sandbox::new();
    let env_dir = sb.root().join("empty-env");
    std::fs::create_dir(&env_dir).unwrap();
    let path = sb.scenario(&grid("nope.tif"));
    let out_path = sb.out();
    let out = sb
        .command([
            OsStr::new("plan"),
            path.as_os_str(),
            OsStr::new("--out"),
            out_path.as_os_str(),
        ])
        .args(FAST)
        .env("NMOPSO_DATA_DIR", &env_dir)
        .output()
        .unwrap();
    let line = assert_bad_input(&out, &["nope.tif", "not found"]);
    for place in [
        display(&env_dir.join("nope.tif")),
        display(&sb.root().join("nope.tif")),
        "./data/nope.tif".to_string(),
        "built into the binary: ChrismasTerrain.tif, ChrismasTerrain2.tif".to_string(),
    ] {
        assert!(
            line.contains(&place),
            "the places searched must include {place}: {line}"
        );
    }
    sb.assert_no_output();
}

#[test]
fn text_file_named_tif_is_not_a_tiff() {
    let sb = Sandbox::new();
    let dem = sb.write("x.tif", "this is not a TIFF, just some text\n");
    let path = sb.scenario(&grid("x.tif"));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&dem), "not a TIFF"]);
    sb.assert_no_output();
}

#[test]
fn truncated_tiff_is_reported() {
    let sb = Sandbox::new();
    let original = std::fs::read(Path::new(DATA_DIR).join("ChrismasTerrain.tif"))
        .expect("the DEM data/ChrismasTerrain.tif");
    let dem = sb.write("truncated.tif", &original[..5000]);
    let path = sb.scenario(&grid("truncated.tif"));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&dem), "truncated"]);
    sb.assert_no_output();
}

#[test]
fn three_band_tiff_is_rejected() {
    use tiff::encoder::{TiffEncoder, colortype};
    use tiff::tags::Tag;

    let sb = Sandbox::new();
    let (columns, rows) = (4u32, 3u32);
    let rgb: Vec<u8> = (0..columns * rows * 3).map(|i| i as u8).collect();
    let mut bytes = std::io::Cursor::new(Vec::new());
    {
        let mut tiff = TiffEncoder::new(&mut bytes).unwrap();
        let mut image = tiff.new_image::<colortype::RGB8>(columns, rows).unwrap();
        let dir = image.encoder();
        dir.write_tag(Tag::ModelPixelScaleTag, &[5.0f64, 5.0, 0.0][..])
            .unwrap();
        dir.write_tag(
            Tag::ModelTiepointTag,
            &[0.0f64, 0.0, 0.0, 400000.0, 9000000.0, 0.0][..],
        )
        .unwrap();
        image.write_data(&rgb).unwrap();
    }
    let dem = sb.write("rgb.tif", bytes.into_inner());
    let v = set(
        set(grid("rgb.tif"), "/start", json!([1, 1, 150])),
        "/goal",
        json!([4, 3, 150]),
    );
    let path = sb.scenario(&set(v, "/threats", json!([])));
    let out = sb.plan(&path);
    assert_bad_input(&out, &[&display(&dem), "3 bands"]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 14. Output paths

#[test]
fn output_in_missing_directory_is_reported() {
    let sb = Sandbox::new();
    let target = Path::new("/nonexistent-dir/x.json");
    assert!(
        !target.parent().unwrap().exists(),
        "/nonexistent-dir must not exist for this test"
    );
    let out = sb.run(
        [
            &["plan", "field", "--out", "/nonexistent-dir/x.json"][..],
            &FAST[..],
        ]
        .concat(),
    );
    assert_fails(&out, 1, &["/nonexistent-dir/x.json", "cannot write"]);
    assert!(!target.exists());
    assert!(
        !target.parent().unwrap().exists(),
        "/nonexistent-dir was created"
    );
}

#[test]
fn output_that_is_a_directory_is_reported() {
    let sb = Sandbox::new();
    let target = sb.out_dir();
    let out = sb.run(
        [
            &["plan", "field", "--out", target.to_str().unwrap()][..],
            &FAST[..],
        ]
        .concat(),
    );
    assert_fails(&out, 1, &[&display(&target), "cannot write"]);
    assert!(target.is_dir(), "the directory must be left alone");
    assert_eq!(
        std::fs::read_dir(&target).unwrap().count(),
        0,
        "nothing written into the directory"
    );
    assert_no_temp_files(sb.root(), "out");
}

#[test]
fn output_under_a_regular_file_is_reported() {
    let sb = Sandbox::new();
    let file = sb.write("plain-file", "x");
    let target = file.join("x.json");
    let out = sb.run(
        [
            &["plan", "field", "--out", target.to_str().unwrap()][..],
            &FAST[..],
        ]
        .concat(),
    );
    assert_fails(&out, 1, &[&display(&target), "cannot write"]);
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
}

/// A 100 m x 20 m corridor fully blocked by one threat: valid input, but no
/// path can be feasible, so the run fails after the output file was opened.
fn blocked_corridor() -> Value {
    json!({
        "name": "wall",
        "frame": "local",
        "terrain": { "flat": { "height": 0, "width": 100, "length": 20 } },
        "start": [5, 10, 10],
        "goal": [95, 10, 10],
        "altitude": { "min": 5, "max": 30 },
        "uav": { "size": 0.5, "danger_distance": 5 },
        "threats": [ { "x": 50, "y": 10, "radius": 15 } ],
        "nodes": 10
    })
}

#[test]
fn infeasible_run_leaves_no_output_file() {
    let sb = Sandbox::new();
    let path = sb.scenario(&blocked_corridor());
    let out = sb.plan_with(&path, &[&FAST[..], &["--init-attempts", "2"][..]].concat());
    assert_fails(&out, 3, &["wall", "infeasible"]);
    sb.assert_no_output();
}

#[test]
fn infeasible_run_keeps_an_existing_output_file_untouched() {
    let sb = Sandbox::new();
    std::fs::write(sb.out(), "previous front\n").unwrap();
    let path = sb.scenario(&blocked_corridor());
    let out = sb.plan_with(&path, &[&FAST[..], &["--init-attempts", "2"][..]].concat());
    assert_fails(&out, 3, &["infeasible"]);
    assert_eq!(
        std::fs::read_to_string(sb.out()).unwrap(),
        "previous front\n"
    );
    assert_no_temp_files(&sb.out_dir(), "front.json");
}

#[test]
fn bad_scenario_keeps_an_existing_output_file_untouched() {
    let sb = Sandbox::new();
    std::fs::write(sb.out(), "previous front\n").unwrap();
    let path = sb.scenario(&set(field(), "/threats/0/radius", json!(0)));
    let out = sb.plan(&path);
    assert_bad_input(&out, &["threats[0].radius"]);
    assert_eq!(
        std::fs::read_to_string(sb.out()).unwrap(),
        "previous front\n"
    );
    assert_no_temp_files(&sb.out_dir(), "front.json");
}

// ---------------------------------------------------------------------------
// 15. The --params file

fn plan_field_with_params(sb: &Sandbox, params: &Path) -> Output {
    sb.plan_field_with(&[&["--params", params.to_str().unwrap()][..], &FAST[..]].concat())
}

#[test]
fn unknown_field_in_params_file_is_named() {
    let sb = Sandbox::new();
    let params = sb.write("params.json", r#"{ "particles": 5, "swarm_colour": 3 }"#);
    let out = plan_field_with_params(&sb, &params);
    assert_bad_input(&out, &[&display(&params), "unknown field", "swarm_colour"]);
    sb.assert_no_output();
}

#[test]
fn invalid_json_params_file_reports_line_and_column() {
    let sb = Sandbox::new();
    let params = sb.write("params.json", "{\n  \"particles\": 5,\n}\n");
    let out = plan_field_with_params(&sb, &params);
    assert_bad_input(&out, &[&display(&params), "line 3, column 1"]);
    sb.assert_no_output();
}

#[test]
fn missing_params_file_is_reported() {
    let sb = Sandbox::new();
    let params = sb.root().join("no-such-params.json");
    let out = plan_field_with_params(&sb, &params);
    assert_bad_input(&out, &[&display(&params), "cannot read"]);
    sb.assert_no_output();
}

#[test]
fn zero_mu_in_params_file_is_rejected() {
    let sb = Sandbox::new();
    let params = sb.write("params.json", r#"{ "mu": 0 }"#);
    let out = plan_field_with_params(&sb, &params);
    assert_bad_input(&out, &[&display(&params), "`mu`", "= 0"]);
    sb.assert_no_output();
}

#[test]
fn one_grid_division_in_params_file_is_rejected() {
    let sb = Sandbox::new();
    let params = sb.write("params.json", r#"{ "grid_divisions": 1 }"#);
    let out = plan_field_with_params(&sb, &params);
    assert_bad_input(&out, &[&display(&params), "`grid_divisions`", "= 1"]);
    sb.assert_no_output();
}

#[test]
fn zero_particles_in_params_file_is_rejected_even_when_the_flag_is_given() {
    // The flags (FAST sets --particles 5) override the file, but the file's
    // own values are validated as a whole when read.
    let sb = Sandbox::new();
    let params = sb.write("params.json", r#"{ "particles": 0 }"#);
    let out = plan_field_with_params(&sb, &params);
    assert_bad_input(&out, &[&display(&params), "`particles`", "= 0"]);
    sb.assert_no_output();
}

#[test]
fn negative_integer_in_params_file_is_rejected() {
    let sb = Sandbox::new();
    let params = sb.write("params.json", "{\n  \"repository\": -3\n}");
    let out = plan_field_with_params(&sb, &params);
    assert_bad_input(&out, &[&display(&params), "-3", "line 2, column "]);
    sb.assert_no_output();
}

// ---------------------------------------------------------------------------
// 16. `nmopso validate`

#[test]
fn validate_reports_a_bad_scenario_like_plan() {
    let sb = Sandbox::new();
    let path = sb.scenario(&set(field(), "/threats/0/radius", json!(0)));
    let plan = sb.plan(&path);
    let validate = sb.run([OsStr::new("validate"), path.as_os_str()]);
    let plan_line = assert_bad_input(&plan, &[&display(&path), "threats[0].radius"]);
    let validate_line = assert_bad_input(&validate, &[&display(&path), "threats[0].radius"]);
    assert_eq!(
        plan_line, validate_line,
        "plan and validate must report the same error"
    );
    sb.assert_no_output();
}

#[test]
fn validate_reports_invalid_json_with_its_position() {
    let sb = Sandbox::new();
    let broken = FIELD_TEXT.replacen(r#""frame": "local""#, r#""frame" "local""#, 1);
    let path = sb.write("scenario.json", broken);
    let out = sb.run([OsStr::new("validate"), path.as_os_str()]);
    assert_bad_input(&out, &[&display(&path), "line 3, column 11"]);
}

#[test]
fn validate_reports_a_missing_scenario_file() {
    let sb = Sandbox::new();
    let path = sb.root().join("absent.json");
    let out = sb.run([OsStr::new("validate"), path.as_os_str()]);
    assert_bad_input(&out, &[&display(&path)]);
}

#[test]
fn validate_christmas_1_prints_the_dem_summary() {
    let sb = Sandbox::new();
    let out = sb.run(["validate", "christmas-1"]);
    let stdout = text(&out.stdout);
    let stderr = text(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr: {stderr}\nstdout: {stdout}"
    );
    assert!(stderr.trim().is_empty(), "stderr: {stderr}");
    for needle in ["1045 x 879", "EPSG:28348", "threats: 6", "valid"] {
        assert!(
            stdout.contains(needle),
            "validate output must contain `{needle}`:\n{stdout}"
        );
    }
}

// ---------------------------------------------------------------------------
// 17. Success, for contrast, and the list of built-ins

#[test]
fn plan_field_succeeds_and_writes_the_front_file() {
    let sb = Sandbox::new();
    let target = sb.out_dir().join("f.json");
    let out = sb.run([
        OsStr::new("plan"),
        OsStr::new("--particles"),
        OsStr::new("10"),
        OsStr::new("--iterations"),
        OsStr::new("3"),
        OsStr::new("--quiet"),
        OsStr::new("--out"),
        target.as_os_str(),
    ]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
    assert!(
        stderr.trim().is_empty(),
        "--quiet prints nothing but errors: {stderr}"
    );
    assert!(
        text(&out.stdout).trim().is_empty(),
        "--quiet prints no summary"
    );
    let written = std::fs::read_to_string(&target).expect("the front file was written");
    assert!(
        written.contains(r#""format": "nmopso-front/1""#),
        "{written}"
    );
    let front: Value = serde_json::from_str(&written).expect("the front file is JSON");
    assert_eq!(front["format"], "nmopso-front/1");
    assert_eq!(front["scenario"], "field");
    assert!(
        !front["solutions"]
            .as_array()
            .expect("solutions array")
            .is_empty()
    );
    assert_no_temp_files(&sb.out_dir(), "f.json");
    let entries: Vec<_> = std::fs::read_dir(sb.out_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(entries, vec![std::ffi::OsString::from("f.json")]);
}

#[test]
fn plan_replaces_an_existing_output_file() {
    let sb = Sandbox::new();
    std::fs::write(sb.out(), "previous front\n").unwrap();
    let out = sb.plan_field_with(&FAST);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let front: Value = serde_json::from_str(&std::fs::read_to_string(sb.out()).unwrap()).unwrap();
    assert_eq!(front["format"], "nmopso-front/1");
    assert_no_temp_files(&sb.out_dir(), "front.json");
}

#[test]
fn scenarios_lists_the_six_builtins() {
    let sb = Sandbox::new();
    let out = sb.run(["scenarios"]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let names: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert_eq!(
        names,
        [
            "name",
            "field",
            "christmas-1",
            "christmas-2",
            "christmas-3",
            "christmas-4",
            "christmas-geo"
        ],
        "{stdout}"
    );
}
