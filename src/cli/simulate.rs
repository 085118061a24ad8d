//! `nmopso simulate`: fly a front file's path with the multirotor or the
//! fixed-wing model ([`nmopso::simulate`]) and print what the flown
//! trajectory does; the model's flags, which `export` shares.

use super::args::names;
use clap::Args;
use nmopso::front::{FrontFile, check_writable, write_atomic};
use nmopso::outputs::front_terrain;
use nmopso::pick::Pick;
use nmopso::simulate::{Hold, Model, Plane, Report, Vehicle, simulate};
use nmopso::{Error, Result};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A front file written by `nmopso plan`.
    pub front: PathBuf,
    /// The solution to fly: as every command's --pick (knee, min-f1 ..
    /// min-f4, index:N, weights:a,b,c,d), or all: every member, one line
    /// each, and the members whose flown path leaves the band the planned
    /// one keeps.
    #[arg(long, default_value = "knee", value_parser = parse_sim_pick)]
    pub pick: SimPick,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Write the results and the sampled trajectory as JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Directory searched first for the front's DEM.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
}

/// `--pick` of `simulate`: one solution, or all of them.
#[derive(Debug, Clone)]
pub enum SimPick {
    One(Pick),
    All,
}

fn parse_sim_pick(s: &str) -> std::result::Result<SimPick, String> {
    if s == "all" {
        Ok(SimPick::All)
    } else {
        s.parse().map(SimPick::One)
    }
}

/// The flight model's flags, shared by `simulate` and `export`.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// The vehicle: multirotor (ArduPilot Copter) or fixed-wing (ArduPlane).
    #[arg(long, default_value = "multirotor", value_parser = names::<Vehicle>(&Vehicle::NAMES))]
    pub vehicle: Vehicle,
    /// Multirotor: what --speed holds in wind, the ground speed along the
    /// track (as ArduPilot Copter does) or the airspeed.
    #[arg(long, default_value = "ground", value_parser = names::<Hold>(&Hold::NAMES))]
    pub hold: Hold,
    /// Multirotor: WPNAV_SPEED, horizontal speed on the legs, m/s.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub speed: f64,
    /// Multirotor: WPNAV_SPEED_UP, climb rate limit (and the takeoff climb), m/s.
    #[arg(long, default_value_t = 2.5, allow_hyphen_values = true)]
    pub speed_up: f64,
    /// Multirotor: WPNAV_SPEED_DN, descent rate limit (and the landing above --land-alt-low), m/s.
    #[arg(long, default_value_t = 1.5, allow_hyphen_values = true)]
    pub speed_dn: f64,
    /// Multirotor: WPNAV_RADIUS, how far before a waypoint the vehicle turns onto the next leg, m.
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub radius: f64,
    /// Multirotor: LAND_SPEED, the landing's last descent rate, m/s.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub land_speed: f64,
    /// Multirotor: LAND_ALT_LOW, height above the ground where the landing slows to --land-speed, m.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub land_alt_low: f64,
    /// Multirotor: electrical power in a hover, W.
    #[arg(long, default_value_t = 200.0, allow_hyphen_values = true)]
    pub hover_power: f64,
    /// Multirotor: power added per (m/s)² of airspeed, W s²/m².
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub speed_power: f64,
    /// Fixed-wing: AIRSPEED_CRUISE (TRIM_ARSPD_CM / 100), the airspeed held, m/s.
    #[arg(long, default_value_t = 12.0, allow_hyphen_values = true)]
    pub airspeed: f64,
    /// Fixed-wing: ROLL_LIMIT_DEG (LIM_ROLL_CD / 100), the bank limit that sets the turn radius, degrees.
    #[arg(long, default_value_t = 45.0, allow_hyphen_values = true)]
    pub bank: f64,
    /// Fixed-wing: TECS_CLMB_MAX, climb rate limit (and the takeoff climb), m/s.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub climb: f64,
    /// Fixed-wing: TECS_SINK_MAX, sink rate limit (and the landing approach), m/s.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub sink: f64,
    /// Fixed-wing: electrical power in cruise, W.
    #[arg(long, default_value_t = 100.0, allow_hyphen_values = true)]
    pub plane_power: f64,
    /// Wind as E,N: metres a second towards the east and towards the north.
    #[arg(long, value_name = "E,N", default_value = "0,0", allow_hyphen_values = true, value_parser = parse_wind)]
    pub wind: [f64; 2],
    /// Take-off mass, kg (climb energy m g dh).
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub mass: f64,
    /// Samples a second.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub rate: f64,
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

