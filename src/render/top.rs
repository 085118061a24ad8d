//! The top view of the paper's figures: shaded terrain, threats and no-fly
//! zones with their danger zones, every Pareto path thin and the picked one
//! bold, start and goal, and a colour bar.

use super::spans::{self, Coverage, PixelGrid, ZonePixel};
use super::{DrawResult, FLAT_SHADE, Scene, TOP_MARGINS, height_range, rgb, terrain_rgb};
use crate::problem::Terrain;
use crate::zones::Zone;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Vertices of a circle in plotted coordinates.
fn circle(s: &Scene, cx: f64, cy: f64, r: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|k| {
            let a = std::f64::consts::TAU * f64::from(k) / 72.0;
            (cx + r * a.cos(), s.vy(cy + r * a.sin()))
        })
        .collect()
}

/// Shaded colour of the terrain at frame `(x, y)`: the height ramp lit from
/// the north-west; sea (height 0 on a DEM) is blue.
pub(super) fn shaded(s: &Scene, x: f64, y: f64, lo: f64, hi: f64) -> RGBColor {
    // The step between neighbouring samples in frame units, metres per
    // frame unit, and which way north is along y (grid rows grow southwards).
    let ([ux, uy], [sx, sy], north) = match s.terrain {
        Terrain::Dem(dem) => ([1.0, 1.0], dem.pixel_scale(), -1.0),
        Terrain::Raster(r) => (r.spacing(), [1.0, 1.0], 1.0),
        Terrain::Flat(_) => return rgb(terrain_rgb(FLAT_SHADE), 1.0),
    };
    let at = |x: f64, y: f64| s.terrain.height_at(x, y);
    let h = at(x, y);
    if h <= 0.0 {
        return RGBColor(170, 200, 230);
    }
    let dzdx = (at(x + ux, y) - at(x - ux, y)) / (2.0 * ux * sx);
    let dzdn = (at(x, y + north * uy) - at(x, y - north * uy)) / (2.0 * uy * sy);
    let n = [-dzdx, -dzdn, 1.0];
    let light = [-1.0, 1.0, 1.4];
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let cos = (n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / (norm(n) * norm(light));
    let flat = light[2] / norm(light);
    let factor = (0.35 + 0.65 * cos / flat).clamp(0.3, 1.2);
    rgb(terrain_rgb((h - lo) / (hi - lo)), factor)
}

/// The corner of the map (a third of each side) that the fewest path points
/// and threat centres fall in, for the legend.
pub(super) fn legend_corner(s: &Scene) -> SeriesLabelPosition {
    let p = &s.front.problem;
    let [[x0, x1], [y0, y1]] = p.map;
    let points = s
        .front
        .solutions
        .iter()
        .flat_map(|sol| sol.waypoints.iter().map(|w| (w[0], w[1])))
        .chain(p.threats.iter().map(|t| (t.x, t.y)));
    // Corners by (left, top) in the picture; grid rows grow downwards.
    let mut counts = [0usize; 4];
    for (x, y) in points {
        let (u, v) = ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
        let v_top = if s.grid() { v } else { 1.0 - v };
        let left = u < 1.0 / 3.0;
        let right = u > 2.0 / 3.0;
        let top = v_top < 1.0 / 3.0;
        let bottom = v_top > 2.0 / 3.0;
        for (k, hit) in [left && top, right && top, left && bottom, right && bottom]
            .into_iter()
            .enumerate()
        {
            counts[k] += usize::from(hit);
        }
    }
    let corners = [
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::LowerLeft,
        SeriesLabelPosition::LowerRight,
    ];
    let best = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
    corners[best].clone()
}

pub(super) fn top_view<DB: DrawingBackend>(
    s: &Scene,
    root: &DrawingArea<DB, Shift>,
    cell: u32,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (width, _) = root.dim_in_pixel();
    let (map_area, bar_area) = root.split_horizontally(width - TOP_MARGINS.1 + 20);
    let caption = format!(
        "{}: {} Pareto paths, picked #{} (bold)",
        s.front.scenario,
        s.front.solutions.len(),
        s.picked
    );
    let mut chart = top_chart(s, &map_area, &caption)?;
    let (lo, hi) = height_range(s.terrain);
    draw_terrain_cells(s, &mut chart, cell, (lo, hi))?;
    draw_threats(s, &mut chart, cell)?;
    draw_zones(s, &mut chart, cell)?;
    draw_paths(s, &mut chart)?;
    draw_start_and_goal(s, &mut chart)?;
    draw_legend(s, &mut chart)?;
    draw_colour_bar(s, &bar_area, (lo, hi))?;
    root.present()
}

/// The top view's chart, in plotted coordinates (`Scene::vy`: north up).
pub(super) type TopChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The plotted y range of the map: grid rows negated, north up.
fn plotted_y_range(s: &Scene) -> (f64, f64) {
    let [_, [y0, y1]] = s.front.problem.map;
    if s.grid() { (-y1, -y0) } else { (y0, y1) }
}

/// The top view's caption, axes and their labels over the map area.
pub(super) fn top_chart<'a, DB: DrawingBackend>(
    s: &Scene,
    map_area: &'a DrawingArea<DB, Shift>,
    caption: &str,
) -> std::result::Result<TopChart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let [[x0, x1], _] = s.front.problem.map;
    let (ya, yb) = plotted_y_range(s);
    let mut chart = ChartBuilder::on(map_area)
        .caption(caption, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(TOP_MARGINS.3 - 10)
        .y_label_area_size(TOP_MARGINS.0 - 10)
        .build_cartesian_2d(x0..x1, ya..yb)?;
    let grid = s.grid();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(if grid {
            "x (column, pixels)"
        } else {
            "x east (m)"
        })
        .y_desc(if grid {
            "y (row, pixels)"
        } else {
            "y north (m)"
        })
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{:.0}", if grid { -v } else { *v }))
        .label_style(("sans-serif", 13))
        .draw()?;
    Ok(chart)
}

