//! The fixed-wing model: how ArduPlane flies the mission `nmopso export
//! --mission` writes (docs/outputs.md, "The fixed-wing model"), in metres.
//!
//! - The airspeed AIRSPEED_CRUISE (formerly TRIM_ARSPD_CM) is held; wind
//!   changes the ground speed along the track (the crab formula of the
//!   multirotor's held-airspeed case), not the ground track.
//! - Turns: at each interior waypoint a circular arc tangent to both legs,
//!   of radius `r = v² / (g tan(bank))` from the bank limit ROLL_LIMIT_DEG
//!   (formerly LIM_ROLL_CD), starting `r tan(θ/2)` before the waypoint
//!   (θ the turn angle). Where that would pass half of either leg the arc
//!   is drawn tighter to fit, and the turn is counted in `tight_turns`.
//! - Height: the target is the planned height, linear along each leg (and
//!   along each arc from the height where it leaves the incoming leg to the
//!   height where it meets the outgoing one); the flown height follows it
//!   with the climb and sink rates limited to TECS_CLMB_MAX and
//!   TECS_SINK_MAX, so a steep planned climb is flown late, not slower.
//! - Takeoff: from the ground below the first waypoint, heading along the
//!   first leg, climbing at TECS_CLMB_MAX until the height meets the target.
//! - Landing: from the last waypoint straight on along the last leg's
//!   heading, sinking at TECS_SINK_MAX to the ground height of the goal
//!   (the touchdown lies `h v / sink` beyond the goal).

use super::{G, Model, Phase, Piece, crab_ground_speed};
use crate::{Error, Result};

/// ArduPlane's parameters; the defaults are its published ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// AIRSPEED_CRUISE (TRIM_ARSPD_CM), m/s (default 12).
    pub airspeed: f64,
    /// ROLL_LIMIT_DEG (LIM_ROLL_CD / 100), degrees (default 45).
    pub bank_deg: f64,
    /// TECS_CLMB_MAX, m/s (default 5).
    pub climb: f64,
    /// TECS_SINK_MAX, m/s (default 5).
    pub sink: f64,
    /// Electrical power in cruise, W (default 100).
    pub power: f64,
}

impl Default for Plane {
    fn default() -> Plane {
        Plane {
            airspeed: 12.0,
            bank_deg: 45.0,
            climb: 5.0,
            sink: 5.0,
            power: 100.0,
        }
    }
}

/// The longest straight step of the discretised track, m.
const STEP: f64 = 0.5;

impl Plane {
    /// Every parameter finite and in its range, or an error naming its flag.
    pub fn check(&self) -> Result<()> {
        for (flag, v) in [
            ("--airspeed", self.airspeed),
            ("--climb", self.climb),
            ("--sink", self.sink),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::field(
                    "command line",
                    flag,
                    v,
                    "must be a number > 0",
                ));
            }
        }
        if !(self.bank_deg.is_finite() && self.bank_deg > 0.0 && self.bank_deg < 90.0) {
            return Err(Error::field(
                "command line",
                "--bank",
                self.bank_deg,
                "must be an angle in degrees, > 0 and < 90",
            ));
        }
        if !(self.power.is_finite() && self.power >= 0.0) {
            return Err(Error::field(
                "command line",
                "--plane-power",
                self.power,
                "must be a number >= 0",
            ));
        }
        Ok(())
    }

    /// The turn radius `v² / (g tan(bank))`, m.
    pub fn turn_radius(&self) -> f64 {
        self.airspeed * self.airspeed / (G * self.bank_deg.to_radians().tan())
    }
}

/// A point of the horizontal track and the height the autopilot aims at
/// there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mark {
    p: [f64; 2],
    target: f64,
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

fn along(a: [f64; 3], b: [f64; 3], d: f64) -> ([f64; 2], f64) {
    let h = norm(sub([b[0], b[1]], [a[0], a[1]]));
    let t = if h > 0.0 {
        (d / h).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])],
        a[2] + t * (b[2] - a[2]),
    )
}

