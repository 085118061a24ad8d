//! `nmopso review`'s pictures: the top view and the side profile of the
//! planned, the simulated and the flown tracks of one path, drawn with the
//! top view's and the profile's own pieces (terrain, start and goal, colour
//! bar; the altitude band over the ground).

use super::top::{
    draw_colour_bar, draw_legend, draw_start_and_goal, draw_terrain_cells, top_chart,
};
use super::{
    DrawResult, PROFILE_SIZE, Scene, TOP_MARGINS, draw_band_and_ground, draw_error, encode_png,
    height_range, profile_chart, profile_data, profile_heights, register_font,
};
use crate::front::check_writable;
use crate::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The tracks beside the front's path: each point's frame `[x, y]`, its
/// altitude above sea level and its station (metres along the planned
/// path to its nearest point).
pub struct Tracks {
    pub flown: Vec<([f64; 2], f64, f64)>,
    pub simulated: Vec<([f64; 2], f64, f64)>,
    /// The stations of the planned path's waypoints, in the same metres.
    pub planned_stations: Vec<f64>,
}

const PLANNED: RGBColor = RGBColor(20, 60, 230);
const SIMULATED: RGBColor = RGBColor(240, 140, 0);
const FLOWN: RGBColor = RGBColor(210, 20, 20);

#[derive(Clone, Copy)]
enum Picture {
    Top,
    Profile,
}

impl Picture {
    fn suffix(self) -> &'static str {
        match self {
            Picture::Top => "review-top",
            Picture::Profile => "review-profile",
        }
    }

    fn size(self, s: &Scene) -> (u32, u32) {
        match self {
            Picture::Top => s.top_size(),
            Picture::Profile => PROFILE_SIZE,
        }
    }

    fn draw<DB: DrawingBackend>(
        self,
        s: &Scene,
        t: &Tracks,
        root: &DrawingArea<DB, Shift>,
        cell: u32,
    ) -> DrawResult<DB> {
        match self {
            Picture::Top => top(s, t, root, cell),
            Picture::Profile => profile(s, t, root),
        }
    }
}

/// The pictures, drawn, as `(path, bytes)` in `dir` (created if missing):
/// `<scenario>-review-top` and `<scenario>-review-profile`, PNG and SVG.
/// Every target is checked before anything is drawn; nothing is written.
pub fn review_pictures(s: &Scene, t: &Tracks, dir: &Path) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut targets = Vec::new();
    for picture in [Picture::Top, Picture::Profile] {
        for ext in ["png", "svg"] {
            let path = dir.join(format!("{}-{}.{ext}", s.front.scenario, picture.suffix()));
            check_writable(&path)?;
            targets.push((picture, ext, path));
        }
    }
    register_font();
    let mut out = Vec::with_capacity(targets.len());
    for (picture, ext, path) in targets {
        let (w, h) = picture.size(s);
        let bytes = if ext == "png" {
            let mut rgb = vec![0u8; (w * h * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                picture
                    .draw(s, t, &root, 1)
                    .map_err(|e| draw_error(&path, e))?;
            }
            encode_png(&rgb, (w, h), &path)?
        } else {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                picture
                    .draw(s, t, &root, 8)
                    .map_err(|e| draw_error(&path, e))?;
            }
            svg.into_bytes()
        };
        out.push((path, bytes));
    }
    Ok(out)
}

/// A line series with its legend entry.
fn line<DB: DrawingBackend, C: plotters::coord::CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, C>,
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    width: u32,
    label: &str,
) -> DrawResult<DB> {
    chart
        .draw_series(LineSeries::new(points, colour.stroke_width(width)))?
        .label(label)
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(width)));
    Ok(())
}

fn top<DB: DrawingBackend>(
    s: &Scene,
    t: &Tracks,
    root: &DrawingArea<DB, Shift>,
    cell: u32,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (width, _) = root.dim_in_pixel();
    let (map_area, bar_area) = root.split_horizontally(width - TOP_MARGINS.1 + 20);
    let caption = format!(
        "{}: path #{} planned, simulated and flown",
        s.front.scenario, s.picked
    );
    let mut chart = top_chart(s, &map_area, &caption)?;
    let (lo, hi) = height_range(s.terrain);
    draw_terrain_cells(s, &mut chart, cell, (lo, hi))?;
    let planned: Vec<(f64, f64)> = s.front.solutions[s.picked]
        .waypoints
        .iter()
        .map(|w| (w[0], s.vy(w[1])))
        .collect();
    let xy = |track: &[([f64; 2], f64, f64)]| -> Vec<(f64, f64)> {
        track.iter().map(|(p, _, _)| (p[0], s.vy(p[1]))).collect()
    };
    // Widest first, so each stays visible where they run together.
    line(&mut chart, xy(&t.flown), FLOWN, 4, "flown (the log)")?;
    line(&mut chart, planned, PLANNED, 2, "planned")?;
    line(
        &mut chart,
        xy(&t.simulated),
        SIMULATED,
        1,
        "simulated (ArduPilot Copter defaults)",
    )?;
    draw_start_and_goal(s, &mut chart)?;
    draw_legend(s, &mut chart)?;
    draw_colour_bar(s, &bar_area, (lo, hi))?;
    root.present()
}

fn profile<DB: DrawingBackend>(
    s: &Scene,
    t: &Tracks,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let data = profile_data(s);
    let length = t.planned_stations.last().copied().unwrap_or(0.0).max(1e-9);
    // The ground is measured in the frame's metres; the tracks' stations
    // in the local metric frame's: the two differ by the projections'
    // scale (under 0.1 %), which is taken out.
    let frame_length = data.at.last().copied().unwrap_or(1.0).max(1e-9);
    let k = length / frame_length;
    let ground: Vec<(f64, f64)> = data.ground.iter().map(|&(d, g)| (d * k, g)).collect();
    let planned: Vec<(f64, f64)> = t
        .planned_stations
        .iter()
        .zip(&s.front.solutions[s.picked].waypoints)
        .map(|(&d, w)| (d, w[2]))
        .collect();
    let along = |track: &[([f64; 2], f64, f64)]| -> Vec<(f64, f64)> {
        track.iter().map(|&(_, z, d)| (d, z)).collect()
    };
    let (flown, simulated) = (along(&t.flown), along(&t.simulated));
    let all: Vec<(f64, f64)> = planned
        .iter()
        .chain(&flown)
        .chain(&simulated)
        .copied()
        .collect();
    let (g_min, top) = profile_heights(s.front.problem.altitude_max, &ground, &all);
    let g_min = g_min.min(all.iter().map(|p| p.1).fold(f64::INFINITY, f64::min));
    let caption = format!(
        "{}: profile of path #{} planned, simulated and flown",
        s.front.scenario, s.picked
    );
    let mut chart = profile_chart(root, &caption, length, (g_min, top))?;
    draw_band_and_ground(&mut chart, s, ground, g_min)?;
    // The flown fixes as dots (at the ends of the path, takeoff, landing
    // and time on the ground, many share one station), under the lines.
    chart
        .draw_series(flown.iter().map(|&c| Circle::new(c, 3, FLOWN.filled())))?
        .label("flown (the log)")
        .legend(|(x, y)| Circle::new((x + 8, y), 3, FLOWN.filled()));
    line(&mut chart, planned, PLANNED, 2, "planned")?;
    line(&mut chart, simulated, SIMULATED, 1, "simulated")?;
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()
}
