//! # fq — a flying-qualities assessor
//!
//! fq takes a nonlinear aircraft model (JSBSim FDM XML), trims it, linearises it
//! numerically, computes and names its modes, and grades them against
//! MIL-F-8785C. The pipeline is the architecture; each stage owns one noun type
//! that the next stage takes in:
//!
//! ```text
//! Aircraft ──► FlightCondition ──► TrimPoint ──► StateSpace ──► ModeSet ──► Assessment ──► Report
//!  (model)      (atmosphere)        (trim)       (linearise)    (modes)     (criteria)    (report)
//!                     eom: one f(x, ẋ, u) shared by trim and linearise
//! ```
//!
//! Units: SI inside (m, kg, s, N, rad); JSBSim's English units are converted at
//! load and CLI values at the edge. Axes: body x forward, y right, z down.
#![deny(clippy::float_cmp)]

pub mod atmosphere;
pub mod cli;
pub mod criteria;
pub mod eom;
pub mod error;
pub mod export;
pub mod linearise;
pub mod model;
pub mod modes;
pub mod pipeline;
pub mod report;
pub mod stability;
pub mod sweep;
pub mod trim;
pub mod units;

pub use error::{Error, Result};
