//! The metric frames' ground: the planning area of a `map` or `geo`
//! scenario and the [`Raster`] of heights over it, read from the DEM once at
//! load (only the strips or tiles the area needs).
//!
//! - `map`: the frame is the DEM's projected CRS (easting, northing in
//!   metres), the samples are the DEM's cell centres inside the area.
//! - `geo`: the frame is a transverse Mercator centred on the mission
//!   ([`crate::geo::tmerc`]); the DEM, in any CRS `proj4rs` knows (EPSG:4326
//!   included), is not resampled: its window under the area stays the
//!   surface, in its own raster indices, and a knot lattice over a square
//!   grid in the frame (as fine as the DEM's own cells near the centre)
//!   maps frame points onto it ([`Warp`]), so the ground is the DEM's own
//!   bilinear interpolation.
//!
//! Both are rebuilt from what a front file records (the DEM's name, the
//! frame, the area's bounds and, for `geo`, the origin and spacing) by the
//! same functions, so `render` and `export` see the ground `plan` saw.

use crate::geo::{self, Georef};
use crate::raster::{Raster, Warp};
use crate::terrain::{DemSource, Header, MAX_CELLS, Window};
use crate::types::Origin;
use crate::{Error, Result};
use proj4rs::Proj;

/// A horizontal rectangle of the frame, `[x_min, x_max] x [y_min, y_max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

impl Rect {
    /// The bounding box of `points` grown by `margin` on every side.
    pub fn around(points: &[[f64; 2]], margin: f64) -> Rect {
        let fold =
            |k: usize, f: fn(f64, f64) -> f64, init: f64| points.iter().map(|p| p[k]).fold(init, f);
        Rect {
            x: [
                fold(0, f64::min, f64::INFINITY) - margin,
                fold(0, f64::max, f64::NEG_INFINITY) + margin,
            ],
            y: [
                fold(1, f64::min, f64::INFINITY) - margin,
                fold(1, f64::max, f64::NEG_INFINITY) + margin,
            ],
        }
    }

    /// The part of `self` inside `other` (possibly empty: max < min).
    pub fn clip(self, other: Rect) -> Rect {
        Rect {
            x: [self.x[0].max(other.x[0]), self.x[1].min(other.x[1])],
            y: [self.y[0].max(other.y[0]), self.y[1].min(other.y[1])],
        }
    }

    pub fn contains(&self, x: f64, y: f64) -> bool {
        (self.x[0]..=self.x[1]).contains(&x) && (self.y[0]..=self.y[1]).contains(&y)
    }

    /// `[x0, x1] x [y0, y1]`, as messages name an area (to the centimetre).
    pub fn describe(&self) -> String {
        format!(
            "[{:.2}, {:.2}] x [{:.2}, {:.2}]",
            self.x[0], self.x[1], self.y[0], self.y[1]
        )
    }

    /// A rectangle of the `geo` frame centred on `centre` as a `geo`
    /// scenario gives positions: `lat [a, b], lon [c, d]`, degrees to 1e-7
    /// (about 1 cm), the range of the points along its sides (a side of the
    /// local frame is not a parallel or a meridian). [`Rect::describe`]'s
    /// metres, said to be local, if a point cannot be converted.
    pub fn describe_geo(&self, centre: Origin) -> String {
        const STEPS: usize = 16;
        let local = || format!("{} (metres in the local frame)", self.describe());
        let Ok(geo) = geo::Geo::new(Georef::Geo {
            origin: centre,
            spacing: 1.0,
        }) else {
            return local();
        };
        let (mut lat, mut dlon) = (
            [f64::INFINITY, f64::NEG_INFINITY],
            [f64::INFINITY, f64::NEG_INFINITY],
        );
        for k in 0..=STEPS {
            let t = k as f64 / STEPS as f64;
            let x = self.x[0] + t * (self.x[1] - self.x[0]);
            let y = self.y[0] + t * (self.y[1] - self.y[0]);
            for (px, py) in [
                (x, self.y[0]),
                (x, self.y[1]),
                (self.x[0], y),
                (self.x[1], y),
            ] {
                let Ok([a, o]) = geo.to_wgs84(px, py) else {
                    return local();
                };
                // Longitudes relative to the centre's, so an area across
                // the antimeridian has a range of its own width.
                let d = (o - centre.lon + 540.0).rem_euclid(360.0) - 180.0;
                if !(a.is_finite() && d.is_finite()) {
                    return local();
                }
                lat = [lat[0].min(a), lat[1].max(a)];
                dlon = [dlon[0].min(d), dlon[1].max(d)];
            }
        }
        let lon = |d: f64| (centre.lon + d + 540.0).rem_euclid(360.0) - 180.0;
        format!(
            "lat [{:.7}, {:.7}], lon [{:.7}, {:.7}]",
            lat[0],
            lat[1],
            lon(dlon[0]),
            lon(dlon[1])
        )
    }
}

