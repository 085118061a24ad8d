//! The paper's top views of a comparison ("top view of the paths generated
//! by the PSO-based algorithms", "... by NMOPSO and other meta-heuristic
//! algorithms"): one hand-written SVG per scenario with the map, the
//! threats, start and goal, and each algorithm's chosen path overlaid in
//! its own colour, with a legend.
//!
//! The chosen path of an algorithm is that of its median run: of its
//! feasible runs sorted by hypervolume, the one at index `(n - 1) / 2`
//! (ties by seed order), and of that run's front the member with the
//! smallest F = F1 + F2 + F3 + F4 (a single-objective algorithm's one
//! path). Algorithms without a feasible run are listed as such.

use super::Outcome;
use super::plot::COLOURS;
use crate::Result;
use crate::front::FrontFile;
use crate::metrics::{hv_reference, hypervolume};
use crate::optim::Algorithm;
use crate::problem::{Frame, Problem};
use std::fmt::Write;

/// An algorithm and its chosen path, if it found one.
pub type Chosen = (Algorithm, Option<Vec<[f64; 2]>>);

/// The chosen path (`(x, y)` of every waypoint, start and goal included) of
/// each algorithm on one scenario, in table order; `None` when it never
/// found a feasible path.
pub fn chosen_paths(outcomes: &[&Outcome], algorithms: &[Algorithm]) -> Result<Vec<Chosen>> {
    let mut out = Vec::with_capacity(algorithms.len());
    for &a in algorithms {
        let mut runs: Vec<(f64, &Outcome)> = outcomes
            .iter()
            .filter(|o| o.algorithm == a && !o.front.is_empty())
            .map(|o| (hypervolume(&o.front, hv_reference(&o.front)), *o))
            .collect();
        runs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.seed.cmp(&y.1.seed)));
        let path = match runs.get(runs.len().saturating_sub(1) / 2) {
            Some((_, o)) => {
                let front = FrontFile::read(&o.file)?;
                front
                    .solutions
                    .iter()
                    .min_by(|x, y| {
                        let f = |s: &crate::front::SolutionRecord| s.objectives.iter().sum::<f64>();
                        f(x).total_cmp(&f(y))
                    })
                    .map(|s| s.waypoints.iter().map(|w| [w[0], w[1]]).collect())
            }
            None => None,
        };
        out.push((a, path));
    }
    Ok(out)
}

const SIZE: f64 = 640.0;
const MARGIN: f64 = 40.0;
const LEGEND: f64 = 230.0;

/// The top view of `problem` with `paths` (from [`chosen_paths`]).
pub fn top_view_svg(problem: &Problem, paths: &[Chosen]) -> String {
    let b = &problem.bounds;
    let (w, h) = (b.x[1] - b.x[0], b.y[1] - b.y[0]);
    let map = MapArea {
        x0: b.x[0],
        y: b.y,
        scale: SIZE / w.max(h).max(f64::MIN_POSITIVE),
        grid: problem.frame == Frame::Grid,
    };
    let scale = map.scale;
    let width = 2.0 * MARGIN + w * scale + LEGEND;
    let height = 2.0 * MARGIN + h * scale;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#f4f1ea" stroke="#444"/>"##,
        map.px(b.x[0]),
        MARGIN,
        w * scale,
        h * scale
    );
    let _ = writeln!(
        s,
        r#"<text x="{MARGIN}" y="{:.0}" font-size="15">{}: top view of each algorithm's chosen path</text>"#,
        MARGIN - 14.0,
        escape(&problem.name)
    );
    write_threats(&mut s, problem, &map);
    write_paths(&mut s, problem, &map, paths);
    write_legend(&mut s, 2.0 * MARGIN + w * scale, paths);
    s.push_str("</svg>\n");
    s
}

/// Where the map is drawn: frame `(x, y)` to pixels, `scale` pixels a
/// frame unit, from the corner `x0` and the y range `y`.
struct MapArea {
    x0: f64,
    y: [f64; 2],
    scale: f64,
    /// A grid frame, whose rows grow southwards.
    grid: bool,
}

impl MapArea {
    /// The pixel column of frame `x`.
    fn px(&self, x: f64) -> f64 {
        MARGIN + (x - self.x0) * self.scale
    }

    /// The pixel row of frame `y`, north at the top, as `render` draws it:
    /// a grid frame's rows grow southwards (row 1 at the top), a metric
    /// frame's y grows northwards.
    fn py(&self, y: f64) -> f64 {
        if self.grid {
            MARGIN + (y - self.y[0]) * self.scale
        } else {
            MARGIN + (self.y[1] - y) * self.scale
        }
    }
}

