//! The objectives, all minimised, each in [0, 1] and `inf` for an infeasible
//! path (SPEC section 1): one file and one type each behind [`Objective`],
//! and [`ALL`], in the order of every objective vector. A problem plans a
//! set of them, the first `m` of [`ALL`] ([`set`]): the paper's F1..F4
//! (`m = 4`, the default), or those and the flight time F5. An objective
//! vector's length says which set it is of, so reports, tables, plots and
//! front files name and iterate over [`set`]`(values.len())`;
//! [`crate::problem::Problem::evaluate`] computes the same values, bit for
//! bit, in one fused pass (F1 and F4 share their walk over the segments),
//! which a test holds equal to [`evaluate_each`].
//!
//! Adding an objective: its file here, one line in [`ALL`],
//! [`crate::types::MAX_OBJECTIVES`] one up, its term in the fused pass, and
//! how a scenario asks for it ([`parse_keys`]).

pub mod altitude;
pub mod danger;
pub mod length;
pub mod smoothness;
pub mod time;

use crate::types::{MAX_OBJECTIVES, Objectives, Point, Threat};
use crate::zones::{Ground, ZoneSet};

/// What an objective reads of a path and of its problem.
pub struct Inputs<'a> {
    /// The polyline from start to goal, absolute heights.
    pub abs: &'a [[f64; 3]],
    /// The interior nodes, heights above ground.
    pub nodes: &'a [Point],
    /// Shortest admissible segment.
    pub r_min: f64,
    pub threats: &'a [Threat],
    pub zones: &'a ZoneSet,
    /// UAV size D.
    pub uav_size: f64,
    /// Danger distance S.
    pub danger_distance: f64,
    /// The altitude band, metres above ground.
    pub band: [f64; 2],
    /// The vehicle's speeds (F5).
    pub speeds: time::Speeds,
    /// How many objectives the problem plans: `set(m)`.
    pub m: usize,
    /// The ground under the path, for the zones' AGL limits.
    pub ground: &'a dyn Ground,
}

/// One objective.
pub trait Objective: Sync {
    /// Its key in tables, CSV headers and front files: `F1`..
    fn key(&self) -> &'static str;
    /// Its short name: `length`, `threat`, ...
    fn name(&self) -> &'static str;
    /// Its label in pictures and summaries: `F1 length`.
    fn label(&self) -> String {
        format!("{} {}", self.key(), self.name())
    }
    /// Its value for a path.
    fn evaluate(&self, inputs: &Inputs) -> f64;
}

/// Every objective, in the order of the objective vector.
pub const ALL: [&dyn Objective; MAX_OBJECTIVES] = [
    &length::Length,
    &danger::Danger,
    &altitude::Altitude,
    &smoothness::Smoothness,
    &time::FlightTime,
];

/// The paper's objectives F1..F4, the set every problem plans by default.
pub const PAPER: usize = 4;

/// The set of `m` objectives: the first `m` of [`ALL`].
///
/// # Panics
/// If `m` exceeds [`MAX_OBJECTIVES`].
pub fn set(m: usize) -> &'static [&'static dyn Objective] {
    &ALL[..m]
}

/// The keys of the set of `m`, in order: `["F1", ..]`.
pub fn keys(m: usize) -> impl Iterator<Item = &'static str> {
    set(m).iter().map(|o| o.key())
}

/// The labels of the set of `m`, in order: `["F1 length", ..]`.
pub fn labels(m: usize) -> Vec<String> {
    set(m).iter().map(|o| o.label()).collect()
}

/// The objective set a scenario's `objectives` field names, by keys: the
/// first `m` of [`ALL`] in order, at least the paper's four. `Err` says
/// what it may be.
pub fn parse_keys(keys: &[String]) -> std::result::Result<usize, String> {
    let m = keys.len();
    if (PAPER..=MAX_OBJECTIVES).contains(&m) && keys.iter().map(String::as_str).eq(self::keys(m)) {
        Ok(m)
    } else {
        Err(
            "must be [\"F1\", \"F2\", \"F3\", \"F4\"] or [\"F1\", \"F2\", \"F3\", \"F4\", \"F5\"]"
                .into(),
        )
    }
}

/// `values` by key, to four places, joined by `separator`:
/// `F1 0.0123  F2 0.2500 ..`.
pub fn describe(values: &Objectives, separator: &str) -> String {
    let parts: Vec<String> = keys(values.len())
        .zip(values.iter())
        .map(|(key, v)| format!("{key} {v:.4}"))
        .collect();
    parts.join(separator)
}

/// Every objective of the problem's set evaluated on its own, in order.
pub fn evaluate_each(inputs: &Inputs) -> Objectives {
    let values: Vec<f64> = set(inputs.m).iter().map(|o| o.evaluate(inputs)).collect();
    Objectives::new(&values)
}

#[inline]
pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
pub(crate) fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

#[inline]
pub(crate) fn is_zero(v: [f64; 3]) -> bool {
    v == [0.0; 3]
}
