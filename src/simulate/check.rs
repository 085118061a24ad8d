//! The flown trajectory sampled in time and checked: height above the
//! ground, distance from the planned path, the altitude band, threats and
//! zones.

use super::{Axes, Model, Phase, Piece, Vehicle, energy_wh};
use crate::front::FrontFile;
use crate::problem::Terrain;
use serde_json::{Value, json};

/// Where a worst value happened: time, frame position, the value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Worst {
    pub value: f64,
    pub t: f64,
    /// `[x, y, z_abs]`, frame units (z metres above sea level).
    pub at: [f64; 3],
}

impl Worst {
    fn none(value: f64) -> Worst {
        Worst {
            value,
            t: 0.0,
            at: [0.0; 3],
        }
    }

    fn json(&self) -> Value {
        json!({ "value": self.value, "t": self.t, "x": self.at[0], "y": self.at[1], "z": self.at[2] })
    }
}

/// What `nmopso simulate` finds.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub index: usize,
    pub model: Model,
    pub flight_time_s: f64,
    /// Takeoff, cruise and landing times, s.
    pub phase_s: [f64; 3],
    pub energy_wh: f64,
    /// Lowest height above the ground while cruising (between the end of
    /// the takeoff climb and the start of the landing descent), m.
    pub min_clearance: Worst,
    /// Highest height above the ground while cruising, m.
    pub max_agl: Worst,
    /// Largest 3D distance of a cruise sample from the planned path
    /// (takeoff and landing verticals included), m.
    pub max_cross_track: Worst,
    /// Fixed-wing turns drawn tighter than the bank limit allows, to fit
    /// between their legs (0 for the multirotor).
    pub tight_turns: usize,
    pub band: [f64; 2],
    /// Whether the planned polyline keeps the band (None: the front file
    /// predates the clearance fields).
    pub planned_in_band: Option<bool>,
    pub flown_in_band: bool,
    /// Smallest horizontal distance from a sample to a threat's edge, m
    /// (negative: inside; None: no threats).
    pub min_threat_gap: Option<Worst>,
    /// The lowest sample of the takeoff and the landing when it is below
    /// the ground (by more than 1 cm): the climb-out or the approach meets
    /// the terrain (None: it does not).
    pub ground_strike: Option<Worst>,
    /// Samples inside a no-fly zone, and the first of them.
    pub zone_samples: usize,
    pub first_in_zone: Option<Worst>,
    /// `[t, x, y, z]`, frame units.
    pub trajectory: Vec<[f64; 4]>,
}

