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

use super::{DrawResult, FLAT_SHADE, Scene, height_range, rgb, terrain_rgb};
use crate::problem::Terrain;
use crate::zones::Zone;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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

/// Frame coordinates to the scene's metres: east and north from the map's
/// south-west corner, height above the floor times the exaggeration.
struct World {
    x: [f64; 2],
    y: [f64; 2],
    scale: [f64; 2],
    grid: bool,
    floor: f64,
    exaggeration: f64,
}

impl World {
    fn point(&self, x: f64, y: f64, z: f64) -> [f64; 3] {
        let e = (x - self.x[0]) * self.scale[0];
        // Grid rows grow southwards.
        let n = if self.grid {
            (self.y[1] - y) * self.scale[1]
        } else {
            (y - self.y[0]) * self.scale[1]
        };
        [e, n, (z - self.floor) * self.exaggeration]
    }

    /// Map extent east and north, metres (never zero).
    fn extent(&self) -> [f64; 2] {
        [
            ((self.x[1] - self.x[0]) * self.scale[0]).max(1e-9),
            ((self.y[1] - self.y[0]) * self.scale[1]).max(1e-9),
        ]
    }
}

/// The orthographic camera and the fit of the scene into the picture.
struct Camera {
    right: [f64; 3],
    up: [f64; 3],
    /// Unit vector from the scene towards the camera: larger dot = nearer.
    toward: [f64; 3],
    k: f64,
    origin: (f64, f64),
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Camera {
    fn new() -> Camera {
        let (b, e) = (
            CAMERA_BEARING_DEG.to_radians(),
            CAMERA_ELEVATION_DEG.to_radians(),
        );
        let toward = [b.sin() * e.cos(), b.cos() * e.cos(), e.sin()];
        let right = [-b.cos(), b.sin(), 0.0];
        // up = toward x right
        let up = [
            toward[1] * right[2] - toward[2] * right[1],
            toward[2] * right[0] - toward[0] * right[2],
            toward[0] * right[1] - toward[1] * right[0],
        ];
        Camera {
            right,
            up,
            toward,
            k: 1.0,
            origin: (0.0, 0.0),
        }
    }

    /// Screen position before the fit (y up).
    fn raw(&self, p: [f64; 3]) -> (f64, f64) {
        (dot(p, self.right), dot(p, self.up))
    }

    /// Scale and place the scene so that `points` fill `area` (left, top,
    /// right, bottom, pixels), centred; returns their extent before the fit.
    fn fit(&mut self, points: &[[f64; 3]], area: (f64, f64, f64, f64)) -> (f64, f64) {
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for &p in points {
            let (u, v) = self.raw(p);
            lo = (lo.0.min(u), lo.1.min(v));
            hi = (hi.0.max(u), hi.1.max(v));
        }
        let span = ((hi.0 - lo.0).max(1e-12), (hi.1 - lo.1).max(1e-12));
        let (l, t, r, b) = area;
        self.k = ((r - l) / span.0).min((b - t) / span.1);
        let centre = ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0);
        self.origin = (
            (l + r) / 2.0 - self.k * centre.0,
            (t + b) / 2.0 + self.k * centre.1,
        );
        span
    }

    fn px(&self, p: [f64; 3]) -> (f64, f64) {
        let (u, v) = self.raw(p);
        (self.origin.0 + self.k * u, self.origin.1 - self.k * v)
    }

    fn pixel(&self, p: [f64; 3]) -> (i32, i32) {
        let (x, y) = self.px(p);
        (round_px(x), round_px(y))
    }

    fn depth(&self, p: [f64; 3]) -> f64 {
        dot(p, self.toward)
    }
}

fn round_px(v: f64) -> i32 {
    v.round().clamp(-1e6, 1e6) as i32
}

/// What the painter draws.
enum Shape {
    Polygon(Vec<(i32, i32)>, RGBAColor),
    Line(Vec<(i32, i32)>, RGBAColor, u32),
    Dot((i32, i32), i32, RGBAColor),
}

struct Prim {
    depth: f64,
    shape: Shape,
}

/// The terrain mesh: `(nx + 1) x (ny + 1)` node heights (absolute metres).
struct Mesh {
    nx: usize,
    ny: usize,
    x: [f64; 2],
    y: [f64; 2],
    heights: Vec<f64>,
}

