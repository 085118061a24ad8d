//! F3, altitude keeping (eq. F3): how far the interior nodes' heights above
//! ground are from the middle of the band; inf for a node outside it.

use super::{Inputs, Objective};

/// F3, the altitude objective.
pub struct Altitude;

impl Objective for Altitude {
    fn key(&self) -> &'static str {
        "F3"
    }

    fn name(&self) -> &'static str {
        "altitude"
    }

    fn evaluate(&self, x: &Inputs) -> f64 {
        altitude_cost(x.nodes.iter().map(|p| p[2]), x.band[0], x.band[1])
    }
}

/// F3, eq. (F3): mean of `2 |h - h_mean| / (h_max - h_min)` over the interior
/// heights above ground, inf if one is outside the band.
pub fn altitude_cost(heights: impl ExactSizeIterator<Item = f64>, h_min: f64, h_max: f64) -> f64 {
    let n = heights.len();
    if n == 0 {
        return 0.0;
    }
    let mean = 0.5 * (h_min + h_max);
    let mut sum = 0.0;
    for h in heights {
        if !(h_min..=h_max).contains(&h) {
            return f64::INFINITY;
        }
        sum += 2.0 * (h - mean).abs() / (h_max - h_min);
    }
    sum / n as f64
}