/// Each threat as a disc, inside its dashed danger zone.
fn write_threats(s: &mut String, problem: &Problem, map: &MapArea) {
    for t in &problem.threats {
        let (cx, cy) = (map.px(t.x), map.py(t.y));
        let danger = (t.radius + problem.uav_size + problem.danger_distance) * map.scale;
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{danger:.1}" fill="none" stroke="#c0392b" stroke-dasharray="4 3" stroke-width="0.8"/>"##
        );
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="#e6a0a0" fill-opacity="0.6" stroke="#c0392b"/>"##,
            t.radius * map.scale
        );
    }
}

/// Each algorithm's chosen path in its colour (the first bold), then the
/// start and goal over them.
fn write_paths(s: &mut String, problem: &Problem, map: &MapArea, paths: &[Chosen]) {
    for (i, (_, path)) in paths.iter().enumerate() {
        if let Some(points) = path {
            let pts: Vec<String> = points
                .iter()
                .map(|p| format!("{:.1},{:.1}", map.px(p[0]), map.py(p[1])))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round"/>"#,
                pts.join(" "),
                COLOURS[i % COLOURS.len()],
                if i == 0 { 3.0 } else { 1.6 }
            );
        }
    }
    for (p, label) in [(problem.start, "start"), (problem.goal, "goal")] {
        let (x, y) = (map.px(p[0]), map.py(p[1]));
        let _ = writeln!(
            s,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="6" fill="#222"/><text x="{:.1}" y="{:.1}">{label}</text>"##,
            x + 9.0,
            y + 4.0
        );
    }
}

/// The legend at pixel column `lx`: one line per algorithm (those that
/// found nothing feasible say so), then the threat's symbol.
fn write_legend(s: &mut String, lx: f64, paths: &[Chosen]) {
    for (i, (a, path)) in paths.iter().enumerate() {
        let y = MARGIN + 10.0 + 20.0 * i as f64;
        let c = COLOURS[i % COLOURS.len()];
        let label = match path {
            Some(_) => escape(a.label()),
            None => format!("{} (nothing feasible)", escape(a.label())),
        };
        let _ = writeln!(
            s,
            r#"<line x1="{lx:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{c}" stroke-width="3"/><text x="{:.1}" y="{:.1}">{label}</text>"#,
            lx + 24.0,
            lx + 30.0,
            y + 4.0
        );
    }
    let y = MARGIN + 20.0 + 20.0 * paths.len() as f64;
    let _ = writeln!(
        s,
        r##"<circle cx="{:.1}" cy="{y:.1}" r="6" fill="#e6a0a0" stroke="#c0392b"/><text x="{:.1}" y="{:.1}">threat (dashed: danger zone)</text>"##,
        lx + 12.0,
        lx + 30.0,
        y + 4.0
    );
}

/// `s` with the characters SVG text cannot hold as they are escaped.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Source;

    #[test]
    fn the_top_view_places_threats_paths_and_legend_by_the_maps_scale() {
        // field: map [0, 100] x [0, 100], so scale 640 / 100 = 6.4 px per
        // metre, origin at (40, 40) px, y up. Threat 1 (30, 28, 8):
        // cx = 40 + 30 * 6.4 = 232.0, cy = 40 + (100 - 28) * 6.4 = 500.8,
        // r = 8 * 6.4 = 51.2; its danger zone 8 + 0.5 + 5 = 13.5 m, 86.4 px.
        // (A local frame: y grows northwards, so it is flipped; a grid
        // frame's rows are not.)
        // A path (0, 0) -> (100, 100): from (40, 680) to (680, 40).
        let problem = Source::load("field").unwrap().problem(None, None).unwrap();
        let paths = vec![
            (Algorithm::Nmopso, Some(vec![[0.0, 0.0], [100.0, 100.0]])),
            (Algorithm::Ga, None),
        ];
        let svg = top_view_svg(&problem, &paths);
        assert!(svg.contains(r#"cx="232.0" cy="500.8" r="51.2""#), "{svg}");
        assert!(svg.contains(r#"cx="232.0" cy="500.8" r="86.4""#), "{svg}");
        assert!(svg.contains(r##"points="40.0,680.0 680.0,40.0" fill="none" stroke="#000000""##));
        assert!(svg.contains(">NMOPSO</text>") && svg.contains(">GA (nothing feasible)</text>"));
        // The GA has no path: one polyline only.
        assert_eq!(svg.matches("<polyline").count(), 1);
    }
}
