//! Placing a scenario in its frame and checking it: positions, the altitude
//! band, the UAV, the map's size, threats and endpoints, each error naming
//! the origin, the field and the value.

use super::{LatLonAgl, Origin, Position, Scenario, ThreatSpec};
use crate::frames::Rect;
use crate::geo::Georef;
use crate::params::MAX_NODES;
use crate::problem::{Frame, Terrain, Threat};
use crate::types::MAX_COORDINATE;
use crate::zones::{self, Zone};
use crate::{Error, Result};

/// The frame's name as scenarios write it.
pub(super) fn frame_name(frame: Frame) -> &'static str {
    match frame {
        Frame::Grid => "grid",
        Frame::Local => "local",
        Frame::Map => "map",
        Frame::Geo => "geo",
    }
}

/// What [`Source::place`] found: positions in the frame, the terrain, the
/// planning area and, for `map` and `geo`, the georeferencing.
pub(super) struct Placed {
    pub(super) terrain: Terrain,
    pub(super) area: Rect,
    pub(super) start: [f64; 3],
    pub(super) goal: [f64; 3],
    pub(super) threats: Vec<Threat>,
    pub(super) georef: Option<Georef>,
    /// No-fly zones in the frame, filled in after placing.
    pub(super) zones: Vec<Zone>,
}

impl Placed {
    /// A frame whose scenario positions are frame coordinates already.
    pub(super) fn in_frame(
        s: &Scenario,
        o: &str,
        terrain: Terrain,
        area: Rect,
        georef: Option<Georef>,
    ) -> Result<Placed> {
        let start = frame_position(s, o, "start", &s.start)?;
        let goal = frame_position(s, o, "goal", &s.goal)?;
        let mut threats = Vec::with_capacity(s.threats.len());
        for (i, t) in s.threats.iter().enumerate() {
            match t {
                ThreatSpec::Frame(t) => threats.push(*t),
                ThreatSpec::LatLon(_) => {
                    return Err(Error::field(
                        o,
                        format!("threats[{i}]"),
                        "{lat, lon, ..}",
                        format!(
                            "frame `{}` takes threats as {{\"x\", \"y\", \"radius\"}}; latitude / longitude is for frame `geo`",
                            frame_name(s.frame)
                        ),
                    ));
                }
            }
        }
        Ok(Placed {
            terrain,
            area,
            start,
            goal,
            threats,
            georef,
            zones: Vec::new(),
        })
    }
}

/// A start or goal written as `[x, y, agl]`, as every frame but `geo` takes.
pub(super) fn frame_position(s: &Scenario, o: &str, field: &str, p: &Position) -> Result<[f64; 3]> {
    match p {
        Position::Frame(p) => Ok(*p),
        Position::LatLon(_) => Err(Error::field(
            o,
            field,
            p.shown(),
            format!(
                "frame `{}` takes [x, y, agl]; latitude / longitude is for frame `geo`",
                frame_name(s.frame)
            ),
        )),
    }
}

/// A start or goal written as `{"lat", "lon", "agl"}`, as `geo` takes.
pub(super) fn lat_lon_position(o: &str, field: &str, p: &Position) -> Result<LatLonAgl> {
    match p {
        Position::LatLon(q) => {
            check_lat_lon(o, field, q.lat, q.lon)?;
            Ok(*q)
        }
        Position::Frame(_) => Err(Error::field(
            o,
            field,
            p.shown(),
            "frame `geo` takes {\"lat\", \"lon\", \"agl\"}",
        )),
    }
}

/// A finite latitude in [-90, 90] and longitude in [-180, 180].
pub(super) fn check_lat_lon(o: &str, field: &str, lat: f64, lon: f64) -> Result<()> {
    if lat.is_finite()
        && lon.is_finite()
        && (-90.0..=90.0).contains(&lat)
        && (-180.0..=180.0).contains(&lon)
    {
        Ok(())
    } else {
        Err(Error::field(
            o,
            field,
            format!("(lat {lat}, lon {lon})"),
            "needs a latitude in [-90, 90] and a longitude in [-180, 180]",
        ))
    }
}

pub(super) fn check_finite(origin: &str, field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::field(origin, field, v, "must be a finite number"))
    }
}

