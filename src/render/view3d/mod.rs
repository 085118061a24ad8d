//! The 3D view of a front, like the paper's "3D view of the paths generated
//! by the NMOPSO": the terrain as a shaded surface coloured by height, the
//! threats (and no-fly zones) as translucent vertical cylinders (prisms),
//! every Pareto path as a thin 3D polyline and the picked one bold with its
//! ground track, start and goal marked, the axes labelled in the
//! scenario's units.
//!
//! The scene is projected orthographically from a fixed camera (south-west,
//! [`CAMERA_BEARING_DEG`], [`CAMERA_ELEVATION_DEG`] above the horizon) and
//! drawn with the painter's algorithm: every face and line piece is sorted
//! by its distance to the camera and drawn farthest first, so nearer faces
//! hide farther ones. The work is bounded whatever the input: the terrain
//! is a mesh of at most [`MESH_QUADS`] x [`MESH_QUADS`] quads (fewer in
//! SVG), path segments are cut into at most [`PATH_PIECE_BUDGET`] pieces in
//! all, and cylinders and zone walls get coarser as they get more numerous.

use super::{DrawResult, Scene, height_range};
use camera::{Camera, Mesh, Shape, World, dot, round_px};
use overlay::{axes, back_walls, markers, panel};
use plotters::coord::Shift;
use plotters::prelude::*;
use prims::{path_prims, terrain_prims, threat_prims, zone_prims};

mod camera;
mod overlay;
mod prims;

/// Size of the 3D view, pixels.
pub const VIEW3D_SIZE: (u32, u32) = (1200, 900);
/// Compass bearing from the scene to the camera, degrees clockwise from
/// north: the camera is to the south-west, as in MATLAB's default view.
pub const CAMERA_BEARING_DEG: f64 = 215.0;
/// Camera elevation above the horizon, degrees.
pub const CAMERA_ELEVATION_DEG: f64 = 30.0;
/// Most quads along the terrain mesh's longer side (PNG).
pub const MESH_QUADS: usize = 80;
/// Most quads along the longer side in SVG, to keep the file small.
pub const MESH_QUADS_SVG: usize = 56;
/// Most pieces all path segments are cut into for the depth sort.
pub const PATH_PIECE_BUDGET: usize = 200_000;
/// The relief (ground and paths) is exaggerated until it is about this
/// fraction of the map's longer side, by a round factor, never below 1.
const RELIEF_TARGET: f64 = 0.3;
/// Width of the panel right of the scene (colour bar, legend).
const PANEL_WIDTH: u32 = 190;
/// Height of the title band.
const TITLE_HEIGHT: u32 = 64;

const PICKED: RGBColor = RGBColor(20, 60, 230);
const OTHERS: RGBColor = RGBColor(25, 25, 25);
const THREAT: RGBColor = RGBColor(220, 30, 30);
const ZONE: RGBColor = RGBColor(120, 40, 160);
const SEA: RGBColor = RGBColor(170, 200, 230);
/// Start and goal markers, the top view's colours.
pub const START_COLOUR: RGBColor = RGBColor(0, 255, 0);
pub const GOAL_COLOUR: RGBColor = RGBColor(255, 0, 255);

/// The largest of 1, 1.5, 2, 3, 4, 5, 6, 8 times a power of ten not above
/// `target`; 1 below 1.
fn round_factor(target: f64) -> f64 {
    if !(target.is_finite() && target > 1.0) {
        return 1.0;
    }
    let target = target.min(1e6);
    let mag = 10f64.powf(target.log10().floor());
    [8.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.5, 1.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&f| f <= target * (1.0 + 1e-12))
        .unwrap_or(mag)
        .max(1.0)
}

/// About `count` round tick values in `lo..=hi`.
fn ticks(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return if lo.is_finite() { vec![lo] } else { Vec::new() };
    }
    let raw = (hi - lo) / count as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil();
    (0..=2 * count + 2)
        .map(|k| (first + k as f64) * step)
        .filter(|&v| v <= hi + 1e-9 * step)
        .collect()
}