/// Marks every [`STEP`] m or less from `a` to `b` (not `a` itself).
fn straight(out: &mut Vec<Mark>, a: Mark, b: Mark) {
    let len = norm(sub(b.p, a.p));
    let n = (len / STEP).ceil().max(1.0) as usize;
    for k in 1..=n {
        let t = k as f64 / n as f64;
        out.push(Mark {
            p: [
                a.p[0] + t * (b.p[0] - a.p[0]),
                a.p[1] + t * (b.p[1] - a.p[1]),
            ],
            target: a.target + t * (b.target - a.target),
        });
    }
}

/// The arc at corner `q` (between legs `p`-`q` and `q`-`n`): where it
/// starts and ends on the legs, its marks, and whether it had to be drawn
/// tighter than `radius`.
fn arc(p: [f64; 3], q: [f64; 3], n: [f64; 3], radius: f64) -> (Mark, Vec<Mark>, bool) {
    let (q2, p2, n2) = ([q[0], q[1]], [p[0], p[1]], [n[0], n[1]]);
    let (h_in, h_out) = (norm(sub(q2, p2)), norm(sub(n2, q2)));
    let at_q = Mark {
        p: q2,
        target: q[2],
    };
    if h_in < 1e-9 || h_out < 1e-9 {
        return (at_q, vec![at_q], false);
    }
    let u1 = [(q2[0] - p2[0]) / h_in, (q2[1] - p2[1]) / h_in];
    let u2 = [(n2[0] - q2[0]) / h_out, (n2[1] - q2[1]) / h_out];
    let cross = u1[0] * u2[1] - u1[1] * u2[0];
    let theta = cross.atan2(u1[0] * u2[0] + u1[1] * u2[1]).abs();
    if theta < 1e-9 {
        return (at_q, vec![at_q], false);
    }
    let half = (theta / 2.0).tan();
    let mut d = radius * half;
    let limit = 0.5 * h_in.min(h_out);
    let tight = d > limit;
    if tight {
        d = limit;
    }
    let r = d / half;
    let (t1, z1) = along(q, p, d);
    let (t2, z2) = along(q, n, d);
    // The centre lies on the inside of the turn, r from the first tangent point.
    let side = if cross > 0.0 { 1.0 } else { -1.0 };
    let c = [t1[0] - side * u1[1] * r, t1[1] + side * u1[0] * r];
    let a0 = (t1[1] - c[1]).atan2(t1[0] - c[0]);
    let n_steps = ((r * theta) / STEP).ceil().max(1.0) as usize;
    let marks = (1..=n_steps)
        .map(|k| {
            let f = k as f64 / n_steps as f64;
            let a = a0 + side * theta * f;
            // The last mark is the outgoing tangent point itself.
            let p = if k == n_steps {
                t2
            } else {
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            };
            Mark {
                p,
                target: z1 + f * (z2 - z1),
            }
        })
        .collect();
    (Mark { p: t1, target: z1 }, marks, tight)
}

/// The horizontal track of the waypoints `wps` (metres) with its target
/// heights, and how many turns were drawn tighter than `radius`.
fn track(wps: &[[f64; 3]], radius: f64) -> (Vec<Mark>, usize) {
    let mut out = vec![Mark {
        p: [wps[0][0], wps[0][1]],
        target: wps[0][2],
    }];
    let mut tight = 0;
    for i in 1..wps.len() {
        if i + 1 == wps.len() {
            let end = Mark {
                p: [wps[i][0], wps[i][1]],
                target: wps[i][2],
            };
            let last = *out.last().unwrap_or(&end);
            straight(&mut out, last, end);
            continue;
        }
        let (start, marks, t) = arc(wps[i - 1], wps[i], wps[i + 1], radius);
        tight += usize::from(t);
        let last = *out.last().unwrap_or(&start);
        straight(&mut out, last, start);
        out.extend(marks);
    }
    out.dedup_by(|b, a| norm(sub(b.p, a.p)) < 1e-9);
    (out, tight)
}

/// Turns of the fixed-wing's track at `points` drawn tighter than the
/// bank limit allows.
pub fn tight_turns(points: &[[f64; 3]], model: &Model) -> usize {
    if points.len() < 3 {
        return 0;
    }
    track(&points[1..points.len() - 1], model.plane.turn_radius()).1
}

