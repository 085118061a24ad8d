//! `nmopso render`'s 2D pictures through the binary, by their pixels and
//! SVG text: threats and zones filled as the geometry says, the flat
//! ground's colour bar, the Pareto plot's labels inside the image, the
//! profile's out-of-band points flagged, and a front's DEM not found
//! answered with the paths tried and `--data-dir`.

mod common;

use common::{nmopso, ok};
use serde_json::{Value, json};
use std::path::Path;

/// A small `field` front (flat ground at 0 m, a 100 x 100 m map) with one
/// solution, as JSON.
fn field_front(dir: &Path) -> Value {
    ok(&nmopso(
        dir,
        &[
            "plan",
            "field",
            "--particles",
            "10",
            "--iterations",
            "5",
            "--seed",
            "1",
            "--quiet",
            "--out",
            "plain.json",
        ],
    ));
    let mut front: Value =
        serde_json::from_slice(&std::fs::read(dir.join("plain.json")).unwrap()).unwrap();
    let first = front["solutions"][0].clone();
    front["solutions"] = json!([first]);
    front
}

struct Image {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn read(path: &Path) -> Image {
        let file = std::fs::File::open(path).unwrap();
        let mut reader = png::Decoder::new(std::io::BufReader::new(file))
            .read_info()
            .unwrap();
        let mut rgb = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut rgb).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        rgb.truncate(info.buffer_size());
        Image {
            w: info.width as usize,
            h: info.height as usize,
            rgb,
        }
    }

    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        let k = 3 * (y * self.w + x);
        [self.rgb[k], self.rgb[k + 1], self.rgb[k + 2]]
    }
}

/// Render `front` as `name` into `name.pics` and read its top view.
fn top_view(dir: &Path, front: &Value, name: &str) -> Image {
    std::fs::write(dir.join(name), front.to_string()).unwrap();
    let pics = format!("{name}.pics");
    ok(&nmopso(
        dir,
        &["render", name, "--out-dir", &pics, "--quiet"],
    ));
    Image::read(&dir.join(pics).join("field-top.png"))
}

/// The plot area of a flat-ground top view: the ground's extent (its most
/// common colour) along the middle row and along a column just inside the
/// left edge, and that colour. (The colour bar's swatch has the ground's
/// colour too, but lies above the middle row.)
fn plot_area(img: &Image) -> ((usize, usize, usize, usize), [u8; 3]) {
    let mut counts = std::collections::HashMap::new();
    for y in 0..img.h {
        for x in 0..img.w {
            *counts.entry(img.at(x, y)).or_insert(0usize) += 1;
        }
    }
    let ground = *counts.iter().max_by_key(|e| e.1).unwrap().0;
    let row: Vec<usize> = (0..img.w)
        .filter(|&x| img.at(x, img.h / 2) == ground)
        .collect();
    let (x0, x1) = (row[0], row[row.len() - 1]);
    let col: Vec<usize> = (0..img.h)
        .filter(|&y| img.at(x0 + 3, y) == ground)
        .collect();
    ((x0, x1, col[0], col[col.len() - 1]), ground)
}

/// One blend of `src` at `alpha` over `dst`, as the PNG backend does it
/// (alpha in 256ths).
fn blend(dst: [u8; 3], src: [u8; 3], alpha: f64) -> [u8; 3] {
    let a = (256.0 * alpha).floor() as u32;
    std::array::from_fn(|k| ((u32::from(dst[k]) * (256 - a) + u32::from(src[k]) * a) >> 8) as u8)
}

fn near(a: [u8; 3], b: [u8; 3], tol: u8) -> bool {
    (0..3).all(|k| a[k].abs_diff(b[k]) <= tol)
}

const ORANGE: [u8; 3] = [255, 150, 0];
const RED: [u8; 3] = [255, 0, 0];
const PURPLE: [u8; 3] = [120, 40, 160];

/// The frame point (x east, y north, metres) at the centre of pixel
/// `(i, j)` of a 100 x 100 m map drawn over `area`.
fn frame_of(area: (usize, usize, usize, usize), i: usize, j: usize) -> (f64, f64) {
    let (x0, x1, y0, y1) = area;
    let x = (i as f64 + 0.5 - x0 as f64) / (x1 + 1 - x0) as f64 * 100.0;
    let y = 100.0 - (j as f64 + 0.5 - y0 as f64) / (y1 + 1 - y0) as f64 * 100.0;
    (x, y)
}