impl Mesh {
    /// Each node the mean of 3 x 3 ground samples a third of a quad apart,
    /// so the mesh does not alias the DEM.
    fn new(s: &Scene, extent: [f64; 2], quads: usize) -> Mesh {
        let [x, y] = s.front.problem.map;
        let long = extent[0].max(extent[1]);
        let count = |e: f64| ((quads as f64 * e / long).round() as usize).clamp(1, quads);
        let (nx, ny) = (count(extent[0]), count(extent[1]));
        let (dx, dy) = ((x[1] - x[0]) / nx as f64, (y[1] - y[0]) / ny as f64);
        let mut heights = Vec::with_capacity((nx + 1) * (ny + 1));
        for j in 0..=ny {
            for i in 0..=nx {
                let (cx, cy) = (x[0] + i as f64 * dx, y[0] + j as f64 * dy);
                let mut sum = 0.0;
                for a in [-1.0, 0.0, 1.0] {
                    for b in [-1.0, 0.0, 1.0] {
                        let px = (cx + a * dx / 3.0).clamp(x[0], x[1]);
                        let py = (cy + b * dy / 3.0).clamp(y[0], y[1]);
                        sum += s.terrain.height_at(px, py);
                    }
                }
                heights.push(sum / 9.0);
            }
        }
        Mesh {
            nx,
            ny,
            x,
            y,
            heights,
        }
    }

    fn node(&self, i: usize, j: usize) -> f64 {
        self.heights[j * (self.nx + 1) + i]
    }

    fn node_xy(&self, i: usize, j: usize) -> (f64, f64) {
        (
            self.x[0] + (self.x[1] - self.x[0]) * i as f64 / self.nx as f64,
            self.y[0] + (self.y[1] - self.y[0]) * j as f64 / self.ny as f64,
        )
    }

    /// The mesh's surface at frame `(x, y)`, bilinear (clamped to the map).
    fn height(&self, x: f64, y: f64) -> f64 {
        let fx = (x - self.x[0]) / (self.x[1] - self.x[0]) * self.nx as f64;
        let fy = (y - self.y[0]) / (self.y[1] - self.y[0]) * self.ny as f64;
        let fx = if fx.is_finite() {
            fx.clamp(0.0, self.nx as f64)
        } else {
            0.0
        };
        let fy = if fy.is_finite() {
            fy.clamp(0.0, self.ny as f64)
        } else {
            0.0
        };
        let (i, j) = (
            (fx as usize).min(self.nx - 1),
            (fy as usize).min(self.ny - 1),
        );
        let (a, b) = (fx - i as f64, fy - j as f64);
        (1.0 - b) * ((1.0 - a) * self.node(i, j) + a * self.node(i + 1, j))
            + b * ((1.0 - a) * self.node(i, j + 1) + a * self.node(i + 1, j + 1))
    }

    fn range(&self) -> (f64, f64) {
        self.heights
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &h| {
                (lo.min(h), hi.max(h))
            })
    }
}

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