/// The ground of a metric frame and how the frame sits on the Earth.
#[derive(Debug, Clone)]
pub struct Ground {
    pub raster: Raster,
    pub georef: Georef,
}

impl Ground {
    /// The planning area: the rectangle the samples cover.
    pub fn area(&self) -> Rect {
        let (x, y) = self.raster.extent();
        Rect { x, y }
    }
}

/// An [`Error::Field`] about the DEM named `name` in `origin`'s `terrain.dem`.
fn dem_error(origin: &str, name: &str, reason: impl Into<String>) -> Error {
    Error::field(origin, "terrain.dem", name, reason.into())
}

/// The DEM's projection, for a frame that needs one: errors for a DEM
/// without a CRS, or one `proj4rs` does not know.
fn dem_proj(header: &Header, frame: &str, origin: &str, name: &str) -> Result<(u32, Proj)> {
    let epsg = header.epsg.ok_or_else(|| {
        dem_error(
            origin,
            name,
            format!("names no CRS (no EPSG code in its GeoKeys); frame `{frame}` needs one"),
        )
    })?;
    let proj = geo::epsg_proj(epsg).map_err(|_| {
        dem_error(
            origin,
            name,
            format!("its CRS EPSG:{epsg} is not one this build knows"),
        )
    })?;
    Ok((epsg, proj))
}

/// Model coordinates of the centre of cell `(i, j)` (0-based) of `header`.
fn cell_centre(h: &Header, i: f64, j: f64) -> [f64; 2] {
    let [sx, sy] = h.pixel_scale;
    let [e0, n0] = h.tiepoint;
    [e0 + (i + 0.5) * sx, n0 - (j + 0.5) * sy]
}

/// Model units a corner may move in a round trip through latitude /
/// longitude before its CRS is said not to hold it (a metre, or a degree
/// in a geographic CRS: far beyond any rounding, far below a planet).
const ROUND_TRIP: f64 = 1.0;

/// The DEM at `path` (with tags `header`) lies on the Earth in its own
/// CRS: each corner of its raster has a latitude in [-90, 90] and, for a
/// projected CRS, one that projects back to it. Nothing to check without a
/// CRS, or with one `proj4rs` does not know (for the `grid` frame, which
/// then only loses its latitudes, with a warning).
///
/// Errors: [`Error::Dem`] naming the file, the corner and the CRS, so a
/// georeferencing that puts the DEM off the planet is refused where it is
/// read, not when a front's points are converted.
pub fn check_on_earth(path: &std::path::Path, header: &Header) -> Result<()> {
    let (Some(epsg), true) = (header.epsg, header.georeferenced) else {
        return Ok(());
    };
    let Ok(proj) = geo::epsg_proj(epsg) else {
        return Ok(());
    };
    let wgs84 = geo::proj(geo::WGS84)?;
    let (w, h) = (header.columns as f64, header.rows as f64);
    let [sx, sy] = header.pixel_scale;
    let [e0, n0] = header.tiepoint;
    for (i, j) in [(0.0, 0.0), (w, 0.0), (0.0, h), (w, h)] {
        let (e, n) = (e0 + i * sx, n0 - j * sy);
        let bad = |why: String| Error::Dem {
            path: path.to_path_buf(),
            reason: format!(
                "its corner ({e}, {n}) in EPSG:{epsg} {why}: the GeoTIFF's tiepoint or pixel scale puts it off the Earth, or it names the wrong CRS"
            ),
        };
        if header.geographic || proj.is_latlong() {
            if !(n.abs() <= 90.0 && e.abs() <= 540.0) {
                return Err(bad(
                    "is not a longitude, latitude (latitude in [-90, 90])".into()
                ));
            }
            continue;
        }
        // convert's reason names the point again: keep what follows.
        let why = |reason: String| {
            let tail = reason
                .rsplit_once("converted: ")
                .map_or(reason.as_str(), |(_, t)| t);
            format!("has no latitude / longitude ({tail})")
        };
        let [lon, lat] = geo::convert(&proj, &wgs84, e, n).map_err(|r| bad(why(r)))?;
        if lat.is_nan() || lat.abs() > 90.0 {
            return Err(bad(format!("has latitude {lat}, off the Earth")));
        }
        let back = geo::convert(&wgs84, &proj, lon, lat)
            .map_err(|reason| bad(format!("is outside the CRS's domain: {reason}")))?;
        let moved = (back[0] - e).hypot(back[1] - n);
        if moved.is_nan() || moved > ROUND_TRIP {
            return Err(bad(format!(
                "is outside the CRS's domain: its latitude / longitude ({lat:.7}, {lon:.7}) projects back to ({:.2}, {:.2})",
                back[0], back[1]
            )));
        }
    }
    Ok(())
}

