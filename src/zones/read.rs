//! Reading no-fly zones from a GeoJSON FeatureCollection: every check a
//! file can fail names the file, the field (`features[i]...`) and its value
//! in one line.

use super::{MAX_FEATURES, MAX_FILE_BYTES, MAX_RING_VERTICES, MAX_VERTICES, Zone, polygon_problem};
use crate::{Error, Result};
use serde_json::Value;
use std::path::Path;

/// Read the zone file at `path` ([`parse`]).
pub fn load(path: &Path, to_frame: &dyn Fn(f64, f64) -> Result<[f64; 2]>) -> Result<Vec<Zone>> {
    let read_error = |source| Error::Read {
        path: path.to_path_buf(),
        source,
    };
    let size = std::fs::metadata(path).map_err(read_error)?.len();
    if size > MAX_FILE_BYTES {
        return Err(Error::field(
            path.display().to_string(),
            "(file)",
            format!("{size} bytes"),
            format!("a zone file may be at most {MAX_FILE_BYTES} bytes"),
        ));
    }
    let text = crate::input::read(path, crate::input::Kind::Zones).map_err(read_error)?;
    parse(&text, &path.display().to_string(), to_frame)
}

/// A JSON value for a message: compact, at most about 60 characters.
fn shown(v: &Value) -> String {
    let text = v.to_string();
    if text.chars().count() <= 60 {
        text
    } else {
        let cut: String = text.chars().take(57).collect();
        format!("{cut}...")
    }
}

/// Parsing state: the file's name, the frame conversion and the running
/// count of positions against [`MAX_VERTICES`].
struct Reader<'a> {
    origin: &'a str,
    to_frame: &'a dyn Fn(f64, f64) -> Result<[f64; 2]>,
    positions: usize,
}

impl Reader<'_> {
    fn error(
        &self,
        field: &str,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Error {
        Error::field(self.origin, field, value, reason)
    }

    /// One `[lon, lat, ...]` position, checked and converted to the frame.
    fn position(&mut self, v: &Value, field: &str) -> Result<[f64; 2]> {
        self.positions += 1;
        if self.positions > MAX_VERTICES {
            return Err(self.error(
                field,
                shown(v),
                format!("the file holds more than {MAX_VERTICES} positions"),
            ));
        }
        let numbers = v
            .as_array()
            .filter(|a| a.len() >= 2)
            .and_then(|a| Some([a[0].as_f64()?, a[1].as_f64()?]));
        let Some([lon, lat]) = numbers else {
            return Err(self.error(field, shown(v), "must be a position [lon, lat]"));
        };
        if !((-180.0..=180.0).contains(&lon) && (-90.0..=90.0).contains(&lat)) {
            return Err(self.error(
                field,
                shown(v),
                "is out of range: longitude must be in [-180, 180] and latitude in [-90, 90]",
            ));
        }
        let p = (self.to_frame)(lat, lon).map_err(|e| {
            self.error(
                field,
                shown(v),
                format!("cannot be placed in the planning frame: {e}"),
            )
        })?;
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(self.error(
                field,
                shown(v),
                format!("lands at {p:?} in the planning frame, not a finite point"),
            ));
        }
        Ok(p)
    }

    /// A ring: at least 4 positions, closed, converted; consecutive repeats
    /// (allowed by RFC 7946) are dropped.
    fn ring(&mut self, v: &Value, field: &str) -> Result<Vec<[f64; 2]>> {
        let Some(list) = v.as_array() else {
            return Err(self.error(field, shown(v), "must be a ring, an array of positions"));
        };
        if list.len() < 4 {
            return Err(self.error(
                field,
                format!("{} positions", list.len()),
                "a ring needs at least 4 positions (3 vertices and the first again)",
            ));
        }
        if list.len() > MAX_RING_VERTICES {
            return Err(self.error(
                field,
                format!("{} positions", list.len()),
                format!("a ring may hold at most {MAX_RING_VERTICES}"),
            ));
        }
        let lon_lat = |p: &Value| {
            p.as_array()
                .map(|a| a.iter().take(2).map(Value::as_f64).collect::<Vec<_>>())
        };
        let (first, last) = (&list[0], &list[list.len() - 1]);
        let mut ring = Vec::with_capacity(list.len());
        for (k, p) in list.iter().enumerate() {
            let q = self.position(p, &format!("{field}[{k}]"))?;
            if ring.last() != Some(&q) {
                ring.push(q);
            }
        }
        // Closed in the file's own numbers, before any conversion rounds them.
        if lon_lat(first) != lon_lat(last) {
            return Err(self.error(
                field,
                format!("first {} last {}", shown(first), shown(last)),
                "the ring is not closed: its last position must repeat its first",
            ));
        }
        // The closing position converts to the first vertex's point.
        if let Some(&a) = ring.first()
            && let Some(b) = ring.last_mut()
        {
            *b = a;
        }
        Ok(ring)
    }

    /// A polygon's rings, outer first, checked as a whole; `name` is its
    /// feature's.
    fn polygon(&mut self, v: &Value, field: &str, name: &Option<String>) -> Result<Zone> {
        let Some(list) = v.as_array().filter(|l| !l.is_empty()) else {
            return Err(self.error(
                field,
                shown(v),
                "must be a polygon: an array of rings, the outer one first",
            ));
        };
        let mut rings = Vec::with_capacity(list.len());
        for (r, ring) in list.iter().enumerate() {
            rings.push(self.ring(ring, &format!("{field}[{r}]"))?);
        }
        if let Some((r, reason)) = polygon_problem(&rings) {
            let what = if r == 0 { "outer ring" } else { "hole" };
            return Err(self.error(
                &format!("{field}[{r}]"),
                format!(
                    "{what} of {} positions",
                    list[r].as_array().map_or(0, Vec::len)
                ),
                reason,
            ));
        }
        Ok(Zone::Polygon {
            rings,
            name: name.clone(),
        })
    }

    /// The `properties.name` of feature `f` (number `i`), if it has one.
    fn name(&self, f: &Value, i: usize) -> Result<Option<String>> {
        match f.get("properties").and_then(|p| p.get("name")) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::String(n)) => Ok(Some(n.clone())),
            Some(other) => Err(self.error(
                &format!("features[{i}].properties.name"),
                shown(other),
                "a zone's name must be a string",
            )),
        }
    }

    /// The zones of feature `i`.
    fn feature(&mut self, f: &Value, i: usize, zones: &mut Vec<Zone>) -> Result<()> {
        let zone_name = self.name(f, i)?;
        // Messages name the feature by its index and, if it has one, its name.
        let name = format!(
            "features[{i}]{}",
            zone_name.as_deref().map_or(String::new(), super::label)
        );
        if f.get("type").and_then(Value::as_str) != Some("Feature") {
            return Err(self.error(
                &format!("{name}.type"),
                f.get("type").map_or("(missing)".into(), shown),
                "must be \"Feature\"",
            ));
        }
        let geometry = match f.get("geometry") {
            Some(g) if g.is_object() => g,
            other => {
                return Err(self.error(
                    &format!("{name}.geometry"),
                    other.map_or("(missing)".into(), shown),
                    "a no-fly zone needs a geometry object",
                ));
            }
        };
        let kind = geometry.get("type").and_then(Value::as_str).unwrap_or("");
        let coordinates = geometry.get("coordinates").unwrap_or(&Value::Null);
        let field = format!("{name}.geometry.coordinates");
        match kind {
            "Polygon" => zones.push(self.polygon(coordinates, &field, &zone_name)?),
            "MultiPolygon" => {
                let Some(list) = coordinates.as_array() else {
                    return Err(self.error(
                        &field,
                        shown(coordinates),
                        "must be an array of polygons",
                    ));
                };
                for (p, poly) in list.iter().enumerate() {
                    zones.push(self.polygon(poly, &format!("{field}[{p}]"), &zone_name)?);
                }
            }
            "Point" => {
                let [x, y] = self.position(coordinates, &field)?;
                let radius = f.get("properties").and_then(|p| p.get("radius"));
                let field = format!("{name}.properties.radius");
                match radius.and_then(Value::as_f64) {
                    Some(r) if r.is_finite() && r > 0.0 => zones.push(Zone::Circle {
                        x,
                        y,
                        radius: r,
                        name: zone_name,
                    }),
                    _ => {
                        return Err(self.error(
                            &field,
                            radius.map_or("(missing)".into(), shown),
                            "a Point zone needs a radius in metres, a number > 0",
                        ));
                    }
                }
            }
            _ => {
                return Err(self.error(
                    &format!("{name}.geometry.type"),
                    geometry.get("type").map_or("(missing)".into(), shown),
                    "is not a zone: expected Polygon, MultiPolygon or Point (with a radius property)",
                ));
            }
        }
        Ok(())
    }
}