/// The shaded terrain, one rectangle per `cell` pixels of the plot area;
/// `(lo, hi)` is the height range of the colour ramp.
pub(super) fn draw_terrain_cells<DB: DrawingBackend>(
    s: &Scene,
    chart: &mut TopChart<DB>,
    cell: u32,
    (lo, hi): (f64, f64),
) -> DrawResult<DB> {
    let [[x0, x1], _] = s.front.problem.map;
    let (ya, yb) = plotted_y_range(s);
    let grid = s.grid();
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let (nx, ny) = (pw.div_ceil(cell), ph.div_ceil(cell));
    let (dx, dy) = ((x1 - x0) / f64::from(nx), (yb - ya) / f64::from(ny));
    let mut cells = Vec::with_capacity((nx * ny) as usize);
    for j in 0..ny {
        for i in 0..nx {
            let (ax, ay) = (x0 + f64::from(i) * dx, ya + f64::from(j) * dy);
            let (cx, cy) = (ax + dx / 2.0, ay + dy / 2.0);
            let frame_y = if grid { -cy } else { cy };
            let c = shaded(s, cx, frame_y, lo, hi);
            cells.push(Rectangle::new([(ax, ay), (ax + dx, ay + dy)], c.filled()));
        }
    }
    chart.draw_series(cells)?;
    Ok(())
}

/// Each threat's danger zone and collision core, and the legend entries
/// of both. In a PNG (`cell` 1) the danger zones are filled as one layer,
/// then their outlines, then the cores ([`spans`]), so the work is the
/// rows each disk spans, never the map per threat; an SVG holds one
/// polygon per disk.
fn draw_threats<DB: DrawingBackend>(
    s: &Scene,
    chart: &mut TopChart<DB>,
    cell: u32,
) -> DrawResult<DB> {
    let p = &s.front.problem;
    if p.threats.is_empty() {
        return Ok(());
    }
    let danger = RGBColor(255, 150, 0);
    let none = std::iter::empty::<Circle<(f64, f64), i32>>;
    chart
        .draw_series(none())?
        .label("danger zone")
        .legend(move |(x, y)| {
            Rectangle::new([(x, y - 5), (x + 16, y + 5)], danger.mix(0.4).filled())
        });
    chart
        .draw_series(none())?
        .label("threat")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], RED.mix(0.6).filled()));
    let reach = p.uav_size + p.danger_distance;
    if cell > 1 {
        for t in &p.threats {
            let zone = circle(s, t.x, t.y, t.radius + reach);
            chart.draw_series([Polygon::new(zone.clone(), danger.mix(0.25))])?;
            chart.draw_series([PathElement::new(zone, danger.stroke_width(1))])?;
            chart.draw_series([Polygon::new(circle(s, t.x, t.y, t.radius), RED.mix(0.55))])?;
        }
        return Ok(());
    }
    let grid = pixel_grid(s, chart);
    let area = chart.plotting_area().strip_coord_spec();
    let (mut zones, mut cores) = (Coverage::new(grid), Coverage::new(grid));
    for t in &p.threats {
        zones.add_disk(t.x, s.vy(t.y), t.radius + reach);
        cores.add_disk(t.x, s.vy(t.y), t.radius);
    }
    spans::paint(&area, &zones.runs(), danger, 0.25)?;
    for t in &p.threats {
        let zone = circle(s, t.x, t.y, t.radius + reach);
        chart.draw_series([PathElement::new(zone, danger.stroke_width(1))])?;
    }
    spans::paint(&area, &cores.runs(), RED, 0.55)
}