/// [`check_on_earth`] for a DEM read whole (the `grid` frame's).
pub fn dem_on_earth(dem: &crate::terrain::Dem) -> Result<()> {
    let header = Header {
        columns: dem.columns(),
        rows: dem.rows(),
        pixel_scale: dem.pixel_scale(),
        tiepoint: dem.tiepoint(),
        epsg: dem.epsg(),
        geographic: dem.geographic(),
        nodata: dem.nodata(),
        georeferenced: dem.georeferenced(),
    };
    check_on_earth(dem.path(), &header)
}

/// The EPSG code of the DEM's CRS, which frame `map` needs projected and
/// in metres.
fn metric_crs(header: &Header, origin: &str, name: &str) -> Result<u32> {
    let (epsg, proj) = dem_proj(header, "map", origin, name)?;
    if header.geographic || proj.is_latlong() {
        return Err(dem_error(
            origin,
            name,
            format!(
                "is in a geographic CRS (EPSG:{epsg}, degrees); frame `map` needs a projected CRS in metres: use frame `geo`"
            ),
        ));
    }
    if proj.to_meter() != 1.0 {
        return Err(dem_error(
            origin,
            name,
            format!(
                "its CRS EPSG:{epsg} is not in metres (1 unit = {} m); frame `map` needs metres: use frame `geo`",
                proj.to_meter()
            ),
        ));
    }
    Ok(epsg)
}

/// The `map` frame's ground: the DEM's cells whose centres lie in `want`
/// (bounds in the DEM's CRS; `None`: the whole DEM).
///
/// Errors: a DEM without a CRS, in a geographic CRS or one not in metres;
/// an area holding fewer than 2 x 2 cell centres.
pub fn map_ground(
    source: &DemSource,
    name: &str,
    want: Option<Rect>,
    origin: &str,
) -> Result<Ground> {
    let header = source.header()?;
    let epsg = metric_crs(&header, origin, name)?;
    check_on_earth(&source.path(), &header)?;
    let (w, h) = (header.columns, header.rows);
    let [sx, sy] = header.pixel_scale;
    let [e0, n0] = header.tiepoint;
    let whole = Rect {
        x: [
            cell_centre(&header, 0.0, 0.0)[0],
            cell_centre(&header, (w - 1) as f64, 0.0)[0],
        ],
        y: [
            cell_centre(&header, 0.0, (h - 1) as f64)[1],
            cell_centre(&header, 0.0, 0.0)[1],
        ],
    };
    let area = want.map_or(whole, |r| r.clip(whole));
    // Cell centres inside the area, with a tolerance for the rounding of
    // bounds that are themselves cell centres (a front file's).
    const EPS: f64 = 1e-6;
    let i0 = ((area.x[0] - e0) / sx - 0.5 - EPS).ceil().max(0.0);
    let i1 = ((area.x[1] - e0) / sx - 0.5 + EPS)
        .floor()
        .min((w - 1) as f64);
    let j0 = ((n0 - area.y[1]) / sy - 0.5 - EPS).ceil().max(0.0);
    let j1 = ((n0 - area.y[0]) / sy - 0.5 + EPS)
        .floor()
        .min((h - 1) as f64);
    if !(i1 > i0 && j1 > j0) {
        return Err(dem_error(
            origin,
            name,
            format!(
                "the planning area {} holds fewer than 2 x 2 of its cell centres (the DEM covers {})",
                area.describe(),
                whole.describe()
            ),
        ));
    }
    let window = Window {
        col0: i0 as usize,
        row0: j0 as usize,
        columns: (i1 - i0) as usize + 1,
        rows: (j1 - j0) as usize + 1,
    };
    let dem = source.read_window(window)?;
    let raster = Raster::new(
        cell_centre(&header, i0, j0),
        [sx, sy],
        window.columns,
        window.rows,
        dem.into_heights(),
    )
    .map_err(|reason| dem_error(origin, name, reason))?
    .with_name(name);
    Ok(Ground {
        raster,
        georef: Georef::Map { epsg },
    })
}

