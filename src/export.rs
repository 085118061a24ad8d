//! Files that flight software and GIS tools open: a QGroundControl plan
//! (`.plan`), a Mission Planner / ArduPilot `QGC WPL 110` list
//! (`.waypoints`) and an RFC 7946 GeoJSON FeatureCollection. All of them are
//! built from the `geo` points of a front file, so they need a georeferenced
//! front.
//!
//! A mission is a takeoff at the start, one waypoint per path point and the
//! end item (`--end`: land at the goal, return to launch, or nothing); a
//! `.plan` also carries a geofence with one exclusion circle per threat
//! and one exclusion circle or polygon per no-fly zone from the ground up
//! (a fence has no heights: a zone with a floor or a ceiling is left out,
//! with a warning).
//! The items' keys and parameters are those QGroundControl writes for the
//! plan's vehicle (ArduPilot, multirotor): `SimpleMissionItem::save` and
//! `_setDefaultsForCommand`, `GeoFenceController::save`,
//! `QGCFenceCircle::saveToJson` and `QGCFencePolygon::saveToJson` in its
//! source, and its "Plan File Format" page.

use crate::front::{FrontFile, PointRecord, ProblemRecord, SolutionRecord};
use crate::geo::{Geo, Georef};
use crate::problem::{Frame, TerrainCheck};
use crate::types::VerticalDatum;
use crate::zones::{Limits, Zone};

use crate::{Error, Result};
use serde_json::{Value, json};
use std::fmt::Write as _;

/// MAVLink command MAV_CMD_NAV_WAYPOINT.
pub const NAV_WAYPOINT: u32 = 16;
/// MAVLink command MAV_CMD_NAV_RETURN_TO_LAUNCH.
pub const NAV_RETURN_TO_LAUNCH: u32 = 20;
/// MAVLink command MAV_CMD_NAV_LAND.
pub const NAV_LAND: u32 = 21;
/// MAVLink command MAV_CMD_NAV_TAKEOFF.
pub const NAV_TAKEOFF: u32 = 22;
/// MAV_FRAME_MISSION, the frame QGroundControl gives an item without a
/// position (return to launch).
pub const FRAME_MISSION: u32 = 2;

/// The altitude reference of mission items.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AltFrame {
    /// Above mean sea level (MAV_FRAME_GLOBAL, 0).
    Amsl,
    /// Above the ground at the start point, the home position (MAV_FRAME_GLOBAL_RELATIVE_ALT, 3).
    Relative,
    /// Above the terrain under each waypoint (MAV_FRAME_GLOBAL_TERRAIN_ALT, 10).
    Terrain,
}

impl std::str::FromStr for AltFrame {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<AltFrame, String> {
        match s {
            "amsl" => Ok(AltFrame::Amsl),
            "relative" => Ok(AltFrame::Relative),
            "terrain" => Ok(AltFrame::Terrain),
            _ => Err(format!("`{s}`: expected amsl, relative or terrain")),
        }
    }
}

impl AltFrame {
    /// The names `--alt-frame` takes.
    pub const NAMES: [&'static str; 3] = ["amsl", "relative", "terrain"];

    /// The MAVLink MAV_FRAME number.
    pub fn mav_frame(self) -> u32 {
        match self {
            AltFrame::Amsl => 0,
            AltFrame::Relative => 3,
            AltFrame::Terrain => 10,
        }
    }

    /// QGroundControl's `AltitudeMode` of a plan item: 1 relative, 2
    /// absolute, 4 terrain frame.
    fn qgc_mode(self) -> u32 {
        match self {
            AltFrame::Amsl => 2,
            AltFrame::Relative => 1,
            AltFrame::Terrain => 4,
        }
    }
}

/// What the mission does after the last waypoint (`--end`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// MAV_CMD_NAV_LAND at the goal.
    Land,
    /// MAV_CMD_NAV_RETURN_TO_LAUNCH: back to the home position (the start).
    Rtl,
    /// Nothing: the vehicle stays at the goal, as its firmware does at the
    /// end of a mission (ArduPilot Copter hovers there).
    None,
}

impl std::str::FromStr for End {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<End, String> {
        match s {
            "land" => Ok(End::Land),
            "rtl" => Ok(End::Rtl),
            "none" => Ok(End::None),
            _ => Err(format!("`{s}`: expected land, rtl or none")),
        }
    }
}

