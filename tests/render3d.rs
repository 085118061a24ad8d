//! `nmopso render`'s 3D view (`<scenario>-3d.png` / `.svg`), through the
//! binary: written in every frame, a valid PNG and SVG, the same bytes
//! twice, start and goal where the README's camera (bearing 215 degrees,
//! south-west, 30 degrees up) puts them, and no panic or hang on
//! degenerate or huge fronts.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn plan(dir: &Path, scenario: &str, out: &str) {
    let data = data_dir();
    ok(&run(
        dir,
        &[
            "plan",
            scenario,
            "--particles",
            "30",
            "--iterations",
            "15",
            "--seed",
            "3",
            "--quiet",
            "--data-dir",
            data.to_str().unwrap(),
            "--out",
            out,
        ],
    ));
}

fn render(dir: &Path, front: &str, extra: &[&str]) {
    let data = data_dir();
    let mut args = vec![
        "render",
        front,
        "--svg",
        "--quiet",
        "--data-dir",
        data.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    ok(&run(dir, &args));
}

struct Image {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn read(path: &Path) -> Image {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut reader = decoder.read_info().expect("a PNG header");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("PNG data decodes");
        assert_eq!(info.color_type, png::ColorType::Rgb, "{}", path.display());
        buf.truncate(info.buffer_size());
        Image {
            width: info.width as usize,
            height: info.height as usize,
            rgb: buf,
        }
    }

    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    fn count(&self, c: [u8; 3]) -> usize {
        self.rgb.chunks(3).filter(|p| *p == c).count()
    }

    /// The centroid and size of the largest 4-connected blob of colour `c`.
    fn largest_blob(&self, c: [u8; 3]) -> Option<((f64, f64), usize)> {
        let (w, h) = (self.width, self.height);
        let mut seen = vec![false; w * h];
        let mut best: Option<((f64, f64), usize)> = None;
        for start in 0..w * h {
            if seen[start] || self.at(start % w, start / w) != c {
                continue;
            }
            let (mut sum, mut n, mut stack) = ((0.0, 0.0), 0usize, vec![start]);
            seen[start] = true;
            while let Some(i) = stack.pop() {
                let (x, y) = (i % w, i / w);
                sum = (sum.0 + x as f64, sum.1 + y as f64);
                n += 1;
                let mut next = |j: usize| {
                    if !seen[j] && self.at(j % w, j / w) == c {
                        seen[j] = true;
                        stack.push(j);
                    }
                };
                if x > 0 {
                    next(i - 1);
                }
                if x + 1 < w {
                    next(i + 1);
                }
                if y > 0 {
                    next(i - w);
                }
                if y + 1 < h {
                    next(i + w);
                }
            }
            if best.is_none_or(|b| n > b.1) {
                best = Some(((sum.0 / n as f64, sum.1 / n as f64), n));
            }
        }
        best
    }
}

const WHITE: [u8; 3] = [255, 255, 255];
const START: [u8; 3] = [0, 255, 0];
const GOAL: [u8; 3] = [255, 0, 255];
const PICKED: [u8; 3] = [20, 60, 230];

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Start and goal east and north in metres, from the front file: grid rows
/// grow southwards and are 5 m (the shared DEMs) like the columns.
fn east_north(front: &Value, key: &str) -> (f64, f64) {
    let p = &front["problem"][key];
    let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
    if front["problem"]["frame"] == "grid" {
        (5.0 * x, -5.0 * y)
    } else {
        (x, y)
    }
}

/// The checks every 3D picture passes; returns the picture.
fn check_picture(dir: &Path, name: &str, front: &Value) -> Image {
    let png_path = dir.join(format!("{name}-3d.png"));
    let img = Image::read(&png_path);
    assert_eq!(img.width, 1200, "{name}");
    assert!((640..=1100).contains(&img.height), "{name}: {}", img.height);
    // The corners are background: the scene, title and panel keep off them.
    for (x, y) in [
        (0, 0),
        (img.width - 1, 0),
        (0, img.height - 1),
        (img.width - 1, img.height - 1),
    ] {
        assert_eq!(img.at(x, y), WHITE, "{name}: corner ({x}, {y})");
    }
    // The picked path is drawn in its colour, bold: many pixels.
    assert!(
        img.count(PICKED) > 300,
        "{name}: {} picked-path pixels",
        img.count(PICKED)
    );
    // Start and goal markers: the largest blob of each colour (the
    // legend's swatches are smaller), on the side the camera puts them.
    // The camera's screen-right vector is horizontal, (-cos b, sin b) in
    // east-north for bearing b = 215 degrees, whatever the exaggeration.
    let (s, s_n) = img.largest_blob(START).expect("start marker");
    let (g, g_n) = img.largest_blob(GOAL).expect("goal marker");
    assert!(s_n > 60 && g_n > 60, "{name}: marker sizes {s_n}, {g_n}");
    let b = 215f64.to_radians();
    let (se, sn) = east_north(front, "start");
    let (ge, gn) = east_north(front, "goal");
    let right = -b.cos() * (ge - se) + b.sin() * (gn - sn);
    let extent = {
        let m = &front["problem"]["map"];
        let w = m[0][1].as_f64().unwrap() - m[0][0].as_f64().unwrap();
        let h = m[1][1].as_f64().unwrap() - m[1][0].as_f64().unwrap();
        w.max(h)
            * if front["problem"]["frame"] == "grid" {
                5.0
            } else {
                1.0
            }
    };
    assert!(
        right.abs() > 0.1 * extent,
        "{name}: a test scenario with a clear left and right"
    );
    assert_eq!(
        g.0 > s.0,
        right > 0.0,
        "{name}: start at {s:?}, goal at {g:?}, screen-right offset {right}"
    );
    let svg = std::fs::read_to_string(dir.join(format!("{name}-3d.svg"))).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
        "{name}: SVG"
    );
    assert!(
        svg.matches("<polygon").count() > 500,
        "{name}: a terrain mesh in the SVG"
    );
    assert!(
        svg.contains("#143CE6"),
        "{name}: the picked path in the SVG"
    );
    assert!(
        svg.contains(&format!("{name}: 3D view")),
        "{name}: the title"
    );
    img
}

