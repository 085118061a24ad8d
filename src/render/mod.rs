//! Pictures of a front, drawn with `plotters`: the top view of the paper's
//! figures (shaded terrain, threats and no-fly zones with their danger
//! zones, every Pareto
//! path thin and the picked one bold, start and goal, a colour bar), the side
//! profile of the picked path (its altitude, the ground under it and the
//! altitude band), the Pareto front as a scatter matrix of F1..F4, and a 3D
//! view of the paths over the shaded terrain (`view3d.rs`).
//!
//! Each figure draws on any plotters backend; PNGs are drawn into a memory
//! bitmap and encoded with `png`, SVGs into a string, and both are written
//! together with [`write_all_atomic`], so a failure leaves no picture. Text uses
//! the DejaVu Sans font embedded from `assets/fonts` (licence beside it).

use crate::front::{FrontFile, check_writable, write_all_atomic};
use crate::problem::{Frame, Objectives, Terrain};
use crate::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use top::top_view;

pub mod review;
mod spans;
mod top;
mod view3d;
pub use view3d::{
    CAMERA_BEARING_DEG, CAMERA_ELEVATION_DEG, GOAL_COLOUR, MESH_QUADS, MESH_QUADS_SVG,
    PATH_PIECE_BUDGET, START_COLOUR, VIEW3D_SIZE,
};

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Width of the top view's map area, pixels.
pub const TOP_MAP_WIDTH: u32 = 800;
/// Side profile size, pixels.
pub const PROFILE_SIZE: (u32, u32) = (1000, 500);
/// Scatter matrix size, pixels.
pub const PARETO_SIZE: (u32, u32) = (1000, 1000);
/// Right margin of each scatter panel, pixels: half the widest tick label.
const PARETO_RIGHT_MARGIN: u32 = 28;
/// Top view: left (labels), right (colour bar), top (caption), bottom (labels) margins.
const TOP_MARGINS: (u32, u32, u32, u32) = (80, 150, 50, 60);

/// Where on the colour ramp flat ground sits.
const FLAT_SHADE: f64 = 0.3;

pub(super) type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Height colour ramp: green lowlands through brown to white peaks; `t` in [0, 1].
pub fn terrain_rgb(t: f64) -> [f64; 3] {
    const STOPS: [(f64, [f64; 3]); 4] = [
        (0.0, [0.20, 0.45, 0.20]),
        (0.4, [0.55, 0.65, 0.30]),
        (0.75, [0.55, 0.40, 0.25]),
        (1.0, [0.95, 0.95, 0.95]),
    ];
    let t = t.clamp(0.0, 1.0);
    for w in STOPS.windows(2) {
        let ((t0, c0), (t1, c1)) = (w[0], w[1]);
        if t <= t1 {
            let u = (t - t0) / (t1 - t0);
            return std::array::from_fn(|i| c0[i] + u * (c1[i] - c0[i]));
        }
    }
    STOPS[3].1
}

fn rgb(c: [f64; 3], factor: f64) -> RGBColor {
    let ch = |v: f64| ((v * factor).clamp(0.0, 1.0) * 255.0).round() as u8;
    RGBColor(ch(c[0]), ch(c[1]), ch(c[2]))
}

/// The height range the colour ramp spans (never empty).
pub fn height_range(terrain: &Terrain) -> (f64, f64) {
    match terrain {
        Terrain::Dem(dem) => {
            let lo = dem.min_height().max(0.0);
            (lo, dem.max_height().max(lo + 1.0))
        }
        Terrain::Raster(r) => {
            let lo = r.min_height().max(0.0);
            (lo, r.max_height().max(lo + 1.0))
        }
        Terrain::Flat(h) => (*h - 1.0, *h + 1.0),
    }
}

/// Metres per frame unit along x and y: a DEM's pixel size (`grid`), 1 for
/// the metric frames.
pub fn frame_scale(terrain: &Terrain) -> [f64; 2] {
    match terrain {
        Terrain::Dem(dem) => dem.pixel_scale(),
        Terrain::Raster(_) | Terrain::Flat(_) => [1.0, 1.0],
    }
}

