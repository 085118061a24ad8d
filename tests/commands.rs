//! The commands end to end through the binary: `plan --algorithm`, what a
//! front file records of its run, the printed summary, `--help`, the units
//! of errors, `validate`'s ground range, and a sweep that does not repeat a
//! baseline across a parameter it does not use.

use serde_json::Value;
use std::path::Path;

mod common;
use common::{nmopso, ok};

fn read(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).expect("file")).expect("JSON")
}

const SMALL: [&str; 5] = ["--particles", "10", "--iterations", "5", "--quiet"];

/// NMOPSO's calls at 10 particles, 5 iterations, mu 0.5: the swarm, one
/// call a particle and iteration, and mutations at rates (1 - t/4)^2 =
/// 1, 0.5625, 0.25, 0.0625, 0: 10 * (1 + 5 + 1.875) = 78.75, so 79. A
/// baseline of 10 makes 10 calls at the start and 10 an iteration: it gets
/// ceil((79 - 10) / 10) = 7 iterations and makes 80 calls.
#[test]
fn plan_runs_a_baseline_under_nmopsos_budget_and_records_its_own_parameters() {
    let dir = tempfile::tempdir().unwrap();
    for (name, own, foreign) in [("pso", "c1", "kappa"), ("de", "crossover_rate", "c1")] {
        let out = format!("{name}.json");
        ok(&nmopso(
            dir.path(),
            &[
                &["plan", "field", "--algorithm", name, "--out", &out][..],
                &SMALL,
            ]
            .concat(),
        ));
        let front = read(&dir.path().join(&out));
        assert_eq!(front["algorithm"], name);
        let params = &front["params"];
        assert!(params.get(own).is_some(), "{name} records {own}: {params}");
        assert!(
            params.get(foreign).is_none(),
            "{name} does not record {foreign}: {params}"
        );
        assert_eq!(params["encoding"], "cartesian");
        assert_eq!(params["budget"]["kind"], "evaluations");
        assert_eq!(params["budget"]["iterations"], 7);
        assert_eq!(params["budget"]["max_evaluations"], 79);
        assert_eq!(front["evaluations"], 80);
    }
    ok(&nmopso(
        dir.path(),
        &[&["plan", "field", "--out", "n.json"][..], &SMALL].concat(),
    ));
    let front = read(&dir.path().join("n.json"));
    assert_eq!(front["algorithm"], "nmopso");
    assert_eq!(front["params"]["kappa"], 2.0);
    assert_eq!(front["params"]["encoding"], "nav");
    assert_eq!(front["params"]["budget"]["iterations"], 5);
    let unknown = nmopso(dir.path(), &["plan", "field", "--algorithm", "sa"]);
    assert_eq!(unknown.status.code(), Some(2));
}

/// The summary `plan` prints agrees with the front file it wrote.
#[test]
fn plan_prints_a_summary_of_the_front_it_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let stdout = ok(&nmopso(
        dir.path(),
        &[
            "plan",
            "field",
            "--seed",
            "3",
            "--particles",
            "20",
            "--iterations",
            "10",
        ],
    ));
    let front = read(&dir.path().join("field.front.json"));
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines[0],
        "scenario field  algorithm nmopso  seed 3  particles 20  iterations 10"
    );
    let n = front["solutions"].as_array().unwrap().len();
    assert!(
        lines[1].starts_with(&format!(
            "front: {n} solutions, {} evaluations, ",
            front["evaluations"]
        )),
        "{}",
        lines[1]
    );
    for (k, name) in ["F1 length", "F2 threat", "F3 altitude", "F4 smooth"]
        .iter()
        .enumerate()
    {
        let row = lines
            .iter()
            .find(|l| l.starts_with(name))
            .expect("objective row");
        let cols: Vec<f64> = row[name.len()..]
            .split_whitespace()
            .map(|c| c.parse().unwrap())
            .collect();
        let values: Vec<f64> = front["solutions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["objectives"][k].as_f64().unwrap())
            .collect();
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        for (shown, exact) in [(cols[0], min), (cols[1], max), (cols[2], mean)] {
            assert!((shown - exact).abs() <= 5e-5, "{name}: {shown} vs {exact}");
        }
    }
    let hv = front["metrics"]["hypervolume"].as_f64().unwrap();
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with(&format!("hypervolume {hv:.4}"))),
        "{stdout}"
    );
    assert_eq!(lines.last().copied(), Some("wrote field.front.json"));
}

