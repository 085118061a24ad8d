//! A zone's altitude limits (SPEC section 1, "No-fly zones", "Floors and
//! ceilings"): a floor and a ceiling, each either above the ground (AGL) or
//! a height in the DEM's own vertical frame, and the 3D gap F2 and the
//! feasibility check take from them.
//!
//! The 3D gap of a segment `a`-`b` to a zone with limits is
//! `sqrt(g^2 + v^2)`: `g` the horizontal gap ([`super::Zone::gap`]) and `v`
//! the vertical separation of the segment from the zone's height range,
//! 0 when they overlap:
//!
//! - `v = max(0, v_ceiling, v_floor)`;
//! - `v_ceiling` = the segment's lowest height minus the ceiling: for a
//!   ceiling in the DEM's frame, `min(z_a, z_b) - U`; for an AGL ceiling,
//!   the lowest height above the ground along the segment minus `U`;
//! - `v_floor` = the floor minus the segment's highest height, alike:
//!   `L - max(z_a, z_b)`, or `L` minus the highest height above the ground
//!   along the segment.
//!
//! The heights above the ground along a segment are the terrain check's
//! (every DEM cell crossed in `grid`, the raster sampled at most half a
//! spacing apart in `map` and `geo`), so an AGL limit follows the ground
//! under the segment. Taking the segment's whole height range is
//! conservative: a segment that dips below a ceiling anywhere along it is
//! treated as being below it wherever it is near the zone, and since
//! `(x - q)^2 + (z - zq)^2 >= g^2 + v^2` for any point of the segment and
//! any point of the zone's volume (with limits in the DEM's frame), the 3D
//! gap never exceeds the true distance.

use serde::{Deserialize, Serialize};

/// One limit of a zone, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Level {
    /// Above the ground under the segment.
    Agl(f64),
    /// A height in the DEM's vertical frame (the `z` of the planner's
    /// absolute points): what an AMSL limit is over a geoid-based DEM and a
    /// WGS84 limit over an ellipsoidal one.
    Abs(f64),
}

impl Level {
    /// Its value, metres.
    pub fn value(self) -> f64 {
        match self {
            Level::Agl(v) | Level::Abs(v) => v,
        }
    }

    /// `60 m AGL` or `812 m (DEM heights)`, for messages.
    pub fn describe(self) -> String {
        match self {
            Level::Agl(v) => format!("{v} m AGL"),
            Level::Abs(v) => format!("{v} m (DEM heights)"),
        }
    }
}

/// A zone's floor and ceiling; `None` is the ground (floor) or no limit
/// (ceiling). A zone with neither is the infinite prism of before.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower: Option<Level>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub upper: Option<Level>,
}

/// The ground a segment flies over: the lowest and highest height above it
/// along the segment `a`-`b` (`[x, y, z_abs]`). The planning problem's
/// terrain is one; F2 asks it only for a segment near a zone with an AGL
/// limit.
pub trait Ground {
    fn agl_range(&self, a: [f64; 3], b: [f64; 3]) -> [f64; 2];
}

/// Flat ground at height `self`.
impl Ground for f64 {
    fn agl_range(&self, a: [f64; 3], b: [f64; 3]) -> [f64; 2] {
        [a[2].min(b[2]) - self, a[2].max(b[2]) - self]
    }
}

impl Limits {
    /// No limits: the zone blocks every height.
    pub const NONE: Limits = Limits {
        lower: None,
        upper: None,
    };

    /// True without a floor or a ceiling (skipped in front files).
    pub fn is_none(&self) -> bool {
        self.lower.is_none() && self.upper.is_none()
    }

    /// True if the zone's floor is the ground: no floor, or an AGL floor at
    /// or below 0. A zone with such a floor and no ceiling is what a 2D
    /// geofence can say.
    pub fn floor_on_ground(&self) -> bool {
        match self.lower {
            None => true,
            Some(Level::Agl(v)) => v <= 0.0,
            Some(Level::Abs(_)) => false,
        }
    }

    /// True if a 2D exclusion fence says what the limits say: the floor is
    /// the ground ([`Limits::floor_on_ground`]) and there is no ceiling.
    pub fn fence_expresses(&self) -> bool {
        self.floor_on_ground() && self.upper.is_none()
    }

    /// `from 0 m AGL to 60 m AGL`, `from the ground to no ceiling`.
    pub fn span(&self) -> String {
        format!(
            "from {} to {}",
            self.lower.map_or("the ground".to_string(), Level::describe),
            self.upper.map_or("no ceiling".to_string(), Level::describe)
        )
    }