/// What every figure needs.
pub struct Scene<'a> {
    pub front: &'a FrontFile,
    pub terrain: &'a Terrain,
    pub picked: usize,
}

impl Scene<'_> {
    fn scale(&self) -> [f64; 2] {
        frame_scale(self.terrain)
    }

    fn grid(&self) -> bool {
        self.front.problem.frame == Frame::Grid
    }

    /// The plotted y of a frame y: grid rows grow southwards, so they are
    /// negated to put north up (labels show the row number).
    fn vy(&self, y: f64) -> f64 {
        if self.grid() { -y } else { y }
    }

    /// Size of the top view: the map area is [`TOP_MAP_WIDTH`] wide and as
    /// high as the map's true aspect ratio makes it (clamped to 300..=1200).
    pub fn top_size(&self) -> (u32, u32) {
        let [[x0, x1], [y0, y1]] = self.front.problem.map;
        let [sx, sy] = self.scale();
        let ratio = ((y1 - y0) * sy) / ((x1 - x0) * sx);
        let h = (f64::from(TOP_MAP_WIDTH) * ratio)
            .round()
            .clamp(300.0, 1200.0) as u32;
        let (l, r, t, b) = TOP_MARGINS;
        (TOP_MAP_WIDTH + l + r, h + t + b)
    }
}

/// The side profile of the picked path: the ground under the whole
/// polyline as (distance along the path in metres, ground height) steps,
/// one per DEM cell each segment crosses (the cells the terrain check
/// uses), the waypoints' distances, and the path's lowest and highest
/// points above ground as (distance, altitude, height above ground).
pub(super) struct ProfileData {
    pub(super) ground: Vec<(f64, f64)>,
    pub(super) at: Vec<f64>,
    lowest: Option<(f64, f64, f64)>,
    highest: Option<(f64, f64, f64)>,
}

pub(super) fn profile_data(s: &Scene) -> ProfileData {
    let sol = &s.front.solutions[s.picked];
    let w = &sol.waypoints;
    let [sx, sy] = s.scale();
    let horizontal = |a: [f64; 3], b: [f64; 3]| ((b[0] - a[0]) * sx).hypot((b[1] - a[1]) * sy);
    let mut ground = Vec::new();
    let mut at = vec![0.0];
    let mut d = 0.0;
    for pair in w.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let len = horizontal(a, b);
        for step in s.terrain.ground_under(a, b) {
            ground.push((d + step.ta * len, step.ground));
            ground.push((d + step.tb * len, step.ground));
        }
        d += len;
        at.push(d);
    }
    // The extremes as the front file records them, measured along the path.
    let place = |rec: &crate::front::PointRecord, agl: f64| {
        let (a, start) = (*w.get(rec.segment)?, *at.get(rec.segment)?);
        Some((start + horizontal(a, rec.point), rec.point[2], agl))
    };
    let (lowest, highest) = match sol.clearance() {
        Some((min, low, max, high)) => (place(&low, min), place(&high, max)),
        None => (None, None),
    };
    ProfileData {
        ground,
        at,
        lowest,
        highest,
    }
}

/// The colour of a point of the profile outside the altitude band.
pub const OUT_OF_BAND_COLOUR: RGBColor = RGBColor(230, 0, 180);
/// Heights above ground within this of the band's floor or ceiling count
/// as in the band (the front file keeps about 16 digits).
const BAND_SLACK: f64 = 1e-6;