fn tick_label(v: f64) -> String {
    let v = if v.abs() < 1e-9 { 0.0 } else { v };
    if v.fract().abs() < 1e-9 || v.abs() >= 1000.0 {
        return format!("{v:.0}");
    }
    // Six decimals at most, trailing zeros dropped (0.30000000000000004 is 0.3).
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// About as many ticks in `lo..=hi` as fit on an axis `pixels` long, one
/// per `room` pixels, at most `count`; none on an axis too short for two.
fn axis_ticks(lo: f64, hi: f64, count: usize, pixels: f64, room: f64) -> Vec<f64> {
    let fit = (pixels / room).floor();
    if fit.is_nan() || fit < 2.0 {
        return Vec::new();
    }
    ticks(lo, hi, count.min(fit as usize))
}

/// Push `p` outwards from the centroid of `pts` by `by` pixels (hides the
/// hairline seams between neighbouring faces), rounded to pixels.
fn grown(pts: &[(f64, f64)], by: f64) -> Vec<(i32, i32)> {
    let n = pts.len() as f64;
    let c = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    pts.iter()
        .map(|&(x, y)| {
            let (dx, dy) = (x - c.0, y - c.1);
            let d = dx.hypot(dy);
            let f = if d > 1e-9 { (d + by) / d } else { 1.0 };
            (round_px(c.0 + dx * f), round_px(c.1 + dy * f))
        })
        .collect()
}

/// The hillshade factor of a face with (unnormalised) normal `n`, lit from
/// the north-west as the top view is.
fn light_factor(n: [f64; 3]) -> f64 {
    let light = [-1.0, 1.0, 1.4];
    let norm = |v: [f64; 3]| dot(v, v).sqrt();
    let (nn, nl) = (norm(n), norm(light));
    if nn <= 0.0 || !nn.is_finite() {
        return 1.0;
    }
    let n = if n[2] < 0.0 { [-n[0], -n[1], -n[2]] } else { n };
    let cos = dot(n, light) / (nn * nl);
    let flat = light[2] / nl;
    (0.35 + 0.65 * cos / flat).clamp(0.3, 1.2)
}

/// Everything the drawing needs, computed once.
struct Layout {
    world: World,
    cam: Camera,
    mesh: Mesh,
    top: f64,
    /// The scene's extent on screen before the fit (x, y), never zero.
    span: (f64, f64),
    colour_range: (f64, f64),
}

/// The scene's margins inside the picture: left (height labels), top
/// (below the title), right (before the panel), bottom (axis labels).
const SCENE_MARGINS: (f64, f64, f64, f64) = (95.0, 35.0, 40.0, 75.0);
/// Lowest and highest picture height: room for the panel, and a bound.
const HEIGHT_RANGE: (f64, f64) = (640.0, 1100.0);

/// The picture's size: [`VIEW3D_SIZE`]'s width, and as high as the scene
/// fitted to that width needs (within 640..=1100 pixels).
pub fn view3d_size(s: &Scene) -> (u32, u32) {
    let (w, h) = VIEW3D_SIZE;
    let l = layout(s, 1, (w, h));
    let (l_, t, r, b) = SCENE_MARGINS;
    let width = f64::from(w - PANEL_WIDTH) - l_ - r;
    let (sx, sy) = l.span;
    let needed = width / sx * sy + f64::from(TITLE_HEIGHT) + t + b;
    let height = if needed.is_finite() {
        needed.clamp(HEIGHT_RANGE.0, HEIGHT_RANGE.1)
    } else {
        f64::from(h)
    };
    (w, height.round() as u32)
}

/// Where the scene sits in a picture of `w` by `h` pixels, and the mesh
/// it is drawn with (`cell` > 1, SVG: coarser).
fn layout(s: &Scene, cell: u32, (w, h): (u32, u32)) -> Layout {
    let p = &s.front.problem;
    let mut world = World {
        x: p.map[0],
        y: p.map[1],
        scale: super::frame_scale(s.terrain),
        grid: s.grid(),
        floor: 0.0,
        exaggeration: 1.0,
    };
    let extent = world.extent();
    let quads = if cell > 1 { MESH_QUADS_SVG } else { MESH_QUADS };
    let mesh = Mesh::new(s, extent, quads);
    // The box from the PNG's mesh whatever is drawn, so PNG and SVG agree.
    let ground = if quads == MESH_QUADS {
        mesh.range()
    } else {
        Mesh::new(s, extent, MESH_QUADS).range()
    };
    let (lo, hi) = altitude_span(s, ground);
    let (exaggeration, top) = vertical_scale(extent, lo, hi);
    world.floor = lo;
    world.exaggeration = exaggeration;
    let corners = fit_points(s, &world, top);
    let mut cam = Camera::new();
    let (ml, mt, mr, mb) = SCENE_MARGINS;
    let span = cam.fit(
        &corners,
        (
            ml,
            f64::from(TITLE_HEIGHT) + mt,
            f64::from(w - PANEL_WIDTH) - mr,
            f64::from(h) - mb,
        ),
    );
    Layout {
        world,
        cam,
        mesh,
        top,
        span,
        colour_range: height_range(s.terrain),
    }
}

/// The altitudes the box spans: the `ground`'s range, the paths', start's
/// and goal's (0..1 if none is finite).
fn altitude_span(s: &Scene, (g_lo, g_hi): (f64, f64)) -> (f64, f64) {
    let p = &s.front.problem;
    let (mut lo, mut hi) = (g_lo, g_hi);
    for z in s
        .front
        .solutions
        .iter()
        .flat_map(|sol| sol.waypoints.iter().map(|w| w[2]))
        .chain([p.start[2], p.goal[2]])
    {
        lo = lo.min(z);
        hi = hi.max(z);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (0.0, 1.0);
    }
    (lo, hi)
}

/// The vertical exaggeration that gives altitudes `lo..hi` over a map of
/// `extent` about [`RELIEF_TARGET`] of its length, and the box's top.
fn vertical_scale(extent: [f64; 2], lo: f64, hi: f64) -> (f64, f64) {
    let long = extent[0].max(extent[1]);
    let relief = hi - lo;
    let exaggeration = if relief > 1e-9 * long.max(1.0) {
        round_factor(RELIEF_TARGET * long / relief)
    } else {
        1.0
    };
    // Headroom above the highest path, and never an empty height axis.
    let top = hi + (0.05 * relief).max(0.02 * long / exaggeration).max(1e-6);
    (exaggeration, top)
}

/// The scene points the camera must fit in the picture: the box up to
/// `top`, and the threat cylinders (which may stand out of the map).
fn fit_points(s: &Scene, world: &World, top: f64) -> Vec<[f64; 3]> {
    let p = &s.front.problem;
    let (lo, scale) = (world.floor, world.scale);
    let ztop = (top - lo) * world.exaggeration;
    let [ew, en] = world.extent();
    let mut corners: Vec<[f64; 3]> = [0.0, ew]
        .into_iter()
        .flat_map(|e| [0.0, en].into_iter().map(move |n| (e, n)))
        .flat_map(|(e, n)| [[e, n, 0.0], [e, n, ztop]])
        .collect();
    for t in &p.threats {
        let c = world.point(t.x, t.y, lo);
        let (rx, ry) = (t.radius * scale[0], t.radius * scale[1]);
        for (dx, dy) in [(rx, 0.0), (-rx, 0.0), (0.0, ry), (0.0, -ry)] {
            corners.push([c[0] + dx, c[1] + dy, 0.0]);
            corners.push([c[0] + dx, c[1] + dy, ztop]);
        }
    }
    corners
}

/// The 3D view of the scene; `cell` > 1 (SVG) draws a coarser mesh.
pub(super) fn view3d<DB: DrawingBackend>(
    s: &Scene,
    root: &DrawingArea<DB, Shift>,
    cell: u32,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let l = layout(s, cell, root.dim_in_pixel());
    let title = ("sans-serif", 22).into_font().color(&BLACK);
    root.draw_text(
        &format!(
            "{}: 3D view, {} Pareto path{}, picked #{} (bold)",
            s.front.scenario,
            s.front.solutions.len(),
            if s.front.solutions.len() == 1 {
                ""
            } else {
                "s"
            },
            s.picked
        ),
        &title,
        (24, 14),
    )?;
    let exaggeration = if l.world.exaggeration > 1.0 {
        format!("heights exaggerated x{}", tick_label(l.world.exaggeration))
    } else {
        "heights to scale".to_string()
    };
    let units = if l.world.grid {
        let [sx, sy] = l.world.scale;
        format!(", DEM pixels of {} x {} m", tick_label(sx), tick_label(sy))
    } else {
        String::new()
    };
    root.draw_text(
        &format!(
            "viewed from the south-west, {CAMERA_ELEVATION_DEG:.0} degrees up; {exaggeration}{units}"
        ),
        &("sans-serif", 14).into_font().color(&RGBColor(70, 70, 70)),
        (24, 42),
    )?;
    back_walls(&l, root)?;
    let mut prims = Vec::new();
    terrain_prims(s, &l, &mut prims);
    threat_prims(s, &l, &mut prims);
    zone_prims(s, &l, &mut prims);
    path_prims(s, &l, &mut prims);
    // Farthest first; a stable sort keeps ties in the order pushed.
    prims.sort_by(|a, b| a.depth.total_cmp(&b.depth));
    for prim in prims {
        match prim.shape {
            Shape::Polygon(pts, c) => root.draw(&Polygon::new(pts, c.filled()))?,
            Shape::Line(pts, c, w) => root.draw(&PathElement::new(pts, c.stroke_width(w)))?,
            Shape::Dot(c, r, colour) => {
                root.draw(&Circle::new(c, r, colour.filled()))?;
                root.draw(&Circle::new(c, r, PICKED.stroke_width(1)))?;
            }
        }
    }
    axes(s, &l, root)?;
    markers(s, &l, root)?;
    panel(s, &l, root)?;
    root.present()
}