/// Points along the boundary of the rectangle of cell centres `[i0, i1] x
/// [j0, j1]` (raster indices), `per_side` a side, corners included.
fn boundary(i: [f64; 2], j: [f64; 2], per_side: usize) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(4 * per_side + 4);
    for k in 0..=per_side {
        let t = k as f64 / per_side as f64;
        let (u, v) = (i[0] + t * (i[1] - i[0]), j[0] + t * (j[1] - j[0]));
        out.extend([[u, j[0]], [u, j[1]], [i[0], v], [i[1], v]]);
    }
    out
}

/// Sides of the DEM footprint sampled when it is put in the local frame.
const FOOTPRINT_POINTS: usize = 64;

/// The `geo` frame's ground: the DEM's window under a square grid in the
/// transverse Mercator frame centred on `centre`, warped onto it, over `want` (frame
/// metres; `None`: the largest rectangle inside the DEM's footprint),
/// clipped to the DEM. `spacing` (metres) is the grid's; `None` takes the
/// DEM's own cell size at the centre (the shorter side).
///
/// Errors: a DEM without a CRS; an area outside the DEM or smaller than
/// 2 x 2 samples; more than [`MAX_CELLS`] samples.
pub fn geo_ground(
    source: &DemSource,
    name: &str,
    centre: Origin,
    want: Option<Rect>,
    spacing: Option<f64>,
    origin: &str,
) -> Result<Ground> {
    let header = source.header()?;
    let (_, dem) = dem_proj(&header, "geo", origin, name)?;
    check_on_earth(&source.path(), &header)?;
    let local = Local {
        header: &header,
        dem,
        tm: geo::proj(&geo::tmerc(centre))?,
    };
    let fail = |reason: String| dem_error(origin, name, reason);
    let inside = local.footprint().map_err(&fail)?;
    let area = want.map_or(inside, |r| r.clip(inside));
    let spacing = match spacing {
        Some(s) => s,
        None => local.centre_cell().map_err(&fail)?,
    };
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(fail(format!(
            "its cells measure {spacing} m in the local frame"
        )));
    }
    let grid = Samples::over(area, inside, spacing, centre).map_err(&fail)?;
    let window = local.window_under(&grid).map_err(&fail)?.ok_or_else(|| {
        fail(format!(
            "the planning area {} is outside the DEM",
            area.describe_geo(centre)
        ))
    })?;
    let cells = source.read_window(window)?;
    let raster = local
        .warp(&grid, window, cells.into_heights())
        .map_err(&fail)?
        .with_name(name);
    Ok(Ground {
        raster,
        georef: Georef::Geo {
            origin: centre,
            spacing,
        },
    })
}

/// A DEM seen from the local transverse Mercator of a `geo` frame.
struct Local<'a> {
    header: &'a Header,
    /// The DEM's CRS.
    dem: Proj,
    /// The local frame's.
    tm: Proj,
}

/// The `geo` frame's ground grid: `columns` x `rows` samples `spacing`
/// metres apart from `origin`, its north-west corner.
struct Samples {
    origin: [f64; 2],
    spacing: f64,
    columns: usize,
    rows: usize,
}

impl Samples {
    /// The samples `spacing` apart that fit in `area` (inside the DEM's
    /// footprint `inside`, which errors name); at least 2 x 2 and at most
    /// [`MAX_CELLS`].
    /// Areas are named in latitude / longitude around `centre`.
    fn over(
        area: Rect,
        inside: Rect,
        spacing: f64,
        centre: Origin,
    ) -> std::result::Result<Samples, String> {
        let count = |len: f64| (len / spacing + 1e-9).floor() + 1.0;
        let (columns, rows) = (count(area.x[1] - area.x[0]), count(area.y[1] - area.y[0]));
        if !(columns >= 2.0 && rows >= 2.0) {
            return Err(format!(
                "the planning area {} is smaller than 2 x 2 samples {spacing:.3} m apart inside the DEM (whose footprint holds {})",
                area.describe_geo(centre),
                inside.describe_geo(centre)
            ));
        }
        if columns * rows > MAX_CELLS as f64 {
            return Err(format!(
                "the planning area {} needs {columns} x {rows} samples {spacing:.3} m apart, more than the {MAX_CELLS} a ground grid may have; set a smaller `area.margin`",
                area.describe_geo(centre)
            ));
        }
        Ok(Samples {
            origin: [area.x[0], area.y[1]],
            spacing,
            columns: columns as usize,
            rows: rows as usize,
        })
    }