fn layout(s: &Scene, cell: u32, (w, h): (u32, u32)) -> Layout {
    let p = &s.front.problem;
    let scale = super::frame_scale(s.terrain);
    let mut world = World {
        x: p.map[0],
        y: p.map[1],
        scale,
        grid: s.grid(),
        floor: 0.0,
        exaggeration: 1.0,
    };
    let extent = world.extent();
    let quads = if cell > 1 { MESH_QUADS_SVG } else { MESH_QUADS };
    let mesh = Mesh::new(s, extent, quads);
    // The box from the PNG's mesh whatever is drawn, so PNG and SVG agree.
    let (g_lo, g_hi) = if quads == MESH_QUADS {
        mesh.range()
    } else {
        Mesh::new(s, extent, MESH_QUADS).range()
    };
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
    let long = extent[0].max(extent[1]);
    let relief = hi - lo;
    let exaggeration = if relief > 1e-9 * long.max(1.0) {
        round_factor(RELIEF_TARGET * long / relief)
    } else {
        1.0
    };
    // Headroom above the highest path, and never an empty height axis.
    let top = hi + (0.05 * relief).max(0.02 * long / exaggeration).max(1e-6);
    world.floor = lo;
    world.exaggeration = exaggeration;
    let ztop = (top - lo) * exaggeration;
    let [ew, en] = extent;
    let mut corners: Vec<[f64; 3]> = [0.0, ew]
        .into_iter()
        .flat_map(|e| [0.0, en].into_iter().map(move |n| (e, n)))
        .flat_map(|(e, n)| [[e, n, 0.0], [e, n, ztop]])
        .collect();
    // Cylinders may stand out of the map.
    for t in &p.threats {
        let c = world.point(t.x, t.y, lo);
        let (rx, ry) = (t.radius * scale[0], t.radius * scale[1]);
        for (dx, dy) in [(rx, 0.0), (-rx, 0.0), (0.0, ry), (0.0, -ry)] {
            corners.push([c[0] + dx, c[1] + dy, 0.0]);
            corners.push([c[0] + dx, c[1] + dy, ztop]);
        }
    }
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

/// The colour of ground at `h` (absolute) lit by `factor`.
fn ground_colour(s: &Scene, h: f64, (lo, hi): (f64, f64), factor: f64) -> RGBColor {
    match s.terrain {
        Terrain::Flat(_) => rgb(terrain_rgb(FLAT_SHADE), factor),
        Terrain::Dem(_) | Terrain::Raster(_) if h <= 0.0 => SEA,
        Terrain::Dem(_) | Terrain::Raster(_) => rgb(terrain_rgb((h - lo) / (hi - lo)), factor),
    }
}

/// Terrain faces and the two walls of the block that face the camera.
fn terrain_prims(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    let m = &l.mesh;
    let node = |i: usize, j: usize| {
        let (x, y) = m.node_xy(i, j);
        l.world.point(x, y, m.node(i, j))
    };
    for j in 0..m.ny {
        for i in 0..m.nx {
            let q = [
                node(i, j),
                node(i + 1, j),
                node(i + 1, j + 1),
                node(i, j + 1),
            ];
            let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
            let (d1, d2) = (sub(q[2], q[0]), sub(q[3], q[1]));
            let n = [
                d1[1] * d2[2] - d1[2] * d2[1],
                d1[2] * d2[0] - d1[0] * d2[2],
                d1[0] * d2[1] - d1[1] * d2[0],
            ];
            let h =
                (m.node(i, j) + m.node(i + 1, j) + m.node(i + 1, j + 1) + m.node(i, j + 1)) / 4.0;
            let colour = ground_colour(s, h, l.colour_range, light_factor(n));
            let centre = std::array::from_fn(|k| q.iter().map(|p| p[k]).sum::<f64>() / 4.0);
            let pts: Vec<(f64, f64)> = q.iter().map(|&p| l.cam.px(p)).collect();
            out.push(Prim {
                depth: l.cam.depth(centre),
                shape: Shape::Polygon(grown(&pts, 0.6), colour.to_rgba()),
            });
        }
    }
    // The block's sides on the camera's side: the map's edges where the
    // outward normal points towards the camera.
    let wall = RGBColor(150, 130, 105);
    let mut side = |ends: [(usize, usize); 2], outward: [f64; 3]| {
        let facing = dot(outward, l.cam.toward);
        if facing <= 0.0 {
            return;
        }
        let [(i0, j0), (i1, j1)] = ends;
        let steps = (i1.abs_diff(i0)).max(j1.abs_diff(j0));
        for k in 0..steps {
            let at = |k: usize| {
                let f = |a: usize, b: usize| {
                    if b >= a { a + k } else { a - k }
                };
                (
                    if i0 == i1 { i0 } else { f(i0, i1) },
                    if j0 == j1 { j0 } else { f(j0, j1) },
                )
            };
            let (a, b) = (at(k), at(k + 1));
            let (pa, pb) = (node(a.0, a.1), node(b.0, b.1));
            let q = [pa, pb, [pb[0], pb[1], 0.0], [pa[0], pa[1], 0.0]];
            let centre = std::array::from_fn(|c| q.iter().map(|p| p[c]).sum::<f64>() / 4.0);
            let pts: Vec<(f64, f64)> = q.iter().map(|&p| l.cam.px(p)).collect();
            out.push(Prim {
                depth: l.cam.depth(centre),
                shape: Shape::Polygon(
                    grown(&pts, 0.6),
                    rgb(
                        [
                            f64::from(wall.0) / 255.0,
                            f64::from(wall.1) / 255.0,
                            f64::from(wall.2) / 255.0,
                        ],
                        0.55 + 0.45 * facing,
                    )
                    .to_rgba(),
                ),
            });
        }
    };
    // Which frame row is south: grid rows grow southwards.
    let (south, north) = if l.world.grid { (m.ny, 0) } else { (0, m.ny) };
    side([(0, south), (m.nx, south)], [0.0, -1.0, 0.0]);
    side([(0, north), (m.nx, north)], [0.0, 1.0, 0.0]);
    side([(0, 0), (0, m.ny)], [-1.0, 0.0, 0.0]);
    side([(m.nx, 0), (m.nx, m.ny)], [1.0, 0.0, 0.0]);
}

/// How many sides a cylinder is drawn with: fewer when there are many.
fn cylinder_sides(count: usize) -> usize {
    match count {
        0..=50 => 72,
        51..=500 => 24,
        _ => 12,
    }
}

/// A vertical prism standing on the mesh up to the box's top, around the
/// ring `ring` of frame points (closed: last = first), in translucent
/// `colour`, its top and foot outlined. The walls are cut into runs of
/// edges that face the camera or away from it, each run one polygon
/// (no seams): a far run sorts at its farthest foot, so the terrain inside
/// is drawn over it, and a near run at its nearest foot, so it tints what
/// is inside and the terrain in front hides it.
fn prism(l: &Layout, ring: &[(f64, f64)], colour: RGBColor, out: &mut Vec<Prim>) {
    if ring.len() < 3 {
        return;
    }
    let top = l.top;
    let foot: Vec<[f64; 3]> = ring
        .iter()
        .map(|&(x, y)| l.world.point(x, y, l.mesh.height(x, y)))
        .collect();
    let head: Vec<[f64; 3]> = ring
        .iter()
        .map(|&(x, y)| l.world.point(x, y, top))
        .collect();
    // Orientation in the scene's east-north plane (grid rows flip it).
    let area: f64 = foot
        .windows(2)
        .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
        .sum();
    let sign = if area >= 0.0 { 1.0 } else { -1.0 };
    let facing: Vec<bool> = foot
        .windows(2)
        .map(|w| {
            let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
            // Outward normal of a counter-clockwise ring: (dy, -dx).
            let n = [sign * dy, -sign * dx, 0.0];
            dot(n, l.cam.toward) > 0.0
        })
        .collect();
    let edges = facing.len();
    // Start the runs where the facing changes, so none wraps around.
    let first = (0..edges)
        .find(|&k| facing[k] != facing[(k + edges - 1) % edges])
        .unwrap_or(0);
    let mut k = 0;
    while k < edges {
        let start = (first + k) % edges;
        let near = facing[start];
        let mut len = 0;
        while k + len < edges && facing[(first + k + len) % edges] == near {
            len += 1;
        }
        let idx: Vec<usize> = (0..=len).map(|m| (start + m) % edges).collect();
        let mut pts: Vec<(f64, f64)> = idx.iter().map(|&i| l.cam.px(head[i])).collect();
        pts.extend(idx.iter().rev().map(|&i| l.cam.px(foot[i])));
        let depths = idx.iter().map(|&i| l.cam.depth(foot[i]));
        let depth = if near {
            depths.fold(f64::NEG_INFINITY, f64::max)
        } else {
            depths.fold(f64::INFINITY, f64::min)
        };
        out.push(Prim {
            depth,
            shape: Shape::Polygon(
                pts.into_iter()
                    .map(|(x, y)| (round_px(x), round_px(y)))
                    .collect(),
                colour.mix(if near { 0.22 } else { 0.14 }),
            ),
        });
        out.push(Prim {
            depth,
            shape: Shape::Line(
                idx.iter().map(|&i| l.cam.pixel(head[i])).collect(),
                colour.mix(0.75),
                1,
            ),
        });
        // The silhouette edges where the facing turns.
        for i in [idx[0], idx[len]] {
            out.push(Prim {
                depth,
                shape: Shape::Line(
                    vec![l.cam.pixel(foot[i]), l.cam.pixel(head[i])],
                    colour.mix(0.5),
                    1,
                ),
            });
        }
        k += len;
    }
    // The foot, so the prism shows where it meets the terrain.
    for w in foot.windows(2) {
        out.push(Prim {
            depth: l.cam.depth(w[0]).max(l.cam.depth(w[1])) + ground_bias(l),
            shape: Shape::Line(
                vec![l.cam.pixel(w[0]), l.cam.pixel(w[1])],
                colour.mix(0.9),
                2,
            ),
        });
    }
}

/// The depth bias that puts a line lying on the terrain in front of the
/// quads it lies on (about one quad).
fn ground_bias(l: &Layout) -> f64 {
    let [e, n] = l.world.extent();
    (e / l.mesh.nx as f64).hypot(n / l.mesh.ny as f64)
}

/// A circle of frame radius `r` (scaled per axis) around frame `(x, y)`.
fn ring_of_circle(x: f64, y: f64, r: f64, sides: usize) -> Vec<(f64, f64)> {
    (0..=sides)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / sides as f64;
            (x + r * a.cos(), y + r * a.sin())
        })
        .collect()
}