/// The side profile's chart: distance along the path against altitude.
pub(super) type ProfileChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The side profile of the picked path: the altitude band over the ground
/// under it, the path's altitude, and its lowest point above ground.
fn profile<DB: DrawingBackend>(
    s: &Scene,
    root: &DrawingArea<DB, Shift>,
    _cell: u32,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let p = &s.front.problem;
    let sol = &s.front.solutions[s.picked];
    let ProfileData {
        ground,
        at,
        lowest,
        highest,
    } = profile_data(s);
    let alt: Vec<(f64, f64)> = at
        .iter()
        .zip(&sol.waypoints)
        .map(|(&d, w)| (d, w[2]))
        .collect();
    let length = at.last().copied().unwrap_or(1.0).max(1e-9);
    let (g_min, top) = profile_heights(p.altitude_max, &ground, &alt);
    let o = &sol.objectives;
    let caption = format!(
        "{}: side profile of path #{} ({})",
        s.front.scenario,
        s.picked,
        crate::objective::describe(o, ", ")
    );
    let mut chart = profile_chart(root, &caption, length, (g_min, top))?;
    draw_band_and_ground(&mut chart, s, ground, g_min)?;
    draw_path_altitude(&mut chart, alt)?;
    draw_extremes(
        &mut chart,
        (p.altitude_min, p.altitude_max),
        lowest,
        highest,
    )?;
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()
}

/// The profile's altitude range: from the lowest ground (or sea level) to
/// the band's top or the highest waypoint, whichever is higher, plus 8 %.
pub(super) fn profile_heights(
    altitude_max: f64,
    ground: &[(f64, f64)],
    alt: &[(f64, f64)],
) -> (f64, f64) {
    let g_min = ground
        .iter()
        .map(|g| g.1)
        .fold(f64::INFINITY, f64::min)
        .min(0.0);
    let top = ground
        .iter()
        .map(|g| g.1 + altitude_max)
        .chain(alt.iter().map(|a| a.1))
        .fold(f64::NEG_INFINITY, f64::max);
    (g_min, top + 0.08 * (top - g_min))
}

/// The profile's caption (the path and its objectives) and axes, over
/// `0..length` and the altitudes `g_min..top`.
pub(super) fn profile_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    caption: &str,
    length: f64,
    (g_min, top): (f64, f64),
) -> std::result::Result<ProfileChart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..length, g_min..top)?;
    chart
        .configure_mesh()
        .x_desc("distance along the path (m)")
        .y_desc("altitude above sea level (m)")
        .label_style(("sans-serif", 13))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    Ok(chart)
}

/// The altitude band above the `ground` and the ground itself down to
/// `g_min`, each with its legend entry.
pub(super) fn draw_band_and_ground<DB: DrawingBackend>(
    chart: &mut ProfileChart<'_, DB>,
    s: &Scene,
    ground: Vec<(f64, f64)>,
    g_min: f64,
) -> DrawResult<DB> {
    let p = &s.front.problem;
    let band: Vec<(f64, f64)> = ground
        .iter()
        .map(|g| (g.0, g.1 + p.altitude_max))
        .chain(ground.iter().rev().map(|g| (g.0, g.1 + p.altitude_min)))
        .collect();
    let sky = RGBColor(120, 170, 255);
    chart
        .draw_series([Polygon::new(band, sky.mix(0.3))])?
        .label(format!(
            "altitude band {}..{} m above ground",
            p.altitude_min, p.altitude_max
        ))
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], sky.mix(0.4).filled()));
    let brown = RGBColor(140, 100, 60);
    chart
        .draw_series(AreaSeries::new(ground, g_min, brown.mix(0.7)).border_style(brown))?
        .label("ground")
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], brown.filled()));
    Ok(())
}

/// The path's altitude `alt` at its waypoints, with its legend entry.
fn draw_path_altitude<DB: DrawingBackend>(
    chart: &mut ProfileChart<'_, DB>,
    alt: Vec<(f64, f64)>,
) -> DrawResult<DB> {
    let blue = RGBColor(20, 60, 230);
    chart
        .draw_series(LineSeries::new(alt.clone(), blue.stroke_width(3)))?
        .label("path altitude")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], blue.stroke_width(3)));
    chart.draw_series(alt.into_iter().map(|c| Circle::new(c, 4, blue.filled())))?;
    Ok(())
}