#[test]
fn threats_are_filled_as_their_disks_with_overlaps_counted() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut front = field_front(dir);
    front["problem"]["threats"] = json!([]);
    let base = top_view(dir, &front, "none.json");
    let (area, ground) = plot_area(&base);
    // Three threats on one spot and one alone, in the map's middle, where
    // the legend (in a corner) never is.
    let p = &front["problem"];
    let reach = p["uav_size"].as_f64().unwrap() + p["danger_distance"].as_f64().unwrap();
    let (triple, single) = ((50.0, 55.0, 8.0), (50.0, 22.0, 5.0));
    front["problem"]["threats"] = json!([
        {"x": triple.0, "y": triple.1, "radius": triple.2},
        {"x": triple.0, "y": triple.1, "radius": triple.2},
        {"x": triple.0, "y": triple.1, "radius": triple.2},
        {"x": single.0, "y": single.1, "radius": single.2},
    ]);
    let img = top_view(dir, &front, "four.json");
    // Pixels more than `slack` metres (2.5 pixels: the outline is a
    // 72-gon stroked on whole pixels) from any circle must be
    // the colour of n successive blends, within 3 levels: the danger zone
    // (orange 0.25) n times, then the core (red 0.55) n times.
    let slack = 2.5 * 100.0 / (area.1 - area.0) as f64;
    let expected = |n: usize, core: bool| {
        let mut c = ground;
        for _ in 0..n {
            c = blend(c, ORANGE, 0.25);
        }
        for _ in 0..if core { n } else { 0 } {
            c = blend(c, RED, 0.55);
        }
        c
    };
    let (mut checked, mut wrong) = (0, Vec::new());
    for j in area.2..=area.3 {
        for i in area.0..=area.1 {
            let (x, y) = frame_of(area, i, j);
            let mut class = None;
            let mut on_edge = false;
            let mut close = false;
            for (t, n) in [(triple, 3), (single, 1)] {
                let d = (x - t.0).hypot(y - t.1);
                close |= d < t.2 + reach + 5.0;
                if (d - t.2).abs() < slack || (d - t.2 - reach).abs() < slack {
                    on_edge = true;
                } else if d < t.2 {
                    class = Some(expected(n, true));
                } else if d < t.2 + reach {
                    class = Some(expected(n, false));
                }
            }
            // The path is drawn over the threats: compare only where the
            // picture without threats shows bare ground.
            if on_edge || !close || base.at(i, j) != ground {
                continue;
            }
            checked += 1;
            let want = class.unwrap_or(ground);
            if !near(img.at(i, j), want, 3) {
                wrong.push((i, j, img.at(i, j), want));
            }
        }
    }
    assert!(checked > 60_000, "{checked} pixels checked");
    assert!(
        wrong.is_empty(),
        "{} of {checked} pixels off, e.g. {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(5)]
    );
}

#[test]
fn ten_thousand_map_sized_threats_saturate_the_map_red() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut front = field_front(dir);
    // Radius 100 (the largest the front allows: the map's size) around
    // each point of a 1 m lattice over the 100 m map: every point of the
    // map lies within 100 m of thousands of them.
    let threats: Vec<Value> = (0..10_000)
        .map(|k| json!({"x": f64::from(k % 100), "y": f64::from(k / 100), "radius": 100.0}))
        .collect();
    front["problem"]["threats"] = Value::Array(threats);
    let mut bare = front.clone();
    bare["problem"]["threats"] = json!([]);
    let base = top_view(dir, &bare, "bare.json");
    let (area, ground) = plot_area(&base);
    let img = top_view(dir, &front, "crowd.json");
    // 0.45^24 of the ground is left under 24 or more red blends: none.
    // Only the legend (in a corner, about 2 % of the map) hides some.
    let (mut bare_px, mut red) = (0, 0);
    for j in area.2..=area.3 {
        for i in area.0..=area.1 {
            if base.at(i, j) == ground {
                bare_px += 1;
                red += usize::from(img.at(i, j) == RED);
            }
        }
    }
    assert!(
        red * 100 >= bare_px * 95,
        "{red} of {bare_px} bare pixels pure red"
    );
}