fn threat_prims(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    let p = &s.front.problem;
    let sides = cylinder_sides(p.threats.len());
    for t in &p.threats {
        prism(l, &ring_of_circle(t.x, t.y, t.radius, sides), THREAT, out);
    }
}

/// Most zone wall edges in all; rings with more vertices are thinned.
const ZONE_EDGE_BUDGET: usize = 20_000;

fn zone_prims(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    let zones = &s.front.problem.zones;
    let sides = cylinder_sides(zones.len());
    let vertices: usize = zones.iter().map(|z| z.vertices()).sum();
    let stride = vertices.div_ceil(ZONE_EDGE_BUDGET).max(1);
    for zone in zones {
        match zone {
            Zone::Circle { x, y, radius } => {
                prism(l, &ring_of_circle(*x, *y, *radius, sides), ZONE, out);
            }
            Zone::Polygon { rings } => {
                for ring in rings {
                    let mut pts: Vec<(f64, f64)> =
                        ring.iter().step_by(stride).map(|v| (v[0], v[1])).collect();
                    if let (Some(first), Some(last)) = (ring.first(), pts.last())
                        && *last != (first[0], first[1])
                    {
                        pts.push((first[0], first[1]));
                    }
                    prism(l, &pts, ZONE, out);
                }
            }
        }
    }
}

