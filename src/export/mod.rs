//! Exports of a model to other tools' input formats, and reading them back.
//!
//! - [`sdsa`]: SDSA (Simulation and Dynamic Stability Analyser, CEASIOM) input sets,
//!   the TEXT multi-file set of seed 004 and the XML single file of CEASIOMpy's
//!   `SDSAEmpty.xml`; [`sdsa_read`] reads either back as a table-driven
//!   [`crate::model::Aircraft`].

pub mod sdsa;
pub mod sdsa_read;