/// The pieces of the fixed-wing's flight along the planned `points`
/// (metres, the ground at the start and the goal included, as
/// [`super::planned`] gives them).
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
    let plane = &model.plane;
    let (marks, _) = track(&points[1..n - 1], plane.turn_radius());
    let mut pieces = Vec::with_capacity(marks.len() + 64);
    let mut z = points[0][2];
    let mut phase = if z < marks[0].target {
        Phase::Takeoff
    } else {
        Phase::Cruise
    };
    for pair in marks.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let dt = step_time(a.p, b.p, model);
        let next = z + (b.target - z).clamp(-plane.sink * dt, plane.climb * dt);
        pieces.push(piece(a.p, z, b.p, next, dt, phase, plane.airspeed));
        z = next;
        if phase == Phase::Takeoff && (b.target - z).abs() < 1e-9 {
            phase = Phase::Cruise;
        }
    }
    land(&mut pieces, &marks, z, points[n - 1][2], model);
    Ok(pieces)
}

/// Time to fly from `a` to `b` at the cruise airspeed in the wind.
fn step_time(a: [f64; 2], b: [f64; 2], model: &Model) -> f64 {
    let h = norm(sub(b, a));
    if h < 1e-12 {
        return 0.0;
    }
    let u = [(b[0] - a[0]) / h, (b[1] - a[1]) / h];
    h / crab_ground_speed(u, model.wind, model.plane.airspeed)
}

fn piece(a: [f64; 2], za: f64, b: [f64; 2], zb: f64, dt: f64, phase: Phase, air: f64) -> Piece {
    Piece {
        a: [a[0], a[1], za],
        b: [b[0], b[1], zb],
        duration: dt,
        phase,
        airspeed: air,
    }
}

/// The landing: straight on along the last heading from height `z`,
/// sinking at TECS_SINK_MAX to `ground`.
fn land(pieces: &mut Vec<Piece>, marks: &[Mark], mut z: f64, ground: f64, model: &Model) {
    let plane = &model.plane;
    let end = marks[marks.len() - 1].p;
    // The last heading: from the last mark at least a step away.
    let from = marks
        .iter()
        .rev()
        .find(|m| norm(sub(end, m.p)) > 1e-6)
        .map_or([end[0] - 1.0, end[1]], |m| m.p);
    let h = norm(sub(end, from));
    let u = [(end[0] - from[0]) / h, (end[1] - from[1]) / h];
    let gs = crab_ground_speed(u, model.wind, plane.airspeed);
    let mut p = end;
    while z > ground + 1e-9 {
        let dt_full = STEP / gs;
        let dz = (z - ground).min(plane.sink * dt_full);
        let dt = dz / plane.sink;
        let q = [p[0] + u[0] * gs * dt, p[1] + u[1] * gs * dt];
        pieces.push(piece(p, z, q, z - dz, dt, Phase::Land, plane.airspeed));
        p = q;
        z -= dz;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_angle_arc_passes_r_sqrt2_minus_1_inside_the_corner() {
        let r = 20.0;
        let (start, marks, tight) = arc(
            [0.0, 0.0, 50.0],
            [100.0, 0.0, 50.0],
            [100.0, 100.0, 50.0],
            r,
        );
        assert!(!tight);
        // tan(45°) r before the corner.
        assert!((start.p[0] - 80.0).abs() < 1e-9 && start.p[1].abs() < 1e-9);
        let end = marks.last().unwrap().p;
        assert!((end[0] - 100.0).abs() < 1e-9 && (end[1] - 20.0).abs() < 1e-9);
        let closest = marks
            .iter()
            .map(|m| norm(sub(m.p, [100.0, 0.0])))
            .fold(f64::INFINITY, f64::min);
        // The marks are 0.5 m apart along the arc: the one nearest its
        // middle is within 0.25 m of it, which moves the distance by < 1 cm.
        assert!(
            (closest - r * (2f64.sqrt() - 1.0)).abs() < 0.01,
            "{closest}"
        );
    }

    #[test]
    fn a_short_leg_draws_the_turn_tighter() {
        let (_, marks, tight) = arc(
            [0.0, 0.0, 50.0],
            [10.0, 0.0, 50.0],
            [10.0, 100.0, 50.0],
            20.0,
        );
        assert!(tight);
        // Tangent points 5 m from the corner: a radius of 5.
        let end = marks.last().unwrap().p;
        assert!((end[1] - 5.0).abs() < 1e-9, "{end:?}");
    }
}
