//! The convergence picture of one scenario as a hand-written SVG: median
//! hypervolume against cost-function calls, one line per algorithm, with a
//! band between the first and third quartiles over the seeds. SVG keeps
//! the picture exact and dependency-free and opens in any browser.

use super::report::Summary;
use std::fmt::Write;

const WIDTH: f64 = 900.0;
const HEIGHT: f64 = 560.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 200.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;

/// One colour per algorithm (Okabe-Ito, then Tableau), in table order: as
/// many as there are algorithms, so no two lines share one.
pub const COLOURS: [&str; 13] = [
    "#000000", "#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7",
    "#8c564b", "#7f7f7f", "#bcbd22", "#17becf", "#9467bd",
];

/// A round axis step near `span / 5`.
fn tick_step(span: f64) -> f64 {
    if span <= 0.0 {
        return 1.0;
    }
    let raw = span / 5.0;
    let power = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * power)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The plot area and the scales that map (evaluations, hypervolume) into it.
struct Axes {
    x_max: f64,
    y_max: f64,
    /// Width and height of the plot area inside the margins.
    pw: f64,
    ph: f64,
}

impl Axes {
    /// Axes spanning every summary's convergence: x to the largest
    /// evaluation count (at least 1), y to 5 % above the largest third
    /// quartile (at most 1; 1 when every value is 0).
    fn for_summaries(summaries: &[Summary]) -> Axes {
        let x_max = summaries
            .iter()
            .flat_map(|s| s.convergence.iter().map(|c| c[0]))
            .fold(0.0, f64::max)
            .max(1.0);
        let y_max = summaries
            .iter()
            .flat_map(|s| s.convergence.iter().map(|c| c[3]))
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let y_max = if y_max > 0.0 {
            (y_max * 1.05).min(1.0)
        } else {
            1.0
        };
        Axes {
            x_max,
            y_max,
            pw: WIDTH - LEFT - RIGHT,
            ph: HEIGHT - TOP - BOTTOM,
        }
    }

    fn px(&self, x: f64) -> f64 {
        LEFT + self.pw * x / self.x_max
    }

    fn py(&self, y: f64) -> f64 {
        TOP + self.ph * (1.0 - y / self.y_max)
    }

    /// `x,y` pairs of evaluations against column `k` (1, 2, 3: first
    /// quartile, median, third quartile) of `points`, space-separated.
    fn points<'a>(&self, points: impl Iterator<Item = &'a [f64; 4]>, k: usize) -> String {
        points
            .map(|p| format!("{:.1},{:.1}", self.px(p[0]), self.py(p[k])))
            .collect::<Vec<String>>()
            .join(" ")
    }
}

/// The SVG document for `scenario`.
pub fn convergence_svg(scenario: &str, summaries: &[Summary]) -> String {
    let a = Axes::for_summaries(summaries);
    let mut s = String::new();
    write_canvas_and_title(&mut s, scenario, &a);
    write_grid(&mut s, &a);
    write_frame_and_axis_labels(&mut s, &a);
    // Bands, then lines on top, then the legend.
    write_quartile_bands(&mut s, summaries, &a);
    write_median_lines_and_legend(&mut s, summaries, &a);
    s.push_str("</svg>\n");
    s
}

/// The opening `<svg>` tag, a white background and the caption.
fn write_canvas_and_title(s: &mut String, scenario: &str, a: &Axes) {
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}: hypervolume against evaluations (median, quartile band over seeds)</text>"#,
        LEFT + a.pw / 2.0,
        escape(scenario)
    );
}

/// Grid lines at round steps of both axes, with their tick labels.
fn write_grid(s: &mut String, a: &Axes) {
    let xs = tick_step(a.x_max);
    let mut t = 0.0;
    while t <= a.x_max + 1e-9 {
        let x = a.px(t);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{:.1}" stroke="#e0e0e0"/>"##,
            TOP + a.ph
        );
        let _ = writeln!(
            s,
            r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{t:.0}</text>"#,
            TOP + a.ph + 18.0
        );
        t += xs;
    }
    let ys = tick_step(a.y_max);
    let mut t = 0.0;
    while t <= a.y_max + 1e-9 {
        let y = a.py(t);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e0e0e0"/>"##,
            LEFT + a.pw
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{t:.2}</text>"#,
            LEFT - 6.0,
            y + 4.0
        );
        t += ys;
    }
}

/// The plot area's border and the names of both axes.
fn write_frame_and_axis_labels(s: &mut String, a: &Axes) {
    let (pw, ph) = (a.pw, a.ph);
    let _ = writeln!(
        s,
        r#"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">cost-function evaluations</text>"#,
        LEFT + pw / 2.0,
        HEIGHT - 15.0
    );
    let _ = writeln!(
        s,
        r#"<text x="18" y="{:.1}" text-anchor="middle" transform="rotate(-90 18 {:.1})">hypervolume</text>"#,
        TOP + ph / 2.0,
        TOP + ph / 2.0
    );
}

/// Per algorithm, the band between the first and third quartiles.
fn write_quartile_bands(s: &mut String, summaries: &[Summary], a: &Axes) {
    for (i, sum) in summaries.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        if !sum.convergence.is_empty() {
            let _ = writeln!(
                s,
                r#"<polygon points="{} {}" fill="{c}" fill-opacity="0.15" stroke="none"/>"#,
                a.points(sum.convergence.iter(), 3),
                a.points(sum.convergence.iter().rev(), 1)
            );
        }
    }
}

/// Per algorithm, the median line and its legend entry.
fn write_median_lines_and_legend(s: &mut String, summaries: &[Summary], a: &Axes) {
    for (i, sum) in summaries.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="2"/>"#,
            a.points(sum.convergence.iter(), 2)
        );
        let ly = TOP + 10.0 + 20.0 * i as f64;
        let lx = LEFT + a.pw + 15.0;
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{c}" stroke-width="3"/>"#,
            lx + 25.0
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}">{}</text>"#,
            lx + 32.0,
            ly + 4.0,
            escape(sum.algorithm.label())
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_steps_are_round() {
        assert_eq!(tick_step(66_700.0), 20_000.0);
        assert_eq!(tick_step(1.0), 0.2);
        assert_eq!(tick_step(0.8), 0.2);
        assert_eq!(tick_step(0.0), 1.0);
    }
}