impl End {
    /// The names `--end` takes.
    pub const NAMES: [&'static str; 3] = ["land", "rtl", "none"];
}

/// A position: latitude, longitude (degrees) and altitude (metres in the
/// chosen frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Item {
    pub lat: f64,
    pub lon: f64,
    pub alt: f64,
}

/// One mission item after the home position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// MAV_CMD_NAV_TAKEOFF at the start, climbing to the first waypoint's
    /// altitude. ArduPilot takes off where it stands and uses the altitude
    /// only; PX4 also uses the position.
    Takeoff(Item),
    /// MAV_CMD_NAV_WAYPOINT at a path point.
    Waypoint(Item),
    /// MAV_CMD_NAV_LAND at the goal; the altitude is the ground there in the
    /// mission's frame (MAVLink's "ground level in current frame"; ArduPilot
    /// ignores it and descends until it touches down).
    Land(Item),
    /// MAV_CMD_NAV_RETURN_TO_LAUNCH, no position.
    ReturnToLaunch,
}

impl Step {
    /// The MAVLink MAV_CMD number.
    pub fn command(self) -> u32 {
        match self {
            Step::Takeoff(_) => NAV_TAKEOFF,
            Step::Waypoint(_) => NAV_WAYPOINT,
            Step::Land(_) => NAV_LAND,
            Step::ReturnToLaunch => NAV_RETURN_TO_LAUNCH,
        }
    }

    /// The position, if the command has one.
    pub fn position(self) -> Option<Item> {
        match self {
            Step::Takeoff(it) | Step::Waypoint(it) | Step::Land(it) => Some(it),
            Step::ReturnToLaunch => None,
        }
    }
}

/// A geofence exclusion circle: centre in degrees, radius in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FenceCircle {
    pub lat: f64,
    pub lon: f64,
    pub radius: f64,
}

/// The geofence of a mission: areas the vehicle must stay out of.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fence {
    /// Exclusion circles, one per threat, then one per circle zone.
    pub circles: Vec<FenceCircle>,
    /// Exclusion polygons, vertices `[lat, lon]` in degrees, clockwise on the
    /// map, not closed (QGroundControl's form).
    pub polygons: Vec<Vec<[f64; 2]>>,
}

