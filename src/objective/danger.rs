//! F2, threat danger (eqs. F2, ColisionT): the segments' nearness to every
//! threat cylinder and no-fly zone, inf inside a collision zone.

use super::{Inputs, Objective};
use crate::types::Threat;
use crate::zones::{Ground, Zone, ZoneSet};

/// F2, the threat-danger objective (threats and no-fly zones).
pub struct Danger;

impl Objective for Danger {
    fn key(&self) -> &'static str {
        "F2"
    }

    fn name(&self) -> &'static str {
        "threat"
    }

    fn evaluate(&self, x: &Inputs) -> f64 {
        threat_and_zone_cost(
            x.abs,
            x.threats,
            x.zones,
            x.uav_size,
            x.danger_distance,
            x.ground,
        )
    }
}

/// Squared horizontal distance from `(cx, cy)` to the segment `a`-`b`.
#[inline]
fn distance_to_segment_squared(cx: f64, cy: f64, a: [f64; 3], b: [f64; 3]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (px, py) = (cx - a[0], cy - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (px - t * dx, py - t * dy);
    ex * ex + ey * ey
}

/// Horizontal distance from `(cx, cy)` to the segment `a`-`b`.
pub fn distance_to_segment(cx: f64, cy: f64, a: [f64; 3], b: [f64; 3]) -> f64 {
    distance_to_segment_squared(cx, cy, a, b).sqrt()
}

/// F2, eqs. (F2, ColisionT), averaged over `K (n + 1)` segment-threat pairs.
///
/// Most segments are far from most threats, so a pair whose bounding boxes
/// are farther apart than the danger zone is skipped before its distance is
/// computed. The test is conservative (a margin of 1e-9 relative and 1e-6
/// frame units, far above the rounding error of the distance for any map
/// under 1e9 units): a skipped pair would have contributed 0, so the sum,
/// taken pair by pair in threat order, is the same to the bit as without it.
pub fn threat_cost(abs: &[[f64; 3]], threats: &[Threat], size: f64, danger: f64) -> f64 {
    let segments = abs.len().saturating_sub(1);
    if threats.is_empty() || segments == 0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for t in threats {
        if !cylinder_terms(abs, t, size, danger, &mut sum) {
            return f64::INFINITY;
        }
    }
    sum / (threats.len() * segments) as f64
}

/// Add the F2 terms of the cylinder `t` with every segment of `abs` to
/// `sum`, segment by segment; false (and `sum` partial) if a segment enters
/// its collision zone. The body of [`threat_cost`]'s loop, shared with the
/// circle zones so a circle zone and the same cylinder as a threat give the
/// same bits.
#[inline(always)]
fn cylinder_terms(abs: &[[f64; 3]], t: &Threat, size: f64, danger: f64, sum: &mut f64) -> bool {
    let collide = size + t.radius;
    let safe = collide + danger;
    let reach = safe * (1.0 + 1e-9) + 1e-6;
    let (x0, x1, y0, y1) = (t.x - reach, t.x + reach, t.y - reach, t.y + reach);
    let Some((&first, rest)) = abs.split_first() else {
        return true;
    };
    let mut previous = first;
    for &b in rest {
        let a = std::mem::replace(&mut previous, b);
        if (a[0] < x0 && b[0] < x0)
            || (a[0] > x1 && b[0] > x1)
            || (a[1] < y0 && b[1] < y0)
            || (a[1] > y1 && b[1] > y1)
        {
            continue;
        }
        // Compare squares first: no square root for a pair out of range.
        let d2 = distance_to_segment_squared(t.x, t.y, a, b);
        if d2 >= safe * safe {
            continue;
        }
        if d2 <= collide * collide {
            return false;
        }
        *sum += 1.0 - (d2.sqrt() - collide) / danger;
    }
    true
}

/// F2 with no-fly zones (SPEC section 1, "No-fly zones"): the threats' terms
/// as in [`threat_cost`], then each zone's with every segment, averaged over
/// `(K + Z) (n + 1)` pairs. A zone's term comes from `g`, the horizontal
/// gap from the segment to it ([`Zone::gap`]): inf for `g <= D`,
/// `1 - (g - D) / S` for `D < g < D + S`, 0 beyond. A circle zone's is
/// computed as a threat's (`g = d - R`), so it equals that threat's to the
/// bit. A polygon more than `D + S` away by bounding boxes (the same margin
/// as [`threat_cost`]'s cull) is skipped: its term would be 0. With no
/// zones this is [`threat_cost`], bit for bit.
///
/// A zone with a floor or a ceiling (SPEC "Floors and ceilings") takes
/// `g`, the 3D gap [`ZoneSet::gap_3d`]: the horizontal gap when the
/// segment's height range meets the zone's, else `sqrt(g_h^2 + v^2)` with
/// `v` the vertical separation, AGL limits measured over `ground`. Its
/// pairs are culled as the polygons' are, and by the horizontal gap, which
/// the 3D gap never falls below. Zones without limits keep the prism terms
/// above, to the bit.
pub fn threat_and_zone_cost<G: Ground + ?Sized>(
    abs: &[[f64; 3]],
    threats: &[Threat],
    zones: &ZoneSet,
    size: f64,
    danger: f64,
    ground: &G,
) -> f64 {
    let segments = abs.len().saturating_sub(1);
    if zones.is_empty() || segments == 0 {
        return threat_cost(abs, threats, size, danger);
    }
    let mut sum = 0.0;
    for t in threats {
        if !cylinder_terms(abs, t, size, danger, &mut sum) {
            return f64::INFINITY;
        }
    }
    let safe = size + danger;
    let reach = safe * (1.0 + 1e-9) + 1e-6;
    for (k, (zone, bbox)) in zones.with_boxes().enumerate() {
        if !zone.limits().is_none() {
            for w in abs.windows(2) {
                let (a, b) = (w[0], w[1]);
                if !bbox.near(a, b, reach) || zones.gap(k, a, b) >= safe {
                    continue;
                }
                let g = zones.gap_3d(k, a, b, ground);
                if g >= safe {
                    continue;
                }
                if g <= size {
                    return f64::INFINITY;
                }
                sum += 1.0 - (g - size) / danger;
            }
            continue;
        }
        match *zone {
            Zone::Circle { x, y, radius, .. } => {
                if !cylinder_terms(abs, &Threat { x, y, radius }, size, danger, &mut sum) {
                    return f64::INFINITY;
                }
            }
            Zone::Polygon { .. } => {
                for w in abs.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    if !bbox.near(a, b, reach) {
                        continue;
                    }
                    let g = zones.gap(k, a, b);
                    if g >= safe {
                        continue;
                    }
                    if g <= size {
                        return f64::INFINITY;
                    }
                    sum += 1.0 - (g - size) / danger;
                }
            }
        }
    }
    sum / ((threats.len() + zones.len()) * segments) as f64
}