/// A scenario's name becomes the default output file name, so it must be a
/// plain file name: not empty, no path separator, not `.` or `..`, no control
/// character.
fn check_name(name: &str, o: &str) -> Result<()> {
    let reason = if name.trim().is_empty() {
        "must not be empty"
    } else if name.contains(['/', '\\']) {
        "must be a plain file name, without a path separator"
    } else if name == "." || name == ".." {
        "must be a plain file name, not `.` or `..`"
    } else if name.chars().any(char::is_control) {
        "must not hold control characters"
    } else {
        return Ok(());
    };
    Err(Error::field(o, "name", format!("{name:?}"), reason))
}

pub(super) fn validate_common(
    s: &Scenario,
    o: &str,
    placed: &Placed,
    nodes: Option<usize>,
) -> Result<()> {
    for (i, v) in placed.start.iter().enumerate() {
        check_finite(o, &format!("start[{i}]"), *v)?;
    }
    for (i, v) in placed.goal.iter().enumerate() {
        check_finite(o, &format!("goal[{i}]"), *v)?;
    }
    check_altitude_band(s, o)?;
    check_uav(s, o)?;
    check_map_size(s, o, placed)?;
    let n = nodes.unwrap_or(s.nodes);
    if !(1..=MAX_NODES).contains(&n) {
        return Err(Error::field(
            o,
            "nodes",
            n,
            format!("must be in 1..={MAX_NODES}"),
        ));
    }
    let map = MapArea::of(s.frame, placed.area, placed.georef);
    check_threats(o, &placed.threats)?;
    for (field, p, shown) in [
        ("start", placed.start, &s.start),
        ("goal", placed.goal, &s.goal),
    ] {
        check_endpoint(s, o, &map, placed, field, p, &shown.shown())?;
    }
    if placed.start[..2] == placed.goal[..2] {
        return Err(Error::field(
            o,
            "goal",
            s.goal.shown(),
            "must differ horizontally from start",
        ));
    }
    Ok(())
}

/// A plain file name, and an origin (if any) that is a latitude and longitude.
pub(super) fn check_name_and_origin(s: &Scenario, o: &str) -> Result<()> {
    check_name(&s.name, o)?;
    if let Some(origin) = s.origin {
        if !(origin.lat.is_finite() && (-90.0..=90.0).contains(&origin.lat)) {
            return Err(Error::field(
                o,
                "origin.lat",
                origin.lat,
                "must be in [-90, 90]",
            ));
        }
        if !(origin.lon.is_finite() && (-180.0..=180.0).contains(&origin.lon)) {
            return Err(Error::field(
                o,
                "origin.lon",
                origin.lon,
                "must be in [-180, 180]",
            ));
        }
    }
    Ok(())
}

/// A finite, non-empty altitude band at or above the ground.
fn check_altitude_band(s: &Scenario, o: &str) -> Result<()> {
    check_finite(o, "altitude.min", s.altitude.min)?;
    check_finite(o, "altitude.max", s.altitude.max)?;
    if s.altitude.min < 0.0 {
        return Err(Error::field(
            o,
            "altitude.min",
            s.altitude.min,
            "must be >= 0 (metres above ground)",
        ));
    }
    if s.altitude.min >= s.altitude.max {
        return Err(Error::field(
            o,
            "altitude",
            format!("{{min: {}, max: {}}}", s.altitude.min, s.altitude.max),
            "the band is empty: min must be below max",
        ));
    }
    Ok(())
}

/// A UAV size >= 0 and a danger distance > 0.
fn check_uav(s: &Scenario, o: &str) -> Result<()> {
    if !(s.uav.size.is_finite() && s.uav.size >= 0.0) {
        return Err(Error::field(
            o,
            "uav.size",
            s.uav.size,
            "must be a finite number >= 0",
        ));
    }
    if !(s.uav.danger_distance.is_finite() && s.uav.danger_distance > 0.0) {
        return Err(Error::field(
            o,
            "uav.danger_distance",
            s.uav.danger_distance,
            "must be a finite number > 0",
        ));
    }
    Ok(())
}