impl Fence {
    /// One exclusion circle per threat of `problem`, centred on the threat,
    /// of its collision radius `R + D` (threat radius plus UAV size) in
    /// metres. That is the zone where F2 is infinite, which no feasible path
    /// enters, so the fence never cuts the planned path; the danger zone
    /// beyond it (`+ S`) is a cost the planner may pay, and fencing it would
    /// make the vehicle breach the fence on a path the plan accepted.
    /// Radii in frame units become metres through [`Geo::metres_per_unit`].
    pub fn of_threats(problem: &ProblemRecord, geo: &Geo) -> Result<Fence> {
        let metres = geo.metres_per_unit()?;
        let circles = problem
            .threats
            .iter()
            .map(|t| {
                let [lat, lon] = geo.to_wgs84(t.x, t.y)?;
                Ok(FenceCircle {
                    lat,
                    lon,
                    radius: (t.radius + problem.uav_size) * metres,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Fence {
            circles,
            polygons: Vec::new(),
        })
    }

    /// The fence of `problem`: its threats ([`Fence::of_threats`]), then
    /// each no-fly zone as it is, a circle zone an exclusion circle of its
    /// own radius and a polygon zone an exclusion polygon. A zone is an
    /// area the vehicle's position may not enter, so it is fenced where
    /// the file puts it; no feasible path comes within the UAV size of it
    /// (F2 is infinite there), so the fence never cuts the planned path.
    /// (A threat is an obstacle of radius R, so its fence is `R + D`.)
    ///
    /// QGroundControl's fence polygons have no holes, so a polygon zone is
    /// fenced by its outer ring alone: the conservative fence, which also
    /// covers the holes. [`Fence::hole_warnings`] says when that matters.
    ///
    /// A zone with a floor above the ground or a ceiling
    /// ([`Limits::fence_expresses`]) is left out: QGroundControl's fence has no
    /// heights, and fencing such a zone would forbid the flight over or
    /// under it that the plan may take. [`Fence::left_out_warning`] names them.
    pub fn of_problem(problem: &ProblemRecord, geo: &Geo) -> Result<Fence> {
        let mut fence = Fence::of_threats(problem, geo)?;
        let mut outer = Vec::new();
        for zone in problem
            .zones
            .iter()
            .filter(|z| z.limits().fence_expresses())
        {
            match zone {
                Zone::Circle { x, y, radius, .. } => {
                    let [lat, lon] = geo.to_wgs84(*x, *y)?;
                    fence.circles.push(FenceCircle {
                        lat,
                        lon,
                        radius: radius * geo.metres_per_unit()?,
                    });
                }
                Zone::Polygon { rings, .. } => {
                    if let Some(ring) = rings.first() {
                        outer.push(ring.clone());
                    }
                }
            }
        }
        fence.exclude_polygons(geo, &outer)?;
        Ok(fence)
    }

    /// One warning naming the zones of `problem` that the fence leaves out
    /// ([`Limits::fence_expresses`]), with their limits; None if it leaves out none.
    pub fn left_out_warning(problem: &ProblemRecord) -> Option<String> {
        let left: Vec<String> = problem
            .zones
            .iter()
            .enumerate()
            .filter(|(_, z)| !z.limits().fence_expresses())
            .map(|(i, z)| format!("problem.zones[{i}]{} ({})", z.label(), z.limits().span()))
            .collect();
        (!left.is_empty()).then(|| {
            format!(
                "the geofence leaves out {} zone(s) with a floor above the ground or a ceiling, which QGroundControl's fence (no heights) cannot express: {}; the planned path keeps clear of their volumes, but the vehicle's fence does not guard them",
                left.len(),
                left.join(", ")
            )
        })
    }

    /// One warning per polygon zone of `problem` with holes, whose fence
    /// ([`Fence::of_problem`]) is its outer ring and so also covers the
    /// holes: a firm one when the path `waypoints` (`[x, y, z]`, frame)
    /// flies through a hole, so that the vehicle would breach the fence on
    /// the planned path, a note otherwise.
    pub fn hole_warnings(problem: &ProblemRecord, waypoints: &[[f64; 3]]) -> Vec<String> {
        let mut out = Vec::new();
        for (i, zone) in problem.zones.iter().enumerate() {
            let Zone::Polygon { rings, .. } = zone else {
                continue;
            };
            if !zone.limits().fence_expresses() {
                continue;
            }
            let (Some(ring), true) = (rings.first(), rings.len() > 1) else {
                continue;
            };
            let outer = Zone::Polygon {
                rings: vec![ring.clone()],
                name: None,
                limits: Limits::NONE,
            };
            let zone = format!("problem.zones[{i}]{}", zone.label());
            let holes = rings.len() - 1;
            let enters = waypoints.windows(2).any(|w| outer.gap(w[0], w[1]) == 0.0);
            out.push(if enters {
                format!(
                    "{zone} has {holes} hole(s) and the path flies through one; the geofence is the zone's outer ring (QGroundControl's fence polygons have no holes), so the vehicle would breach it on the planned path: disable or edit that fence polygon before flying"
                )
            } else {
                format!(
                    "{zone} has {holes} hole(s); the geofence is its outer ring (QGroundControl's fence polygons have no holes), which also fences the holes"
                )
            });
        }
        out
    }

    /// Add no-fly polygons, vertices `[x, y]` in frame coordinates, as
    /// exclusion polygons. A ring may be closed (last vertex equal to the
    /// first) or not; it is stored open, from its first vertex, and
    /// clockwise on the map whatever the frame's handedness.
    ///
    /// Errors: a polygon of fewer than three vertices (a closing repeat not
    /// counted), or a vertex that cannot be georeferenced.
    pub fn exclude_polygons(&mut self, geo: &Geo, polygons: &[Vec<[f64; 2]>]) -> Result<()> {
        // All or nothing: the fence is unchanged when one polygon is bad.
        let mut rings = Vec::with_capacity(polygons.len());
        for (i, poly) in polygons.iter().enumerate() {
            let open = match poly.split_last() {
                Some((last, rest)) if rest.first() == Some(last) => rest,
                _ => &poly[..],
            };
            if open.len() < 3 {
                return Err(Error::field(
                    "fence",
                    format!("polygons[{i}]"),
                    format!("{} vertices", open.len()),
                    "a polygon needs at least 3 vertices",
                ));
            }
            let mut ring = open
                .iter()
                .map(|p| geo.to_wgs84(p[0], p[1]))
                .collect::<Result<Vec<_>>>()?;
            // Shoelace area with x = lon, y = lat: positive is counter-clockwise.
            let n = ring.len();
            let area: f64 = (0..n)
                .map(|k| {
                    let (p, q) = (ring[k], ring[(k + 1) % n]);
                    p[1] * q[0] - q[1] * p[0]
                })
                .sum();
            if area > 0.0 {
                // Clockwise, from the same first vertex.
                ring[1..].reverse();
            }
            rings.push(ring);
        }
        self.polygons.extend(rings);
        Ok(())
    }

    /// The plan's `geoFence` object (version 2).
    pub fn qgc(&self) -> Value {
        let circles: Vec<Value> = self
            .circles
            .iter()
            .map(|c| {
                json!({
                    "circle": { "center": [c.lat, c.lon], "radius": c.radius },
                    "inclusion": false,
                    "version": 1
                })
            })
            .collect();
        let polygons: Vec<Value> = self
            .polygons
            .iter()
            .map(|p| json!({ "inclusion": false, "polygon": p, "version": 1 }))
            .collect();
        json!({ "circles": circles, "polygons": polygons, "version": 2 })
    }
}

/// A mission: the home position (start point on the ground, altitude above
/// sea level), the items and the geofence.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    pub home: Item,
    pub frame: AltFrame,
    /// The vertical datum of the front's heights, if its scenario stated it:
    /// what `amsl` altitudes are above.
    pub datum: Option<VerticalDatum>,
    /// Takeoff at the start, one waypoint per path point (start and goal
    /// included), then the end item if any.
    pub steps: Vec<Step>,
    pub fence: Fence,
    /// What the fence could not say as the problem does (zones' holes),
    /// for the user to read before flying.
    pub warnings: Vec<String>,
}

/// The `geo` points of solution `index` (as many as its waypoints, which
/// [`FrontFile::read`] checked), or an error naming the file.
pub fn geo_points<'a>(s: &'a SolutionRecord, origin: &str, index: usize) -> Result<&'a [[f64; 3]]> {
    s.geo.as_deref().ok_or_else(|| {
        Error::field(
            origin,
            format!("solutions[{index}].geo"),
            "(missing)",
            "the front is not georeferenced (its DEM has no usable CRS, or its local scenario no origin), so it has no latitude / longitude",
        )
    })
}

