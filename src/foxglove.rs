//! A run as an MCAP file that Foxglove opens: a 3D scene on `/scene`
//! (Foxglove's well-known `foxglove.SceneUpdate`, JSON-encoded with a JSON
//! schema: terrain mesh, threat cylinders, every Pareto path as a line with
//! the picked one highlighted, start and goal), the search history on
//! `/convergence` (one message per iteration, for a Plot panel) and the front
//! on `/front` (the front file's solutions, points as objects).
//!
//! Every channel's JSON schema is one Foxglove's reader
//! (`parseJsonSchema.ts` of foxglove/mcap-support) accepts: every object
//! has `properties`, every array has `items`, and no array holds arrays.
//!
//! The scene is in metres with z up: a `grid` frame's x grows east from the
//! first column and its y north from the last row (cells of the DEM's pixel
//! size); a `local` frame is used as it is.

use crate::front::FrontFile;
use crate::problem::{Frame, Problem, Terrain};
use crate::render::{frame_scale, height_range, terrain_rgb};
use crate::run::IterationStatus;
use crate::{Error, Result};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::Path;

/// Topic of the 3D scene.
pub const SCENE_TOPIC: &str = "/scene";
/// Topic of the per-iteration search history.
pub const CONVERGENCE_TOPIC: &str = "/convergence";
/// Topic of the front file.
pub const FRONT_TOPIC: &str = "/front";
/// Frame id of every scene entity.
pub const FRAME_ID: &str = "map";
/// Log-time spacing of the convergence messages, nanoseconds (10 ms an iteration).
pub const ITERATION_NS: u64 = 10_000_000;
/// Most terrain mesh vertices along either side.
const MESH_SIDE: usize = 160;

/// Frame `(x, y, z)` to scene metres.
struct SceneFrame {
    scale: [f64; 2],
    grid: bool,
    y_max: f64,
    x_min: f64,
}

impl SceneFrame {
    fn new(front: &FrontFile, problem: &Problem) -> SceneFrame {
        let p = &front.problem;
        SceneFrame {
            scale: frame_scale(&problem.terrain),
            grid: p.frame == Frame::Grid,
            x_min: p.map[0][0],
            y_max: p.map[1][1],
        }
    }

    fn point(&self, x: f64, y: f64, z: f64) -> Value {
        let [sx, sy] = self.scale;
        if self.grid {
            vec3((x - self.x_min) * sx, (self.y_max - y) * sy, z)
        } else {
            vec3(x, y, z)
        }
    }

    /// Frame length along x in scene metres (threat radii, UAV size).
    fn length(&self, d: f64) -> f64 {
        d * self.scale[0]
    }
}

fn vec3(x: f64, y: f64, z: f64) -> Value {
    json!({ "x": x, "y": y, "z": z })
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({ "r": r, "g": g, "b": b, "a": a })
}

fn pose(position: Value) -> Value {
    json!({ "position": position, "orientation": { "x": 0, "y": 0, "z": 0, "w": 1 } })
}

