//! What `export` makes of a simulation: the clearances the planned path
//! keeps and the flown trajectory breaks.
//!
//! - the flown trajectory comes closer to the ground than the UAV size
//!   where the planned one keeps it: refused without `--force`;
//! - its takeoff climb or landing approach goes below the ground;
//! - it enters a threat's cylinder, or a no-fly zone, that the planned
//!   path stays out of: refused without `--force`;
//! - it leaves the altitude band the planned one keeps: a warning.

use super::{Axes, Report, Worst, planned};
use crate::front::FrontFile;
use crate::problem::Terrain;

/// The breaks found: `refuse` without `--force`, `warn` always.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Verdict {
    pub refuse: Vec<String>,
    pub warn: Vec<String>,
}

fn at(front: &FrontFile, w: &Worst) -> String {
    let place = format!(
        "at t {:.1} s, x {:.2}, y {:.2}, {:.1} m above sea level",
        w.t, w.at[0], w.at[1], w.at[2]
    );
    match front
        .problem
        .georef
        .and_then(|g| crate::geo::Geo::new(g).ok())
    {
        Some(geo) => match geo.to_wgs84(w.at[0], w.at[1]) {
            Ok([lat, lon]) => format!("{place} (lat {lat:.6}, lon {lon:.6})"),
            Err(_) => place,
        },
        None => place,
    }
}

/// The smallest horizontal gap, metres, from the planned polyline `plan`
/// (metres) to a threat's edge (negative: inside), None without threats.
fn planned_threat_gap(front: &FrontFile, plan: &[[f64; 3]], axes: Axes) -> Option<f64> {
    let mut best: Option<f64> = None;
    for th in &front.problem.threats {
        let c = axes.to_metres([th.x, th.y, 0.0]);
        let r = th.radius * axes.unit();
        for s in plan.windows(2) {
            let gap = horizontal_to_segment([c[0], c[1]], s[0], s[1]) - r;
            best = Some(best.map_or(gap, |b: f64| b.min(gap)));
        }
    }
    best
}

fn horizontal_to_segment(p: [f64; 2], a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let w = [p[0] - a[0], p[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        ((w[0] * d[0] + w[1] * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (w[0] - t * d[0]).hypot(w[1] - t * d[1])
}

/// Whether the planned polyline (metres, absolute heights) passes through
/// a no-fly zone, looked at every 10 cm: in its area and between its floor
/// and ceiling, as the flown samples are judged (`check.rs`).
fn planned_enters_zone(
    front: &FrontFile,
    plan: &[[f64; 3]],
    axes: Axes,
    terrain: &Terrain,
) -> bool {
    let zones = &front.problem.zones;
    if zones.is_empty() {
        return false;
    }
    plan.windows(2).any(|s| {
        let len = (s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1]);
        let n = (len / 0.1).ceil().max(1.0) as usize;
        (0..=n).any(|k| {
            let t = k as f64 / n as f64;
            let f = axes.to_frame(std::array::from_fn(|c| s[0][c] + t * (s[1][c] - s[0][c])));
            let ground = terrain.height_at(f[0], f[1]);
            zones
                .iter()
                .any(|z| z.contains(f[0], f[1]) && z.limits().separation(f, f, &ground) == 0.0)
        })
    })
}

/// Compare `report`, the simulation of solution `report.index` over
/// `terrain`, with the planned path; `size` is the UAV size in metres.
pub fn verdict(front: &FrontFile, report: &Report, size: f64, terrain: &Terrain) -> Verdict {
    let mut v = Verdict::default();
    let s = &front.solutions[report.index];
    let axes = Axes::of(front);
    let plan = planned(&s.waypoints, &s.agl, axes);
    let cruise = &plan[1..plan.len().saturating_sub(1).max(1)];
    let low = &report.min_clearance;
    if let Some(planned_min) = s.min_clearance
        && planned_min >= size
        && low.value < size
    {
        v.refuse.push(format!(
            "flown, it comes {:.2} m above the ground {}, closer than the UAV size ({size} m), where the planned path keeps {planned_min:.2} m",
            low.value,
            at(front, low)
        ));
    }
    if let Some(strike) = &report.ground_strike {
        v.refuse.push(format!(
            "flown, its takeoff or landing meets the ground, {:.2} m below it {}",
            -strike.value,
            at(front, strike)
        ));
    }
    if let (Some(flown), Some(planned)) = (
        report.min_threat_gap,
        planned_threat_gap(front, cruise, axes),
    ) && planned >= 0.0
        && flown.value < 0.0
    {
        v.refuse.push(format!(
            "flown, it enters a threat, {:.2} m inside its edge {}, where the planned path stays {planned:.2} m outside",
            -flown.value,
            at(front, &flown)
        ));
    }
    if let Some(first) = report.first_in_zone
        && !planned_enters_zone(front, cruise, axes, terrain)
    {
        v.refuse.push(format!(
            "flown, it enters a no-fly zone the planned path stays out of ({} samples inside, the first {})",
            report.zone_samples,
            at(front, &first)
        ));
    }
    if report.leaves_band() {
        let [lo, hi] = report.band;
        let mut parts = Vec::new();
        if low.value < lo {
            parts.push(format!("down to {:.1} m {}", low.value, at(front, low)));
        }
        if report.max_agl.value > hi {
            parts.push(format!(
                "up to {:.1} m {}",
                report.max_agl.value,
                at(front, &report.max_agl)
            ));
        }
        v.warn.push(format!(
            "flown, it leaves the altitude band {lo}..{hi} m above ground that the planned path keeps: {}",
            parts.join("; ")
        ));
    }
    v
}
