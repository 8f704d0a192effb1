//! The model boundary: what trim, linearisation, modes and criteria ask of a model.
//!
//! [`FlightModel`] sits where [`crate::eom::Context`] meets the model, the way an
//! optimisation library separates the problem from the solver: the equations of
//! motion hand it a state and controls and get forces and moments back, and the
//! stages above read its geometry, mass properties and engines. Nothing above this
//! trait knows how a model is stored.
//!
//! [`super::Aircraft`] (a compiled JSBSim FDM, also the target of the SDSA reader)
//! is the first implementation. A model format whose data cannot be expressed as a
//! JSBSim program implements the trait itself; `tests/model_trait.rs` does so with
//! a linear stability-derivative model written in Rust and runs it through the same
//! trim → linearise → modes → criteria pipeline as a JSBSim file.

use super::{
    AirState, Controls, EngineInfo, Evaluation, FcsState, MassProperties, Metrics, Workspace,
};
use crate::dual::Tangent;

/// A flight-dynamics model: forces and moments at a state, and its description.
///
/// Everything is SI in body axes (x forward, y right, z down), moments about the CG;
/// see [`Evaluation`]. Implementations must be deterministic: the same state,
/// controls and workspace settings give the same result whatever was evaluated
/// before (trim, linearisation and sweeps rely on it).
pub trait FlightModel: Send + Sync + std::fmt::Debug {
    /// The model's name, for reports.
    fn name(&self) -> &str;
    /// Where the model came from (a path, or a description), for reports.
    fn source(&self) -> String;
    /// Reference geometry.
    fn metrics(&self) -> &Metrics;
    /// Mass properties (mass, CG, inertia about the CG).
    fn mass(&self) -> &MassProperties;
    /// The engines, one entry per engine; [`Controls::throttle`] has one entry each.
    fn engines(&self) -> &[EngineInfo];
    /// What the model meets but does not model, one line each (shown in reports).
    fn notes(&self) -> &[String];
    /// The angle-of-attack range the model is valid in, rad, if it says.
    fn alpha_limits(&self) -> Option<(f64, f64)>;
    /// A fresh scratch space for [`FlightModel::evaluate`].
    fn workspace(&self) -> Workspace;
    /// Forces and moments at one state. Non-finite inputs may give non-finite
    /// outputs but never a panic.
    fn evaluate(&self, ws: &mut Workspace, s: &AirState, c: &Controls) -> Evaluation;
    /// Forces and moments with their exact first derivatives: `s` carries a tangent
    /// per air-state scalar, and the result's derivatives also have the lanes of the
    /// elevator, aileron, rudder and common throttle commands (see
    /// [`crate::dual::lane`]). The default, `None`, says the model gives no exact
    /// derivatives: trim and linearisation then take finite differences of
    /// [`FlightModel::evaluate`].
    fn evaluate_dual(
        &self,
        _ws: &mut Workspace,
        _s: &AirState<Tangent>,
        _c: &Controls,
    ) -> Option<Evaluation<Tangent>> {
        None
    }
    /// A steady evaluation on [`crate::dual::Narrow`] numbers, whose lanes are the
    /// caller's directions: those of the air state `s`, of the elevator, aileron, rudder
    /// and common throttle commands (`ctl`, their values `c`'s) and of the load that
    /// holds the state steady (`load`, which an FCS that reads accelerations reads, as
    /// with [`Workspace::steady`]). The trim's Levenberg–Marquardt Jacobian, one lane per
    /// unknown, at less cost than [`FlightModel::evaluate_dual`]'s sixteen. `None` (the
    /// default) when the model has no such evaluation or the workspace is not steady
    /// where the model reads accelerations: the caller then takes the full Jacobian.
    fn evaluate_narrow(
        &self,
        _ws: &mut Workspace,
        _s: &AirState<crate::dual::Narrow>,
        _c: &Controls,
        _ctl: &[crate::dual::Narrow; 4],
        _load: &super::NarrowLoad,
    ) -> Option<Evaluation<crate::dual::Narrow>> {
        None
    }
    /// A named model quantity after the last evaluate (in the units its name says),
    /// for reports and trim diagnostics; `None` if the model has no such quantity.
    fn property(&self, _ws: &Workspace, _name: &str) -> Option<f64> {
        None
    }
    /// The states of the model's dynamic FCS elements (filters), which the linearisation
    /// can carry ([`Workspace::fcs_on`]); none by default. Trim and every evaluation
    /// with the states off hold them at steady state.
    fn fcs_states(&self) -> &[FcsState] {
        &[]
    }
    /// After an evaluation with the states off and [`Workspace::diagnostics`] on: each
    /// FCS state's steady value at that point (one per [`FlightModel::fcs_states`]).
    fn fcs_steady(&self, _ws: &Workspace, _out: &mut [f64]) {}
    /// After an evaluation with [`Workspace::fcs_on`]: each FCS state's derivative, 1/s
    /// times its unit.
    fn fcs_rates(&self, _ws: &Workspace, _out: &mut [f64]) {}
    /// After [`FlightModel::evaluate_dual`] with [`Workspace::fcs_on`]: each FCS state's
    /// derivative with its tangent.
    fn fcs_rates_dual(&self, _ws: &Workspace, _out: &mut [Tangent]) {}
    /// Whether [`Workspace::steady`] changes how the model evaluates: it solves a fixed
    /// point per evaluation (an FCS that reads accelerations) that a steady state's
    /// known load replaces. False by default; the trim sets the workspace steady only
    /// when this is true.
    fn steady_evaluations(&self) -> bool {
        false
    }
    /// Number of engines.
    fn n_engines(&self) -> usize {
        self.engines().len()
    }
    /// Neutral controls sized for this model's engines (all running, throttle 0).
    fn controls(&self) -> Controls {
        Controls::for_engines(self.n_engines())
    }
}

