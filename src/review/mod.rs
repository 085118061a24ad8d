//! `nmopso review`: a flown track (a [`FlightLog`]) against the plan it
//! flew, one solution of a front file.
//!
//! Distances are measured in a local metric frame, the transverse Mercator
//! projection centred on the planned path's first point ([`crate::geo::tmerc`],
//! scale 1 there: it stretches lengths by less than 1e-6 within 9 km of
//! that point). The planned path is the solution's `geo` points
//! (latitude, longitude, altitude above sea level), joined by straight
//! lines. For each fix of the log:
//! - its cross-track is the horizontal distance to the nearest point of
//!   that polyline, and its station the distance along the polyline to
//!   that point;
//! - its height above the ground is its altitude less the front's terrain
//!   under it, where it is inside the front's map or within
//!   [`EDGE_SLACK`] of it (farther out, the terrain is not known and the
//!   fix has none).
//!
//! Every fix the log keeps counts ([`crate::flightlog`]: on the ground
//! before takeoff and after landing too), so the mean cross-track is over
//! the whole log and the lowest height above the ground may be a moment on
//! the ground; each worst moment carries its time and place to tell.

use crate::export::geo_points;
use crate::flightlog::FlightLog;
use crate::front::FrontFile;
use crate::geo::{self, Geo};
use crate::problem::Terrain;
use crate::types::Origin;
use crate::{Error, Result};
use proj4rs::Proj;
use serde_json::{Value, json};

/// The review document's `format`.
pub const FORMAT: &str = "nmopso-review/1";

/// How far outside the front's map (frame units: a `grid` frame's half
/// pixel, half a metre in the others) a fix still has a height above the
/// ground: a path may run along the map's edge, and a fix on it lands a
/// rounding off either side.
pub const EDGE_SLACK: f64 = 0.5;

/// One fix of the log, placed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Seconds after the log's first fix.
    pub t: f64,
    pub lat: f64,
    pub lon: f64,
    /// Altitude above mean sea level, m.
    pub alt: f64,
    /// The front's frame coordinates of the fix.
    pub frame: [f64; 2],
    /// Horizontal distance from the planned path, m.
    pub cross_track: f64,
    /// Distance along the planned path to its nearest point, m.
    pub station: f64,
    /// Height above the front's terrain, m (None outside the map).
    pub agl: Option<f64>,
}

/// A worst moment: the sample where it happened and its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moment {
    pub value: f64,
    pub sample: Sample,
}

impl Moment {
    fn json(&self) -> Value {
        let s = &self.sample;
        json!({ "value_m": self.value, "t_s": s.t, "lat": s.lat, "lon": s.lon, "alt_m": s.alt })
    }
}

/// What the review finds.
#[derive(Debug, Clone, PartialEq)]
pub struct Review {
    pub index: usize,
    pub samples: Vec<Sample>,
    pub duration_s: f64,
    pub cross_track_mean_m: f64,
    pub cross_track_max: Moment,
    /// None when no fix is over the map.
    pub min_agl: Option<Moment>,
    /// Fixes outside the front's map (no height above ground).
    pub outside_map: usize,
    /// The planned path's length, m (the last station).
    pub planned_length_m: f64,
}

/// The planned path in the local metric frame, with the stations of its
/// vertices.
pub struct Plan {
    wgs84: Proj,
    local: Proj,
    /// `[east, north]`, m.
    pub points: Vec<[f64; 2]>,
    /// Distance along the path of each point, m.
    pub stations: Vec<f64>,
}

impl Plan {
    /// The local frame centred on `geo_points[0]` and the points in it.
    pub fn new(geo_points: &[[f64; 3]]) -> Result<Plan> {
        let first = geo_points
            .first()
            .ok_or_else(|| Error::field("front", "geo", "(empty)", "the path has no points"))?;
        let local = geo::proj(&geo::tmerc(Origin {
            lat: first[0],
            lon: first[1],
        }))?;
        let mut plan = Plan {
            wgs84: geo::proj(geo::WGS84)?,
            local,
            points: Vec::with_capacity(geo_points.len()),
            stations: Vec::with_capacity(geo_points.len()),
        };
        for p in geo_points {
            let q = plan.to_local(p[0], p[1])?;
            let d = plan
                .points
                .last()
                .zip(plan.stations.last())
                .map_or(0.0, |(a, s)| s + (q[0] - a[0]).hypot(q[1] - a[1]));
            plan.points.push(q);
            plan.stations.push(d);
        }
        Ok(plan)
    }

    /// `[east, north]` in metres of `(lat, lon)`.
    pub fn to_local(&self, lat: f64, lon: f64) -> Result<[f64; 2]> {
        geo::convert(&self.wgs84, &self.local, lon, lat).map_err(|reason| {
            Error::field(
                "flight log",
                "position",
                format!("(lat {lat}, lon {lon})"),
                reason,
            )
        })
    }