/// The plot area's pixels, mapped as the chart maps them.
fn pixel_grid<DB: DrawingBackend>(s: &Scene, chart: &TopChart<DB>) -> PixelGrid {
    let [[x0, x1], _] = s.front.problem.map;
    PixelGrid::new(
        chart.plotting_area().dim_in_pixel(),
        (x0, x1),
        plotted_y_range(s),
    )
}

/// Each no-fly zone filled (its holes left open) with its danger band, the
/// ground where a segment would pay in F2 (gap under `D + S`), and its
/// rings outlined. The fill and the band are rasterised row by row
/// ([`spans::zone_rows`]): a pixel is filled when its centre is, the
/// band's edge is the exact rounded offset of the rings, and every pixel
/// is blended once. In an SVG the rows are 2 pixels high.
fn draw_zones<DB: DrawingBackend>(
    s: &Scene,
    chart: &mut TopChart<DB>,
    cell: u32,
) -> DrawResult<DB> {
    let p = &s.front.problem;
    let band = p.uav_size + p.danger_distance;
    let (purple, danger) = (RGBColor(120, 40, 160), RGBColor(255, 150, 0));
    let full = pixel_grid(s, chart);
    // An SVG samples every other row and draws each 2 pixels high.
    let step = if cell > 1 { 2 } else { 1 };
    let area = chart.plotting_area().strip_coord_spec();
    for (k, zone) in p.zones.iter().enumerate() {
        let rows = match zone {
            Zone::Circle { x, y, radius, .. } => {
                spans::circle_rows(&full, (*x, s.vy(*y), *radius), band)
            }
            Zone::Polygon { rings, .. } => {
                let rings: Vec<Vec<[f64; 2]>> = rings
                    .iter()
                    .map(|r| r.iter().map(|v| [v[0], s.vy(v[1])]).collect())
                    .collect();
                spans::zone_rows(&full, &rings, band)
            }
        };
        let rows: Vec<_> = rows.into_iter().filter(|r| r.0 % step == 0).collect();
        for (what, colour, alpha) in [
            (ZonePixel::Inside, purple, 0.45),
            (ZonePixel::Band, danger, 0.25),
        ] {
            for (j, i0, i1, _) in spans::zone_runs(&rows, what) {
                let (j, i0, i1) = (j as i32, i0 as i32, i1 as i32);
                // A filled rectangle's far corner is exclusive.
                area.draw(&Rectangle::new(
                    [(i0, j), (i1 + 1, j + step as i32)],
                    colour.mix(alpha).filled(),
                ))?;
            }
        }
        let rings: Vec<Vec<(f64, f64)>> = match zone {
            Zone::Circle { x, y, radius, .. } => vec![circle(s, *x, *y, *radius)],
            Zone::Polygon { rings, .. } => rings
                .iter()
                .map(|r| r.iter().map(|v| (v[0], s.vy(v[1]))).collect())
                .collect(),
        };
        for (r, ring) in rings.into_iter().enumerate() {
            let series = chart.draw_series([PathElement::new(ring, purple.stroke_width(2))])?;
            if k == 0 && r == 0 {
                series.label("no-fly zone").legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 16, y + 5)], purple.mix(0.5).filled())
                });
            }
        }
    }
    Ok(())
}

