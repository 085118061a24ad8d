//! Where a problem's frame lies on the Earth: the georeferencing a front
//! file records ([`Georef::of`]) and the conversion to WGS84 that every
//! command writing fronts builds ([`for_problem`]).

use super::{Problem, Terrain};
use crate::geo::Geo;
use crate::types::{Frame, Georef, Origin};

impl Georef {
    /// The georeferencing of `problem`: its DEM's CRS for a `grid` frame (none
    /// when the DEM names no EPSG code), `origin` for a `local` one.
    pub fn of(problem: &Problem, origin: Option<Origin>) -> Option<Georef> {
        match (problem.frame, &problem.terrain) {
            (Frame::Grid, Terrain::Dem(dem)) => dem.epsg().map(|epsg| Georef::Grid {
                epsg,
                tiepoint: dem.tiepoint(),
                pixel_scale: dem.pixel_scale(),
            }),
            (Frame::Local, _) => origin.map(|origin| Georef::Local { origin }),
            (Frame::Map | Frame::Geo, _) => problem.georef,
            _ => None,
        }
    }
}

/// The conversion to WGS84 of `problem`'s frame, the one step every command
/// that writes fronts takes. `Ok(None)` when the frame is not meant to be on
/// the Earth (a `local` scenario without an origin); `Err(warning)` when it
/// is but cannot be placed (a DEM without a usable CRS): the plan goes on,
/// its front without latitudes, and the caller shows the warning.
pub fn for_problem(problem: &Problem, origin: Option<Origin>) -> Result<Option<Geo>, String> {
    let lost = "the front will have no latitude / longitude";
    if let Terrain::Dem(dem) = &problem.terrain
        && dem.geographic()
        && problem.frame == Frame::Grid
    {
        return Err(format!(
            "{}: a geographic DEM's grid frame is not projected; {lost}",
            dem.path().display()
        ));
    }
    match Georef::of(problem, origin) {
        Some(g) => Geo::new(g).map(Some).map_err(|e| format!("{e}; {lost}")),
        None => match &problem.terrain {
            Terrain::Dem(dem) if problem.frame == Frame::Grid => Err(format!(
                "{}: the DEM names no EPSG code (CRS unknown); {lost}",
                dem.path().display()
            )),
            _ => Ok(None),
        },
    }
}