    /// Why a reader would refuse these limits (a value not finite or beyond
    /// [`MAX_LIMIT_M`], an AGL limit below the ground, a floor not below a
    /// ceiling measured alike), for a front file's; None if it would not.
    pub fn problem(&self) -> Option<String> {
        for level in [self.lower, self.upper].into_iter().flatten() {
            let v = level.value();
            if !(v.is_finite() && v.abs() <= MAX_LIMIT_M) {
                return Some(format!(
                    "a limit must be finite and at most {MAX_LIMIT_M} m either way"
                ));
            }
            if matches!(level, Level::Agl(_)) && v < 0.0 {
                return Some("an AGL limit must be at or above the ground (>= 0)".into());
            }
        }
        match (self.lower, self.upper) {
            (Some(Level::Agl(l)), Some(Level::Agl(u)))
            | (Some(Level::Abs(l)), Some(Level::Abs(u)))
                if l >= u =>
            {
                Some("the zone's floor must be below its ceiling".into())
            }
            _ => None,
        }
    }

    /// `v`, the segment's vertical separation from the zone's height range
    /// (module docs), 0 when they overlap. `ground` is asked only for an AGL
    /// limit.
    #[inline]
    pub fn separation<G: Ground + ?Sized>(&self, a: [f64; 3], b: [f64; 3], ground: &G) -> f64 {
        let z = [a[2].min(b[2]), a[2].max(b[2])];
        let mut agl: Option<[f64; 2]> = None;
        let mut above_ground = || *agl.get_or_insert_with(|| ground.agl_range(a, b));
        let ceiling = match self.upper {
            None => f64::NEG_INFINITY,
            Some(Level::Abs(u)) => z[0] - u,
            Some(Level::Agl(u)) => above_ground()[0] - u,
        };
        let floor = match self.lower {
            None => f64::NEG_INFINITY,
            Some(Level::Abs(l)) => l - z[1],
            Some(Level::Agl(l)) => l - above_ground()[1],
        };
        ceiling.max(floor).max(0.0)
    }

    /// The 3D gap of the segment `a`-`b` to the zone whose horizontal gap
    /// to it is `g`: `sqrt(g^2 + v^2)` (module docs), `g` itself, to the
    /// bit, when the segment is within the zone's height range.
    #[inline]
    pub fn gap<G: Ground + ?Sized>(&self, g: f64, a: [f64; 3], b: [f64; 3], ground: &G) -> f64 {
        let v = self.separation(a, b, ground);
        if v > 0.0 { g.hypot(v) } else { g }
    }
}

/// What a limit in a file is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reference {
    /// Above the ground.
    Agl,
    /// Above mean sea level (the geoid).
    Amsl,
    /// Above the WGS84 ellipsoid.
    Wgs84,
}

impl Reference {
    /// The reference a file names (`AGL`, `AMSL`, `WGS84`, any case).
    pub fn parse(s: &str) -> Option<Reference> {
        match s.to_ascii_uppercase().as_str() {
            "AGL" => Some(Reference::Agl),
            "AMSL" => Some(Reference::Amsl),
            "WGS84" => Some(Reference::Wgs84),
            _ => None,
        }
    }
}

/// Largest magnitude of a limit, metres: above any airspace a UAV flies in.
pub const MAX_LIMIT_M: f64 = 100_000.0;

/// Metres per foot (international foot).
pub const FOOT: f64 = 0.3048;

/// The unit a file names (`m`, `ft`, any case): metres per unit.
pub fn unit(s: &str) -> Option<f64> {
    match s.to_ascii_lowercase().as_str() {
        "m" => Some(1.0),
        "ft" => Some(FOOT),
        _ => None,
    }
}

/// The limit `value` metres above `reference` as a [`Level`] over a DEM
/// whose heights are above `datum` (`None`: not stated), or why it cannot
/// be one. AMSL is a DEM height over a geoid-based DEM, and over a DEM of
/// unstated datum (most are geoid-based: SRTM, Copernicus); WGS84 is one
/// over an ellipsoidal DEM only: nmopso holds no geoid model to convert
/// between them (the undulation is tens of metres).
pub fn resolve(
    value: f64,
    reference: Reference,
    datum: Option<crate::types::VerticalDatum>,
) -> Result<Level, String> {
    use crate::types::VerticalDatum::Ellipsoid;
    let stated = datum.map_or("not stated".to_string(), |d| d.name().to_string());
    match (reference, datum) {
        (Reference::Agl, _) => Ok(Level::Agl(value)),
        (Reference::Amsl, Some(Ellipsoid)) => Err(
            "an AMSL limit over a DEM whose heights are above the WGS84 ellipsoid (vertical_datum \"ellipsoid\") needs the geoid undulation, which nmopso does not hold: give the limit above the WGS84 ellipsoid or AGL".into(),
        ),
        (Reference::Amsl, _) => Ok(Level::Abs(value)),
        (Reference::Wgs84, Some(Ellipsoid)) => Ok(Level::Abs(value)),
        (Reference::Wgs84, _) => Err(format!(
            "a limit above the WGS84 ellipsoid needs the DEM's heights above the ellipsoid (the scenario's vertical_datum \"ellipsoid\"; here it is {stated}), as nmopso holds no geoid model to convert: give the limit AMSL or AGL"
        )),
    }
}
