//! Reading EUROCAE ED-269 UAS geographical-zone documents, the JSON format
//! in which EU states publish their UAS zones (EASA AMC1 Article 15 of
//! Regulation (EU) 2019/947): a `features` array (or `UASZoneList`) of
//! zones, each with a `name` and `identifier` and a `geometry` array of
//! airspace volumes:
//!
//! ```json
//! {"uomDimensions": "M",
//!  "lowerLimit": 0, "lowerVerticalReference": "AGL",
//!  "upperLimit": 60, "upperVerticalReference": "AGL",
//!  "horizontalProjection": {"type": "Polygon", "coordinates": [[[lon, lat], ...]]}}
//! ```
//!
//! or a `"horizontalProjection": {"type": "Circle", "center": [lon, lat],
//! "radius": r}`, `r` in `uomDimensions` like the limits. Each volume
//! becomes one [`Zone`] named after its zone. A missing `lowerLimit` is
//! the ground, a missing `upperLimit` no ceiling. Every zone of the file is
//! a no-fly zone whatever its `restriction` and `applicability` (time
//! windows), which are not read: a file holds the zones to keep out of.

use super::read::{Reader, check_count, shown};
use super::vertical::{self, Level, Reference};
use super::{Zone, label};
use crate::Result;
use serde_json::Value;

impl Reader<'_> {
    /// The zones of the ED-269 document `doc`.
    pub(super) fn ed269(&mut self, doc: &Value) -> Result<Vec<Zone>> {
        let key = if doc.get("features").is_some() {
            "features"
        } else {
            "UASZoneList"
        };
        let Some(list) = doc.get(key).and_then(Value::as_array) else {
            return Err(self.error(
                key,
                doc.get(key).map_or("(missing)".into(), shown),
                "must be an array of UAS zones",
            ));
        };
        check_count(list, self.origin, key)?;
        let mut zones = Vec::new();
        for (i, zone) in list.iter().enumerate() {
            self.ed269_zone(zone, &format!("{key}[{i}]"), &mut zones)?;
        }
        Ok(zones)
    }

    /// The volumes of one zone, `field` its place (`features[3]`).
    fn ed269_zone(&mut self, zone: &Value, field: &str, zones: &mut Vec<Zone>) -> Result<()> {
        if !zone.is_object() {
            return Err(self.error(field, shown(zone), "a UAS zone must be an object"));
        }
        let mut name = None;
        for key in ["name", "identifier"] {
            match zone.get(key) {
                None | Some(Value::Null) => {}
                Some(Value::String(n)) => {
                    name = name.or(Some(n.clone()));
                }
                Some(other) => {
                    return Err(self.error(
                        &format!("{field}.{key}"),
                        shown(other),
                        format!("a zone's {key} must be a string"),
                    ));
                }
            }
        }
        let field = format!("{field}{}", name.as_deref().map_or(String::new(), label));
        let volumes = match zone.get("geometry").and_then(Value::as_array) {
            Some(v) if !v.is_empty() => v,
            other => {
                return Err(self.error(
                    &format!("{field}.geometry"),
                    other.map_or_else(
                        || zone.get("geometry").map_or("(missing)".into(), shown),
                        |_| "[]".into(),
                    ),
                    "a UAS zone needs a geometry array of at least one volume",
                ));
            }
        };
        for (j, volume) in volumes.iter().enumerate() {
            let zone = self.ed269_volume(volume, &format!("{field}.geometry[{j}]"), &name)?;
            zones.push(zone);
        }
        Ok(())
    }

    /// `uomDimensions` of the volume at `field`: metres per unit.
    fn ed269_unit(&self, volume: &Value, field: &str) -> Result<f64> {
        let v = volume.get("uomDimensions");
        v.and_then(Value::as_str)
            .and_then(vertical::unit)
            .ok_or_else(|| {
                self.error(
                    &format!("{field}.uomDimensions"),
                    v.map_or("(missing)".into(), shown),
                    "must be \"M\" or \"FT\" (the unit of the limits and of a circle's radius)",
                )
            })
    }

    /// The volume's `lowerLimit` or `upperLimit` (`which`: `lower` or
    /// `upper`) with its vertical reference; `None` when absent.
    fn ed269_limit(&self, volume: &Value, field: &str, which: &str) -> Result<Option<Level>> {
        let key = format!("{which}Limit");
        let value = match volume.get(&key) {
            None | Some(Value::Null) => return Ok(None),
            Some(v) => v,
        };
        let Some(number) = value.as_f64() else {
            return Err(self.error(
                &format!("{field}.{key}"),
                shown(value),
                "a limit must be a number",
            ));
        };
        let reference_key = format!("{which}VerticalReference");
        let reference_value = volume.get(&reference_key);
        let Some(reference) = reference_value
            .and_then(Value::as_str)
            .and_then(Reference::parse)
        else {
            return Err(self.error(
                &format!("{field}.{reference_key}"),
                reference_value.map_or("(missing)".into(), shown),
                format!("{key} needs a reference: \"AGL\", \"AMSL\" or \"WGS84\""),
            ));
        };
        let per_unit = self.ed269_unit(volume, field)?;
        self.level(
            number * per_unit,
            &shown(value),
            &format!("{field}.{key}"),
            reference,
            (
                &format!("{field}.{reference_key}"),
                &shown(reference_value.unwrap_or(&Value::Null)),
            ),
        )
        .map(Some)
    }

    /// One airspace volume, `field` its place (`features[3].geometry[0]`).
    fn ed269_volume(&mut self, volume: &Value, field: &str, name: &Option<String>) -> Result<Zone> {
        if !volume.is_object() {
            return Err(self.error(field, shown(volume), "a volume must be an object"));
        }
        let lower = self.ed269_limit(volume, field, "lower")?;
        let upper = self.ed269_limit(volume, field, "upper")?;
        let limits = self.limits(lower, upper, field)?;
        let hp_field = format!("{field}.horizontalProjection");
        let Some(hp) = volume.get("horizontalProjection").filter(|v| v.is_object()) else {
            return Err(self.error(
                &hp_field,
                volume
                    .get("horizontalProjection")
                    .map_or("(missing)".into(), shown),
                "a volume needs a horizontalProjection object (Polygon or Circle)",
            ));
        };
        match hp.get("type").and_then(Value::as_str) {
            Some("Polygon") => {
                let coordinates = hp.get("coordinates").unwrap_or(&Value::Null);
                self.polygon(
                    coordinates,
                    &format!("{hp_field}.coordinates"),
                    name,
                    limits,
                )
            }
            Some("Circle") => {
                let center = hp.get("center").unwrap_or(&Value::Null);
                let [x, y] = self.position(center, &format!("{hp_field}.center"))?;
                let radius = hp.get("radius");
                let radius_field = format!("{hp_field}.radius");
                let r = radius
                    .and_then(Value::as_f64)
                    .filter(|r| r.is_finite() && *r > 0.0);
                let Some(r) = r else {
                    return Err(self.error(
                        &radius_field,
                        radius.map_or("(missing)".into(), shown),
                        "a Circle needs a radius, a number > 0 in uomDimensions",
                    ));
                };
                let metres = r * self.ed269_unit(volume, field)?;
                Ok(Zone::Circle {
                    x,
                    y,
                    radius: metres,
                    name: name.clone(),
                    limits,
                })
            }
            _ => Err(self.error(
                &format!("{hp_field}.type"),
                hp.get("type").map_or("(missing)".into(), shown),
                "is not a zone: expected Polygon or Circle",
            )),
        }
    }
}