/// The conversion of `front`'s frame to WGS84, or an error naming `what`
/// cannot be made without it.
fn front_geo(front: &FrontFile, origin: &str, what: &str) -> Result<Geo> {
    let georef = front.problem.georef.ok_or_else(|| {
        Error::field(
            origin,
            "problem.georef",
            "(missing)",
            format!("the front is not georeferenced, so it cannot be written as {what}"),
        )
    })?;
    Geo::new(georef)
}

impl Mission {
    /// The mission of solution `index` of `front` with altitudes in `frame`
    /// and `end` after the goal.
    pub fn new(
        front: &FrontFile,
        index: usize,
        frame: AltFrame,
        end: End,
        origin: &str,
    ) -> Result<Mission> {
        let s = &front.solutions[index];
        let geo = geo_points(s, origin, index)?;
        // The ground under each point, above sea level.
        let ground: Vec<f64> = s
            .waypoints
            .iter()
            .zip(&s.agl)
            .map(|(w, h)| w[2] - h)
            .collect();
        let (Some(first), Some(last), Some(&home_ground), Some(&goal_ground)) =
            (geo.first(), geo.last(), ground.first(), ground.last())
        else {
            return Err(Error::field(
                origin,
                format!("solutions[{index}].geo"),
                "[]",
                "the path has no points",
            ));
        };
        let home = Item {
            lat: first[0],
            lon: first[1],
            alt: home_ground,
        };
        // A point `amsl` above sea level and `agl` above the ground under it.
        let in_frame = |amsl: f64, agl: f64| match frame {
            AltFrame::Amsl => amsl,
            AltFrame::Relative => amsl - home.alt,
            AltFrame::Terrain => agl,
        };
        let waypoints: Vec<Item> = geo
            .iter()
            .zip(&s.agl)
            .map(|(g, &agl)| Item {
                lat: g[0],
                lon: g[1],
                alt: in_frame(g[2], agl),
            })
            .collect();
        let mut steps = Vec::with_capacity(waypoints.len() + 2);
        steps.push(Step::Takeoff(waypoints[0]));
        steps.extend(waypoints.iter().copied().map(Step::Waypoint));
        match end {
            End::Land => steps.push(Step::Land(Item {
                lat: last[0],
                lon: last[1],
                alt: in_frame(goal_ground, 0.0),
            })),
            End::Rtl => steps.push(Step::ReturnToLaunch),
            End::None => {}
        }
        let fence = Fence::of_problem(&front.problem, &front_geo(front, origin, "a mission")?)?;
        let datum = front.problem.vertical_datum;
        let warnings = Fence::left_out_warning(&front.problem)
            .into_iter()
            .chain(Fence::hole_warnings(&front.problem, &s.waypoints))
            .chain(
                (frame == AltFrame::Amsl)
                    .then(|| VerticalDatum::amsl_warning(datum))
                    .flatten(),
            )
            .map(|w| format!("{origin}: solutions[{index}]: {w}"))
            .collect();
        Ok(Mission {
            home,
            frame,
            datum,
            steps,
            fence,
            warnings,
        })
    }