/// How many objectives the scenario plans (its `objectives`, the paper's
/// four by default), with the speeds F5 needs checked: F5 only in a metric
/// frame, `uav.speeds` only with F5, each speed finite and > 0.
pub(super) fn objective_count(s: &Scenario, o: &str) -> Result<usize> {
    let m = match &s.objectives {
        None => crate::objective::PAPER,
        Some(keys) => crate::objective::parse_keys(keys)
            .map_err(|why| Error::field(o, "objectives", format!("{keys:?}"), why))?,
    };
    let timed = m > crate::objective::PAPER;
    if timed && !s.frame.is_metric() {
        return Err(Error::field(
            o,
            "objectives",
            "F5",
            "the flight time needs a metric frame (`local`, `map` or `geo`), not `grid`",
        ));
    }
    let Some(speeds) = s.uav.speeds else {
        return Ok(m);
    };
    if !timed {
        return Err(Error::field(
            o,
            "uav.speeds",
            "{..}",
            "is for the flight time F5: add \"F5\" to `objectives`",
        ));
    }
    let named = [
        ("uav.speeds.cruise", speeds.cruise),
        ("uav.speeds.climb", speeds.climb),
        ("uav.speeds.descent", speeds.descent),
    ];
    for (field, v) in named {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::field(
                o,
                field,
                v,
                "must be a finite number > 0 (m/s)",
            ));
        }
    }
    Ok(m)
}

/// A map with room to fly, and lengths no larger than it: what `plan`
/// accepts, the front-file reader (and so `render` and `export`) accepts.
fn check_map_size(s: &Scenario, o: &str, placed: &Placed) -> Result<()> {
    let Rect { x: bx, y: by } = placed.area;
    let (w, h) = (bx[1] - bx[0], by[1] - by[0]);
    if !(w > 0.0 && h > 0.0) {
        return Err(Error::field(
            o,
            "terrain",
            format!("map [{}, {}] x [{}, {}]", bx[0], bx[1], by[0], by[1]),
            "the map must have a width and a length (a DEM needs at least 2 x 2 cells)",
        ));
    }
    let size = w.max(h);
    let lengths = [
        ("uav.size", s.uav.size),
        ("uav.danger_distance", s.uav.danger_distance),
    ];
    let radii = placed
        .threats
        .iter()
        .enumerate()
        .map(|(i, t)| (format!("threats[{i}].radius"), t.radius));
    for (field, v) in lengths
        .iter()
        .map(|(f, v)| (f.to_string(), *v))
        .chain(radii)
    {
        if v > size {
            let shown = if v.abs() >= 1e9 {
                format!("{v:e}")
            } else {
                v.to_string()
            };
            return Err(Error::field(
                o,
                field,
                shown,
                format!("must be at most the map's size, {size}"),
            ));
        }
    }
    Ok(())
}

/// The map's horizontal bounds, for the checks of what must lie on it.
pub(super) struct MapArea {
    area: Rect,
    /// A `map` or `geo` planning area (named so in messages), not a map.
    metric: bool,
    /// The centre of a `geo` frame, whose messages give latitudes and
    /// longitudes as its scenarios do.
    geo: Option<Origin>,
}

impl MapArea {
    pub(super) fn of(frame: Frame, area: Rect, georef: Option<Georef>) -> MapArea {
        MapArea {
            area,
            metric: matches!(frame, Frame::Map | Frame::Geo),
            geo: match (frame, georef) {
                (Frame::Geo, Some(Georef::Geo { origin, .. })) => Some(origin),
                _ => None,
            },
        }
    }

    fn contains(&self, x: f64, y: f64) -> bool {
        self.area.contains(x, y)
    }

    /// `the map [x0, x1] x [y0, y1]`, or `the planning area ...` in the
    /// frame's own coordinates (latitude / longitude in `geo`).
    fn describe(&self) -> String {
        let Rect { x, y } = self.area;
        match (self.metric, self.geo) {
            (_, Some(centre)) => format!("the planning area {}", self.area.describe_geo(centre)),
            (true, None) => format!("the planning area {}", self.area.describe()),
            (false, None) => format!("the map [{}, {}] x [{}, {}]", x[0], x[1], y[0], y[1]),
        }
    }

    /// Horizontal distance from `(x, y)` to the area (0 inside it).
    fn distance(&self, x: f64, y: f64) -> f64 {
        let Rect { x: bx, y: by } = self.area;
        let dx = (bx[0] - x).max(x - bx[1]).max(0.0);
        let dy = (by[0] - y).max(y - by[1]).max(0.0);
        dx.hypot(dy)
    }
}