/// Each path as line pieces (about a quad long) for the depth sort; the
/// picked one bold, with its ground track and lines down to the ground
/// from its waypoints.
fn path_prims(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    let sols = &s.front.solutions;
    let [sx, sy] = l.world.scale;
    let flat_len = |a: [f64; 3], b: [f64; 3]| ((b[0] - a[0]) * sx).hypot((b[1] - a[1]) * sy);
    let segments: usize = sols
        .iter()
        .map(|x| x.waypoints.len().saturating_sub(1))
        .sum();
    let total: f64 = sols
        .iter()
        .flat_map(|x| x.waypoints.windows(2).map(|w| flat_len(w[0], w[1])))
        .sum();
    // A piece about a quad long, longer if the budget demands it.
    let budget = PATH_PIECE_BUDGET.saturating_sub(segments).max(1) as f64;
    let piece = (ground_bias(l) / 1.5).max(total / budget).max(1e-12);
    let pieces_of = |len: f64| -> usize {
        let n = (len / piece).ceil();
        if n.is_finite() {
            (n as usize).clamp(1, 10_000)
        } else {
            1
        }
    };
    let lerp = |a: [f64; 3], b: [f64; 3], t: f64| -> [f64; 3] {
        std::array::from_fn(|k| a[k] + t * (b[k] - a[k]))
    };
    let pt = |w: [f64; 3]| l.world.point(w[0], w[1], w[2]);
    for (i, sol) in sols.iter().enumerate() {
        let picked = i == s.picked;
        let (colour, width) = if picked {
            (PICKED.to_rgba(), 4)
        } else {
            (OTHERS.mix(0.55), 1)
        };
        for w in sol.waypoints.windows(2) {
            let n = pieces_of(flat_len(w[0], w[1]));
            for k in 0..n {
                let a = lerp(w[0], w[1], k as f64 / n as f64);
                let b = lerp(w[0], w[1], (k + 1) as f64 / n as f64);
                let (pa, pb) = (pt(a), pt(b));
                let mid = lerp(pa, pb, 0.5);
                out.push(Prim {
                    depth: l.cam.depth(mid),
                    shape: Shape::Line(vec![l.cam.pixel(pa), l.cam.pixel(pb)], colour, width),
                });
                if picked {
                    let ga = l.world.point(a[0], a[1], l.mesh.height(a[0], a[1]));
                    let gb = l.world.point(b[0], b[1], l.mesh.height(b[0], b[1]));
                    let gm = lerp(ga, gb, 0.5);
                    out.push(Prim {
                        depth: l.cam.depth(gm) + ground_bias(l),
                        shape: Shape::Line(
                            vec![l.cam.pixel(ga), l.cam.pixel(gb)],
                            RGBColor(10, 10, 40).mix(0.55),
                            2,
                        ),
                    });
                }
            }
        }
    }
    // Drop lines and waypoint dots of the picked path.
    if let Some(sol) = sols.get(s.picked) {
        for &w in &sol.waypoints {
            let g = l.mesh.height(w[0], w[1]);
            let bands = 4;
            for k in 0..bands {
                let za = g + (w[2] - g) * k as f64 / bands as f64;
                let zb = g + (w[2] - g) * (k + 1) as f64 / bands as f64;
                let (pa, pb) = (pt([w[0], w[1], za]), pt([w[0], w[1], zb]));
                let bias = if k == 0 { ground_bias(l) } else { 0.0 };
                out.push(Prim {
                    depth: l.cam.depth(lerp(pa, pb, 0.5)) + bias,
                    shape: Shape::Line(vec![l.cam.pixel(pa), l.cam.pixel(pb)], PICKED.mix(0.6), 1),
                });
            }
            let p = pt(w);
            out.push(Prim {
                depth: l.cam.depth(p) + 1e-6,
                shape: Shape::Dot(l.cam.pixel(p), 3, WHITE.to_rgba()),
            });
        }
    }
}

/// The height axis's ticks, one per 24 pixels of its length at most.
fn z_ticks(l: &Layout) -> Vec<f64> {
    let zt = (l.top - l.world.floor) * l.world.exaggeration;
    let (a, b) = (l.cam.px([0.0, 0.0, 0.0]), l.cam.px([0.0, 0.0, zt]));
    axis_ticks(l.world.floor, l.top, 6, (b.1 - a.1).abs(), 24.0)
}