    /// A QGroundControl plan file (JSON, `fileType: Plan`).
    pub fn qgc_plan(&self) -> Value {
        let items: Vec<Value> = self
            .steps
            .iter()
            .enumerate()
            .map(|(i, &step)| {
                let mut item = json!({
                    "autoContinue": true,
                    "command": step.command(),
                    "doJumpId": i + 1,
                    "type": "SimpleItem"
                });
                let (frame, params) = match step {
                    // QGroundControl keeps NaN (JSON null) in a waypoint's
                    // yaw; ArduPilot multirotor takeoff and land have
                    // params 1-4 removed, which it writes as 0.
                    Step::Waypoint(it) => (
                        self.frame.mav_frame(),
                        json!([0, 0, 0, null, it.lat, it.lon, it.alt]),
                    ),
                    Step::Takeoff(it) | Step::Land(it) => (
                        self.frame.mav_frame(),
                        json!([0, 0, 0, 0, it.lat, it.lon, it.alt]),
                    ),
                    Step::ReturnToLaunch => (FRAME_MISSION, json!([0, 0, 0, 0, 0, 0, 0])),
                };
                item["frame"] = json!(frame);
                item["params"] = params;
                // Only items with an altitude carry the editor's altitude keys.
                if let Some(it) = step.position() {
                    item["AMSLAltAboveTerrain"] = Value::Null;
                    item["Altitude"] = json!(it.alt);
                    item["AltitudeMode"] = json!(self.frame.qgc_mode());
                }
                item
            })
            .collect();
        json!({
            "fileType": "Plan",
            "version": 1,
            "groundStation": "nmopso",
            "geoFence": self.fence.qgc(),
            "rallyPoints": { "points": [], "version": 2 },
            "mission": {
                "version": 2,
                "firmwareType": 3,
                "vehicleType": 2,
                "cruiseSpeed": 15,
                "hoverSpeed": 5,
                "globalPlanAltitudeMode": self.frame.qgc_mode(),
                "plannedHomePosition": [self.home.lat, self.home.lon, self.home.alt],
                "items": items
            }
        })
    }

    /// A `QGC WPL 110` text file as Mission Planner writes it: item 0 is the
    /// home position (frame 0, absolute), then one line per step with the
    /// same commands and frames as the plan. The geofence is not part of
    /// this format.
    pub fn wpl(&self) -> String {
        let mut s = String::from("QGC WPL 110\n");
        let line = |s: &mut String, i: usize, current: u8, frame: u32, command: u32, it: &Item| {
            let _ = writeln!(
                s,
                "{i}\t{current}\t{frame}\t{command}\t0\t0\t0\t0\t{:.8}\t{:.8}\t{:.3}\t1",
                it.lat, it.lon, it.alt
            );
        };
        line(&mut s, 0, 1, 0, NAV_WAYPOINT, &self.home);
        let nowhere = Item {
            lat: 0.0,
            lon: 0.0,
            alt: 0.0,
        };
        for (i, step) in self.steps.iter().enumerate() {
            let (frame, at) = match step.position() {
                Some(it) => (self.frame.mav_frame(), it),
                None => (FRAME_MISSION, nowhere),
            };
            line(&mut s, i + 1, 0, frame, step.command(), &at);
        }
        s
    }
}