fn time(ns: u64) -> Value {
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

/// A SceneEntity with every primitive list present (empty unless given).
fn entity(id: &str, metadata: &[(&str, String)], mut primitives: Value) -> Value {
    let mut e = json!({
        "timestamp": time(0),
        "frame_id": FRAME_ID,
        "id": id,
        "lifetime": time(0),
        "frame_locked": false,
        "metadata": metadata.iter().map(|(k, v)| json!({ "key": k, "value": v })).collect::<Vec<_>>(),
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "lines": [], "triangles": [], "texts": [], "models": []
    });
    if let (Some(e), Some(p)) = (e.as_object_mut(), primitives.as_object_mut()) {
        e.append(p);
    }
    e
}

/// The terrain as a TriangleListPrimitive: a DEM decimated to at most
/// [`MESH_SIDE`] vertices a side, coloured by height; flat ground as one quad.
fn terrain_entity(front: &FrontFile, problem: &Problem, f: &SceneFrame) -> Value {
    let [[x0, x1], [y0, y1]] = front.problem.map;
    let (cols, rows) = match &problem.terrain {
        Terrain::Dem(dem) => {
            let step = dem.columns().max(dem.rows()).div_ceil(MESH_SIDE).max(1);
            (
                dem.columns().div_ceil(step).max(2),
                dem.rows().div_ceil(step).max(2),
            )
        }
        Terrain::Raster(r) => {
            let step = r.columns().max(r.rows()).div_ceil(MESH_SIDE).max(1);
            (
                r.columns().div_ceil(step).max(2),
                r.rows().div_ceil(step).max(2),
            )
        }
        Terrain::Flat(_) => (2, 2),
    };
    let (lo, hi) = height_range(&problem.terrain);
    let mut points = Vec::with_capacity(cols * rows);
    let mut colors = Vec::with_capacity(cols * rows);
    for r in 0..rows {
        for c in 0..cols {
            let x = x0 + (x1 - x0) * c as f64 / (cols - 1) as f64;
            let y = y0 + (y1 - y0) * r as f64 / (rows - 1) as f64;
            let z = problem.terrain.height_at(x, y);
            points.push(f.point(x, y, z));
            let t = (z - lo) / (hi - lo);
            let [cr, cg, cb] = terrain_rgb(t);
            colors.push(color(cr, cg, cb, 1.0));
        }
    }
    let mut indices = Vec::with_capacity((cols - 1) * (rows - 1) * 6);
    for r in 0..rows - 1 {
        for c in 0..cols - 1 {
            let i = r * cols + c;
            indices.extend([i, i + 1, i + cols, i + 1, i + cols + 1, i + cols]);
        }
    }
    entity(
        "terrain",
        &[],
        json!({ "triangles": [{
            "pose": pose(vec3(0.0, 0.0, 0.0)),
            "points": points,
            "color": color(0.5, 0.5, 0.5, 1.0),
            "colors": colors,
            "indices": indices
        }]}),
    )
}

/// The whole scene: terrain, threats, paths, start and goal.
pub fn scene(front: &FrontFile, problem: &Problem, picked: usize) -> Value {
    let f = SceneFrame::new(front, problem);
    let p = &front.problem;
    let top = front
        .solutions
        .iter()
        .flat_map(|s| s.waypoints.iter().map(|w| w[2]))
        .fold(p.altitude_max, f64::max)
        + p.altitude_max;
    let mut entities = vec![terrain_entity(front, problem, &f)];
    let mut cylinders = Vec::new();
    for t in &p.threats {
        let zones = [
            (t.radius, color(0.85, 0.1, 0.1, 0.55)),
            (
                t.radius + p.uav_size + p.danger_distance,
                color(1.0, 0.6, 0.1, 0.2),
            ),
        ];
        for (r, c) in zones {
            let d = 2.0 * f.length(r);
            let centre = f.point(t.x, t.y, top / 2.0);
            cylinders.push(json!({
                "pose": pose(centre),
                "size": vec3(d, d, top),
                "bottom_scale": 1, "top_scale": 1,
                "color": c
            }));
        }
    }
    entities.push(entity("threats", &[], json!({ "cylinders": cylinders })));
    for (i, s) in front.solutions.iter().enumerate() {
        let chosen = i == picked;
        let points: Vec<Value> = s
            .waypoints
            .iter()
            .map(|w| f.point(w[0], w[1], w[2]))
            .collect();
        let o = s.objectives;
        entities.push(entity(
            &format!("path-{i}"),
            &[
                ("index", i.to_string()),
                ("picked", chosen.to_string()),
                ("objectives", format!("{} {} {} {}", o[0], o[1], o[2], o[3])),
            ],
            json!({ "lines": [{
                "type": 0,
                "pose": pose(vec3(0.0, 0.0, 0.0)),
                "thickness": if chosen { 6 } else { 2 },
                "scale_invariant": true,
                "points": points,
                "color": if chosen { color(0.1, 0.3, 1.0, 1.0) } else { color(0.2, 0.2, 0.2, 0.6) },
                "colors": [],
                "indices": []
            }]}),
        ));
    }
    let marker = f.length(p.uav_size + p.danger_distance).max(1.0) * 2.0;
    for (name, at, c) in [
        ("start", p.start, color(0.0, 0.8, 0.0, 1.0)),
        ("goal", p.goal, color(0.9, 0.0, 0.9, 1.0)),
    ] {
        let centre = f.point(at[0], at[1], at[2]);
        entities.push(entity(
            name,
            &[],
            json!({
                "spheres": [{ "pose": pose(centre.clone()), "size": vec3(marker, marker, marker), "color": c }],
                "texts": [{
                    "pose": pose(centre), "billboard": true, "font_size": 14,
                    "scale_invariant": true, "color": color(1.0, 1.0, 1.0, 1.0), "text": name
                }]
            }),
        ));
    }
    json!({ "deletions": [], "entities": entities })
}

/// One `/convergence` message.
pub fn convergence(s: &IterationStatus) -> Value {
    json!({
        "iteration": s.iteration,
        "repository_size": s.repository_size,
        "occupied_cells": s.occupied_cells,
        "evaluations": s.evaluations,
        "best_f1": s.best[0], "best_f2": s.best[1], "best_f3": s.best[2], "best_f4": s.best[3]
    })
}

fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

/// JSON schemas of the messages written (Foxglove reads JSON messages by
/// schema name; the schema documents the fields).
fn scene_schema() -> Value {
    let vector3 = json!({ "type": "object", "properties": { "x": number("x"), "y": number("y"), "z": number("z") } });
    let quaternion = json!({ "type": "object", "properties": { "x": number("x"), "y": number("y"), "z": number("z"), "w": number("w") } });
    let pose = json!({ "type": "object", "properties": { "position": vector3, "orientation": quaternion } });
    let color = json!({ "type": "object", "properties": { "r": number("red"), "g": number("green"), "b": number("blue"), "a": number("alpha") } });
    let time = json!({ "type": "object", "properties": { "sec": { "type": "integer" }, "nsec": { "type": "integer" } } });
    let points = json!({ "type": "array", "items": vector3 });
    let colors = json!({ "type": "array", "items": color });
    let indices = json!({ "type": "array", "items": { "type": "integer" } });
    let primitive = |props: Value| json!({ "type": "array", "items": { "type": "object", "properties": props } });
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities displayed in a 3D scene",
        "type": "object",
        "properties": {
            "deletions": { "type": "array", "items": { "type": "object", "properties": {
                "timestamp": time, "type": { "type": "integer" }, "id": { "type": "string" } } } },
            "entities": { "type": "array", "items": { "type": "object", "properties": {
                "timestamp": time, "frame_id": { "type": "string" }, "id": { "type": "string" },
                "lifetime": time, "frame_locked": { "type": "boolean" },
                "metadata": { "type": "array", "items": { "type": "object", "properties": {
                    "key": { "type": "string" }, "value": { "type": "string" } } } },
                "arrows": primitive(json!({ "pose": pose, "shaft_length": number("m"), "shaft_diameter": number("m"),
                    "head_length": number("m"), "head_diameter": number("m"), "color": color })),
                "cubes": primitive(json!({ "pose": pose, "size": vector3, "color": color })),
                "spheres": primitive(json!({ "pose": pose, "size": vector3, "color": color })),
                "cylinders": primitive(json!({ "pose": pose, "size": vector3, "bottom_scale": number("scale"),
                    "top_scale": number("scale"), "color": color })),
                "lines": primitive(json!({ "type": { "type": "integer", "description": "0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST" },
                    "pose": pose, "thickness": number("thickness"), "scale_invariant": { "type": "boolean" },
                    "points": points, "color": color, "colors": colors, "indices": indices })),
                "triangles": primitive(json!({ "pose": pose, "points": points, "color": color,
                    "colors": colors, "indices": indices })),
                "texts": primitive(json!({ "pose": pose, "billboard": { "type": "boolean" }, "font_size": number("size"),
                    "scale_invariant": { "type": "boolean" }, "color": color, "text": { "type": "string" } })),
                "models": primitive(json!({ "pose": pose, "scale": vector3, "color": color,
                    "override_color": { "type": "boolean" }, "url": { "type": "string" },
                    "media_type": { "type": "string" }, "data": { "type": "string", "contentEncoding": "base64" } }))
            } } }
        }
    })
}

