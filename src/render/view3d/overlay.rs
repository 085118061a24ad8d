//! What is drawn over the scene: the back walls, the three axes with their
//! ticks and titles, the side panel, the legend and the start and goal
//! markers.

use super::camera::{Camera, dot, round_px};
use super::{
    GOAL_COLOUR, Layout, OTHERS, PANEL_WIDTH, PICKED, START_COLOUR, THREAT, TITLE_HEIGHT, ZONE,
    axis_ticks, tick_label, ticks,
};
use crate::problem::Terrain;
use crate::render::{DrawResult, FLAT_SHADE, Scene, rgb, terrain_rgb};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The height axis's ticks, one per 24 pixels of its length at most.
fn z_ticks(l: &Layout) -> Vec<f64> {
    let zt = (l.top - l.world.floor) * l.world.exaggeration;
    let (a, b) = (l.cam.px([0.0, 0.0, 0.0]), l.cam.px([0.0, 0.0, zt]));
    axis_ticks(l.world.floor, l.top, 6, (b.1 - a.1).abs(), 24.0)
}

/// The box behind the scene: the two far walls and the floor, light grey
/// with grid lines at the ticks, as MATLAB draws its axes.
pub(super) fn back_walls<DB: DrawingBackend>(
    l: &Layout,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult<DB> {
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

/// The label anchor for text pushed out along the screen direction `o`:
/// the side of the text nearest its tick.
fn label_pos(o: (f64, f64)) -> Pos {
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
}

/// Screen direction of the scene direction `v`, unit length.
fn screen_dir(cam: &Camera, v: [f64; 3]) -> (f64, f64) {
    let (a, b) = (cam.px([0.0, 0.0, 0.0]), cam.px(v));
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let d = dx.hypot(dy).max(1e-12);
    (dx / d, dy / d)
}

/// Length on screen, in pixels, of the scene segment `a`-`b`.
fn screen_length(cam: &Camera, a: [f64; 3], b: [f64; 3]) -> f64 {
    let (p, q) = (cam.px(a), cam.px(b));
    (q.0 - p.0).hypot(q.1 - p.1)
}

/// One of the floor's two near axes as drawn: its edge (scene points), its
/// ticks (frame values) and their scene points, the screen direction its
/// labels go out in, and its title.
struct FloorAxis<'a> {
    edge: [[f64; 3]; 2],
    ticks: &'a [f64],
    points: Vec<[f64; 3]>,
    out: (f64, f64),
    name: &'a str,
}

/// The colour of the axes' lines and tick marks.
const AXIS_EDGE: RGBColor = RGBColor(90, 90, 95);

/// A floor axis: the edge, a tick mark and label at each tick, and the
/// title beside the edge's middle past the labels (none without ticks).
fn floor_axis<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    cam: &Camera,
    axis: &FloorAxis,
) -> DrawResult<DB> {
    let label = ("sans-serif", 13).into_font().color(&BLACK);
    let title = ("sans-serif", 15).into_font().color(&BLACK);
    let [a, b] = axis.edge;
    let o = axis.out;
    root.draw(&PathElement::new(
        vec![cam.pixel(a), cam.pixel(b)],
        AXIS_EDGE.stroke_width(1),
    ))?;
    for (&t, &at) in axis.ticks.iter().zip(&axis.points) {
        let (px, py) = cam.px(at);
        root.draw(&PathElement::new(
            vec![
                (round_px(px), round_px(py)),
                (round_px(px + 6.0 * o.0), round_px(py + 6.0 * o.1)),
            ],
            AXIS_EDGE.stroke_width(1),
        ))?;
        root.draw_text(
            &tick_label(t),
            &label.clone().pos(label_pos(o)),
            (round_px(px + 10.0 * o.0), round_px(py + 10.0 * o.1)),
        )?;
    }
    let mid = cam.px([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, 0.0]);
    let off = title_offset(axis.ticks, o);
    if !axis.ticks.is_empty() {
        root.draw_text(
            axis.name,
            &title.pos(label_pos(o)),
            (round_px(mid.0 + off * o.0), round_px(mid.1 + off * o.1)),
        )?;
    }
    Ok(())
}

/// The height axis at the floor corner leftmost on screen: its line, tick
/// marks and labels, and its title above the top.
fn height_axis<DB: DrawingBackend>(l: &Layout, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
    let cam = &l.cam;
    let [ew, en] = l.world.extent();
    let label = ("sans-serif", 13).into_font().color(&BLACK);
    let title = ("sans-serif", 15).into_font().color(&BLACK);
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
        AXIS_EDGE.stroke_width(1),
    ))?;
    for z in z_ticks(l) {
        let zz = (z - l.world.floor) * l.world.exaggeration;
        let (px, py) = cam.px([left[0], left[1], zz]);
        root.draw(&PathElement::new(
            vec![
                (round_px(px), round_px(py)),
                (round_px(px - 6.0), round_px(py)),
            ],
            AXIS_EDGE.stroke_width(1),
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

/// Tick marks and labels along the floor's two near edges and the height
/// axis at the leftmost corner, and the axis titles.
pub(super) fn axes<DB: DrawingBackend>(
    s: &Scene,
    l: &Layout,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult<DB> {
    let p = &s.front.problem;
    let [[x0, x1], [y0, y1]] = p.map;
    let [ew, en] = l.world.extent();
    let cam = &l.cam;
    let (grid, floor, scale) = (l.world.grid, l.world.floor, l.world.scale);
    // The near edge along x is the south one if the camera is south.
    let south_near = cam.toward[1] < 0.0;
    let west_near = cam.toward[0] < 0.0;
    let n_edge = if south_near { 0.0 } else { en };
    let e_edge = if west_near { 0.0 } else { ew };
    let out_n = if south_near { -1.0 } else { 1.0 };
    let out_e = if west_near { -1.0 } else { 1.0 };
    let (x_name, y_name) = if grid {
        ("x (column, pixels)", "y (row, pixels)")
    } else {
        ("x east (m)", "y north (m)")
    };
    let origin = [0.0, 0.0, 0.0];
    let x_ticks = axis_ticks(x0, x1, 5, screen_length(cam, origin, [ew, 0.0, 0.0]), 60.0);
    let y_ticks = axis_ticks(y0, y1, 5, screen_length(cam, origin, [0.0, en, 0.0]), 60.0);
    // The frame coordinates of the near edges.
    let n_y = if grid {
        y1 - n_edge / scale[1]
    } else {
        y0 + n_edge / scale[1]
    };
    let e_x = x0 + e_edge / scale[0];
    let x_axis = FloorAxis {
        edge: [[0.0, n_edge, 0.0], [ew, n_edge, 0.0]],
        ticks: &x_ticks,
        points: x_ticks
            .iter()
            .map(|&x| l.world.point(x, n_y, floor))
            .collect(),
        out: screen_dir(cam, [0.0, out_n, 0.0]),
        name: x_name,
    };
    floor_axis(root, cam, &x_axis)?;
    let y_axis = FloorAxis {
        edge: [[e_edge, 0.0, 0.0], [e_edge, en, 0.0]],
        ticks: &y_ticks,
        points: y_ticks
            .iter()
            .map(|&y| l.world.point(e_x, y, floor))
            .collect(),
        out: screen_dir(cam, [out_e, 0.0, 0.0]),
        name: y_name,
    };
    floor_axis(root, cam, &y_axis)?;
    height_axis(l, root)
}

/// The colour bar and the legend in the right panel.
pub(super) fn panel<DB: DrawingBackend>(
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
pub(super) fn legend<DB: DrawingBackend>(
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
pub(super) fn markers<DB: DrawingBackend>(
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
