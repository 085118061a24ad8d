//! The objectives, all minimised, each in [0, 1] and `inf` for an infeasible
//! path (SPEC section 1): one file and one type each behind [`Objective`],
//! and [`SET`], the paper's F1..F4, in the order of every objective vector.
//! Reports, tables, plots and front files name and iterate over [`SET`];
//! [`crate::problem::Problem::evaluate`] computes the same values, bit for
//! bit, in one fused pass (F1 and F4 share their walk over the segments),
//! which a test holds equal to [`evaluate_each`].
//!
//! Adding an objective: its file here, one line in [`SET`],
//! [`crate::types::OBJECTIVES`] one up, and its term in the fused pass.

pub mod altitude;
pub mod danger;
pub mod length;
pub mod smoothness;

use crate::types::{OBJECTIVES, Objectives, Point, Threat};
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

/// The objectives of every problem, in the order of the objective vector.
pub const SET: [&dyn Objective; OBJECTIVES] = [
    &length::Length,
    &danger::Danger,
    &altitude::Altitude,
    &smoothness::Smoothness,
];

/// The objectives' keys, in order: `["F1", ..]`.
pub fn keys() -> impl Iterator<Item = &'static str> {
    SET.iter().map(|o| o.key())
}

/// The objectives' labels, in order: `["F1 length", ..]`.
pub fn labels() -> Vec<String> {
    SET.iter().map(|o| o.label()).collect()
}

/// `values` by key, to four places, joined by `separator`:
/// `F1 0.0123  F2 0.2500 ..`.
pub fn describe(values: &Objectives, separator: &str) -> String {
    let parts: Vec<String> = keys()
        .zip(values)
        .map(|(key, v)| format!("{key} {v:.4}"))
        .collect();
    parts.join(separator)
}

/// Every objective of [`SET`] evaluated on its own, in order.
pub fn evaluate_each(inputs: &Inputs) -> Objectives {
    std::array::from_fn(|i| SET[i].evaluate(inputs))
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