fn convergence_schema() -> Value {
    let int = |d: &str| json!({ "type": "integer", "description": d });
    json!({
        "title": "nmopso.Convergence",
        "description": "The state of the search after one iteration",
        "type": "object",
        "properties": {
            "iteration": int("0-based iteration"),
            "repository_size": int("members of the non-dominated repository"),
            "occupied_cells": int("occupied hypercubes of the repository's grid"),
            "evaluations": int("cost-function calls so far"),
            "best_f1": number("best F1 (path length) over the repository"),
            "best_f2": number("best F2 (threats)"),
            "best_f3": number("best F3 (altitude)"),
            "best_f4": number("best F4 (smoothness)")
        }
    })
}

fn front_schema() -> Value {
    let string = json!({ "type": "string" });
    let int = |d: &str| json!({ "type": "integer", "description": d });
    let numbers =
        |d: &str| json!({ "type": "array", "items": { "type": "number" }, "description": d });
    let points = |props: Value, d: &str| json!({ "type": "array", "description": d, "items": { "type": "object", "properties": props } });
    json!({
        "title": "nmopso.Front",
        "description": "The Pareto front of the run (the front file's solutions, points as objects)",
        "type": "object",
        "properties": {
            "format": string, "scenario": string, "algorithm": string,
            "seed": int("random seed"),
            "evaluations": int("cost-function calls made"),
            "elapsed_seconds": number("wall time of the run"),
            "hypervolume": number("hypervolume of the front (reference 1, 1, 1, 1)"),
            "picked": int("index of the highlighted solution"),
            "solutions": { "type": "array", "items": { "type": "object", "properties": {
                "objectives": numbers("F1 length, F2 threat, F3 altitude, F4 smoothness"),
                "waypoints": points(json!({ "x": number("x"), "y": number("y"), "z": number("altitude above sea level") }),
                    "start, nodes and goal in the scenario's frame"),
                "agl": numbers("height above ground of each waypoint"),
                "max_turn_deg": number("largest turn"),
                "max_climb_deg": number("largest climb"),
                "geo": points(json!({ "lat": number("latitude, degrees"), "lon": number("longitude, degrees"),
                    "alt": number("altitude above sea level, metres") }), "WGS84 waypoints, when georeferenced")
            } } }
        }
    })
}