/// The box behind the scene: the two far walls and the floor, light grey
/// with grid lines at the ticks, as MATLAB draws its axes.
fn back_walls<DB: DrawingBackend>(l: &Layout, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
    let [ew, en] = l.world.extent();
    let zt = (l.top - l.world.floor) * l.world.exaggeration;
    // Far walls: those whose outward normal points away from the camera.
    let walls: [([f64; 3], [[f64; 2]; 2]); 4] = [
        ([0.0, -1.0, 0.0], [[0.0, 0.0], [ew, 0.0]]),
        ([0.0, 1.0, 0.0], [[0.0, en], [ew, en]]),
        ([-1.0, 0.0, 0.0], [[0.0, 0.0], [0.0, en]]),
        ([1.0, 0.0, 0.0], [[ew, 0.0], [ew, en]]),
    ];
    let pane = RGBColor(240, 240, 242);
    let line = RGBColor(205, 205, 210);
    let z_ticks = z_ticks(l);
    for (normal, [a, b]) in walls {
        if dot(normal, l.cam.toward) >= 0.0 {
            continue;
        }
        let q = [
            [a[0], a[1], 0.0],
            [b[0], b[1], 0.0],
            [b[0], b[1], zt],
            [a[0], a[1], zt],
        ];
        root.draw(&Polygon::new(
            q.iter().map(|&p| l.cam.pixel(p)).collect::<Vec<_>>(),
            pane.filled(),
        ))?;
        for &z in &z_ticks {
            let zz = (z - l.world.floor) * l.world.exaggeration;
            root.draw(&PathElement::new(
                vec![l.cam.pixel([a[0], a[1], zz]), l.cam.pixel([b[0], b[1], zz])],
                line.stroke_width(1),
            ))?;
        }
        root.draw(&PathElement::new(
            q.iter()
                .chain(q.first())
                .map(|&p| l.cam.pixel(p))
                .collect::<Vec<_>>(),
            RGBColor(150, 150, 155).stroke_width(1),
        ))?;
    }
    Ok(())
}

/// How far from its axis an axis title goes along the screen direction
/// `o`: past the tick labels, as wide as their longest is along `o`.
fn title_offset(ticks: &[f64], o: (f64, f64)) -> f64 {
    let chars = ticks
        .iter()
        .map(|&v| tick_label(v).len())
        .max()
        .unwrap_or(1) as f64;
    // About 7.5 pixels a character, 16 a line, at 13 px.
    let along = (7.5 * chars * o.0.abs()).max(16.0 * o.1.abs());
    16.0 + along + 14.0
}

