//! Reading no-fly zones from a GeoJSON FeatureCollection or an ED-269
//! document ([`super::ed269`]): every check a file can fail names the
//! file, the field (`features[i]...`) and its value in one line.

use super::vertical::{self, Level, Limits, MAX_LIMIT_M, Reference};
use super::{MAX_FEATURES, MAX_FILE_BYTES, MAX_RING_VERTICES, MAX_VERTICES, Zone, polygon_problem};
use crate::types::VerticalDatum;
use crate::{Error, Result};
use serde_json::Value;
use std::path::Path;

/// Read the zone file at `path` ([`parse`]).
pub fn load(path: &Path, to_frame: &dyn Fn(f64, f64) -> Result<[f64; 2]>) -> Result<Vec<Zone>> {
    load_with(path, to_frame, None)
}

/// Read the zone file at `path` over a DEM of vertical `datum` ([`parse_with`]).
pub fn load_with(
    path: &Path,
    to_frame: &dyn Fn(f64, f64) -> Result<[f64; 2]>,
    datum: Option<VerticalDatum>,
) -> Result<Vec<Zone>> {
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
    parse_with(&text, &path.display().to_string(), to_frame, datum)
}

/// A JSON value for a message: compact, at most about 60 characters.
pub(super) fn shown(v: &Value) -> String {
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
pub(super) struct Reader<'a> {
    pub(super) origin: &'a str,
    pub(super) to_frame: &'a dyn Fn(f64, f64) -> Result<[f64; 2]>,
    pub(super) positions: usize,
    /// The DEM's vertical datum, which AMSL and WGS84 limits need.
    pub(super) datum: Option<VerticalDatum>,
}