/// The UAV size in metres: frame units, except in the `grid` frame, whose
/// horizontal unit is the DEM's pixel (the mean of its two sizes).
pub fn uav_size_m(front: &FrontFile) -> f64 {
    let p = &front.problem;
    match (p.frame, p.georef) {
        (Frame::Grid, Some(Georef::Grid { pixel_scale, .. })) => {
            p.uav_size * 0.5 * (pixel_scale[0] + pixel_scale[1])
        }
        _ => p.uav_size,
    }
}

/// Where a point of a path is, for a message: its segment, frame position,
/// latitude / longitude when the front is georeferenced, and altitude.
fn describe_point(front: &FrontFile, p: &PointRecord) -> String {
    let [x, y, z] = p.point;
    let lat_lon = front
        .problem
        .georef
        .and_then(|g| Geo::new(g).ok())
        .and_then(|geo| geo.to_wgs84(x, y).ok())
        .map_or(String::new(), |[lat, lon]| {
            format!(" (lat {lat:.6}, lon {lon:.6})")
        });
    format!(
        "on segment {} (waypoints {} to {}) at x {x:.2}, y {y:.2}{lat_lon}, {z:.1} m above sea level",
        p.segment,
        p.segment,
        p.segment + 1
    )
}

/// Whether solution `index` of `front` may be exported: an error if it
/// comes closer to the ground than the UAV size anywhere along it (or the
/// file predates the clearance fields), a warning if it leaves the altitude
/// band between its waypoints, None if it stays in the band.
pub fn clearance_verdict(front: &FrontFile, index: usize, origin: &str) -> Result<Option<String>> {
    let s = &front.solutions[index];
    let Some((min, lowest, max, highest)) = s.clearance() else {
        return Err(Error::field(
            origin,
            format!("solutions[{index}].min_clearance"),
            "(missing)",
            "the front file was written before clearances along the segments were recorded; plan it again, or pass --force to export it unchecked",
        ));
    };
    let size = uav_size_m(front);
    if min < size {
        return Err(Error::field(
            origin,
            format!("solutions[{index}]"),
            format!("lowest point {min:.2} m above ground"),
            format!(
                "comes closer to the ground than the UAV size ({size} m) {}; pick another path or plan again, or pass --force to export it anyway",
                describe_point(front, &lowest)
            ),
        ));
    }
    let p = &front.problem;
    let mut out = Vec::new();
    if min < p.altitude_min {
        out.push(format!(
            "down to {min:.1} m above ground {}",
            describe_point(front, &lowest)
        ));
    }
    if max > p.altitude_max {
        out.push(format!(
            "up to {max:.1} m above ground {}",
            describe_point(front, &highest)
        ));
    }
    Ok((!out.is_empty()).then(|| {
        format!(
            "{origin}: solutions[{index}] leaves the altitude band {}..{} m above ground between its waypoints{}: {}",
            p.altitude_min,
            p.altitude_max,
            match p.terrain_check {
                TerrainCheck::Nodes => " (planned with terrain_check \"nodes\")",
                TerrainCheck::Segments => "",
            },
            out.join("; ")
        )
    }))
}