#[test]
fn a_3d_view_is_written_in_every_frame() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // christmas-3's mission in the map frame (tests/frames.rs), EPSG:28348.
    let mapped = serde_json::json!({
        "name": "mapped", "frame": "map", "terrain": {"dem": "ChrismasTerrain2.tif"},
        "start": [562_797.5, 8_842_997.5, 60.0], "goal": [566_547.5, 8_839_247.5, 60.0],
        "altitude": {"min": 30.0, "max": 120.0},
        "uav": {"size": 5.0, "danger_distance": 50.0},
        "threats": [{"x": 564_797.5, "y": 8_840_497.5, "radius": 350.0}],
        "area": {"margin": 300.0}, "nodes": 10
    });
    std::fs::write(dir.join("mapped.json"), mapped.to_string()).unwrap();
    for (scenario, name, frame) in [
        ("christmas-3", "christmas-3", "grid"),
        ("field", "field", "local"),
        ("mapped.json", "mapped", "map"),
        ("christmas-geo", "christmas-geo", "geo"),
    ] {
        let front_name = format!("{name}.front.json");
        plan(dir, scenario, &front_name);
        let front = read_json(&dir.join(&front_name));
        assert_eq!(front["problem"]["frame"], frame);
        render(dir, &front_name, &[]);
        check_picture(dir, name, &front);
    }
    // christmas-geo's no-fly zones are drawn: their purple appears in the
    // SVG (the top view and the 3D view share it) and the legend names them.
    let svg = std::fs::read_to_string(dir.join("christmas-geo-3d.svg")).unwrap();
    assert!(svg.contains("no-fly zone") && svg.contains("#7828A0"));
    let svg = std::fs::read_to_string(dir.join("field-3d.svg")).unwrap();
    assert!(!svg.contains("no-fly zone"), "no zones, no zone legend");
}