    /// `(distance, station)` of the local point `p`: the horizontal
    /// distance to the nearest point of the path and that point's distance
    /// along it.
    pub fn nearest(&self, p: [f64; 2]) -> (f64, f64) {
        if self.points.len() == 1 {
            let a = self.points[0];
            return ((p[0] - a[0]).hypot(p[1] - a[1]), 0.0);
        }
        let mut best = (f64::INFINITY, 0.0);
        for (k, w) in self.points.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let len2 = d[0] * d[0] + d[1] * d[1];
            let u = if len2 > 0.0 {
                (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let dist = (a[0] + u * d[0] - p[0]).hypot(a[1] + u * d[1] - p[1]);
            if dist < best.0 {
                best = (dist, self.stations[k] + u * len2.sqrt());
            }
        }
        best
    }

    /// The path's length, m.
    pub fn length(&self) -> f64 {
        self.stations.last().copied().unwrap_or(0.0)
    }
}

/// The conversion of `front`'s frame to and from WGS84, or an error naming
/// the file (`origin`).
pub fn front_geo(front: &FrontFile, origin: &str) -> Result<Geo> {
    let georef = front.problem.georef.ok_or_else(|| {
        Error::field(
            origin,
            "problem.georef",
            "(missing)",
            "the front is not georeferenced, so a flown track cannot be placed on it",
        )
    })?;
    Geo::new(georef)
}

/// Review `log` against solution `index` of `front` (read from `origin`)
/// over `terrain`.
///
/// Errors: the front is not georeferenced; a fix that cannot be projected.
pub fn review(
    front: &FrontFile,
    index: usize,
    origin: &str,
    terrain: &Terrain,
    log: &FlightLog,
) -> Result<Review> {
    let plan = Plan::new(geo_points(&front.solutions[index], origin, index)?)?;
    let geo = front_geo(front, origin)?;
    let [[x0, x1], [y0, y1]] = front.problem.map;
    let mut samples = Vec::with_capacity(log.fixes.len());
    for (k, f) in log.fixes.iter().enumerate() {
        let (cross_track, station) = plan.nearest(plan.to_local(f.lat, f.lon)?);
        let frame = geo.from_wgs84(f.lat, f.lon)?;
        let inside = (x0 - EDGE_SLACK..=x1 + EDGE_SLACK).contains(&frame[0])
            && (y0 - EDGE_SLACK..=y1 + EDGE_SLACK).contains(&frame[1]);
        let agl = inside.then(|| f.alt - terrain.height_at(frame[0], frame[1]));
        samples.push(Sample {
            t: log.t(k),
            lat: f.lat,
            lon: f.lon,
            alt: f.alt,
            frame,
            cross_track,
            station,
            agl,
        });
    }
    let worst = |value: fn(&Sample) -> Option<f64>, lower: bool| {
        samples
            .iter()
            .filter_map(|s| {
                value(s).map(|v| Moment {
                    value: v,
                    sample: *s,
                })
            })
            .reduce(|a, b| {
                let better = if lower {
                    b.value < a.value
                } else {
                    b.value > a.value
                };
                if better { b } else { a }
            })
    };
    let cross_track_max = worst(|s| Some(s.cross_track), false).ok_or_else(|| {
        Error::field(
            origin,
            "flight",
            "(no fixes)",
            "the log has no track to review",
        )
    })?;
    let min_agl = worst(|s| s.agl, true);
    let n = samples.len() as f64;
    Ok(Review {
        index,
        duration_s: log.duration_s(),
        cross_track_mean_m: samples.iter().map(|s| s.cross_track).sum::<f64>() / n,
        cross_track_max,
        min_agl,
        outside_map: samples.iter().filter(|s| s.agl.is_none()).count(),
        planned_length_m: plan.length(),
        samples,
    })
}

impl Review {
    /// The `nmopso-review/1` document; `simulated_s` is the simulated
    /// flight time of the same solution when it was flown.
    pub fn json(
        &self,
        front: &str,
        flight: &str,
        log: &FlightLog,
        simulated_s: Option<f64>,
    ) -> Value {
        let track: Vec<Value> = self
            .samples
            .iter()
            .map(|s| json!([s.t, s.lat, s.lon, s.alt, s.cross_track, s.agl]))
            .collect();
        json!({
            "format": FORMAT,
            "front": front,
            "flight": flight,
            "log_format": log.format.name(),
            "solution": self.index,
            "samples": self.samples.len(),
            "read": log.stats,
            "duration_s": self.duration_s,
            "simulated_flight_time_s": simulated_s,
            "planned_length_m": self.planned_length_m,
            "cross_track_mean_m": self.cross_track_mean_m,
            "cross_track_max_m": self.cross_track_max.value,
            "min_agl_m": self.min_agl.map(|m| m.value),
            "outside_map": self.outside_map,
            "worst": {
                "cross_track": self.cross_track_max.json(),
                "min_agl": self.min_agl.map(|m| m.json()),
            },
            "track_fields": ["t_s", "lat", "lon", "alt_m", "cross_track_m", "agl_m"],
            "track": track,
        })
    }
}
