//! `nmopso review`: a flight log against the plan it flew
//! ([`nmopso::review`]), with the simulated flight of the same path
//! ([`nmopso::simulate`], ArduPilot Copter's defaults) beside it.

use super::args::PickArg;
use clap::Args;
use nmopso::flightlog::{self, FlightLog};
use nmopso::front::{FrontFile, check_writable, write_all_atomic};
use nmopso::outputs::front_terrain;
use nmopso::render::Scene;
use nmopso::render::review::{Tracks, review_pictures};
use nmopso::review::{Plan, Review, front_geo, review};
use nmopso::simulate::{Model, simulate};
use nmopso::{Error, Result};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ReviewArgs {
    /// A front file written by `nmopso plan` (georeferenced).
    pub front: PathBuf,
    /// The flight log: a MAVLink telemetry log (.tlog) or a PX4 ULog (.ulg).
    #[arg(long, value_name = "LOG")]
    pub flight: PathBuf,
    #[command(flatten)]
    pub pick: PickArg,
    /// Write the review and the flown track as JSON (`nmopso-review/1`).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Draw the top view and the profile of the planned, simulated and
    /// flown tracks into this directory (PNG and SVG).
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// Directory searched first for the front's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
}

/// `nmopso review`.
pub fn run(args: &ReviewArgs) -> Result<()> {
    if let Some(out) = &args.json {
        check_writable(out)?;
    }
    let front = FrontFile::read(&args.front)?;
    let origin = args.front.display().to_string();
    let picked = args.pick.pick.choose(&front, &origin)?;
    let terrain = front_terrain(&front, &args.front, args.data_dir.as_deref())?;
    let log = flightlog::read(&args.flight)?;
    let found = review(&front, picked, &origin, &terrain, &log)?;
    let flown = simulate(&front, picked, &terrain, &Model::default())?;
    let mut outputs: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    if let Some(dir) = &args.out_dir {
        let plan = Plan::new(nmopso::export::geo_points(
            &front.solutions[picked],
            &origin,
            picked,
        )?)?;
        let geo = front_geo(&front, &origin)?;
        let mut simulated = Vec::with_capacity(flown.trajectory.len());
        for &[_, x, y, z] in &flown.trajectory {
            let [lat, lon] = geo.to_wgs84(x, y)?;
            let (_, station) = plan.nearest(plan.to_local(lat, lon)?);
            simulated.push(([x, y], z, station));
        }
        let tracks = Tracks {
            flown: found
                .samples
                .iter()
                .map(|s| (s.frame, s.alt, s.station))
                .collect(),
            simulated,
            planned_stations: plan.stations.clone(),
        };
        let scene = Scene {
            front: &front,
            terrain: &terrain,
            picked,
        };
        outputs.extend(review_pictures(&scene, &tracks, dir)?);
    }
    let flight = args.flight.display().to_string();
    if let Some(out) = &args.json {
        let doc = found.json(&origin, &flight, &log, Some(flown.flight_time_s));
        let bytes = serde_json::to_vec(&doc).map_err(|e| Error::Write {
            path: out.clone(),
            source: std::io::Error::other(e),
        })?;
        outputs.push((out.clone(), bytes));
    }
    let refs: Vec<(&std::path::Path, &[u8])> = outputs
        .iter()
        .map(|(p, b)| (p.as_path(), b.as_slice()))
        .collect();
    write_all_atomic(&refs)?;
    nmopso::say!("{}", args.pick.pick.describe(&front, picked));
    for line in summary(&found, &log, flown.flight_time_s) {
        nmopso::say!("{line}");
    }
    for (path, _) in &outputs {
        nmopso::say!("wrote {}", path.display());
    }
    Ok(())
}

/// The human summary, a few lines.
fn summary(r: &Review, log: &FlightLog, simulated_s: f64) -> Vec<String> {
    let s = &log.stats;
    let mut out = vec![
        format!(
            "{} fixes from the {} ({} bad frames skipped, {} without a position, {} out of order)",
            r.samples.len(),
            log.format.name(),
            s.bad_frames,
            s.no_fix,
            s.out_of_order
        ),
        format!(
            "flown {:.1} s (first to last fix); simulated {:.1} s",
            r.duration_s, simulated_s
        ),
        format!(
            "cross-track mean {:.2} m, largest {:.2} m at t {:.1} s",
            r.cross_track_mean_m, r.cross_track_max.value, r.cross_track_max.sample.t
        ),
    ];
    out.push(match r.min_agl {
        Some(m) => format!(
            "lowest {:.1} m above ground at t {:.1} s",
            m.value, m.sample.t
        ),
        None => "no fix over the front's map (is it the log of this plan?): no height above ground"
            .to_string(),
    });
    if r.outside_map > 0 {
        out.push(format!(
            "{} fixes outside the front's map (no height above ground)",
            r.outside_map
        ));
    }
    out
}