/// Every threat finite, within a front file's coordinates, with a
/// radius above 0. A threat off the map is accepted, as a no-fly zone
/// there is: [`area_warnings`] says so.
fn check_threats(o: &str, threats: &[Threat]) -> Result<()> {
    for (i, t) in threats.iter().enumerate() {
        for (axis, v) in [("x", t.x), ("y", t.y)] {
            let field = format!("threats[{i}].{axis}");
            check_finite(o, &field, v)?;
            if v.abs() > MAX_COORDINATE {
                return Err(Error::field(
                    o,
                    field,
                    v,
                    format!(
                        "must be within +-{MAX_COORDINATE:e} (frame units), as a front file's coordinates are"
                    ),
                ));
            }
        }
        check_finite(o, &format!("threats[{i}].radius"), t.radius)?;
        if t.radius <= 0.0 {
            return Err(Error::field(
                o,
                format!("threats[{i}].radius"),
                t.radius,
                "must be > 0",
            ));
        }
    }
    Ok(())
}

/// The threats of `s` (placed as `threats`) whose circle does not reach
/// `map`: one warning each, naming it as the scenario and the front file
/// do, and saying what it still does. A threat whose circle reaches in,
/// whatever its centre, gets none.
pub(super) fn area_warnings(
    s: &Scenario,
    o: &str,
    map: &MapArea,
    threats: &[Threat],
) -> Vec<String> {
    threats
        .iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let gap = map.distance(t.x, t.y) - t.radius;
            if gap <= 0.0 {
                return None;
            }
            let at = match s.threats.get(i) {
                Some(ThreatSpec::LatLon(g)) => format!("(lat {:.7}, lon {:.7})", g.lat, g.lon),
                _ => format!("({}, {})", t.x, t.y),
            };
            let reach = t.radius + s.uav.size + s.uav.danger_distance;
            let effect = if map.distance(t.x, t.y) < reach {
                "only its danger zone reaches in"
            } else {
                "no path can come near it, but it is kept and counts in F2's average"
            };
            Some(format!(
                "{o}: `threats[{i}]` (problem.threats[{i}] in the front) at {at}, radius {}, does not touch {}: its circle is {gap:.2} {} away; {effect}",
                t.radius,
                map.describe(),
                if s.frame == Frame::Grid { "px" } else { "m" }
            ))
        })
        .collect()
}

/// The start or goal `p` (named `field`): on the map, inside the altitude
/// band, and outside every threat's collision zone.
fn check_endpoint(
    s: &Scenario,
    o: &str,
    map: &MapArea,
    placed: &Placed,
    field: &str,
    p: [f64; 3],
    value: &str,
) -> Result<()> {
    if !map.contains(p[0], p[1]) {
        return Err(Error::field(
            o,
            field,
            value,
            format!("outside {}", map.describe()),
        ));
    }
    if !(s.altitude.min..=s.altitude.max).contains(&p[2]) {
        return Err(Error::field(
            o,
            field,
            value,
            format!(
                "height {} is outside the altitude band [{}, {}]",
                p[2], s.altitude.min, s.altitude.max
            ),
        ));
    }
    let ground = placed.terrain.height_at(p[0], p[1]);
    let abs = [p[0], p[1], p[2] + ground];
    if let Some((i, gap)) = zones::first_blocking(&placed.zones, abs, ground, s.uav.size) {
        return Err(Error::field(
            o,
            field,
            value,
            format!(
                "inside no-fly zone {i}{} of `no_fly` or within the UAV size ({}) of it (distance {gap:.3})",
                placed.zones[i].label(),
                s.uav.size
            ),
        ));
    }
    for (i, t) in placed.threats.iter().enumerate() {
        let d = (p[0] - t.x).hypot(p[1] - t.y);
        if d <= s.uav.size + t.radius {
            return Err(Error::field(
                o,
                field,
                value,
                format!(
                    "inside the collision zone of threats[{i}] (distance {d:.3} <= radius {} + uav size {})",
                    t.radius, s.uav.size
                ),
            ));
        }
    }
    Ok(())
}