/// A cross at the path's `lowest` point above ground (distance, altitude,
/// height above ground), red in the altitude band `(floor, ceiling)` and
/// [`OUT_OF_BAND_COLOUR`] with "below the band" under its floor; and one
/// at its `highest` point when that is above the ceiling. Each has its
/// legend entry.
fn draw_extremes<DB: DrawingBackend>(
    chart: &mut ProfileChart<'_, DB>,
    (floor, ceiling): (f64, f64),
    lowest: Option<(f64, f64, f64)>,
    highest: Option<(f64, f64, f64)>,
) -> DrawResult<DB> {
    let mut mark = |(d, z): (f64, f64), colour: RGBColor, label: String| {
        chart
            .draw_series([Cross::new((d, z), 7, colour.stroke_width(3))])
            .map(|series| {
                series
                    .label(label)
                    .legend(move |(x, y)| Cross::new((x + 8, y), 5, colour.stroke_width(2)));
            })
    };
    if let Some((d, z, agl)) = lowest {
        if agl < floor - BAND_SLACK {
            let label =
                format!("lowest point: {agl:.1} m above ground, below the band ({floor} m)");
            mark((d, z), OUT_OF_BAND_COLOUR, label)?;
        } else {
            mark(
                (d, z),
                RGBColor(210, 30, 30),
                format!("lowest point: {agl:.1} m above ground"),
            )?;
        }
    }
    if let Some((d, z, agl)) = highest
        && agl > ceiling + BAND_SLACK
    {
        let label = format!("highest point: {agl:.1} m above ground, above the band ({ceiling} m)");
        mark((d, z), OUT_OF_BAND_COLOUR, label)?;
    }
    Ok(())
}

/// An axis range around `lo..hi` with a margin, never empty.
fn padded(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let pad = if hi > lo {
        0.06 * (hi - lo)
    } else {
        0.05 * lo.abs().max(1e-3)
    };
    (lo - pad)..(hi + pad)
}

fn pareto<DB: DrawingBackend>(
    s: &Scene,
    root: &DrawingArea<DB, Shift>,
    _cell: u32,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.draw_text(
        &format!(
            "{}: Pareto front, {} solutions (picked #{} in red)",
            s.front.scenario,
            s.front.solutions.len(),
            s.picked
        ),
        &("sans-serif", 20).into_text_style(&title),
        (20, 10),
    )?;
    let costs: Vec<Objectives> = s.front.solutions.iter().map(|x| x.objectives).collect();
    let m = costs.first().map_or(crate::objective::PAPER, |c| c.len());
    let names = crate::objective::labels(m);
    let range = |i: usize| {
        let lo = costs.iter().map(|c| c[i]).fold(f64::INFINITY, f64::min);
        let hi = costs.iter().map(|c| c[i]).fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let panels = body.split_evenly((m, m));
    for (k, panel) in panels.iter().enumerate() {
        let (row, col) = (k / m, k % m);
        if row == col {
            let (lo, hi) = range(row);
            panel.draw_text(
                &names[row],
                &("sans-serif", 18).into_text_style(panel),
                (40, 90),
            )?;
            panel.draw_text(
                &format!("{lo:.4} .. {hi:.4}"),
                &("sans-serif", 13).into_text_style(panel),
                (40, 120),
            )?;
            continue;
        }
        let ((xl, xh), (yl, yh)) = (range(col), range(row));
        // Room on the right for half the last x tick label, which is
        // centred on its tick and may sit at the axis' end.
        let mut chart = ChartBuilder::on(panel)
            .margin(6)
            .margin_right(PARETO_RIGHT_MARGIN)
            .x_label_area_size(28)
            .y_label_area_size(48)
            .build_cartesian_2d(padded(xl, xh), padded(yl, yh))?;
        chart
            .configure_mesh()
            .x_labels(4)
            .y_labels(4)
            .x_desc(&names[col])
            .y_desc(&names[row])
            .label_style(("sans-serif", 10))
            .axis_desc_style(("sans-serif", 11))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        chart.draw_series(
            costs
                .iter()
                .map(|c| Circle::new((c[col], c[row]), 3, RGBColor(60, 60, 60).filled())),
        )?;
        let c = costs[s.picked];
        chart.draw_series([Circle::new((c[col], c[row]), 6, RED.filled())])?;
    }
    root.present()
}

/// A figure: its file stem suffix, its size, its drawing.
#[derive(Clone, Copy)]
pub enum Figure {
    Top,
    Profile,
    Pareto,
    /// The 3D view over the shaded terrain.
    View3d,
}

impl Figure {
    pub const ALL: [Figure; 4] = [Figure::Top, Figure::Profile, Figure::Pareto, Figure::View3d];

    pub fn suffix(self) -> &'static str {
        match self {
            Figure::Top => "top",
            Figure::Profile => "profile",
            Figure::Pareto => "pareto",
            Figure::View3d => "3d",
        }
    }

    pub fn size(self, s: &Scene) -> (u32, u32) {
        match self {
            Figure::Top => s.top_size(),
            Figure::Profile => PROFILE_SIZE,
            Figure::Pareto => PARETO_SIZE,
            Figure::View3d => view3d::view3d_size(s),
        }
    }

    /// Draw on `root`; `cell` is the terrain's raster step in pixels.
    fn draw<DB: DrawingBackend>(
        self,
        s: &Scene,
        root: &DrawingArea<DB, Shift>,
        cell: u32,
    ) -> DrawResult<DB> {
        match self {
            Figure::Top => top_view(s, root, cell),
            Figure::Profile => profile(s, root, cell),
            Figure::Pareto => pareto(s, root, cell),
            Figure::View3d => view3d::view3d(s, root, cell),
        }
    }
}

