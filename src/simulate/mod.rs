//! `nmopso simulate`: how an ArduPilot Copter flies the mission that
//! `nmopso export --mission` writes (takeoff at the start, one waypoint per
//! path point, land at the goal), as a kinematic model, sampled in time and
//! checked against the ground, threats and zones the plan was made over.
//!
//! The model (docs/outputs.md, "nmopso simulate"), in metres east / north
//! of the frame's origin:
//! - takeoff: a vertical climb from the ground at the start to the first
//!   waypoint at WPNAV_SPEED_UP;
//! - waypoint legs at WPNAV_SPEED horizontally, each interior waypoint cut
//!   by a straight chord from the point `r` before it on the incoming leg to
//!   the point `r` after it on the outgoing leg (`r` = WPNAV_RADIUS, at most
//!   half of either leg's horizontal length); a leg whose climb or descent
//!   would exceed WPNAV_SPEED_UP / WPNAV_SPEED_DN is flown slower;
//! - wind: WPNAV_SPEED is held as the ground speed along the track, as
//!   ArduPilot Copter's position controller holds it, and the airspeed (for
//!   the power) is what the wind makes of it; [`Hold::Air`] holds the
//!   airspeed instead (the ground speed is what is left of it after the
//!   crab angle, plus the tail wind);
//! - landing: a vertical descent at the goal at WPNAV_SPEED_DN down to
//!   LAND_ALT_LOW above the ground, then at LAND_SPEED;
//! - constant speed on every piece: WPNAV_ACCEL is not modelled.
//!
//! The fixed-wing model (ArduPlane) is in [`plane`].

mod check;
pub mod plane;
mod verdict;

pub use check::{Report, Worst};
pub use plane::Plane;
pub use verdict::{Verdict, verdict};

use crate::front::FrontFile;
use crate::geo::Georef;
use crate::problem::Terrain;
use crate::types::Frame;
use crate::{Error, Result};

/// Most samples one simulation takes.
pub const MAX_SAMPLES: f64 = 1e7;

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;

/// The vehicle and its autopilot's parameters; the defaults are
/// ArduPilot Copter's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    /// WPNAV_SPEED, horizontal airspeed on the legs, m/s (default 10).
    pub speed: f64,
    /// WPNAV_SPEED_UP, climb rate limit, m/s (default 2.5).
    pub speed_up: f64,
    /// WPNAV_SPEED_DN, descent rate limit, m/s (default 1.5).
    pub speed_dn: f64,
    /// WPNAV_RADIUS, m (default 2).
    pub radius: f64,
    /// LAND_SPEED, the last part of the landing, m/s (default 0.5).
    pub land_speed: f64,
    /// LAND_ALT_LOW, height above the ground where the landing slows to
    /// LAND_SPEED, m (default 10).
    pub land_alt_low: f64,
    /// Wind towards the east and the north, m/s (default calm).
    pub wind: [f64; 2],
    /// Take-off mass, kg (default 2).
    pub mass: f64,
    /// Electrical power in a hover, W (default 200).
    pub hover_power: f64,
    /// Power added per (m/s)² of airspeed, W s²/m² (default 0.5).
    pub speed_power: f64,
    /// Samples a second (default 10).
    pub rate: f64,
    /// What the multirotor holds in wind (default: the ground speed).
    pub hold: Hold,
    /// The vehicle (default: multirotor).
    pub vehicle: Vehicle,
    /// The fixed-wing's parameters (used with [`Vehicle::FixedWing`]).
    pub plane: Plane,
}

/// What WPNAV_SPEED is in wind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    /// The ground speed along the track (ArduPilot Copter).
    Ground,
    /// The airspeed: wind changes the ground speed.
    Air,
}

impl Hold {
    pub const NAMES: [&'static str; 2] = ["ground", "air"];

    pub fn name(self) -> &'static str {
        match self {
            Hold::Ground => "ground",
            Hold::Air => "air",
        }
    }
}

impl std::str::FromStr for Hold {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Hold, String> {
        match s {
            "ground" => Ok(Hold::Ground),
            "air" => Ok(Hold::Air),
            _ => Err(format!("expected one of {}", Hold::NAMES.join(", "))),
        }
    }
}

