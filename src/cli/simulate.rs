//! `nmopso simulate`: fly a front file's path with the multirotor model
//! ([`nmopso::simulate`]) and print what the flown trajectory does.

use super::args::PickArg;
use clap::Args;
use nmopso::front::{FrontFile, check_writable, write_atomic};
use nmopso::outputs::front_terrain;
use nmopso::simulate::{Model, Report, simulate};
use nmopso::{Error, Result};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A front file written by `nmopso plan`.
    pub front: PathBuf,
    #[command(flatten)]
    pub pick: PickArg,
    /// The vehicle: multirotor (ArduPilot Copter). fixed-wing is refused:
    /// it is not implemented yet.
    #[arg(long, default_value = "multirotor", value_parser = ["multirotor", "fixed-wing"])]
    pub vehicle: String,
    /// WPNAV_SPEED: horizontal airspeed on the legs, m/s.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub speed: f64,
    /// WPNAV_SPEED_UP: climb rate limit (and the takeoff climb), m/s.
    #[arg(long, default_value_t = 2.5, allow_hyphen_values = true)]
    pub speed_up: f64,
    /// WPNAV_SPEED_DN: descent rate limit (and the landing above --land-alt-low), m/s.
    #[arg(long, default_value_t = 1.5, allow_hyphen_values = true)]
    pub speed_dn: f64,
    /// WPNAV_RADIUS: how far before a waypoint the vehicle turns onto the next leg, m.
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub radius: f64,
    /// LAND_SPEED: the landing's last descent rate, m/s.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub land_speed: f64,
    /// LAND_ALT_LOW: height above the ground where the landing slows to --land-speed, m.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub land_alt_low: f64,
    /// Wind as E,N: metres a second towards the east and towards the north.
    #[arg(long, value_name = "E,N", default_value = "0,0", allow_hyphen_values = true, value_parser = parse_wind)]
    pub wind: [f64; 2],
    /// Take-off mass, kg (climb energy m g dh).
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub mass: f64,
    /// Electrical power in a hover, W.
    #[arg(long, default_value_t = 200.0, allow_hyphen_values = true)]
    pub hover_power: f64,
    /// Power added per (m/s)² of airspeed, W s²/m².
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub speed_power: f64,
    /// Samples a second.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub rate: f64,
    /// Write the results and the sampled trajectory as JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Directory searched first for the front's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
}

fn parse_wind(s: &str) -> std::result::Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    match parts[..] {
        [e, n] => match (e.parse::<f64>(), n.parse::<f64>()) {
            (Ok(e), Ok(n)) => Ok([e, n]),
            _ => Err("expected two numbers E,N in m/s".into()),
        },
        _ => Err("expected two numbers E,N in m/s".into()),
    }
}

impl SimulateArgs {
    fn model(&self) -> Model {
        Model {
            speed: self.speed,
            speed_up: self.speed_up,
            speed_dn: self.speed_dn,
            radius: self.radius,
            land_speed: self.land_speed,
            land_alt_low: self.land_alt_low,
            wind: self.wind,
            mass: self.mass,
            hover_power: self.hover_power,
            speed_power: self.speed_power,
            rate: self.rate,
        }
    }
}

/// `nmopso simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    if args.vehicle != "multirotor" {
        return Err(Error::field(
            "command line",
            "--vehicle",
            &args.vehicle,
            "not implemented yet: only multirotor (ArduPilot Copter) is simulated",
        ));
    }
    let model = args.model();
    model.check()?;
    if let Some(out) = &args.json {
        check_writable(out)?;
    }
    let front = FrontFile::read(&args.front)?;
    let origin = args.front.display().to_string();
    let picked = args.pick.pick.choose(&front, &origin)?;
    let terrain = front_terrain(&front, &args.front, args.data_dir.as_deref())?;
    let report = simulate(&front, picked, &terrain, &model)?;
    if let Some(out) = &args.json {
        let bytes = serde_json::to_vec(&report.json(&origin)).map_err(|e| Error::Write {
            path: out.clone(),
            source: std::io::Error::other(e),
        })?;
        write_atomic(out, &bytes)?;
    }
    nmopso::say!("{}", args.pick.pick.describe(&front, picked));
    for line in summary(&report) {
        nmopso::say!("{line}");
    }
    if let Some(out) = &args.json {
        nmopso::say!("wrote {}", out.display());
    }
    Ok(())
}

/// The human summary, a few lines.
fn summary(r: &Report) -> Vec<String> {
    let mut out = vec![
        format!(
            "flight time {:.1} s (takeoff {:.1} s, waypoints {:.1} s, landing {:.1} s), energy {:.1} Wh",
            r.flight_time_s, r.phase_s[0], r.phase_s[1], r.phase_s[2], r.energy_wh
        ),
        format!(
            "lowest {:.1} m above ground at t {:.1} s; largest cross-track {:.2} m at t {:.1} s",
            r.min_clearance.value, r.min_clearance.t, r.max_cross_track.value, r.max_cross_track.t
        ),
    ];
    let planned = match r.planned_in_band {
        Some(true) => "the planned path keeps it",
        Some(false) => "the planned path leaves it",
        None => "the front file does not say whether the planned path keeps it",
    };
    let flown = if r.flown_in_band {
        "the flown one keeps it"
    } else {
        "the flown one leaves it"
    };
    out.push(format!(
        "altitude band {}..{} m above ground: {planned}, {flown} (flown {:.1}..{:.1} m)",
        r.band[0], r.band[1], r.min_clearance.value, r.max_agl.value
    ));
    if let Some(w) = r.min_threat_gap {
        out.push(format!(
            "closest threat edge {:.1} m away at t {:.1} s",
            w.value, w.t
        ));
    }
    if let Some(w) = r.first_in_zone {
        out.push(format!(
            "{} samples inside a no-fly zone, the first at t {:.1} s",
            r.zone_samples, w.t
        ));
    }
    out
}