impl FlightModel for super::Aircraft {
    fn name(&self) -> &str {
        &self.name
    }
    fn source(&self) -> String {
        self.path.display().to_string()
    }
    fn metrics(&self) -> &Metrics {
        &self.metrics
    }
    fn mass(&self) -> &MassProperties {
        &self.mass
    }
    fn engines(&self) -> &[EngineInfo] {
        &self.engines
    }
    fn notes(&self) -> &[String] {
        &self.notes
    }
    fn alpha_limits(&self) -> Option<(f64, f64)> {
        self.alpha_limits
    }
    fn workspace(&self) -> Workspace {
        super::Aircraft::workspace(self)
    }
    fn evaluate(&self, ws: &mut Workspace, s: &AirState, c: &Controls) -> Evaluation {
        super::Aircraft::evaluate(self, ws, s, c)
    }
    fn evaluate_dual(
        &self,
        ws: &mut Workspace,
        s: &AirState<Tangent>,
        c: &Controls,
    ) -> Option<Evaluation<Tangent>> {
        super::Aircraft::evaluate_dual(self, ws, s, c)
    }
    fn evaluate_narrow(
        &self,
        ws: &mut Workspace,
        s: &AirState<crate::dual::Narrow>,
        c: &Controls,
        ctl: &[crate::dual::Narrow; 4],
        load: &super::NarrowLoad,
    ) -> Option<Evaluation<crate::dual::Narrow>> {
        super::Aircraft::evaluate_narrow(self, ws, s, c, ctl, load)
    }
    fn property(&self, ws: &Workspace, name: &str) -> Option<f64> {
        super::Aircraft::property(self, ws, name)
    }
    fn fcs_states(&self) -> &[FcsState] {
        super::Aircraft::fcs_states(self)
    }
    fn steady_evaluations(&self) -> bool {
        self.model.reads_accel && !self.model.back_reads
    }
    fn fcs_steady(&self, ws: &Workspace, out: &mut [f64]) {
        self.model.fcs_steady(&ws.values, out);
    }
    fn fcs_rates(&self, ws: &Workspace, out: &mut [f64]) {
        self.model.fcs_rates(&ws.values, out);
    }
    fn fcs_rates_dual(&self, ws: &Workspace, out: &mut [Tangent]) {
        self.model.fcs_rates(&ws.dvalues, out);
    }
}