/// The kind of vehicle flown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vehicle {
    /// ArduPilot Copter.
    Multirotor,
    /// ArduPlane.
    FixedWing,
}

impl Vehicle {
    pub const NAMES: [&'static str; 2] = ["multirotor", "fixed-wing"];

    pub fn name(self) -> &'static str {
        match self {
            Vehicle::Multirotor => "multirotor",
            Vehicle::FixedWing => "fixed-wing",
        }
    }
}

impl std::str::FromStr for Vehicle {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Vehicle, String> {
        match s {
            "multirotor" => Ok(Vehicle::Multirotor),
            "fixed-wing" => Ok(Vehicle::FixedWing),
            _ => Err(format!("expected one of {}", Vehicle::NAMES.join(", "))),
        }
    }
}

impl Default for Model {
    fn default() -> Model {
        Model {
            speed: 10.0,
            speed_up: 2.5,
            speed_dn: 1.5,
            radius: 2.0,
            land_speed: 0.5,
            land_alt_low: 10.0,
            wind: [0.0, 0.0],
            mass: 2.0,
            hover_power: 200.0,
            speed_power: 0.5,
            rate: 10.0,
            hold: Hold::Ground,
            vehicle: Vehicle::Multirotor,
            plane: Plane::default(),
        }
    }
}

impl Model {
    /// Every parameter finite and in its range, or an error naming its flag.
    pub fn check(&self) -> Result<()> {
        let positive = [
            ("--speed", self.speed),
            ("--speed-up", self.speed_up),
            ("--speed-dn", self.speed_dn),
            ("--land-speed", self.land_speed),
            ("--mass", self.mass),
            ("--rate", self.rate),
        ];
        for (flag, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::field(
                    "command line",
                    flag,
                    v,
                    "must be a number > 0",
                ));
            }
        }
        let at_least_zero = [
            ("--radius", self.radius),
            ("--land-alt-low", self.land_alt_low),
            ("--hover-power", self.hover_power),
            ("--speed-power", self.speed_power),
        ];
        for (flag, v) in at_least_zero {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::field(
                    "command line",
                    flag,
                    v,
                    "must be a number >= 0",
                ));
            }
        }
        if self.rate > 1000.0 {
            return Err(Error::field(
                "command line",
                "--rate",
                self.rate,
                "must be at most 1000 samples a second",
            ));
        }
        let [e, n] = self.wind;
        let (flag, speed) = match self.vehicle {
            Vehicle::Multirotor => ("--speed", self.speed),
            Vehicle::FixedWing => ("--airspeed", self.plane.airspeed),
        };
        if !(e.is_finite() && n.is_finite()) || e.hypot(n) >= speed {
            return Err(Error::field(
                "command line",
                "--wind",
                format!("{e},{n}"),
                format!("must be finite and slower than {flag} {speed} m/s"),
            ));
        }
        if self.vehicle == Vehicle::FixedWing {
            self.plane.check()?;
        }
        Ok(())
    }

    /// Power drawn at horizontal airspeed `v`, W (the fixed-wing's
    /// cruise power whatever `v`).
    pub fn power(&self, v: f64) -> f64 {
        match self.vehicle {
            Vehicle::Multirotor => self.hover_power + self.speed_power * v * v,
            Vehicle::FixedWing => self.plane.power,
        }
    }
}

/// What the vehicle is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Takeoff,
    Cruise,
    Land,
}

/// One straight piece of the flight at constant velocity, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub a: [f64; 3],
    pub b: [f64; 3],
    pub duration: f64,
    pub phase: Phase,
    /// Horizontal airspeed, m/s (for the power).
    pub airspeed: f64,
}

/// Frame units to metres east / north: `east = x * e`, `north = y * n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    pub e: f64,
    pub n: f64,
}