/// The `/front` message: the front file's solutions with points as objects,
/// since Foxglove's JSON-schema reader takes no arrays of arrays.
pub fn front_message(front: &FrontFile, picked: usize) -> Value {
    let solutions: Vec<Value> = front
        .solutions
        .iter()
        .map(|s| {
            let mut v = json!({
                "objectives": s.objectives,
                "waypoints": s.waypoints.iter().map(|p| json!({ "x": p[0], "y": p[1], "z": p[2] })).collect::<Vec<_>>(),
                "agl": s.agl,
                "max_turn_deg": s.max_turn_deg,
                "max_climb_deg": s.max_climb_deg,
            });
            if let Some(geo) = &s.geo {
                v["geo"] = geo.iter().map(|p| json!({ "lat": p[0], "lon": p[1], "alt": p[2] })).collect();
            }
            v
        })
        .collect();
    json!({
        "format": front.format,
        "scenario": front.scenario,
        "algorithm": front.algorithm,
        "seed": front.seed,
        "evaluations": front.evaluations,
        "elapsed_seconds": front.elapsed_seconds,
        "hypervolume": front.metrics.hypervolume,
        "picked": picked,
        "solutions": solutions,
    })
}

/// The schema of every channel, by topic (for tests and tools).
pub fn schemas() -> [(&'static str, Value); 3] {
    [
        (SCENE_TOPIC, scene_schema()),
        (CONVERGENCE_TOPIC, convergence_schema()),
        (FRONT_TOPIC, front_schema()),
    ]
}

fn mcap_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// The MCAP file of a run, in memory (so it is written whole or not at all).
/// `path` only names the file in errors.
pub fn mcap(
    front: &FrontFile,
    problem: &Problem,
    history: &[IterationStatus],
    picked: usize,
    path: &Path,
) -> Result<Vec<u8>> {
    let err = |e: mcap::McapError| mcap_error(path, e);
    let json_bytes = |v: &Value| serde_json::to_vec(v).map_err(|e| mcap_error(path, e));
    let mut w = mcap::WriteOptions::new()
        .compression(None)
        .create(Cursor::new(Vec::new()))
        .map_err(err)?;
    let no_meta = BTreeMap::new();
    let channel = |w: &mut mcap::Writer<Cursor<Vec<u8>>>, topic: &str, schema: Value| {
        let name = schema["title"].as_str().unwrap_or(topic).to_string();
        let id = w
            .add_schema(&name, "jsonschema", &json_bytes(&schema)?)
            .map_err(err)?;
        w.add_channel(id, topic, "json", &no_meta).map_err(err)
    };
    let scene_ch = channel(&mut w, SCENE_TOPIC, scene_schema())?;
    let conv_ch = channel(&mut w, CONVERGENCE_TOPIC, convergence_schema())?;
    let front_ch = channel(&mut w, FRONT_TOPIC, front_schema())?;
    let mut sequence = 0u32;
    let mut write = |w: &mut mcap::Writer<Cursor<Vec<u8>>>, ch: u16, t: u64, data: &[u8]| {
        sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id: ch,
            sequence,
            log_time: t,
            publish_time: t,
        };
        w.write_to_known_channel(&header, data).map_err(err)
    };
    write(
        &mut w,
        scene_ch,
        0,
        &json_bytes(&scene(front, problem, picked))?,
    )?;
    for s in history {
        let t = (s.iteration as u64 + 1) * ITERATION_NS;
        write(&mut w, conv_ch, t, &json_bytes(&convergence(s))?)?;
    }
    // After the last iteration (the history may skip some: see MAX_HISTORY).
    let end = (history.last().map_or(0, |s| s.iteration as u64 + 1) + 1) * ITERATION_NS;
    write(
        &mut w,
        front_ch,
        end,
        &json_bytes(&front_message(front, picked))?,
    )?;
    w.finish().map_err(err)?;
    Ok(w.into_inner().into_inner())
}