/// Vertices of a circle of `radius` frame units around `(cx, y)` as a closed
/// GeoJSON ring `[lon, lat]`, counter-clockwise on the map (RFC 7946's
/// right-hand rule), whatever the frame's handedness.
fn circle_ring(geo: &Geo, cx: f64, cy: f64, radius: f64) -> Result<Vec<[f64; 2]>> {
    const SIDES: usize = 64;
    let mut ring = Vec::with_capacity(SIDES + 1);
    for k in 0..SIDES {
        let a = std::f64::consts::TAU * k as f64 / SIDES as f64;
        let [lat, lon] = geo.to_wgs84(cx + radius * a.cos(), cy + radius * a.sin())?;
        ring.push([lon, lat]);
    }
    // Shoelace area in (lon, lat): negative means clockwise.
    let area: f64 = (0..SIDES)
        .map(|k| {
            let (p, q) = (ring[k], ring[(k + 1) % SIDES]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum();
    if area < 0.0 {
        ring.reverse();
    }
    ring.push(ring[0]);
    Ok(ring)
}

/// The closed frame ring `ring` as a GeoJSON ring `[lon, lat]`, oriented by
/// RFC 7946's right-hand rule: counter-clockwise for an outer ring,
/// clockwise for a hole, whatever the frame's handedness.
fn lon_lat_ring(geo: &Geo, ring: &[[f64; 2]], outer: bool) -> Result<Vec<[f64; 2]>> {
    let mut out = ring
        .iter()
        .map(|p| geo.to_wgs84(p[0], p[1]).map(|[lat, lon]| [lon, lat]))
        .collect::<Result<Vec<_>>>()?;
    // Shoelace area in (lon, lat): positive is counter-clockwise.
    let area: f64 = out
        .windows(2)
        .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
        .sum();
    if (area > 0.0) != outer {
        out.reverse();
    }
    Ok(out)
}

/// The front as an RFC 7946 FeatureCollection: every solution a 3D
/// LineString `[lon, lat, alt_amsl]` with its objectives, each threat and its
/// danger zone a circle polygon, each no-fly zone a polygon (a circle zone
/// as 64 sides), start and goal points.
pub fn geojson(front: &FrontFile, picked: usize, origin: &str) -> Result<Value> {
    let geo = front_geo(front, origin, "GeoJSON")?;
    let mut features = Vec::new();
    for (i, s) in front.solutions.iter().enumerate() {
        let points = geo_points(s, origin, i)?;
        let coords: Vec<[f64; 3]> = points.iter().map(|g| [g[1], g[0], g[2]]).collect();
        let mut properties = json!({
            "kind": "path",
            "index": i,
            "picked": i == picked,
            "max_turn_deg": s.max_turn_deg,
            "max_climb_deg": s.max_climb_deg,
            "min_clearance": s.min_clearance,
            "max_agl": s.max_agl,
            "agl": s.agl,
        });
        for (key, v) in crate::objective::keys(s.objectives.len()).zip(&s.objectives) {
            properties[key.to_lowercase()] = json!(v);
        }
        features.push(json!({
            "type": "Feature",
            "geometry": { "type": "LineString", "coordinates": coords },
            "properties": properties,
        }));
    }
    let p = &front.problem;
    for (i, t) in p.threats.iter().enumerate() {
        let zones = [
            ("threat", t.radius),
            ("collision_zone", t.radius + p.uav_size),
            ("danger_zone", t.radius + p.uav_size + p.danger_distance),
        ];
        for (kind, r) in zones {
            features.push(json!({
                "type": "Feature",
                "geometry": { "type": "Polygon", "coordinates": [circle_ring(&geo, t.x, t.y, r)?] },
                "properties": { "kind": kind, "threat": i, "radius": r, "x": t.x, "y": t.y }
            }));
        }
    }
    for (i, zone) in p.zones.iter().enumerate() {
        let rings = match zone {
            Zone::Circle { x, y, radius, .. } => vec![circle_ring(&geo, *x, *y, *radius)?],
            Zone::Polygon { rings, .. } => rings
                .iter()
                .enumerate()
                .map(|(r, ring)| lon_lat_ring(&geo, ring, r == 0))
                .collect::<Result<_>>()?,
        };
        let mut properties = json!({ "kind": "no_fly_zone", "zone": i });
        if let Some(name) = zone.name() {
            properties["name"] = json!(name);
        }
        features.push(json!({
            "type": "Feature",
            "geometry": { "type": "Polygon", "coordinates": rings },
            "properties": properties
        }));
    }
    let ends = [("start", p.start), ("goal", p.goal)];
    for (kind, at) in ends {
        let [lat, lon] = geo.to_wgs84(at[0], at[1])?;
        features.push(json!({
            "type": "Feature",
            "geometry": { "type": "Point", "coordinates": [lon, lat, at[2]] },
            "properties": { "kind": kind }
        }));
    }
    Ok(json!({
        "type": "FeatureCollection",
        "name": front.scenario,
        "features": features
    }))
}