#[test]
fn help_documents_the_exit_codes_and_sweep_help_the_file_format() {
    let dir = tempfile::tempdir().unwrap();
    let help = ok(&nmopso(dir.path(), &["--help"]));
    assert!(
        help.contains("Exit codes: 0 success, 2 bad input"),
        "{help}"
    );
    assert!(help.contains("3 no feasible path found"), "{help}");
    let sweep = ok(&nmopso(dir.path(), &["sweep", "--help"]));
    assert!(
        sweep.contains("\"scenarios\"") && sweep.contains("\"seeds\""),
        "{sweep}"
    );
    assert!(
        !sweep.contains("README"),
        "an installed binary has no README: {sweep}"
    );
}

#[test]
fn angle_errors_answer_in_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let out = nmopso(dir.path(), &["plan", "field", "--theta-max-deg", "100"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("`--theta-max-deg` = 100: must be in (0, 90) degrees"),
        "{err}"
    );
    assert!(!err.contains("radians"), "{err}");
}

#[test]
fn an_unknown_key_inside_terrain_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = r#"{"name": "t", "frame": "local",
        "terrain": {"flat": {"height": 0, "width": 100, "length": 100}, "slope": 3},
        "start": [5, 5, 10], "goal": [95, 95, 10], "altitude": {"min": 5, "max": 30},
        "uav": {"size": 0.5, "danger_distance": 5}, "threats": [], "nodes": 5}"#;
    std::fs::write(dir.path().join("t.json"), scenario).unwrap();
    let out = nmopso(dir.path(), &["validate", "t.json"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown field `slope`"), "{err}");
}

/// christmas-3's DEM has raw heights down to -2.2 m (and NoData sea); the
/// planner reads both as 0, so the ground it plans over starts at 0.
#[test]
fn validate_prints_the_ground_the_planner_uses_and_the_raw_range() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(&nmopso(dir.path(), &["validate", "christmas-3"]));
    assert!(out.contains("ground 0.0 .. 358.4 m as planned"), "{out}");
    assert!(out.contains("raw heights -2.2 .. 358.4 m"), "{out}");
}

/// 2 algorithms over a kappa axis of 2 values and 2 seeds: nmopso uses
/// kappa (4 runs), pso does not (2 runs, not 4 with repeated results).
#[test]
fn a_sweep_runs_a_baseline_once_per_parameter_set_it_uses() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = r#"{"scenarios": ["field"], "seeds": [1, 2],
        "params": {"particles": [8], "iterations": [3], "kappa": [1, 3]},
        "algorithms": ["nmopso", "pso"]}"#;
    std::fs::write(dir.path().join("s.json"), sweep).unwrap();
    let out = nmopso(dir.path(), &["sweep", "s.json", "--out", "r.jsonl"]);
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("note: pso does not use kappa"), "{err}");
    let text = std::fs::read_to_string(dir.path().join("r.jsonl")).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let count = |a: &str| lines.iter().filter(|l| l["algorithm"] == a).count();
    assert_eq!((count("nmopso"), count("pso")), (4, 2));
    let mut ids: Vec<&str> = lines
        .iter()
        .map(|l| l["run_id"].as_str().unwrap())
        .collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 6, "every run id once");
    let csv = ok(&nmopso(
        dir.path(),
        &[
            "sweep",
            "summarize",
            "r.jsonl",
            "--by",
            "algorithm,kappa",
            "--quiet",
        ],
    ));
    for key in ["nmopso,1,", "nmopso,3,"] {
        assert!(
            csv.lines().any(|l| l.starts_with(key)),
            "integral kappa prints as given: {csv}"
        );
    }
}