impl ModelArgs {
    /// The model the flags describe, checked.
    pub fn model(&self) -> Result<Model> {
        let model = Model {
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
            hold: self.hold,
            vehicle: self.vehicle,
            plane: Plane {
                airspeed: self.airspeed,
                bank_deg: self.bank,
                climb: self.climb,
                sink: self.sink,
                power: self.plane_power,
            },
        };
        model.check()?;
        Ok(model)
    }
}

/// `nmopso simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let model = args.model.model()?;
    if let Some(out) = &args.json {
        check_writable(out)?;
    }
    let front = FrontFile::read(&args.front)?;
    let origin = args.front.display().to_string();
    let pick = match &args.pick {
        SimPick::One(pick) => pick,
        SimPick::All => return run_all(args, &front, &origin, &model),
    };
    let picked = pick.choose(&front, &origin)?;
    let terrain = front_terrain(&front, &args.front, args.data_dir.as_deref())?;
    let report = simulate(&front, picked, &terrain, &model)?;
    if let Some(out) = &args.json {
        write_json(out, &report.json(&origin))?;
    }
    nmopso::say!("{}", pick.describe(&front, picked));
    for line in summary(&report) {
        nmopso::say!("{line}");
    }
    if let Some(out) = &args.json {
        nmopso::say!("wrote {}", out.display());
    }
    Ok(())
}

fn write_json(out: &Path, doc: &serde_json::Value) -> Result<()> {
    let bytes = serde_json::to_vec(doc).map_err(|e| Error::Write {
        path: out.to_path_buf(),
        source: std::io::Error::other(e),
    })?;
    write_atomic(out, &bytes)
}

/// `simulate --pick all`: every member flown, a line each, and the
/// members whose flown path leaves the band the planned one keeps.
fn run_all(args: &SimulateArgs, front: &FrontFile, origin: &str, model: &Model) -> Result<()> {
    let terrain = front_terrain(front, &args.front, args.data_dir.as_deref())?;
    let reports = (0..front.solutions.len())
        .map(|i| simulate(front, i, &terrain, model))
        .collect::<Result<Vec<Report>>>()?;
    let leaving: Vec<usize> = reports
        .iter()
        .filter(|r| r.leaves_band())
        .map(|r| r.index)
        .collect();
    if let Some(out) = &args.json {
        let doc = serde_json::json!({
            "format": "nmopso-simulate-all/1",
            "front": origin,
            "vehicle": model.vehicle.name(),
            "model": reports.first().map(Report::model_json),
            "members": reports.iter().map(Report::summary_json).collect::<Vec<_>>(),
            "leaves_band": leaving,
        });
        write_json(out, &doc)?;
    }
    for r in &reports {
        nmopso::say!("{}", member_line(r));
    }
    let names: Vec<String> = leaving.iter().map(|i| format!("index:{i}")).collect();
    nmopso::say!(
        "{} of {} members leave the altitude band flown that keep it planned{}{}",
        leaving.len(),
        reports.len(),
        if names.is_empty() { "" } else { ": " },
        names.join(", ")
    );
    if let Some(out) = &args.json {
        nmopso::say!("wrote {}", out.display());
    }
    Ok(())
}

/// One member of `--pick all`, in a line.
fn member_line(r: &Report) -> String {
    let band = match (r.planned_in_band, r.flown_in_band) {
        (Some(true), false) => "planned in band, flown out of it",
        (Some(true), true) => "planned and flown in band",
        (Some(false), true) => "planned out of band, flown in it",
        (Some(false), false) => "planned and flown out of band",
        (None, true) => "flown in band",
        (None, false) => "flown out of band",
    };
    format!(
        "index:{}  {:.1} s  {:.1} Wh  flown {:.1}..{:.1} m above ground  cross-track {:.2} m  {band}",
        r.index,
        r.flight_time_s,
        r.energy_wh,
        r.min_clearance.value,
        r.max_agl.value,
        r.max_cross_track.value
    )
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
    if let Some(w) = r.ground_strike {
        out.push(format!(
            "the takeoff or landing goes {:.1} m below the ground at t {:.1} s",
            -w.value, w.t
        ));
    }
    if let Some(w) = r.first_in_zone {
        out.push(format!(
            "{} samples inside a no-fly zone, the first at t {:.1} s",
            r.zone_samples, w.t
        ));
    }
    if r.model.vehicle == Vehicle::FixedWing {
        out.push(format!(
            "fixed-wing turn radius {:.1} m; {} turns drawn tighter to fit between their legs",
            r.model.plane.turn_radius(),
            r.tight_turns
        ));
    }
    out
}