#[test]
fn the_3d_view_is_the_same_bytes_twice_and_follows_the_pick() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plan(dir, "christmas-1", "c1.json");
    std::fs::create_dir(dir.join("a")).unwrap();
    std::fs::create_dir(dir.join("b")).unwrap();
    std::fs::create_dir(dir.join("c")).unwrap();
    render(dir, "c1.json", &["--out-dir", "a"]);
    render(dir, "c1.json", &["--out-dir", "b"]);
    for ext in ["png", "svg"] {
        let file = format!("christmas-1-3d.{ext}");
        assert_eq!(
            std::fs::read(dir.join("a").join(&file)).unwrap(),
            std::fs::read(dir.join("b").join(&file)).unwrap(),
            "{file} differs between two renders"
        );
    }
    // Another pick draws another path bold: the picture changes, and the
    // legend names the new pick.
    let front = read_json(&dir.join("c1.json"));
    let n = front["solutions"].as_array().unwrap().len();
    let knee = std::fs::read_to_string(dir.join("a/christmas-1-3d.svg")).unwrap();
    let other = (0..n)
        .find(|i| !knee.contains(&format!("picked #{i} ")))
        .unwrap();
    render(
        dir,
        "c1.json",
        &["--out-dir", "c", "--pick", &format!("index:{other}")],
    );
    let svg = std::fs::read_to_string(dir.join("c/christmas-1-3d.svg")).unwrap();
    assert!(svg.contains(&format!("picked #{other} (bold)")));
    if n > 1 {
        assert_ne!(
            std::fs::read(dir.join("a/christmas-1-3d.png")).unwrap(),
            std::fs::read(dir.join("c/christmas-1-3d.png")).unwrap()
        );
    }
}

/// Flat ground, a single solution, a map 1 m deep (an axis with no room
/// for ticks), paths all at one height: pictures, no panic.
#[test]
fn degenerate_fronts_draw_without_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let thin = serde_json::json!({
        "name": "thin", "frame": "local",
        "terrain": {"flat": {"height": 0, "width": 100, "length": 1}},
        "start": [5, 0.5, 10], "goal": [95, 0.5, 10],
        "altitude": {"min": 5, "max": 30},
        "uav": {"size": 0.1, "danger_distance": 0.2}, "threats": [], "nodes": 4
    });
    std::fs::write(dir.join("thin.json"), thin.to_string()).unwrap();
    plan(dir, "thin.json", "thin.front.json");
    render(dir, "thin.front.json", &[]);
    let img = Image::read(&dir.join("thin-3d.png"));
    assert_eq!(img.at(0, 0), WHITE);
    assert!(img.count(PICKED) > 300);
    // One solution, flat: field cut to its first path.
    plan(dir, "field", "field.front.json");
    let mut front = read_json(&dir.join("field.front.json"));
    let first = front["solutions"][0].clone();
    front["solutions"] = Value::Array(vec![first]);
    std::fs::write(dir.join("one.front.json"), front.to_string()).unwrap();
    std::fs::create_dir(dir.join("one")).unwrap();
    render(dir, "one.front.json", &["--out-dir", "one"]);
    let one = check_picture(&dir.join("one"), "field", &front);
    assert!(one.count(PICKED) > 300);
    let svg = std::fs::read_to_string(dir.join("one/field-3d.svg")).unwrap();
    assert!(svg.contains("1 Pareto path, picked #0"));
    assert!(!svg.contains("Pareto paths"), "no thin paths to name");
}

/// A front at the reader's limit of 10,000 threats: the 3D view draws
/// coarser cylinders when there are many, so render ends in seconds.
#[test]
fn a_huge_front_renders_within_seconds() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plan(dir, "field", "f.json");
    let mut front = read_json(&dir.join("f.json"));
    front["problem"]["threats"] = (0..10_000)
        .map(|i| serde_json::json!({"x": 20 + i % 60, "y": 90 - (i / 1000), "radius": 0.3}))
        .collect();
    std::fs::write(dir.join("f.json"), front.to_string()).unwrap();
    let mut child = Command::new(BIN)
        .current_dir(dir)
        .args(["render", "f.json", "--svg", "--quiet"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let clock = std::time::Instant::now();
    let deadline = clock + std::time::Duration::from_secs(120);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            child.kill().unwrap();
            let _ = child.wait();
            panic!("render of 10,000 threats still running after 120 s: a hang");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    ok(&out);
    let img = Image::read(&dir.join("field-3d.png"));
    assert_eq!(img.at(0, 0), WHITE);
    // Threat red is everywhere the cylinders' feet are.
    assert!(
        img.rgb
            .chunks(3)
            .any(|p| p[0] > 200 && p[1] < 80 && p[2] < 80)
    );
}