    /// Sample `(i, j)` (column, row; fractions allowed) in the local frame.
    fn point(&self, i: f64, j: f64) -> [f64; 2] {
        [
            self.origin[0] + i * self.spacing,
            self.origin[1] - j * self.spacing,
        ]
    }
}

impl Local<'_> {
    /// The centre of DEM cell `(i, j)` in the local frame.
    fn to_tm(&self, i: f64, j: f64) -> std::result::Result<[f64; 2], String> {
        let [mx, my] = cell_centre(self.header, i, j);
        geo::convert(&self.dem, &self.tm, mx, my)
    }

    /// The local point `p` in raster indices of the DEM (column, row of
    /// cell centres).
    fn to_raster(&self, p: [f64; 2]) -> std::result::Result<[f64; 2], String> {
        let [mx, my] = geo::convert(&self.tm, &self.dem, p[0], p[1])?;
        let [sx, sy] = self.header.pixel_scale;
        let [e0, n0] = self.header.tiepoint;
        Ok([(mx - e0) / sx - 0.5, (n0 - my) / sy - 0.5])
    }

    /// The largest rectangle inside the footprint of the DEM's cell centres
    /// in the local frame: its west and east sides bound x, south and north y.
    fn footprint(&self) -> std::result::Result<Rect, String> {
        let (w, h) = (self.header.columns as f64, self.header.rows as f64);
        let mut inside = Rect {
            x: [f64::NEG_INFINITY, f64::INFINITY],
            y: [f64::NEG_INFINITY, f64::INFINITY],
        };
        for k in 0..=FOOTPRINT_POINTS {
            let t = k as f64 / FOOTPRINT_POINTS as f64;
            let west = self.to_tm(0.0, t * (h - 1.0))?;
            let east = self.to_tm(w - 1.0, t * (h - 1.0))?;
            let north = self.to_tm(t * (w - 1.0), 0.0)?;
            let south = self.to_tm(t * (w - 1.0), h - 1.0)?;
            inside.x = [inside.x[0].max(west[0]), inside.x[1].min(east[0])];
            inside.y = [inside.y[0].max(south[1]), inside.y[1].min(north[1])];
        }
        Ok(inside)
    }

    /// The DEM's cell at the frame's centre, measured in the local frame
    /// (its shorter side), metres.
    fn centre_cell(&self) -> std::result::Result<f64, String> {
        let c = geo::convert(&self.tm, &self.dem, 0.0, 0.0)?;
        let [sx, sy] = self.header.pixel_scale;
        let east = geo::convert(&self.dem, &self.tm, c[0] + sx, c[1])?;
        let north = geo::convert(&self.dem, &self.tm, c[0], c[1] + sy)?;
        let here = geo::convert(&self.dem, &self.tm, c[0], c[1])?;
        let d = |p: [f64; 2]| (p[0] - here[0]).hypot(p[1] - here[1]);
        Ok(d(east).min(d(north)))
    }

    /// The DEM cells under `grid`: its boundary in raster indices, grown by
    /// two cells for the bilinear neighbours and the curvature of the
    /// sides; None when that is outside the DEM.
    fn window_under(&self, grid: &Samples) -> std::result::Result<Option<Window>, String> {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let last = [(grid.columns - 1) as f64, (grid.rows - 1) as f64];
        for b in boundary([0.0, last[0]], [0.0, last[1]], FOOTPRINT_POINTS) {
            let r = self.to_raster(grid.point(b[0], b[1]))?;
            for k in 0..2 {
                lo[k] = lo[k].min(r[k]);
                hi[k] = hi[k].max(r[k]);
            }
        }
        let col0 = (lo[0].floor() - 2.0).max(0.0) as usize;
        let row0 = (lo[1].floor() - 2.0).max(0.0) as usize;
        let col1 = ((hi[0].ceil() + 2.0) as usize).min(self.header.columns - 1);
        let row1 = ((hi[1].ceil() + 2.0) as usize).min(self.header.rows - 1);
        Ok((col1 > col0 && row1 > row0).then_some(Window {
            col0,
            row0,
            columns: col1 - col0 + 1,
            rows: row1 - row0 + 1,
        }))
    }

    /// The ground of `grid`: `cells` (the DEM's `window`) as a raster in
    /// raster-index units (x = column, y = minus the row), warped by the
    /// knot lattice of `grid`. Where a frame point falls in the DEM is
    /// projected exactly at every [`Warp::LATTICE`]-th sample (and the last) and
    /// bilinear in between, which the smooth projection allows
    /// (`lattice_matches_the_projection` bounds the error) at a small
    /// fraction of the cost of projecting each point.
    fn warp(
        &self,
        grid: &Samples,
        window: Window,
        cells: Vec<f32>,
    ) -> std::result::Result<Raster, String> {
        let source = Raster::new(
            [window.col0 as f64, -(window.row0 as f64)],
            [1.0, 1.0],
            window.columns,
            window.rows,
            cells,
        )?;
        let (li, lj) = (Warp::lattice(grid.columns), Warp::lattice(grid.rows));
        let mut knots = Vec::with_capacity(li.len() * lj.len());
        for &j in &lj {
            for &i in &li {
                let [u, v] = self.to_raster(grid.point(i as f64, j as f64))?;
                knots.push([u, -v]);
            }
        }
        let warp = Warp::new(
            grid.origin,
            grid.spacing,
            grid.columns,
            grid.rows,
            knots,
            &source,
        )?;
        source.warped(warp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LATTICE: usize = Warp::LATTICE;

    #[test]
    fn rectangles_grow_and_clip() {
        let r = Rect::around(&[[10.0, 50.0], [30.0, 20.0]], 5.0);
        assert_eq!(
            r,
            Rect {
                x: [5.0, 35.0],
                y: [15.0, 55.0]
            }
        );
        let c = r.clip(Rect {
            x: [0.0, 20.0],
            y: [30.0, 100.0],
        });
        assert_eq!(
            c,
            Rect {
                x: [5.0, 20.0],
                y: [30.0, 55.0]
            }
        );
        assert!(c.contains(5.0, 55.0) && !c.contains(4.9, 40.0));
    }

    /// Over 16 samples (80 m at christmas-geo's 5 m) the transverse Mercator
    /// to latitude / longitude map is affine to far below a cell: the
    /// bilinear lattice puts every sample within 1e-4 cells (0.5 mm) of the
    /// exact projection, here checked at every sample of a 2 km square at
    /// Christmas Island, 10 degrees south (and at 60 degrees north, where
    /// meridians converge faster).
    #[test]
    fn lattice_matches_the_projection() {
        for (lat, lon) in [(-10.483, 105.591), (60.0, 10.0)] {
            let tm = geo::proj(&geo::tmerc(Origin { lat, lon })).unwrap();
            let ll = geo::proj(geo::WGS84).unwrap();
            let cell = 4.5e-5; // degrees, as ChristmasGeo.tif
            let at = |i: usize, j: usize| {
                let p = geo::convert(&tm, &ll, -1000.0 + 5.0 * i as f64, 1000.0 - 5.0 * j as f64)
                    .unwrap();
                [p[0] / cell, p[1] / cell]
            };
            let mut worst: f64 = 0.0;
            for j in 0..=400 {
                for i in 0..=400 {
                    let (a, b) = (i / LATTICE * LATTICE, j / LATTICE * LATTICE);
                    let (a1, b1) = ((a + LATTICE).min(400), (b + LATTICE).min(400));
                    let tu = if a1 > a {
                        (i - a) as f64 / (a1 - a) as f64
                    } else {
                        0.0
                    };
                    let tv = if b1 > b {
                        (j - b) as f64 / (b1 - b) as f64
                    } else {
                        0.0
                    };
                    let (p00, p10, p01, p11) = (at(a, b), at(a1, b), at(a, b1), at(a1, b1));
                    let exact = at(i, j);
                    for c in 0..2 {
                        let north = p00[c] + tu * (p10[c] - p00[c]);
                        let south = p01[c] + tu * (p11[c] - p01[c]);
                        worst = worst.max((north + tv * (south - north) - exact[c]).abs());
                    }
                }
            }
            assert!(worst < 1e-4, "lat {lat}: {worst} cells");
        }
    }

    #[test]
    fn the_boundary_has_its_corners() {
        let b = boundary([0.0, 4.0], [0.0, 2.0], 2);
        for corner in [[0.0, 0.0], [4.0, 0.0], [0.0, 2.0], [4.0, 2.0]] {
            assert!(b.contains(&corner), "{corner:?}");
        }
    }
}