pub(super) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a font embedded at build time; a failure here would
        // show as missing text, never as a crash.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

pub(super) fn draw_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(format!("cannot draw: {e}")),
    }
}

/// The figure as PNG bytes.
pub fn png(figure: Figure, s: &Scene, path: &Path) -> Result<Vec<u8>> {
    register_font();
    let (w, h) = figure.size(s);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        figure.draw(s, &root, 1).map_err(|e| draw_error(path, e))?;
    }
    encode_png(&rgb, (w, h), path)
}

/// `rgb` (8-bit RGB rows of `w` x `h` pixels) as PNG bytes.
pub(super) fn encode_png(rgb: &[u8], (w, h): (u32, u32), path: &Path) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| draw_error(path, e))?;
        writer
            .write_image_data(rgb)
            .map_err(|e| draw_error(path, e))?;
    }
    Ok(out)
}

/// The figure as an SVG document (terrain drawn in 8-pixel cells to keep it small).
pub fn svg(figure: Figure, s: &Scene, path: &Path) -> Result<String> {
    register_font();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, figure.size(s)).into_drawing_area();
        figure.draw(s, &root, 8).map_err(|e| draw_error(path, e))?;
    }
    Ok(out)
}

/// Write every figure of `s` into `dir` (created if missing) as
/// `<scenario>-<figure>.png` (and `.svg` with `svg`); returns the files
/// written. Every target is checked before anything is drawn.
pub fn render_all(s: &Scene, dir: &Path, with_svg: bool) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let exts: &[&str] = if with_svg { &["png", "svg"] } else { &["png"] };
    let mut targets = Vec::new();
    for f in Figure::ALL {
        for ext in exts {
            let path = dir.join(format!("{}-{}.{ext}", s.front.scenario, f.suffix()));
            check_writable(&path)?;
            targets.push((f, *ext, path));
        }
    }
    // Draw everything, then write all pictures or none.
    let mut pictures = Vec::with_capacity(targets.len());
    for (f, ext, path) in &targets {
        let bytes = if *ext == "png" {
            png(*f, s, path)?
        } else {
            svg(*f, s, path)?.into_bytes()
        };
        pictures.push((path.as_path(), bytes));
    }
    let outputs: Vec<(&Path, &[u8])> = pictures.iter().map(|(p, b)| (*p, b.as_slice())).collect();
    write_all_atomic(&outputs)?;
    Ok(targets.into_iter().map(|t| t.2).collect())
}