impl Reader<'_> {
    pub(super) fn error(
        &self,
        field: &str,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Error {
        Error::field(self.origin, field, value, reason)
    }

    /// One `[lon, lat, ...]` position, checked and converted to the frame.
    pub(super) fn position(&mut self, v: &Value, field: &str) -> Result<[f64; 2]> {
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
    pub(super) fn polygon(
        &mut self,
        v: &Value,
        field: &str,
        name: &Option<String>,
        limits: Limits,
    ) -> Result<Zone> {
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
            limits,
        })
    }

    /// A limit `value` metres above `reference` as a [`Level`], checked:
    /// finite, within [`MAX_LIMIT_M`], not below the ground if AGL, and one
    /// the DEM's datum can place ([`vertical::resolve`]). `field` names the
    /// value and `reference_field` the reference, for messages.
    pub(super) fn level(
        &self,
        metres: f64,
        shown_value: &str,
        field: &str,
        reference: Reference,
        reference_field: (&str, &str),
    ) -> Result<Level> {
        if !(metres.is_finite() && metres.abs() <= MAX_LIMIT_M) {
            return Err(self.error(
                field,
                shown_value,
                format!("a limit must be a finite number of at most {MAX_LIMIT_M} m either way"),
            ));
        }
        if reference == Reference::Agl && metres < 0.0 {
            return Err(self.error(
                field,
                shown_value,
                "an AGL limit must be at or above the ground (>= 0)",
            ));
        }
        vertical::resolve(metres, reference, self.datum)
            .map_err(|reason| self.error(reference_field.0, reference_field.1, reason))
    }

    /// The floor and ceiling together: the floor below the ceiling when both
    /// are measured alike (both AGL, or both in the DEM's heights).
    pub(super) fn limits(
        &self,
        lower: Option<Level>,
        upper: Option<Level>,
        field: &str,
    ) -> Result<Limits> {
        let same = matches!(
            (lower, upper),
            (Some(Level::Agl(_)), Some(Level::Agl(_))) | (Some(Level::Abs(_)), Some(Level::Abs(_)))
        );
        if let (true, Some(l), Some(u)) = (same, lower, upper)
            && l.value() >= u.value()
        {
            return Err(self.error(
                field,
                format!("lower {} upper {}", l.describe(), u.describe()),
                "the zone's floor must be below its ceiling",
            ));
        }
        Ok(Limits { lower, upper })
    }

    /// One GeoJSON limit, `properties.lower` or `properties.upper` of the
    /// feature `name` (`features[i] ("x")`): `{"value": 60, "reference":
    /// "AGL", "unit": "m"}`, the unit `m` unless given.
    fn geojson_limit(&self, f: &Value, name: &str, key: &str) -> Result<Option<Level>> {
        let field = format!("{name}.properties.{key}");
        let v = match f.get("properties").and_then(|p| p.get(key)) {
            None | Some(Value::Null) => return Ok(None),
            Some(v) => v,
        };
        let Some(object) = v.as_object() else {
            return Err(self.error(
                &field,
                shown(v),
                "a limit must be an object {\"value\": number, \"reference\": \"AGL\" | \"AMSL\" | \"WGS84\", \"unit\": \"m\" | \"ft\"}",
            ));
        };
        if let Some(k) = object
            .keys()
            .find(|k| !matches!(k.as_str(), "value" | "reference" | "unit"))
        {
            return Err(self.error(
                &format!("{field}.{k}"),
                shown(&object[k]),
                "is not a field of a limit: expected value, reference and unit",
            ));
        }
        let value = object.get("value");
        let Some(number) = value.and_then(Value::as_f64) else {
            return Err(self.error(
                &format!("{field}.value"),
                value.map_or("(missing)".into(), shown),
                "a limit's value must be a number",
            ));
        };
        let reference_value = object.get("reference");
        let Some(reference) = reference_value
            .and_then(Value::as_str)
            .and_then(Reference::parse)
        else {
            return Err(self.error(
                &format!("{field}.reference"),
                reference_value.map_or("(missing)".into(), shown),
                "must be \"AGL\" (above the ground), \"AMSL\" or \"WGS84\" (above the ellipsoid)",
            ));
        };
        let per_unit = match object.get("unit") {
            None => 1.0,
            Some(u) => match u.as_str().and_then(vertical::unit) {
                Some(m) => m,
                None => {
                    return Err(self.error(
                        &format!("{field}.unit"),
                        shown(u),
                        "must be \"m\" or \"ft\"",
                    ));
                }
            },
        };
        let reference_shown = shown(reference_value.unwrap_or(&Value::Null));
        self.level(
            number * per_unit,
            &shown(value.unwrap_or(&Value::Null)),
            &format!("{field}.value"),
            reference,
            (&format!("{field}.reference"), &reference_shown),
        )
        .map(Some)
    }

    /// The `properties.name` of feature `f` (number `i`), if it has one.
    pub(super) fn name_of(&self, f: &Value, i: usize) -> Result<Option<String>> {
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
        let zone_name = self.name_of(f, i)?;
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
        let lower = self.geojson_limit(f, &name, "lower")?;
        let upper = self.geojson_limit(f, &name, "upper")?;
        let limits = self.limits(lower, upper, &format!("{name}.properties"))?;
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
            "Polygon" => zones.push(self.polygon(coordinates, &field, &zone_name, limits)?),
            "MultiPolygon" => {
                let Some(list) = coordinates.as_array() else {
                    return Err(self.error(
                        &field,
                        shown(coordinates),
                        "must be an array of polygons",
                    ));
                };
                for (p, poly) in list.iter().enumerate() {
                    zones.push(self.polygon(poly, &format!("{field}[{p}]"), &zone_name, limits)?);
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
                        limits,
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
/// with a `radius` property (metres) a [`Zone::Circle`]. An ED-269 document
/// is read as [`parse_with`] reads it. Limits must be AGL or AMSL ([`parse_with`]
/// with no datum).
///
/// Errors, one line naming the feature: not a FeatureCollection, a geometry
/// that is not a zone, a ring with fewer than 4 positions or not closed, a
/// ring that crosses itself or another, a hole outside its outer ring,
/// coordinates out of range, a missing or non-positive radius, a malformed
/// limit, more than [`MAX_FEATURES`] features or [`MAX_VERTICES`] positions.
pub fn parse(
    text: &str,
    origin: &str,
    to_frame: &dyn Fn(f64, f64) -> Result<[f64; 2]>,
) -> Result<Vec<Zone>> {
    parse_with(text, origin, to_frame, None)
}

/// True if `value` is an ED-269 document rather than GeoJSON: no `type`,
/// and a `UASZoneList` array or a `features` array whose first zone has a
/// `geometry` array (a GeoJSON feature's geometry is one object).
fn is_ed269(value: &Value) -> bool {
    if value.get("type").is_some() {
        return false;
    }
    value.get("UASZoneList").is_some_and(Value::is_array)
        || value
            .get("features")
            .and_then(Value::as_array)
            .and_then(|f| f.first())
            .is_some_and(|f| f.get("geometry").is_some_and(Value::is_array))
}

/// [`parse`] over a DEM whose heights are above `datum` (`None`: not
/// stated), which places the zones' AMSL and WGS84 limits
/// (`vertical::resolve`). The format is told by the content: a GeoJSON
/// FeatureCollection, or an ED-269 document (`zones/ed269.rs`).
pub fn parse_with(
    text: &str,
    origin: &str,
    to_frame: &dyn Fn(f64, f64) -> Result<[f64; 2]>,
    datum: Option<VerticalDatum>,
) -> Result<Vec<Zone>> {
    let value = super::strict::parse(text).map_err(|e| Error::json(origin, &e))?;
    let mut reader = Reader {
        origin,
        to_frame,
        positions: 0,
        datum,
    };
    if is_ed269(&value) {
        return reader.ed269(&value);
    }
    let kind = value.get("type");
    if kind.and_then(Value::as_str) != Some("FeatureCollection") {
        return Err(Error::field(
            origin,
            "type",
            kind.map_or("(missing)".into(), shown),
            "a zone file must be a GeoJSON \"FeatureCollection\" (or an ED-269 document: a `features` array of UAS zones)",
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
    check_count(features, origin, "features")?;
    let mut zones = Vec::new();
    for (i, f) in features.iter().enumerate() {
        reader.feature(f, i, &mut zones)?;
    }
    Ok(zones)
}

/// At most [`MAX_FEATURES`] features in the list `field`.
pub(super) fn check_count(features: &[Value], origin: &str, field: &str) -> Result<()> {
    if features.len() > MAX_FEATURES {
        return Err(Error::field(
            origin,
            field,
            format!("{} features", features.len()),
            format!("a zone file may hold at most {MAX_FEATURES}"),
        ));
    }
    Ok(())
}