/// A geographic DEM (EPSG:4326, as GLO-30 and SRTM are) is named as such,
/// its pixels in degrees, and planning over it in the grid frame warns.
#[test]
fn a_geographic_dem_is_recognised_and_planning_over_it_warns() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/geographic-4326.tif"),
        dir.path().join("geo.tif"),
    )
    .unwrap();
    let scenario = r#"{"name": "g", "frame": "grid", "terrain": {"dem": "geo.tif"},
        "start": [3, 3, 150], "goal": [37, 37, 150], "altitude": {"min": 100, "max": 200},
        "uav": {"size": 0.1, "danger_distance": 0.5}, "threats": [], "nodes": 4}"#;
    std::fs::write(dir.path().join("g.json"), scenario).unwrap();
    let out = ok(&nmopso(dir.path(), &["validate", "g.json"]));
    assert!(
        out.contains("pixel 0.00025000 x 0.00025000 degrees, CRS EPSG:4326 (geographic)"),
        "{out}"
    );
    let plan = nmopso(
        dir.path(),
        &["plan", "g.json", "--particles", "10", "--iterations", "3"],
    );
    ok(&plan);
    let err = String::from_utf8_lossy(&plan.stderr);
    assert!(
        err.contains("warning: ") && err.contains("geographic (EPSG:4326)"),
        "{err}"
    );
}

// ---------------------------------------------------------------------------
// A new user's friction (issue 25)

/// The built-in `field` scenario with threat `k` moved to `(x, y)`.
fn field_with_threat(k: usize, x: f64, y: f64) -> Value {
    let mut s: Value = read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/field.json"));
    s["threats"][k]["x"] = x.into();
    s["threats"][k]["y"] = y.into();
    s
}