/// Tick marks and labels along the floor's two near edges and the height
/// axis at the leftmost corner, and the axis titles.
fn axes<DB: DrawingBackend>(
    s: &Scene,
    l: &Layout,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult<DB> {
    let p = &s.front.problem;
    let [[x0, x1], [y0, y1]] = p.map;
    let [ew, en] = l.world.extent();
    let cam = &l.cam;
    let label = ("sans-serif", 13).into_font().color(&BLACK);
    let title = ("sans-serif", 15).into_font().color(&BLACK);
    let edge = RGBColor(90, 90, 95);
    // The near edge along x is the south one if the camera is south.
    let south_near = cam.toward[1] < 0.0;
    let west_near = cam.toward[0] < 0.0;
    let n_edge = if south_near { 0.0 } else { en };
    let e_edge = if west_near { 0.0 } else { ew };
    let out_n = if south_near { -1.0 } else { 1.0 };
    let out_e = if west_near { -1.0 } else { 1.0 };
    // Screen direction of a world direction, unit length.
    let dir = |v: [f64; 3]| {
        let (a, b) = (cam.px([0.0, 0.0, 0.0]), cam.px(v));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let d = dx.hypot(dy).max(1e-12);
        (dx / d, dy / d)
    };
    let grid = l.world.grid;
    let (x_name, y_name) = if grid {
        ("x (column, pixels)", "y (row, pixels)")
    } else {
        ("x east (m)", "y north (m)")
    };
    // x axis.
    let ox = dir([0.0, out_n, 0.0]);
    root.draw(&PathElement::new(
        vec![cam.pixel([0.0, n_edge, 0.0]), cam.pixel([ew, n_edge, 0.0])],
        edge.stroke_width(1),
    ))?;
    let pos = |o: (f64, f64)| {
        let h = if o.0 > 0.3 {
            HPos::Left
        } else if o.0 < -0.3 {
            HPos::Right
        } else {
            HPos::Center
        };
        let v = if o.1 > 0.3 {
            VPos::Top
        } else if o.1 < -0.3 {
            VPos::Bottom
        } else {
            VPos::Center
        };
        Pos::new(h, v)
    };
    let frame_y_of_n = |n: f64| {
        if grid {
            y1 - n / l.world.scale[1]
        } else {
            y0 + n / l.world.scale[1]
        }
    };
    let n_y = frame_y_of_n(n_edge);
    let length = |a: [f64; 3], b: [f64; 3]| {
        let (p, q) = (cam.px(a), cam.px(b));
        (q.0 - p.0).hypot(q.1 - p.1)
    };
    let x_ticks = axis_ticks(x0, x1, 5, length([0.0, 0.0, 0.0], [ew, 0.0, 0.0]), 60.0);
    let y_ticks = axis_ticks(y0, y1, 5, length([0.0, 0.0, 0.0], [0.0, en, 0.0]), 60.0);
    for &x in &x_ticks {
        let a = l.world.point(x, n_y, l.world.floor);
        let (px, py) = cam.px(a);
        root.draw(&PathElement::new(
            vec![
                (round_px(px), round_px(py)),
                (round_px(px + 6.0 * ox.0), round_px(py + 6.0 * ox.1)),
            ],
            edge.stroke_width(1),
        ))?;
        root.draw_text(
            &tick_label(x),
            &label.clone().pos(pos(ox)),
            (round_px(px + 10.0 * ox.0), round_px(py + 10.0 * ox.1)),
        )?;
    }
    let mid = cam.px([ew / 2.0, n_edge, 0.0]);
    let off = title_offset(&x_ticks, ox);
    if !x_ticks.is_empty() {
        root.draw_text(
            x_name,
            &title.clone().pos(pos(ox)),
            (round_px(mid.0 + off * ox.0), round_px(mid.1 + off * ox.1)),
        )?;
    }
    // y axis.
    let oy = dir([out_e, 0.0, 0.0]);
    root.draw(&PathElement::new(
        vec![cam.pixel([e_edge, 0.0, 0.0]), cam.pixel([e_edge, en, 0.0])],
        edge.stroke_width(1),
    ))?;
    let e_x = x0 + e_edge / l.world.scale[0];
    for &y in &y_ticks {
        let a = l.world.point(e_x, y, l.world.floor);
        let (px, py) = cam.px(a);
        root.draw(&PathElement::new(
            vec![
                (round_px(px), round_px(py)),
                (round_px(px + 6.0 * oy.0), round_px(py + 6.0 * oy.1)),
            ],
            edge.stroke_width(1),
        ))?;
        root.draw_text(
            &tick_label(y),
            &label.clone().pos(pos(oy)),
            (round_px(px + 10.0 * oy.0), round_px(py + 10.0 * oy.1)),
        )?;
    }
    let mid = cam.px([e_edge, en / 2.0, 0.0]);
    let off = title_offset(&y_ticks, oy);
    if !y_ticks.is_empty() {
        root.draw_text(
            y_name,
            &title.clone().pos(pos(oy)),
            (round_px(mid.0 + off * oy.0), round_px(mid.1 + off * oy.1)),
        )?;
    }
    // Height axis at the leftmost floor corner.
    let corners = [[0.0, 0.0], [ew, 0.0], [0.0, en], [ew, en]];
    let left = corners
        .into_iter()
        .min_by(|a, b| {
            cam.px([a[0], a[1], 0.0])
                .0
                .total_cmp(&cam.px([b[0], b[1], 0.0]).0)
        })
        .unwrap_or([0.0, 0.0]);
    let zt = (l.top - l.world.floor) * l.world.exaggeration;
    root.draw(&PathElement::new(
        vec![
            cam.pixel([left[0], left[1], 0.0]),
            cam.pixel([left[0], left[1], zt]),
        ],
        edge.stroke_width(1),
    ))?;
    for z in z_ticks(l) {
        let zz = (z - l.world.floor) * l.world.exaggeration;
        let (px, py) = cam.px([left[0], left[1], zz]);
        root.draw(&PathElement::new(
            vec![
                (round_px(px), round_px(py)),
                (round_px(px - 6.0), round_px(py)),
            ],
            edge.stroke_width(1),
        ))?;
        root.draw_text(
            &tick_label(z),
            &label.clone().pos(Pos::new(HPos::Right, VPos::Center)),
            (round_px(px - 9.0), round_px(py)),
        )?;
    }
    let (px, py) = cam.px([left[0], left[1], zt]);
    root.draw_text(
        "altitude (m)",
        &title.pos(Pos::new(HPos::Center, VPos::Bottom)),
        (round_px(px), round_px(py - 12.0)),
    )?;
    Ok(())
}

/// The colour bar and the legend in the right panel.
fn panel<DB: DrawingBackend>(
    s: &Scene,
    l: &Layout,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult<DB> {
    let (w, _) = root.dim_in_pixel();
    let x = (w - PANEL_WIDTH) as i32 + 10;
    let label = ("sans-serif", 13).into_font().color(&BLACK);
    // Colour bar.
    let (lo, hi) = l.colour_range;
    let (bar_top, bar_h) = (TITLE_HEIGHT as i32 + 30, 240);
    if let Terrain::Flat(h) = s.terrain {
        root.draw(&Rectangle::new(
            [(x + 2, bar_top - 6), (x + 24, bar_top + 6)],
            rgb(terrain_rgb(FLAT_SHADE), 1.0).filled(),
        ))?;
        root.draw_text(
            &format!("flat ground, {} m", tick_label(*h)),
            &label.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            (x + 32, bar_top),
        )?;
        return legend(s, root, x, bar_top + 40);
    }
    root.draw_text("terrain height (m)", &label.clone(), (x, bar_top - 22))?;
    let steps = 120;
    for k in 0..steps {
        let t = 1.0 - (f64::from(k) + 0.5) / f64::from(steps);
        let c = match s.terrain {
            Terrain::Flat(_) => rgb(terrain_rgb(FLAT_SHADE), 1.0),
            _ => rgb(terrain_rgb(t), 1.0),
        };
        let y0 = bar_top + k * bar_h / steps;
        let y1 = bar_top + (k + 1) * bar_h / steps;
        root.draw(&Rectangle::new([(x, y0), (x + 22, y1)], c.filled()))?;
    }
    root.draw(&Rectangle::new(
        [(x, bar_top), (x + 22, bar_top + bar_h)],
        BLACK.stroke_width(1),
    ))?;
    for v in ticks(lo, hi, 5) {
        let y = bar_top + ((hi - v) / (hi - lo) * f64::from(bar_h)).round() as i32;
        root.draw(&PathElement::new(
            vec![(x + 22, y), (x + 27, y)],
            BLACK.stroke_width(1),
        ))?;
        root.draw_text(
            &tick_label(v),
            &label.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            (x + 31, y),
        )?;
    }
    legend(s, root, x, bar_top + bar_h + 40)
}

/// The legend, from `(x, y)` down.
fn legend<DB: DrawingBackend>(
    s: &Scene,
    root: &DrawingArea<DB, Shift>,
    x: i32,
    mut y: i32,
) -> DrawResult<DB> {
    let label = ("sans-serif", 13).into_font().color(&BLACK);
    let row = 24;
    let text = |root: &DrawingArea<DB, Shift>, t: &str, y: i32| {
        root.draw_text(
            t,
            &label.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            (x + 32, y),
        )
    };
    let swatch = |root: &DrawingArea<DB, Shift>, c: RGBAColor, y: i32| {
        root.draw(&Rectangle::new(
            [(x + 2, y - 6), (x + 24, y + 6)],
            c.filled(),
        ))?;
        root.draw(&Rectangle::new(
            [(x + 2, y - 6), (x + 24, y + 6)],
            c.mix(1.0).stroke_width(1),
        ))
    };
    if !s.front.problem.threats.is_empty() {
        swatch(root, THREAT.mix(0.3), y)?;
        text(root, "threat", y)?;
        y += row;
    }
    if !s.front.problem.zones.is_empty() {
        swatch(root, ZONE.mix(0.3), y)?;
        text(root, "no-fly zone", y)?;
        y += row;
    }
    if s.front.solutions.len() > 1 {
        root.draw(&PathElement::new(
            vec![(x + 2, y), (x + 24, y)],
            OTHERS.mix(0.7).stroke_width(1),
        ))?;
        text(root, "Pareto paths", y)?;
        y += row;
    }
    root.draw(&PathElement::new(
        vec![(x + 2, y), (x + 24, y)],
        PICKED.stroke_width(4),
    ))?;
    text(root, &format!("picked #{}", s.picked), y)?;
    y += row;
    root.draw(&PathElement::new(
        vec![(x + 2, y), (x + 24, y)],
        RGBColor(10, 10, 40).mix(0.55).stroke_width(2),
    ))?;
    text(root, "its ground track", y)?;
    y += row;
    root.draw(&TriangleMarker::new((x + 13, y), 6, START_COLOUR.filled()))?;
    text(root, "start", y)?;
    y += row;
    root.draw(&Circle::new((x + 13, y), 5, GOAL_COLOUR.filled()))?;
    text(root, "goal", y)?;
    Ok(())
}

/// The start and goal markers, on top of everything, and their poles
/// down to the ground.
fn markers<DB: DrawingBackend>(
    s: &Scene,
    l: &Layout,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult<DB> {
    let p = &s.front.problem;
    let at = |w: [f64; 3]| l.cam.pixel(l.world.point(w[0], w[1], w[2]));
    let (start, goal) = (at(p.start), at(p.goal));
    root.draw(&TriangleMarker::new(start, 12, BLACK.filled()))?;
    root.draw(&TriangleMarker::new(start, 9, START_COLOUR.filled()))?;
    root.draw(&Circle::new(goal, 10, BLACK.filled()))?;
    root.draw(&Circle::new(goal, 8, GOAL_COLOUR.filled()))?;
    Ok(())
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
