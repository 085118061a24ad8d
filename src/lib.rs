//! nmopso: Pareto-optimal UAV path planning over real terrain with NMOPSO
//! (Duong, Bui and Phung, Neural Computing and Applications, 2025).
//!
//! Data flows one way: a [`scenario::Source`] (file or built-in) is validated
//! into a [`problem::Problem`] (terrain, threats, bounds), an optimiser from
//! [`optim`] searches it through a [`path::Encoding`], and the result becomes
//! a [`front::FrontFile`] with its [`metrics`].

pub mod cartesian;
pub mod clearance;
pub mod compare;
pub mod corridor;
pub mod error;
pub mod export;
pub mod fastmath;
pub mod flightlog;
pub mod foxglove;
pub mod frames;
pub mod front;
pub mod geo;
pub mod input;
pub mod metrics;
pub mod objective;
pub mod optim;
pub mod outputs;
pub mod params;
pub mod pareto;
pub mod path;
pub mod pick;
pub mod problem;
pub mod raster;
pub mod render;
pub mod review;
pub mod run;
pub mod scenario;
pub mod seeds;
pub mod simulate;
pub mod sweep;
pub mod terrain;
pub mod types;
pub mod violation;
pub mod zones;

pub use error::{Error, Result};