fn write_json(dir: &Path, name: &str, v: &Value) {
    std::fs::write(dir.join(name), serde_json::to_string_pretty(v).unwrap()).unwrap();
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// The lines of `text` that start with `warning: `.
fn warnings(text: &str) -> Vec<&str> {
    text.lines()
        .filter(|l| l.starts_with("warning: "))
        .collect()
}

/// A threat whose circle misses the map is accepted, as a no-fly zone
/// there is, with one warning naming it and the map; the front keeps it
/// and reads back. A threat whose circle reaches in, its centre outside,
/// gets no warning.
#[test]
fn a_threat_off_the_map_is_a_warning_and_one_reaching_in_is_silent() {
    let dir = tempfile::tempdir().unwrap();
    // field's threats[1] has radius 10; at x = 130 its circle ends at 120,
    // 20 beyond the map's east edge at 100.
    write_json(dir.path(), "off.json", &field_with_threat(1, 130.0, 42.0));
    let out = nmopso(dir.path(), &["validate", "off.json"]);
    ok(&out);
    let err = stderr(&out);
    let w = warnings(&err);
    assert_eq!(w.len(), 1, "{err}");
    for needle in [
        "off.json",
        "threats[1]",
        "(130, 42)",
        "radius 10",
        "does not touch the map [0, 100] x [0, 100]",
        "20.00",
    ] {
        assert!(w[0].contains(needle), "`{needle}` not in {}", w[0]);
    }
    let out = nmopso(
        dir.path(),
        &[
            "plan",
            "off.json",
            "--particles",
            "10",
            "--iterations",
            "3",
            "--out",
            "f.json",
        ],
    );
    ok(&out);
    assert_eq!(warnings(&stderr(&out)).len(), 1, "{}", stderr(&out));
    let front = read(&dir.path().join("f.json"));
    assert_eq!(front["problem"]["threats"][1]["x"], 130.0);
    ok(&nmopso(
        dir.path(),
        &["export", "f.json", "--geojson", "f.geojson"],
    ));
    // --quiet says nothing.
    let quiet = nmopso(
        dir.path(),
        &[
            "plan",
            "off.json",
            "--particles",
            "10",
            "--iterations",
            "3",
            "--out",
            "g.json",
            "--quiet",
        ],
    );
    ok(&quiet);
    assert_eq!(stderr(&quiet), "");
    // Centre 5 beyond the edge, radius 10: the circle reaches in.
    write_json(dir.path(), "edge.json", &field_with_threat(1, 105.0, 42.0));
    let out = nmopso(dir.path(), &["validate", "edge.json"]);
    ok(&out);
    assert!(warnings(&stderr(&out)).is_empty(), "{}", stderr(&out));
    // Beyond what a front file may hold: one error line.
    write_json(dir.path(), "far.json", &field_with_threat(1, 2e9, 42.0));
    let out = nmopso(dir.path(), &["validate", "far.json"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("`threats[1].x` = 2000000000"),
        "{}",
        stderr(&out)
    );
}

/// The numbers in `s` after `key` (`lat [a, b], lon [c, d]`).
fn range_after(s: &str, key: &str) -> [f64; 2] {
    let start = s.find(key).unwrap_or_else(|| panic!("`{key}` not in {s}")) + key.len();
    let inner = &s[start..start + s[start..].find(']').unwrap()];
    let v: Vec<f64> = inner
        .split(',')
        .map(|t| t.trim().parse().unwrap())
        .collect();
    [v[0], v[1]]
}

/// In a `geo` mission the planning area is named in latitude / longitude,
/// as the scenario gives positions: christmas-geo's area is start and goal
/// grown by 300 m, so its latitudes and longitudes reach 300 m beyond
/// theirs.
#[test]
fn a_geo_missions_area_is_named_in_latitude_and_longitude() {
    let dir = tempfile::tempdir().unwrap();
    let mut s: Value =
        read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/christmas-geo.json"));
    s.as_object_mut().unwrap().remove("no_fly");
    // A threat 0.1 degree (11 km) north of the start.
    s["threats"][0] = serde_json::json!({"lat": -10.366086, "lon": 105.573821, "radius": 100});
    write_json(dir.path(), "g.json", &s);
    let out = nmopso(dir.path(), &["validate", "g.json"]);
    ok(&out);
    let err = stderr(&out);
    let w = warnings(&err);
    assert_eq!(w.len(), 1, "{err}");
    assert!(
        w[0].contains("threats[0]") && w[0].contains("(lat -10.3660860, lon 105.5738210)"),
        "{}",
        w[0]
    );
    assert!(!w[0].contains("x ["), "no local metres: {}", w[0]);
    let lat = range_after(w[0], "lat [");
    let lon = range_after(w[0], "lon [");
    // The same area in the local metres validate also prints, from the
    // frame's centre, the midpoint of start and goal; the DEM clips it on
    // the north and west, so the area is not quite start and goal grown
    // by 300 m.
    let stdout = String::from_utf8_lossy(&out.stdout);
    let bounds = stdout.lines().find(|l| l.starts_with("bounds: ")).unwrap();
    let (x, y) = (range_after(bounds, "local x ["), range_after(bounds, "y ["));
    let (lat0, lon0): (f64, f64) = (
        0.5 * (-10.466086 - 10.499937),
        0.5 * (105.573821 + 105.608152),
    );
    // Metres in a degree of latitude and of longitude at lat0 on WGS84
    // (the series of the ellipsoid's meridian and parallel arcs); within
    // 2.2 km of the centre the transverse Mercator departs from them by
    // under 1e-5 degrees (a metre).
    let phi = lat0.to_radians();
    let m_lat = 111_132.954 - 559.822 * (2.0 * phi).cos() + 1.175 * (4.0 * phi).cos();
    let m_lon = 111_412.84 * phi.cos() - 93.5 * (3.0 * phi).cos() + 0.118 * (5.0 * phi).cos();
    let near = |v: f64, want: f64| (v - want).abs() < 1e-5;
    assert!(
        near(lat[0], lat0 + y[0] / m_lat) && near(lat[1], lat0 + y[1] / m_lat),
        "{lat:?} {y:?}"
    );
    assert!(
        near(lon[0], lon0 + x[0] / m_lon) && near(lon[1], lon0 + x[1] / m_lon),
        "{lon:?} {x:?}"
    );
    // Start and goal are inside, 300 m or less from the sides.
    assert!(
        lat[0] < -10.499937 && -10.499937 - lat[0] < 300.0 / m_lat,
        "{lat:?}"
    );
    assert!(
        lat[1] > -10.466086 && lon[0] < 105.573821 && lon[1] > 105.608152,
        "{lat:?} {lon:?}"
    );
    // validate lists it in latitude / longitude, to 1e-7 degrees.
    assert!(
        stdout.contains("[0] lat -10.3660860, lon 105.5738210 (local x "),
        "{stdout}"
    );
}

/// Every number `validate` prints has at most `decimals` digits after its
/// point.
fn assert_decimals(text: &str, decimals: usize) {
    for (i, c) in text.char_indices() {
        if c == '.' && text[..i].ends_with(|p: char| p.is_ascii_digit()) {
            let digits = text[i + 1..]
                .chars()
                .take_while(char::is_ascii_digit)
                .count();
            assert!(
                digits <= decimals,
                "{digits} decimals at `{}`\n{text}",
                &text[i.saturating_sub(12)..(i + 1 + digits).min(text.len())]
            );
        }
    }
}

#[test]
fn validate_prints_positions_to_the_centimetre_and_degrees_to_1e_7() {
    let dir = tempfile::tempdir().unwrap();
    let geo = ok(&nmopso(dir.path(), &["validate", "christmas-geo"]));
    // The PROJ definition in the frame line is a definition, not a
    // position: leave it out.
    let shown: String = geo
        .lines()
        .filter(|l| !l.starts_with("frame:"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_decimals(&shown, 7);
    assert!(
        geo.contains("start lat -10.4660860, lon 105.5738210, 60 m above ground (local x "),
        "{geo}"
    );
    assert!(
        geo.contains("goal lat -10.4999370, lon 105.6081520, 60 m above ground"),
        "{geo}"
    );
    // Local metres to the centimetre: the `(local x A, y B)` numbers.
    for line in geo.lines().filter(|l| l.contains("(local x ")) {
        let local = &line[line.find("(local x ").unwrap()..];
        assert_decimals(local, 2);
    }
    for name in ["field", "christmas-1"] {
        let out = ok(&nmopso(dir.path(), &["validate", name]));
        assert_decimals(&out, 3);
    }
}

/// `--seed -1` is one line saying what a seed is, exit 2 like any usage
/// error; so is a seed past u64, and u64::MAX itself is a seed.
#[test]
fn a_negative_seed_is_one_line_saying_what_a_seed_is() {
    let dir = tempfile::tempdir().unwrap();
    let range = "the seed must be an integer 0..=18446744073709551615";
    for args in [
        &["plan", "field", "--seed", "-1"][..],
        &["plan", "field", "--seed", "18446744073709551616"],
        &["plan", "field", "--seed=-1"],
        &["scenarios", "generate", "--seed", "-1"],
    ] {
        let out = nmopso(dir.path(), args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains("--seed") && err.contains(range),
            "{args:?}: {err}"
        );
        assert!(!err.contains("unexpected argument"), "{err}");
    }
    let out = nmopso(
        dir.path(),
        &["compare", "field", "--seeds", "-1", "--out", "c"],
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--seeds") && err.contains("non-negative integers"),
        "{err}"
    );
    ok(&nmopso(
        dir.path(),
        &[
            "plan",
            "field",
            "--seed",
            "18446744073709551615",
            "--particles",
            "5",
            "--iterations",
            "2",
            "--quiet",
        ],
    ));
}

/// `nmopso scenarios` is a table: every column starts at the same offset
/// in every row, two spaces after the widest cell before it.
#[test]
fn the_scenarios_table_is_aligned() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(&nmopso(dir.path(), &["scenarios"]));
    let lines: Vec<&str> = out.lines().collect();
    let header = lines[0];
    let names = ["name", "frame", "terrain", "threats", "start", "goal"];
    let starts: Vec<usize> = names.iter().map(|n| header.find(n).unwrap()).collect();
    assert_eq!(starts[0], 0, "{header}");
    assert_eq!(lines.len(), 7, "{out}");
    for line in &lines {
        assert!(!line.ends_with(' '), "trailing space: `{line}`");
        let chars: Vec<char> = line.chars().collect();
        for (k, &c) in starts.iter().enumerate().skip(1) {
            assert!(
                chars[c - 2] == ' ' && chars[c - 1] == ' ' && chars[c] != ' ',
                "column {} does not start at {c} in `{line}`\n{out}",
                names[k]
            );
        }
    }
    assert!(
        lines[1].starts_with("field ") && lines[1].ends_with("(default)"),
        "{out}"
    );
    assert!(lines[6].starts_with("christmas-geo "), "{out}");
    assert_eq!(&lines[6][starts[1]..starts[1] + 3], "geo", "{out}");
}

/// Every place that names the picked solution numbers it as `--pick
/// index:N` takes it, from 0: the printed line, the GeoJSON's `index`,
/// the top view's caption; `index:N` of that N picks the same solution.
#[test]
fn every_place_numbers_the_pick_as_pick_index_takes_it() {
    let dir = tempfile::tempdir().unwrap();
    ok(&nmopso(
        dir.path(),
        &[&["plan", "field", "--out", "f.json"][..], &SMALL].concat(),
    ));
    let front = read(&dir.path().join("f.json"));
    let m = front["solutions"].as_array().unwrap().len();
    let knee = ok(&nmopso(
        dir.path(),
        &["export", "f.json", "--geojson", "a.geojson"],
    ));
    let line = knee.lines().next().unwrap();
    let n: usize = line
        .strip_prefix("picked index:")
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(
        line.starts_with(&format!(
            "picked index:{n} (knee), of {m} solutions numbered from 0: "
        )),
        "{line}"
    );
    let f1 = front["solutions"][n]["objectives"][0].as_f64().unwrap();
    assert!(line.contains(&format!("F1 {f1:.4}")), "{line} vs F1 {f1}");
    let geojson = read(&dir.path().join("a.geojson"));
    let picked: Vec<&Value> = geojson["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["picked"] == true)
        .collect();
    assert_eq!(picked.len(), 1);
    assert_eq!(picked[0]["properties"]["index"], n);
    let by_index = ok(&nmopso(
        dir.path(),
        &[
            "export",
            "f.json",
            "--geojson",
            "b.geojson",
            "--pick",
            &format!("index:{n}"),
        ],
    ));
    let again = by_index.lines().next().unwrap();
    assert!(
        again.starts_with(&format!("picked index:{n} (index:{n}), ")),
        "{again}"
    );
    let objectives = |l: &str| l[l.find(": ").unwrap()..].to_string();
    assert_eq!(objectives(again), objectives(line));
    ok(&nmopso(
        dir.path(),
        &[
            "render",
            "f.json",
            "--svg",
            "--out-dir",
            "pics",
            "--pick",
            &format!("index:{n}"),
            "--quiet",
        ],
    ));
    let svg = std::fs::read_to_string(dir.path().join("pics/field-top.svg")).unwrap();
    assert!(
        svg.contains(&format!("picked #{n} ")),
        "the top view names #{n}"
    );
    // Past the end: the error gives the range in the same numbering.
    let out = nmopso(
        dir.path(),
        &[
            "export",
            "f.json",
            "--geojson",
            "c.geojson",
            "--pick",
            &format!("index:{m}"),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains(&format!("index:0 .. index:{} (counted from 0)", m - 1)),
        "{}",
        stderr(&out)
    );
}

/// A float32 GeoTIFF of `columns` x `rows` cells of `cell` model units,
/// heights `height(column, row)` (0-based), its outer corner at
/// `corner`, with `geokeys`, written by the `tiff` crate's encoder.
fn write_dem(
    path: &Path,
    (columns, rows): (u32, u32),
    cell: f64,
    corner: [f64; 2],
    geokeys: &[u16],
    height: impl Fn(u32, u32) -> f32,
) {
    use tiff::encoder::{TiffEncoder, colortype::Gray32Float};
    use tiff::tags::Tag;
    let heights: Vec<f32> = (0..rows)
        .flat_map(|r| (0..columns).map(move |c| (r, c)))
        .map(|(r, c)| height(c, r))
        .collect();
    let mut bytes = std::io::Cursor::new(Vec::new());
    let mut tiff = TiffEncoder::new(&mut bytes).unwrap();
    let mut image = tiff.new_image::<Gray32Float>(columns, rows).unwrap();
    let dir = image.encoder();
    dir.write_tag(Tag::ModelPixelScaleTag, &[cell, cell, 0.0][..])
        .unwrap();
    dir.write_tag(
        Tag::ModelTiepointTag,
        &[0.0, 0.0, 0.0, corner[0], corner[1], 0.0][..],
    )
    .unwrap();
    dir.write_tag(Tag::GeoKeyDirectoryTag, geokeys).unwrap();
    image.write_data(&heights).unwrap();
    std::fs::write(path, bytes.into_inner()).unwrap();
}

/// GeoKeys: a projected CRS, ProjectedCSTypeGeoKey 32748 (WGS 84 / UTM
/// zone 48S).
const UTM_48S: [u16; 12] = [1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 32748];
/// GeoKeys: a geographic CRS, GeographicTypeGeoKey 4326 (WGS 84).
const WGS84: [u16; 12] = [1, 1, 0, 2, 1024, 0, 1, 2, 2048, 0, 1, 4326];

/// A `grid` scenario over `dem` from column `from` to column `to`, row 3.
fn grid_scenario(dem: &str, from: u32, to: u32) -> Value {
    serde_json::json!({
        "name": "slope", "frame": "grid", "terrain": { "dem": dem },
        "start": [from, 3, 150], "goal": [to, 3, 150],
        "altitude": { "min": 100, "max": 200 },
        "uav": { "size": 0.5, "danger_distance": 1 },
        "threats": [], "nodes": 4
    })
}

/// `export` says in one line what the altitudes mean and what the
/// vehicle flies between waypoints, as docs/outputs.md does; in the
/// relative frame, that a LAND item below home is negative, by how much.
#[test]
fn export_says_what_each_altitude_frame_means() {
    let dir = tempfile::tempdir().unwrap();
    // Ground 0.5 m a column higher eastwards: column 2 (0-based 1) at
    // 0.5 m, column 19 (0-based 18) at 9 m. Flying from 19 to 2 lands
    // 8.5 m below home.
    write_dem(
        &dir.path().join("slope.tif"),
        (20, 20),
        10.0,
        [400_000.0, 9_000_000.0],
        &UTM_48S,
        |c, _| 0.5 * c as f32,
    );
    write_json(dir.path(), "down.json", &grid_scenario("slope.tif", 19, 2));
    ok(&nmopso(
        dir.path(),
        &[
            "plan",
            "down.json",
            "--particles",
            "20",
            "--iterations",
            "10",
            "--out",
            "down.front.json",
            "--quiet",
        ],
    ));
    let export = |frame: &str| {
        let plan = format!("{frame}.plan");
        let out = ok(&nmopso(
            dir.path(),
            &[
                "export",
                "down.front.json",
                "--mission",
                &plan,
                "--alt-frame",
                frame,
            ],
        ));
        (out, read(&dir.path().join(plan)))
    };
    let straight = "between waypoints the vehicle flies the straight segment the planner checked";
    let (amsl, _) = export("amsl");
    assert!(
        amsl.contains(&format!(
            "--alt-frame amsl: heights above sea level; {straight}\n"
        )),
        "{amsl}"
    );
    let (terrain, _) = export("terrain");
    assert!(
        terrain.contains(
            "--alt-frame terrain: heights above the autopilot's own terrain data; between waypoints \
             the vehicle follows its terrain data, not the straight segment the planner checked\n"
        ),
        "{terrain}"
    );
    let (relative, plan) = export("relative");
    let items = plan["mission"]["items"].as_array().unwrap();
    let land = items.iter().find(|i| i["command"] == 21).unwrap();
    assert!(
        (land["params"][6].as_f64().unwrap() + 8.5).abs() < 1e-4,
        "{land}"
    );
    assert!(
        relative.contains(&format!(
            "--alt-frame relative: heights relative to home, the ground at the start; {straight}; \
             the LAND item is at -8.5 m, the goal's ground being 8.5 m below home\n"
        )),
        "{relative}"
    );
    // Uphill, the LAND item is above home and nothing is said of it.
    write_json(dir.path(), "up.json", &grid_scenario("slope.tif", 2, 19));
    ok(&nmopso(
        dir.path(),
        &[
            "plan",
            "up.json",
            "--particles",
            "20",
            "--iterations",
            "10",
            "--out",
            "up.front.json",
            "--quiet",
        ],
    ));
    let up = ok(&nmopso(
        dir.path(),
        &[
            "export",
            "up.front.json",
            "--mission",
            "up.plan",
            "--alt-frame",
            "relative",
        ],
    ));
    assert!(
        up.contains(&format!("the ground at the start; {straight}\n")),
        "{up}"
    );
    // Without a mission there is no altitude to explain.
    let geojson = ok(&nmopso(
        dir.path(),
        &["export", "up.front.json", "--geojson", "up.geojson"],
    ));
    assert!(!geojson.contains("--alt-frame"), "{geojson}");
}

/// A DEM whose georeferencing puts it off the Earth in its own CRS is
/// refused by `validate` as by `plan`, in one line naming the file and
/// the corner; the same DEM placed on the Earth is valid.
#[test]
fn a_dem_off_the_earth_is_refused_naming_the_file_and_the_value() {
    let dir = tempfile::tempdir().unwrap();
    let flat = |_: u32, _: u32| 10.0;
    // UTM 48S eastings run about 166,000 .. 834,000 m; 1e8 m is a quarter
    // of the way to the Moon.
    write_dem(
        &dir.path().join("far.tif"),
        (20, 20),
        10.0,
        [1e8, 9_000_000.0],
        &UTM_48S,
        flat,
    );
    // A latitude of 95 degrees.
    write_dem(
        &dir.path().join("pole.tif"),
        (20, 20),
        0.001,
        [105.0, 95.0],
        &WGS84,
        flat,
    );
    write_dem(
        &dir.path().join("here.tif"),
        (20, 20),
        10.0,
        [400_000.0, 9_000_000.0],
        &UTM_48S,
        flat,
    );
    for (dem, value) in [
        ("far.tif", "(100000000, 9000000)"),
        ("pole.tif", "(105, 95)"),
    ] {
        write_json(dir.path(), "s.json", &grid_scenario(dem, 2, 19));
        for command in ["validate", "plan"] {
            let out = nmopso(
                dir.path(),
                &[command, "s.json", "--out", "x.json"][..if command == "plan" { 4 } else { 2 }],
            );
            let err = stderr(&out);
            assert_eq!(out.status.code(), Some(2), "{command} {dem}: {err}");
            assert_eq!(err.lines().count(), 1, "{err}");
            assert!(
                err.starts_with("error: ") && err.contains(dem) && err.contains(value),
                "{command} {dem}: {err}"
            );
            assert!(out.stdout.is_empty(), "{command} {dem}");
            assert!(!dir.path().join("x.json").exists());
        }
    }
    write_json(dir.path(), "s.json", &grid_scenario("here.tif", 2, 19));
    ok(&nmopso(dir.path(), &["validate", "s.json"]));
}
