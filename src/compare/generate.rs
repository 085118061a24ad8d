//! Generated scenarios, so the optimiser is not judged (or tuned) on the
//! four Christmas Island scenarios alone: seeded random threats on one of
//! the two Christmas Island DEMs, start and goal far apart. Scenario `k`
//! is a pure function of `k`. The harder classes of
//! [`crate::compare::classes`] place start, goal and threats with the same
//! two steps, `endpoints` and `place_threats`.

use crate::optim::stream_key;
use crate::problem::{TerrainCheck, Threat};
use crate::scenario::{Position, Scenario, ThreatSpec, builtin};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Threat radii are drawn from this range (frame units, DEM cells), the
/// Christmas scenarios' 40 to 80.
pub const RADII: [f64; 2] = [40.0, 80.0];

/// The side of the square map both DEMs are read on (the Christmas
/// scenarios' frame: cells 0..=MAP).
pub(crate) const MAP: f64 = 900.0;

/// Threat centres are drawn in `[INTERIOR, MAP - INTERIOR]` on both axes.
pub(crate) const INTERIOR: f64 = 150.0;

/// What a threat's danger zone (`D + R + S`) keeps clear of start and goal
/// beyond itself, in cells.
pub(crate) const CLEARANCE: f64 = 20.0;

/// Start and goal, each within 20..120 cells of opposite corners of the
/// `MAP` square (which diagonal, and which end starts, drawn first), in
/// that order of draws from `rng`.
pub(crate) fn endpoints(rng: &mut ChaCha8Rng) -> ([f64; 2], [f64; 2]) {
    let corner = |rng: &mut ChaCha8Rng, cx: f64, cy: f64| {
        let dx: f64 = rng.random_range(20.0..120.0);
        let dy: f64 = rng.random_range(20.0..120.0);
        [
            if cx == 0.0 { dx } else { MAP - dx },
            if cy == 0.0 { dy } else { MAP - dy },
        ]
    };
    // Main diagonal or anti-diagonal, and which end starts.
    let (a, b) = if rng.random_bool(0.5) {
        ((0.0, 0.0), (MAP, MAP))
    } else {
        ((0.0, MAP), (MAP, 0.0))
    };
    let (a, b) = if rng.random_bool(0.5) { (a, b) } else { (b, a) };
    let start = corner(rng, a.0, a.1);
    let goal = corner(rng, b.0, b.1);
    (start, goal)
}

/// `count` threats of radius in `radii`, centres in the interior square,
/// each drawn again until its centre is more than `radius + reach` from
/// both `start` and `goal`.
pub(crate) fn place_threats(
    rng: &mut ChaCha8Rng,
    count: usize,
    radii: [f64; 2],
    reach: f64,
    [start, goal]: [[f64; 2]; 2],
) -> Vec<Threat> {
    let mut threats = Vec::with_capacity(count);
    while threats.len() < count {
        let radius = rng.random_range(radii[0]..radii[1]);
        let x = rng.random_range(INTERIOR..MAP - INTERIOR);
        let y = rng.random_range(INTERIOR..MAP - INTERIOR);
        let clear = |p: [f64; 2]| (p[0] - x).hypot(p[1] - y) > radius + reach;
        if clear(start) && clear(goal) {
            threats.push(Threat { x, y, radius });
        }
    }
    threats
}

/// Generated scenario `k`: the DEM of christmas-1 for even `k`, of
/// christmas-3 for odd; start and goal at 150 m above ground (the middle of
/// the 100..200 band), each within 120 cells of opposite corners (which pair
/// of corners is drawn), so at least 0.7 of the diagonal apart; 6 to 9
/// threats of radius in [`RADII`], whose centres lie in the square's
/// interior and whose danger zones (`D + R + S`, plus 20 cells) leave start
/// and goal free. The paper's model: the band is checked at the nodes. All
/// draws come from the stream `(k, 0, 0)`.
pub fn generate(k: u64) -> Scenario {
    christmas(k, None)
}

/// [`generate`]`(k)` with `threats` threats instead of the 6 to 9 drawn
/// (the count is drawn all the same, so start and goal, and the stream
/// the threats come from, stay those of `k`).
pub fn christmas(k: u64, threats: Option<usize>) -> Scenario {
    let base = if k.is_multiple_of(2) {
        "christmas-1"
    } else {
        "christmas-3"
    };
    let mut s = builtin(base).expect("the Christmas scenarios are built in");
    // ChaCha8, as when the generator was written: scenario K stays the same
    // whatever generator the runs use.
    let mut rng = ChaCha8Rng::seed_from_u64(stream_key(k, 0, 0));
    let (start, goal) = endpoints(&mut rng);
    let drawn = rng.random_range(6..=9);
    let reach = s.uav.size + s.uav.danger_distance + CLEARANCE;
    let threats = place_threats(
        &mut rng,
        threats.unwrap_or(drawn),
        RADII,
        reach,
        [start, goal],
    );
    s.name = format!("generated-{k}");
    s.start = Position::Frame([start[0], start[1], 150.0]);
    s.goal = Position::Frame([goal[0], goal[1], 150.0]);
    s.threats = threats.into_iter().map(ThreatSpec::Frame).collect();
    s.terrain_check = TerrainCheck::Nodes;
    s
}