impl Axes {
    /// The axes of `front`'s frame: a `grid` frame's pixel size (its rows
    /// count southwards), one metre a unit in the others.
    pub fn of(front: &FrontFile) -> Axes {
        match (front.problem.frame, front.problem.georef) {
            (Frame::Grid, Some(Georef::Grid { pixel_scale, .. })) => Axes {
                e: pixel_scale[0],
                n: -pixel_scale[1],
            },
            (Frame::Grid, _) => Axes { e: 1.0, n: -1.0 },
            _ => Axes { e: 1.0, n: 1.0 },
        }
    }

    pub fn to_metres(self, p: [f64; 3]) -> [f64; 3] {
        [p[0] * self.e, p[1] * self.n, p[2]]
    }

    pub fn to_frame(self, p: [f64; 3]) -> [f64; 3] {
        [p[0] / self.e, p[1] / self.n, p[2]]
    }

    /// Metres of one horizontal frame unit (the mean of the two).
    pub fn unit(self) -> f64 {
        0.5 * (self.e.abs() + self.n.abs())
    }
}

/// The planned path as the mission flies it, metres: the ground at the
/// start, the waypoints, the ground at the goal.
pub fn planned(waypoints: &[[f64; 3]], agl: &[f64], axes: Axes) -> Vec<[f64; 3]> {
    let mut out: Vec<[f64; 3]> = waypoints.iter().map(|&p| axes.to_metres(p)).collect();
    if let (Some(&first), Some(&last), Some(&h0), Some(&hn)) =
        (out.first(), out.last(), agl.first(), agl.last())
    {
        out.insert(0, [first[0], first[1], first[2] - h0]);
        out.push([last[0], last[1], last[2] - hn]);
    }
    out
}