/// Distance from `(x, y)` to the axis-aligned square `[a, b]^2`'s boundary
/// (0 inside counts as inside: negative).
fn square_distance(x: f64, y: f64, a: f64, b: f64) -> f64 {
    let dx = (a - x).max(x - b);
    let dy = (a - y).max(y - b);
    if dx <= 0.0 && dy <= 0.0 {
        dx.max(dy)
    } else {
        dx.max(0.0).hypot(dy.max(0.0))
    }
}

#[test]
fn zones_and_their_bands_are_filled_smooth_and_even() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut front = field_front(dir);
    front["problem"]["threats"] = json!([]);
    let base = top_view(dir, &front, "none.json");
    let (area, ground) = plot_area(&base);
    let p = &front["problem"];
    let band = p["uav_size"].as_f64().unwrap() + p["danger_distance"].as_f64().unwrap();
    // In the map's middle, away from the legend's corner.
    let (cx, cy, r) = (50.0, 20.0, 7.0);
    let (a, b) = (42.0, 62.0);
    front["problem"]["zones"] = json!([
        {"kind": "circle", "x": cx, "y": cy, "radius": r},
        {"kind": "polygon", "rings": [[[a, a], [b, a], [b, b], [a, b], [a, a]]]},
    ]);
    let img = top_view(dir, &front, "zones.json");
    let inside = blend(ground, PURPLE, 0.45);
    let in_band = blend(ground, ORANGE, 0.25);
    // Away from every edge (3 pixels, for the outline's 2 px stroke of a
    // 72-gon and the pixel grid), each pixel is exactly one blend: no
    // staircase past the true rounded offset, no line blended twice.
    let slack = 3.0 * 100.0 / (area.1 - area.0) as f64;
    let (mut checked, mut wrong) = (0, Vec::new());
    for j in area.2..=area.3 {
        for i in area.0..=area.1 {
            if base.at(i, j) != ground {
                continue;
            }
            let (x, y) = frame_of(area, i, j);
            let circle = (x - cx).hypot(y - cy) - r;
            let square = square_distance(x, y, a, b);
            if circle.min(square) > band + 5.0 {
                continue;
            }
            let mut want = Some(ground);
            for d in [circle, square] {
                if d.abs() < slack || (d - band).abs() < slack {
                    want = None;
                    break;
                }
                if d < 0.0 {
                    want = Some(inside);
                } else if d < band && want == Some(ground) {
                    want = Some(in_band);
                }
            }
            let Some(want) = want else { continue };
            checked += 1;
            if !near(img.at(i, j), want, 1) {
                wrong.push((i, j, img.at(i, j), want));
            }
        }
    }
    assert!(checked > 60_000, "{checked} pixels checked");
    assert!(
        wrong.is_empty(),
        "{} pixels off, e.g. {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(5)]
    );
}

/// The text of every `<text>` element of an SVG.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

#[test]
fn flat_ground_colour_bar_shows_its_one_height() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let front = field_front(dir);
    std::fs::write(dir.join("f.json"), front.to_string()).unwrap();
    ok(&nmopso(dir, &["render", "f.json", "--svg", "--quiet"]));
    let texts = svg_texts(&std::fs::read_to_string(dir.join("field-top.svg")).unwrap());
    // field's ground is flat at 0 m (docs/scenarios.md).
    assert!(texts.iter().any(|t| t == "flat ground, 0 m"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "terrain height (m)"), "{texts:?}");
    // No tick of an invented -1..1 m range: the map's ticks are 0..100.
    assert!(!texts.iter().any(|t| t.starts_with('-')), "{texts:?}");
}

#[test]
fn pareto_tick_labels_stay_inside_the_image() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    for scenario in ["field", "christmas-3"] {
        ok(&nmopso(
            dir,
            &[
                "plan",
                scenario,
                "--quiet",
                "--out",
                &format!("{scenario}.json"),
            ],
        ));
        ok(&nmopso(
            dir,
            &["render", &format!("{scenario}.json"), "--quiet"],
        ));
        let img = Image::read(&dir.join(format!("{scenario}-pareto.png")));
        // Nothing is drawn in the outer 3 pixels: a label cut by the
        // image's edge would touch them.
        let white = [255, 255, 255];
        for y in 0..img.h {
            for x in (0..3).chain(img.w - 3..img.w) {
                assert_eq!(img.at(x, y), white, "{scenario} at ({x}, {y})");
            }
        }
        for x in 0..img.w {
            for y in (0..3).chain(img.h - 3..img.h) {
                assert_eq!(img.at(x, y), white, "{scenario} at ({x}, {y})");
            }
        }
    }
}