/// Every Pareto path thin and grey, then the picked one bold with its
/// waypoints.
fn draw_paths<DB: DrawingBackend>(s: &Scene, chart: &mut TopChart<DB>) -> DrawResult<DB> {
    let path_of = |i: usize| -> Vec<(f64, f64)> {
        s.front.solutions[i]
            .waypoints
            .iter()
            .map(|w| (w[0], s.vy(w[1])))
            .collect()
    };
    let grey = RGBColor(40, 40, 40);
    for i in (0..s.front.solutions.len()).filter(|&i| i != s.picked) {
        let series =
            chart.draw_series(LineSeries::new(path_of(i), grey.mix(0.6).stroke_width(1)))?;
        if i == usize::from(s.picked == 0) {
            series.label("Pareto paths").legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 16, y)], grey.stroke_width(1))
            });
        }
    }
    let blue = RGBColor(20, 60, 230);
    chart
        .draw_series(LineSeries::new(path_of(s.picked), blue.stroke_width(4)))?
        .label(format!("picked #{}", s.picked))
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], blue.stroke_width(4)));
    chart.draw_series(
        path_of(s.picked)
            .into_iter()
            .map(|c| Circle::new(c, 3, WHITE.filled())),
    )?;
    Ok(())
}

/// The series' legend of a top view, in the corner the paths leave free.
pub(super) fn draw_legend<'a, DB: DrawingBackend + 'a>(
    s: &Scene,
    chart: &mut TopChart<'a, DB>,
) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .position(legend_corner(s))
        .draw()?;
    Ok(())
}

/// The start (a triangle) and goal (a circle) markers.
pub(super) fn draw_start_and_goal<DB: DrawingBackend>(
    s: &Scene,
    chart: &mut TopChart<DB>,
) -> DrawResult<DB> {
    let p = &s.front.problem;
    chart
        .draw_series([TriangleMarker::new(
            (p.start[0], s.vy(p.start[1])),
            9,
            GREEN.filled(),
        )])?
        .label("start")
        .legend(|(x, y)| TriangleMarker::new((x + 8, y), 6, GREEN.filled()));
    chart
        .draw_series([Circle::new(
            (p.goal[0], s.vy(p.goal[1])),
            8,
            MAGENTA.filled(),
        )])?
        .label("goal")
        .legend(|(x, y)| Circle::new((x + 8, y), 5, MAGENTA.filled()));
    Ok(())
}

/// The colour bar of terrain height `lo..hi` beside the map; flat ground
/// has one height, shown as one swatch labelled with it.
pub(super) fn draw_colour_bar<DB: DrawingBackend>(
    s: &Scene,
    bar_area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
) -> DrawResult<DB> {
    if let Terrain::Flat(h) = s.terrain {
        let (x, y) = (10, TOP_MARGINS.2 as i32 + 10);
        let swatch = [(x, y), (x + 22, y + 22)];
        bar_area.draw(&Rectangle::new(
            swatch,
            rgb(terrain_rgb(FLAT_SHADE), 1.0).filled(),
        ))?;
        bar_area.draw(&Rectangle::new(swatch, BLACK.stroke_width(1)))?;
        let label = ("sans-serif", 12).into_font().color(&BLACK);
        bar_area.draw_text("terrain height (m)", &label, (x, y + 32))?;
        bar_area.draw_text(&format!("flat ground, {h} m"), &label, (x, y + 50))?;
        return Ok(());
    }
    let mut bar = ChartBuilder::on(bar_area)
        .margin_top(TOP_MARGINS.2 + 10)
        .margin_bottom(TOP_MARGINS.3)
        .margin_left(10)
        .margin_right(8)
        .set_label_area_size(LabelAreaPosition::Right, 80)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("terrain height (m)")
        .label_style(("sans-serif", 12))
        .draw()?;
    let steps = 100;
    bar.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * f64::from(k) / f64::from(steps);
        let b = lo + (hi - lo) * f64::from(k + 1) / f64::from(steps);
        let t = (a - lo) / (hi - lo);
        let c = match s.terrain {
            Terrain::Dem(_) | Terrain::Raster(_) => terrain_rgb(t),
            Terrain::Flat(_) => terrain_rgb(FLAT_SHADE),
        };
        Rectangle::new([(0.0, a), (1.0, b)], rgb(c, 1.0).filled())
    }))?;
    Ok(())
}