fn horizontal(a: [f64; 3], b: [f64; 3]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

/// The cruise vertices: the first waypoint, the two ends of each corner's
/// chord, the last waypoint (points closer than a millimetre merged).
pub fn cruise_vertices(points: &[[f64; 3]], radius: f64) -> Vec<[f64; 3]> {
    let mut pts: Vec<[f64; 3]> = Vec::with_capacity(points.len());
    for &p in points {
        if pts
            .last()
            .is_none_or(|&q| horizontal(q, p).hypot(p[2] - q[2]) > 1e-3)
        {
            pts.push(p);
        }
    }
    let mut out = Vec::with_capacity(2 * pts.len());
    for (i, &p) in pts.iter().enumerate() {
        if i == 0 || i + 1 == pts.len() {
            out.push(p);
            continue;
        }
        let (prev, next) = (pts[i - 1], pts[i + 1]);
        let (h_in, h_out) = (horizontal(prev, p), horizontal(p, next));
        let r = radius.min(0.5 * h_in).min(0.5 * h_out);
        if r <= 0.0 {
            out.push(p);
            continue;
        }
        out.push(lerp(p, prev, r / h_in));
        out.push(lerp(p, next, r / h_out));
    }
    out
}

/// The pieces of the flight along the planned `points` (metres, the
/// mission's takeoff and landing ends included, as [`planned`] gives them).
pub fn fly(points: &[[f64; 3]], model: &Model) -> Result<Vec<Piece>> {
    let n = points.len();
    if n < 3 {
        return Err(Error::field(
            "front",
            "waypoints",
            n,
            "a path needs at least one waypoint",
        ));
    }
    let wind = model.wind[0].hypot(model.wind[1]);
    let mut pieces = Vec::new();
    let (ground0, first) = (points[0], points[1]);
    let takeoff_rate = if first[2] >= ground0[2] {
        model.speed_up
    } else {
        model.speed_dn
    };
    vertical(
        &mut pieces,
        [ground0, first],
        takeoff_rate,
        Phase::Takeoff,
        wind,
    );
    for pair in cruise_vertices(&points[1..n - 1], model.radius).windows(2) {
        pieces.push(leg(pair[0], pair[1], model));
    }
    let (last, ground_n) = (points[n - 2], points[n - 1]);
    let low = [
        last[0],
        last[1],
        (ground_n[2] + model.land_alt_low).min(last[2]),
    ];
    vertical(&mut pieces, [last, low], model.speed_dn, Phase::Land, wind);
    vertical(
        &mut pieces,
        [low, ground_n],
        model.land_speed,
        Phase::Land,
        wind,
    );
    Ok(pieces)
}

/// A vertical piece `ends[0]`-`ends[1]` at `rate`, if it has a length.
fn vertical(pieces: &mut Vec<Piece>, [a, b]: [[f64; 3]; 2], rate: f64, phase: Phase, wind: f64) {
    let dz = (b[2] - a[2]).abs();
    if dz > 0.0 {
        pieces.push(Piece {
            a,
            b,
            duration: dz / rate,
            phase,
            airspeed: wind,
        });
    }
}

/// One cruise leg `a`-`b`: its ground speed from the airspeed and the wind,
/// then slowed if its climb or descent would pass the limit.
fn leg(a: [f64; 3], b: [f64; 3], model: &Model) -> Piece {
    let h = horizontal(a, b);
    let dz = b[2] - a[2];
    let limit = if dz >= 0.0 {
        model.speed_up
    } else {
        model.speed_dn
    };
    if h < 1e-9 {
        let wind = model.wind[0].hypot(model.wind[1]);
        let duration = dz.abs() / limit;
        return Piece {
            a,
            b,
            duration,
            phase: Phase::Cruise,
            airspeed: wind,
        };
    }
    let u = [(b[0] - a[0]) / h, (b[1] - a[1]) / h];
    let [we, wn] = model.wind;
    let mut ground = match model.hold {
        Hold::Ground => model.speed,
        Hold::Air => crab_ground_speed(u, model.wind, model.speed),
    };
    if dz.abs() > 0.0 {
        ground = ground.min(limit * h / dz.abs());
    }
    let air = (ground * u[0] - we).hypot(ground * u[1] - wn);
    Piece {
        a,
        b,
        duration: h / ground,
        phase: Phase::Cruise,
        airspeed: air,
    }
}

/// Ground speed along the unit direction `u` of a vehicle holding
/// `airspeed` in `wind` and crabbing to keep the track:
/// `w·u + sqrt(V² - (w×u)²)`. `|wind| < airspeed` (Model::check), so the
/// root is real and the sum > 0.
pub fn crab_ground_speed(u: [f64; 2], wind: [f64; 2], airspeed: f64) -> f64 {
    let [we, wn] = wind;
    let along = we * u[0] + wn * u[1];
    let cross = we * u[1] - wn * u[0];
    along + (airspeed * airspeed - cross * cross).sqrt()
}

/// Energy of the flight, Wh: power over time plus m g of every climb.
pub fn energy_wh(pieces: &[Piece], model: &Model) -> f64 {
    let joules: f64 = pieces
        .iter()
        .map(|p| model.power(p.airspeed) * p.duration + model.mass * G * (p.b[2] - p.a[2]).max(0.0))
        .sum();
    joules / 3600.0
}

/// Simulate solution `index` of `front` over `terrain`.
pub fn simulate(
    front: &FrontFile,
    index: usize,
    terrain: &Terrain,
    model: &Model,
) -> Result<Report> {
    model.check()?;
    let s = &front.solutions[index];
    let axes = Axes::of(front);
    let plan = planned(&s.waypoints, &s.agl, axes);
    let pieces = match model.vehicle {
        Vehicle::Multirotor => fly(&plan, model)?,
        Vehicle::FixedWing => plane::fly(&plan, model)?,
    };
    if pieces.is_empty() {
        return Err(Error::field(
            "front",
            format!("solutions[{index}].waypoints"),
            s.waypoints.len(),
            "the path has no length to fly",
        ));
    }
    let total: f64 = pieces.iter().map(|p| p.duration).sum();
    let samples = total * model.rate;
    if samples.is_nan() || samples > MAX_SAMPLES {
        return Err(Error::field(
            "command line",
            "--rate",
            model.rate,
            format!(
                "the flight takes {total:.0} s, more than {MAX_SAMPLES} samples at this rate; give a lower --rate"
            ),
        ));
    }
    let mut report = check::report(front, index, terrain, model, axes, &plan, &pieces);
    if model.vehicle == Vehicle::FixedWing {
        report.tight_turns = plane::tight_turns(&plan, model);
    }
    Ok(report)
}
