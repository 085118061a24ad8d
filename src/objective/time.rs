//! F5, flight time: how much longer the vehicle takes along the path than
//! along the straight line from start to goal, at its cruise speed and its
//! climb and descent rates. A segment takes the longest of its horizontal
//! run at the cruise speed and its climb (or descent) at the climb (or
//! descent) rate, as a multirotor's waypoint controller flies it (ArduPilot
//! Copter slows a steep leg to keep its vertical speed within limits).
//!
//! `F5 = 1 - T_straight / T_path`, in `[0, 1)`: `T_path >= T_straight`
//! because a sum of maxima is at least the maximum of the sums, the
//! horizontal run of the path at least the straight line's, and its climb
//! (or descent) at least the net one. Like F1, it is inf when a segment is
//! shorter than `r_min`. Only for the metric frames, whose lengths are
//! metres.

use super::{Inputs, Objective};
use serde::{Deserialize, Serialize};

/// F5, the flight-time objective.
pub struct FlightTime;

impl Objective for FlightTime {
    fn key(&self) -> &'static str {
        "F5"
    }

    fn name(&self) -> &'static str {
        "time"
    }

    fn evaluate(&self, x: &Inputs) -> f64 {
        flight_time_cost(x.abs, x.r_min, &x.speeds)
    }
}

/// The vehicle's speeds that F5 times a path with, metres per second.
/// The defaults are ArduPilot Copter's: WPNAV_SPEED 10 m/s, WPNAV_SPEED_UP
/// 2.5 m/s, WPNAV_SPEED_DN 1.5 m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Speeds {
    /// Horizontal cruise speed.
    pub cruise: f64,
    /// Largest climb rate.
    pub climb: f64,
    /// Largest descent rate.
    pub descent: f64,
}

impl Default for Speeds {
    fn default() -> Speeds {
        Speeds {
            cruise: 10.0,
            climb: 2.5,
            descent: 1.5,
        }
    }
}

impl Speeds {
    /// Seconds from `a` to `b`, absolute points.
    #[inline]
    pub fn segment_time(&self, a: [f64; 3], b: [f64; 3]) -> f64 {
        let run = (b[0] - a[0]).hypot(b[1] - a[1]);
        let dz = b[2] - a[2];
        let vertical = if dz > 0.0 {
            dz / self.climb
        } else {
            -dz / self.descent
        };
        (run / self.cruise).max(vertical)
    }
}

/// F5 of the polyline `abs`: `1 - T_straight / T_path`; inf if a segment is
/// shorter than `r_min` (as F1), 0 for a path that takes no time.
pub fn flight_time_cost(abs: &[[f64; 3]], r_min: f64, speeds: &Speeds) -> f64 {
    let mut total = 0.0;
    for w in abs.windows(2) {
        if super::norm(super::sub(w[1], w[0])) < r_min {
            return f64::INFINITY;
        }
        total += speeds.segment_time(w[0], w[1]);
    }
    match (abs.first(), abs.last()) {
        (Some(&a), Some(&b)) if total > 0.0 => 1.0 - speeds.segment_time(a, b) / total,
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_level_detour_costs_its_extra_length() {
        // 300 m straight, flown as 200 m + 200 m at 10 m/s: 30 s against 40 s.
        let abs = [
            [0.0, 0.0, 50.0],
            [150.0, 132.28756555322954, 50.0],
            [300.0, 0.0, 50.0],
        ];
        let f = flight_time_cost(&abs, 1.0, &Speeds::default());
        assert!((f - 0.25).abs() < 1e-12, "{f}");
    }

    #[test]
    fn a_climb_is_timed_at_the_climb_rate() {
        // 100 m run with a 50 m climb: 10 s of run, 20 s of climb (2.5 m/s).
        // Straight: the same segment, so F5 = 0. Via a hop up 50 m then
        // level: 20 s climb (run 50 m: 5 s) + 5 s level = 25 s against 20 s.
        let s = Speeds::default();
        assert_eq!(s.segment_time([0.0; 3], [100.0, 0.0, 50.0]), 20.0);
        assert_eq!(s.segment_time([0.0, 0.0, 50.0], [0.0, 100.0, 20.0]), 20.0);
        let abs = [[0.0, 0.0, 0.0], [50.0, 0.0, 50.0], [100.0, 0.0, 50.0]];
        let f = flight_time_cost(&abs, 1.0, &s);
        assert!((f - (1.0 - 20.0 / 25.0)).abs() < 1e-12, "{f}");
    }

    #[test]
    fn a_short_segment_is_infeasible() {
        let abs = [[0.0; 3], [0.5, 0.0, 0.0], [100.0, 0.0, 0.0]];
        assert_eq!(
            flight_time_cost(&abs, 1.0, &Speeds::default()),
            f64::INFINITY
        );
    }
}