#[test]
fn profile_flags_points_outside_the_altitude_band() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // christmas-3 checks the band at the nodes only, so segments may leave it.
    ok(&nmopso(
        dir,
        &["plan", "christmas-3", "--quiet", "--out", "c3.json"],
    ));
    let front: Value =
        serde_json::from_slice(&std::fs::read(dir.join("c3.json")).unwrap()).unwrap();
    let (lo, hi) = (
        front["problem"]["altitude_min"].as_f64().unwrap(),
        front["problem"]["altitude_max"].as_f64().unwrap(),
    );
    let sols = front["solutions"].as_array().unwrap();
    let f = |s: &Value, k: &str| s[k].as_f64().unwrap();
    let find = |pred: &dyn Fn(&Value) -> bool| sols.iter().position(pred);
    let below = find(&|s| f(s, "min_clearance") < lo - 1e-3).expect("a path below the band");
    let above = find(&|s| f(s, "max_agl") > hi + 1e-3).expect("a path above the band");
    let within = find(&|s| f(s, "min_clearance") >= lo && f(s, "max_agl") <= hi)
        .expect("a path in the band");
    let svg = |k: usize| {
        let out = format!("p{k}");
        ok(&nmopso(
            dir,
            &[
                "render",
                "c3.json",
                "--svg",
                "--quiet",
                "--out-dir",
                &out,
                "--pick",
                &format!("index:{k}"),
            ],
        ));
        std::fs::read_to_string(dir.join(out).join("christmas-3-profile.svg")).unwrap()
    };
    let magenta = "#E600B4";
    let s = svg(below);
    let low = f(&sols[below], "min_clearance");
    let label = format!("lowest point: {low:.1} m above ground, below the band ({lo} m)");
    assert!(svg_texts(&s).contains(&label), "{:?}", svg_texts(&s));
    assert!(s.contains(magenta), "the flagged cross is magenta");
    let s = svg(above);
    let high = f(&sols[above], "max_agl");
    let label = format!("highest point: {high:.1} m above ground, above the band ({hi} m)");
    assert!(svg_texts(&s).contains(&label), "{:?}", svg_texts(&s));
    assert!(s.contains(magenta), "the flagged cross is magenta");
    let s = svg(within);
    assert!(!s.contains("the band ("), "nothing flagged in the band");
    assert!(!s.contains(magenta), "no magenta in the band");
}

#[test]
fn a_front_away_from_its_dem_names_the_paths_and_data_dir() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let dems = dir.join("dems");
    std::fs::create_dir(&dems).unwrap();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    std::fs::copy(data.join("ChrismasTerrain.tif"), dems.join("Island.tif")).unwrap();
    let scenario = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/christmas-1.json"),
    )
    .unwrap()
    .replace("ChrismasTerrain.tif", "Island.tif");
    std::fs::write(dems.join("island.json"), scenario).unwrap();
    ok(&nmopso(
        dir,
        &[
            "plan",
            "dems/island.json",
            "--particles",
            "10",
            "--iterations",
            "3",
            "--quiet",
            "--out",
            "dems/island.front.json",
        ],
    ));
    let away = dir.join("away");
    std::fs::create_dir(&away).unwrap();
    std::fs::copy(dems.join("island.front.json"), away.join("f.json")).unwrap();
    let out = nmopso(&away, &["render", "f.json"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    for needle in [
        "f.json",
        "problem.terrain",
        "Island.tif",
        "./Island.tif",
        "./data/Island.tif",
        "--data-dir",
        "NMOPSO_DATA_DIR",
    ] {
        assert!(err.contains(needle), "{needle} in {err}");
    }
    assert_eq!(std::fs::read_dir(&away).unwrap().count(), 1, "no picture");
    ok(&nmopso(
        &away,
        &["render", "f.json", "--quiet", "--data-dir", "../dems"],
    ));
    assert!(away.join("christmas-1-top.png").exists());
}