/// Distance from `p` to the segment `a`-`b`, 3D.
fn to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let w = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let t = if len2 > 0.0 {
        ((w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [w[0] - t * d[0], w[1] - t * d[1], w[2] - t * d[2]];
    (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt()
}

/// Position at time `t` (metres) and the phase, walking `pieces` from
/// `*k` (times only grow, so the walk is linear overall).
fn at_time(pieces: &[Piece], start: &[f64], k: &mut usize, t: f64) -> ([f64; 3], Phase) {
    while *k + 1 < pieces.len() && t > start[*k] + pieces[*k].duration {
        *k += 1;
    }
    let p = &pieces[*k];
    let f = if p.duration > 0.0 {
        ((t - start[*k]) / p.duration).clamp(0.0, 1.0)
    } else {
        1.0
    };
    (super::lerp(p.a, p.b, f), p.phase)
}

/// The sample times: every `1 / rate` s from 0, and the end.
fn times(total: f64, rate: f64) -> Vec<f64> {
    let n = (total * rate).floor() as usize;
    let mut out: Vec<f64> = (0..=n).map(|k| k as f64 / rate).collect();
    if out.last().is_some_and(|&t| total - t > 1e-9) {
        out.push(total);
    }
    out
}

struct Scan {
    min_clearance: Worst,
    max_agl: Worst,
    cross: Worst,
    edge_low: Worst,
    threat: Option<Worst>,
    zone_samples: usize,
    first_in_zone: Option<Worst>,
    out_of_band: bool,
}

/// Check one sample at `t`, metres `m`, frame `f`.
fn scan_sample(
    scan: &mut Scan,
    front: &FrontFile,
    terrain: &Terrain,
    axes: Axes,
    plan: &[[f64; 3]],
    sample: (f64, [f64; 3], Phase),
) {
    let (t, m, phase) = sample;
    let f = axes.to_frame(m);
    let here = |value| Worst { value, t, at: f };
    let p = &front.problem;
    let agl = f[2] - terrain.height_at(f[0], f[1]);
    if phase != Phase::Cruise && agl < scan.edge_low.value {
        scan.edge_low = here(agl);
    }
    if phase == Phase::Cruise {
        if agl < scan.min_clearance.value {
            scan.min_clearance = here(agl);
        }
        if agl > scan.max_agl.value {
            scan.max_agl = here(agl);
        }
        scan.out_of_band |= agl < p.altitude_min || agl > p.altitude_max;
        let cross = plan
            .windows(2)
            .map(|s| to_segment(m, s[0], s[1]))
            .fold(f64::INFINITY, f64::min);
        if cross > scan.cross.value {
            scan.cross = here(cross);
        }
    }
    for th in &p.threats {
        let c = axes.to_metres([th.x, th.y, 0.0]);
        let gap = (m[0] - c[0]).hypot(m[1] - c[1]) - th.radius * axes.unit();
        if scan.threat.is_none_or(|w| gap < w.value) {
            scan.threat = Some(here(gap));
        }
    }
    // In a zone's area and between its floor and ceiling (AGL limits over
    // the ground under the sample).
    let ground = terrain.height_at(f[0], f[1]);
    let inside = |z: &crate::zones::Zone| {
        z.contains(f[0], f[1]) && z.limits().separation(f, f, &ground) == 0.0
    };
    if p.zones.iter().any(inside) {
        scan.zone_samples += 1;
        scan.first_in_zone.get_or_insert(here(0.0));
    }
}

/// Sample `pieces` and check every sample.
pub(super) fn report(
    front: &FrontFile,
    index: usize,
    terrain: &Terrain,
    model: &Model,
    axes: Axes,
    plan: &[[f64; 3]],
    pieces: &[Piece],
) -> Report {
    let mut start = Vec::with_capacity(pieces.len());
    let mut total = 0.0;
    let mut phase_s = [0.0; 3];
    for p in pieces {
        start.push(total);
        total += p.duration;
        phase_s[p.phase as usize] += p.duration;
    }
    let mut scan = Scan {
        min_clearance: Worst::none(f64::INFINITY),
        max_agl: Worst::none(f64::NEG_INFINITY),
        cross: Worst::none(0.0),
        edge_low: Worst::none(f64::INFINITY),
        threat: None,
        zone_samples: 0,
        first_in_zone: None,
        out_of_band: false,
    };
    let mut trajectory = Vec::new();
    let mut k = 0;
    for t in times(total, model.rate) {
        let (m, phase) = at_time(pieces, &start, &mut k, t);
        scan_sample(&mut scan, front, terrain, axes, plan, (t, m, phase));
        let f = axes.to_frame(m);
        trajectory.push([t, f[0], f[1], f[2]]);
    }
    let p = &front.problem;
    let s = &front.solutions[index];
    let planned_in_band = s
        .clearance()
        .map(|(min, _, max, _)| min >= p.altitude_min && max <= p.altitude_max);
    Report {
        index,
        model: *model,
        flight_time_s: total,
        phase_s,
        energy_wh: energy_wh(pieces, model),
        min_clearance: scan.min_clearance,
        max_agl: scan.max_agl,
        max_cross_track: scan.cross,
        tight_turns: 0,
        band: [p.altitude_min, p.altitude_max],
        planned_in_band,
        flown_in_band: !scan.out_of_band,
        min_threat_gap: scan.threat,
        ground_strike: (scan.edge_low.value < -0.01).then_some(scan.edge_low),
        zone_samples: scan.zone_samples,
        first_in_zone: scan.first_in_zone,
        trajectory,
    }
}

impl Report {
    /// True when the flown trajectory leaves the band the planned one keeps.
    pub fn leaves_band(&self) -> bool {
        self.planned_in_band == Some(true) && !self.flown_in_band
    }

    /// Every model parameter, as the JSON names them.
    pub fn model_json(&self) -> Value {
        let m = &self.model;
        match m.vehicle {
            Vehicle::Multirotor => json!({
                "corner": "chord",
                "hold": m.hold.name(),
                "speed_m_s": m.speed,
                "speed_up_m_s": m.speed_up,
                "speed_dn_m_s": m.speed_dn,
                "radius_m": m.radius,
                "land_speed_m_s": m.land_speed,
                "land_alt_low_m": m.land_alt_low,
                "wind_m_s": m.wind,
                "mass_kg": m.mass,
                "hover_power_w": m.hover_power,
                "speed_power_w_s2_m2": m.speed_power,
                "rate_hz": m.rate,
            }),
            Vehicle::FixedWing => json!({
                "corner": "arc",
                "hold": "air",
                "airspeed_m_s": m.plane.airspeed,
                "bank_deg": m.plane.bank_deg,
                "turn_radius_m": m.plane.turn_radius(),
                "climb_m_s": m.plane.climb,
                "sink_m_s": m.plane.sink,
                "wind_m_s": m.wind,
                "mass_kg": m.mass,
                "plane_power_w": m.plane.power,
                "rate_hz": m.rate,
            }),
        }
    }

    /// One member's entry of `simulate --pick all`: the document without
    /// the trajectory, the format and the front.
    pub fn summary_json(&self) -> Value {
        let mut doc = self.json("");
        if let Some(obj) = doc.as_object_mut() {
            for key in ["trajectory", "format", "front", "model", "vehicle"] {
                obj.remove(key);
            }
        }
        doc
    }

    /// The `--json` document (docs/outputs.md, "nmopso simulate").
    pub fn json(&self, front: &str) -> Value {
        json!({
            "format": "nmopso-simulate/1",
            "front": front,
            "pick": self.index,
            "vehicle": self.model.vehicle.name(),
            "model": self.model_json(),
            "flight_time_s": self.flight_time_s,
            "takeoff_s": self.phase_s[Phase::Takeoff as usize],
            "cruise_s": self.phase_s[Phase::Cruise as usize],
            "land_s": self.phase_s[Phase::Land as usize],
            "energy_wh": self.energy_wh,
            "min_clearance_m": self.min_clearance.value,
            "min_clearance_at": self.min_clearance.json(),
            "max_agl_m": self.max_agl.value,
            "max_cross_track_m": self.max_cross_track.value,
            "max_cross_track_at": self.max_cross_track.json(),
            "tight_turns": self.tight_turns,
            "altitude_band_m": self.band,
            "planned_in_band": self.planned_in_band,
            "flown_in_band": self.flown_in_band,
            "leaves_band": self.leaves_band(),
            "min_threat_gap_m": self.min_threat_gap.map(|w| w.value),
            "min_threat_gap_at": self.min_threat_gap.map(|w| w.json()),
            "ground_strike_at": self.ground_strike.map(|w| w.json()),
            "zone_samples": self.zone_samples,
            "first_in_zone_at": self.first_in_zone.map(|w| w.json()),
            "trajectory": self.trajectory,
        })
    }
}