/// Read the no-fly zones of an RFC 7946 FeatureCollection (positions
/// `[lon, lat]`, WGS84 degrees) named `origin` in messages; `to_frame(lat,
/// lon)` places a position in the planning frame. Polygon features become
/// one [`Zone::Polygon`] each, MultiPolygons one per polygon, Point features
/// with a `radius` property (metres) a [`Zone::Circle`].
///
/// Errors, one line naming the feature: not a FeatureCollection, a geometry
/// that is not a zone, a ring with fewer than 4 positions or not closed, a
/// ring that crosses itself or another, a hole outside its outer ring,
/// coordinates out of range, a missing or non-positive radius, more than
/// [`MAX_FEATURES`] features or [`MAX_VERTICES`] positions.
pub fn parse(
    text: &str,
    origin: &str,
    to_frame: &dyn Fn(f64, f64) -> Result<[f64; 2]>,
) -> Result<Vec<Zone>> {
    let value = super::strict::parse(text).map_err(|e| Error::json(origin, &e))?;
    let kind = value.get("type");
    if kind.and_then(Value::as_str) != Some("FeatureCollection") {
        return Err(Error::field(
            origin,
            "type",
            kind.map_or("(missing)".into(), shown),
            "a zone file must be a GeoJSON \"FeatureCollection\"",
        ));
    }
    let Some(features) = value.get("features").and_then(Value::as_array) else {
        return Err(Error::field(
            origin,
            "features",
            value.get("features").map_or("(missing)".into(), shown),
            "must be an array of features",
        ));
    };
    if features.len() > MAX_FEATURES {
        return Err(Error::field(
            origin,
            "features",
            format!("{} features", features.len()),
            format!("a zone file may hold at most {MAX_FEATURES}"),
        ));
    }
    let mut reader = Reader {
        origin,
        to_frame,
        positions: 0,
    };
    let mut zones = Vec::new();
    for (i, f) in features.iter().enumerate() {
        reader.feature(f, i, &mut zones)?;
    }
    Ok(zones)
}
