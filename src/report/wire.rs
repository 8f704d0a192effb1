//! The wire types: what fq writes as JSON, separate from the pipeline's own types.
//!
//! Every JSON document fq prints or writes for one point is built here: `fq trim --json`
//! ([`TrimDocument`], `fq-trim/2`), `fq linearise --json` ([`LinearDocument`],
//! `fq-linear/2`), and the parts of `fq assess --json` ([`super::Report`], `fq-report/2`)
//! that come from the trim, the modes and the linearisation. The rules (documented
//! field by field in `src/report/SCHEMA.md`, and as JSON Schemas in `schemas/`, which a
//! test validates real output against):
//!
//! - snake_case names; a name carries its unit where it is not SI or where the SI unit
//!   is not obvious (`alpha_rad`, `altitude_m`, `tas_m_s`); commands are `_cmd`, normalised;
//! - states, inputs and outputs are named with their units (`names`/`units`/`values`);
//! - one entry per real engine;
//! - the manoeuvre, the speed and the lateral condition are plain fields (`kind` plus
//!   values), not a Rust enum's tags;
//! - every absent value is present as `null`; non-finite numbers are `null`;
//! - each quantity is under one name (the flight condition is in `condition`, not again
//!   in `trim`).

use crate::atmosphere;
use crate::eom::{self, idx};
use crate::linearise::{Linearisation, Signal, StateSpace};
use crate::model::{Controls, EngineInfo, FlightModel};
use crate::modes::{Approximation, Mode, ModeSet};
use crate::trim::{Lateral, Manoeuvre, Residual, TrimPoint, TrimStatus, TrimVariable};
use crate::units::SpeedSpec;
use serde::Serialize;

/// Schema of `fq trim --json`.
pub const TRIM_SCHEMA: &str = "fq-trim/2";
/// Schema of `fq linearise --json`.
pub const LINEAR_SCHEMA: &str = "fq-linear/2";

/// The model a document is about.
#[derive(Debug, Clone, Serialize)]
pub struct ModelRef {
    /// The model's name (`fdm_config@name` for a JSBSim file).
    pub name: String,
    /// Where it came from (the path as given).
    pub source: String,
}

impl ModelRef {
    /// Of a model.
    pub fn of(m: &dyn FlightModel) -> Self {
        ModelRef {
            name: m.name().to_string(),
            source: m.source(),
        }
    }
}

/// The flight condition a trim reached.
#[derive(Debug, Clone, Serialize)]
pub struct Condition {
    /// Geometric altitude, m.
    pub altitude_m: f64,
    /// The same in feet (for a person).
    pub altitude_ft: f64,
    /// True airspeed, m/s.
    pub tas_m_s: f64,
    /// Calibrated airspeed, m/s.
    pub cas_m_s: f64,
    /// Equivalent airspeed, m/s.
    pub eas_m_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub qbar_pa: f64,
    /// Flight-path angle, rad.
    pub gamma_rad: f64,
    /// Body-axis normal load factor n_z, g.
    pub load_factor_g: f64,
    /// ISA density, kg/m³.
    pub density_kg_m3: f64,
    /// ISA temperature, K.
    pub temperature_k: f64,
    /// ISA speed of sound, m/s.
    pub sound_speed_m_s: f64,
}

impl Condition {
    /// The condition of a trim.
    pub fn of(t: &TrimPoint) -> Self {
        let h = t.state[idx::H];
        let air = atmosphere::isa(h);
        Condition {
            altitude_m: h,
            altitude_ft: h / crate::units::FT,
            tas_m_s: t.vt,
            cas_m_s: atmosphere::cas_from_tas(t.vt, &air),
            eas_m_s: atmosphere::eas_from_tas(t.vt, &air),
            mach: t.mach,
            qbar_pa: t.qbar,
            gamma_rad: t.gamma,
            load_factor_g: t.load_factor,
            density_kg_m3: air.density,
            temperature_k: air.temperature,
            sound_speed_m_s: air.sound_speed,
        }
    }
}

/// Values with their names and units, in parallel arrays.
#[derive(Debug, Clone, Serialize)]
pub struct Named {
    /// Names.
    pub names: Vec<String>,
    /// Units.
    pub units: Vec<String>,
    /// Values (null when not finite).
    pub values: Vec<f64>,
}

impl Named {
    fn states(x: &eom::StateVec) -> Self {
        Named {
            names: eom::STATES.iter().map(|s| s.0.to_string()).collect(),
            units: eom::STATES.iter().map(|s| s.1.to_string()).collect(),
            values: x.to_vec(),
        }
    }
    fn state_rates(x: &eom::StateVec) -> Self {
        Named {
            names: eom::STATES.iter().map(|s| format!("{}_dot", s.0)).collect(),
            units: eom::STATES.iter().map(|s| rate_unit(s.1)).collect(),
            values: x.to_vec(),
        }
    }
}

/// The unit of a rate of a quantity in `unit`.
fn rate_unit(unit: &str) -> String {
    match unit {
        "m/s" => "m/s2".into(),
        "rad/s" => "rad/s2".into(),
        "rad" => "rad/s".into(),
        "m" => "m/s".into(),
        u => format!("{u}/s"),
    }
}

/// What the trim was asked for, as plain fields.
#[derive(Debug, Clone, Serialize)]
pub struct Request {
    /// Geometric altitude asked, m.
    pub altitude_m: f64,
    /// How the speed was given: `tas`, `cas`, `eas` or `mach`.
    pub speed_kind: &'static str,
    /// The speed as given: m/s for `tas`/`cas`/`eas`, Mach number for `mach`.
    pub speed_value: f64,
    /// `straight`, `turn_at_bank` (bank given), `turn_at_rate` (turn rate given),
    /// `turn_at_load_factor` (load factor given) or `pullup`.
    pub manoeuvre: &'static str,
    /// A turn's bank angle as given, rad (null when solved or not a turn).
    pub turn_bank_rad: Option<f64>,
    /// A turn's turn rate as given, rad/s (null when solved or not a turn).
    pub turn_rate_rad_s: Option<f64>,
    /// The load factor normal to the flight path as given (a turn at a load factor, or a
    /// pull-up), g; null otherwise.
    pub load_factor_g: Option<f64>,
    /// Straight flight and pull-ups: `bank` (bank held, sideslip solved) or `sideslip`
    /// (sideslip held, bank solved); null for turns.
    pub lateral_hold: Option<&'static str>,
    /// The held bank or sideslip angle, rad (null for turns).
    pub lateral_value_rad: Option<f64>,
    /// Imposed flight-path angle, rad (null in a steady glide, where it is solved).
    pub gamma_rad: Option<f64>,
    /// Whether the lateral-directional balance was solved.
    pub lateral_balance: bool,
    /// Engines stopped, numbered from 1.
    pub engines_out: Vec<usize>,
}

/// One engine's setting.
#[derive(Debug, Clone, Serialize)]
pub struct EngineSetting {
    /// Engine number, from 1.
    pub number: usize,
    /// Engine name from the model.
    pub name: String,
    /// Whether it runs.
    pub running: bool,
    /// Throttle command, 0..1.
    pub throttle_cmd: f64,
}

/// Pilot commands at the trim.
#[derive(Debug, Clone, Serialize)]
pub struct ControlSettings {
    /// Elevator command, −1..1 (+ nose down).
    pub elevator_cmd: f64,
    /// Aileron command, −1..1 (+ rolls right).
    pub aileron_cmd: f64,
    /// Rudder command, −1..1 (+ yaws left).
    pub rudder_cmd: f64,
    /// Pitch trim command, −1..1.
    pub pitch_trim_cmd: f64,
    /// Flap command, 0..1.
    pub flap_cmd: f64,
    /// Speedbrake command, 0..1.
    pub speedbrake_cmd: f64,
    /// Gear command, 0 (up) ..1 (down).
    pub gear_cmd: f64,
    /// One entry per engine of the model.
    pub engines: Vec<EngineSetting>,
}

impl ControlSettings {
    fn of(c: &Controls, engines: &[EngineInfo]) -> Self {
        ControlSettings {
            elevator_cmd: c.elevator,
            aileron_cmd: c.aileron,
            rudder_cmd: c.rudder,
            pitch_trim_cmd: c.pitch_trim,
            flap_cmd: c.flaps,
            speedbrake_cmd: c.speedbrake,
            gear_cmd: c.gear,
            engines: engines
                .iter()
                .enumerate()
                .map(|(i, e)| EngineSetting {
                    number: i + 1,
                    name: e.name.clone(),
                    running: c.engine_running.get(i).copied().unwrap_or(true),
                    throttle_cmd: c.throttle.get(i).copied().unwrap_or(0.0),
                })
                .collect(),
        }
    }
}

/// A model output read back at the trim (a surface position).
#[derive(Debug, Clone, Serialize)]
pub struct Readback {
    /// Property name; its unit is in the name (`-rad`, `-deg`, `-norm`).
    pub name: String,
    /// Value.
    pub value: f64,
}

/// The trim: how it ended, the attitude, controls, state and diagnostics.
#[derive(Debug, Clone, Serialize)]
pub struct Trim {
    /// Whether every scaled residual is below the tolerance.
    pub converged: bool,
    /// Why the solver stopped: `converged`, `saturated`, `no_equilibrium`, `singular`,
    /// `iteration_limit` or `non_finite`.
    pub status: &'static str,
    /// For `saturated`: the variables at their limits (empty otherwise).
    pub saturated_variables: Vec<String>,
    /// The status in words.
    pub status_text: String,
    /// Iterations used: Levenberg-Marquardt steps (each with a fresh Jacobian) and chord
    /// steps (each one plain evaluation) together, over every start tried.
    pub iterations: usize,
    /// Scaled-residual tolerance.
    pub tolerance: f64,
    /// 2-norm condition number of the scaled Jacobian at the solution.
    pub jacobian_condition: f64,
    /// What was asked.
    pub request: Request,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Sideslip, rad.
    pub beta_rad: f64,
    /// Bank, rad.
    pub phi_rad: f64,
    /// Pitch attitude, rad.
    pub theta_rad: f64,
    /// Steady-glide figures (null unless no engine runs).
    pub glide: Option<crate::trim::Glide>,
    /// Pilot commands and engine settings.
    pub controls: ControlSettings,
    /// Surface positions read back from the model.
    pub surfaces: Vec<Readback>,
    /// The 12 states.
    pub state: Named,
    /// Their derivatives.
    pub state_dot: Named,
    /// The unknowns solved for, with bounds.
    pub variables: Vec<TrimVariable>,
    /// The residual of each equation, SI and scaled.
    pub residuals: Vec<Residual>,
}

fn status_name(s: &TrimStatus) -> (&'static str, Vec<String>) {
    match s {
        TrimStatus::Converged => ("converged", vec![]),
        TrimStatus::Saturated { variables } => ("saturated", variables.clone()),
        TrimStatus::NoEquilibrium => ("no_equilibrium", vec![]),
        TrimStatus::Singular => ("singular", vec![]),
        TrimStatus::IterationLimit => ("iteration_limit", vec![]),
        TrimStatus::NonFinite => ("non_finite", vec![]),
    }
}

fn request(t: &TrimPoint) -> Request {
    let s = &t.spec;
    let (speed_kind, speed_value) = match s.speed {
        SpeedSpec::Tas(v) => ("tas", v),
        SpeedSpec::Cas(v) => ("cas", v),
        SpeedSpec::Eas(v) => ("eas", v),
        SpeedSpec::Mach(m) => ("mach", m),
    };
    let (manoeuvre, bank, rate, n) = match s.manoeuvre {
        Manoeuvre::Straight => ("straight", None, None, None),
        Manoeuvre::Turn { bank, rate } => ("turn_at_bank", Some(bank), rate, None),
        Manoeuvre::TurnRate { rate } => ("turn_at_rate", None, Some(rate), None),
        Manoeuvre::TurnLoadFactor { load_factor } => {
            ("turn_at_load_factor", None, None, Some(load_factor))
        }
        Manoeuvre::Pullup { load_factor } => ("pullup", None, None, Some(load_factor)),
    };
    let (hold, value) = match (s.manoeuvre, s.lateral) {
        (
            Manoeuvre::Turn { .. } | Manoeuvre::TurnRate { .. } | Manoeuvre::TurnLoadFactor { .. },
            _,
        ) => (None, None),
        (_, Lateral::Bank(b)) => (Some("bank"), Some(b)),
        (_, Lateral::Sideslip(b)) => (Some("sideslip"), Some(b)),
    };
    Request {
        altitude_m: s.altitude,
        speed_kind,
        speed_value,
        manoeuvre,
        turn_bank_rad: bank,
        turn_rate_rad_s: rate,
        load_factor_g: n,
        lateral_hold: hold,
        lateral_value_rad: value,
        gamma_rad: t.glide().is_none().then_some(s.gamma),
        lateral_balance: s.lateral_balance,
        engines_out: s.engines_out.iter().map(|e| e + 1).collect(),
    }
}

impl Trim {
    /// The wire form of a trim of a model with these engines.
    pub fn of(t: &TrimPoint, engines: &[EngineInfo]) -> Self {
        let (status, saturated_variables) = status_name(&t.status);
        Trim {
            converged: t.converged(),
            status,
            saturated_variables,
            status_text: t.diagnostics().lines().next().unwrap_or("").to_string(),
            iterations: t.iterations,
            tolerance: t.tolerance,
            jacobian_condition: t.jacobian_condition,
            request: request(t),
            alpha_rad: t.evaluation.alpha,
            beta_rad: t.evaluation.beta,
            phi_rad: t.state[idx::PHI],
            theta_rad: t.state[idx::THETA],
            glide: t.glide(),
            controls: ControlSettings::of(&t.controls, engines),
            surfaces: t
                .surfaces
                .iter()
                .map(|(n, v)| Readback {
                    name: n.clone(),
                    value: *v,
                })
                .collect(),
            state: Named::states(&t.state),
            state_dot: Named::state_rates(&t.state_dot),
            variables: t.variables.clone(),
            residuals: t.residuals.clone(),
        }
    }
}

/// `fq trim --json`.
#[derive(Debug, Clone, Serialize)]
pub struct TrimDocument {
    /// Always [`TRIM_SCHEMA`].
    pub schema_version: &'static str,
    /// The fq version that wrote it.
    pub fq_version: &'static str,
    /// The model.
    pub model: ModelRef,
    /// Where the condition came from (options, or an initial-condition file).
    pub condition_source: String,
    /// The condition reached.
    pub condition: Condition,
    /// The trim.
    pub trim: Trim,
}

impl TrimDocument {
    /// The document of one trim.
    pub fn new(t: &TrimPoint, m: &dyn FlightModel, condition_source: &str) -> Self {
        TrimDocument {
            schema_version: TRIM_SCHEMA,
            fq_version: env!("CARGO_PKG_VERSION"),
            model: ModelRef::of(m),
            condition_source: condition_source.to_string(),
            condition: Condition::of(t),
            trim: Trim::of(t, m.engines()),
        }
    }
}

/// A named signal.
#[derive(Debug, Clone, Serialize)]
pub struct SignalWire {
    /// Name.
    pub name: String,
    /// Unit.
    pub unit: String,
}

fn signals(v: &[Signal]) -> Vec<SignalWire> {
    v.iter()
        .map(|s| SignalWire {
            name: s.name.to_string(),
            unit: s.unit.to_string(),
        })
        .collect()
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// One state-space model ẋ = A x + B u, y = C x + D u (or its discrete form).
#[derive(Debug, Clone, Serialize)]
pub struct StateSpaceWire {
    /// Which form (`full_body`, `longitudinal_stability`, …, or `…_discrete_dt0.1`).
    pub form: String,
    /// States, in row/column order of A.
    pub states: Vec<SignalWire>,
    /// Inputs, in column order of B and D.
    pub inputs: Vec<SignalWire>,
    /// Outputs, in row order of C and D.
    pub outputs: Vec<SignalWire>,
    /// A, rows of state derivatives.
    pub a: Vec<Vec<f64>>,
    /// B.
    pub b: Vec<Vec<f64>>,
    /// C.
    pub c: Vec<Vec<f64>>,
    /// D.
    pub d: Vec<Vec<f64>>,
    /// Error estimate of each element of A (same units).
    pub a_error: Vec<Vec<f64>>,
    /// Error estimate of each element of B.
    pub b_error: Vec<Vec<f64>>,
}

impl StateSpaceWire {
    /// The wire form of a state-space model.
    pub fn of(s: &StateSpace) -> Self {
        StateSpaceWire {
            form: s.form.clone(),
            states: signals(&s.states),
            inputs: signals(&s.inputs),
            outputs: signals(&s.outputs),
            a: rows(&s.a),
            b: rows(&s.b),
            c: rows(&s.c),
            d: rows(&s.d),
            a_error: rows(&s.a_error),
            b_error: rows(&s.b_error),
        }
    }
}

/// Every form of one linearisation.
#[derive(Debug, Clone, Serialize)]
pub struct LinearModels {
    /// Full body-axis model (u v w p q r φ θ ψ x y h).
    pub full_body: StateSpaceWire,
    /// Longitudinal, body axes (u w q θ).
    pub longitudinal_body: StateSpaceWire,
    /// Longitudinal, stability axes (V α q θ).
    pub longitudinal_stability: StateSpaceWire,
    /// Lateral-directional, body axes (v p r φ).
    pub lateral_body: StateSpaceWire,
    /// Lateral-directional, stability axes (β p_s r_s φ).
    pub lateral_stability: StateSpaceWire,
    /// E of the implicit form E ẋ = A' x + B' u (full states), before inversion.
    pub e_matrix: Vec<Vec<f64>>,
    /// Largest relative error estimate over A's significant elements.
    pub max_relative_error: f64,
    /// Model evaluations used.
    pub evaluations: usize,
}

impl LinearModels {
    /// The wire form of a linearisation.
    pub fn of(l: &Linearisation) -> Self {
        LinearModels {
            full_body: StateSpaceWire::of(&l.full),
            longitudinal_body: StateSpaceWire::of(&l.longitudinal_body),
            longitudinal_stability: StateSpaceWire::of(&l.longitudinal),
            lateral_body: StateSpaceWire::of(&l.lateral_body),
            lateral_stability: StateSpaceWire::of(&l.lateral),
            e_matrix: rows(&l.e),
            max_relative_error: l.max_relative_error,
            evaluations: l.evaluations,
        }
    }
}

/// One mode, every field present (null where it does not apply).
#[derive(Debug, Clone, Serialize)]
pub struct ModeWire {
    /// Mode name (`short_period`, `phugoid`, `dutch_roll`, `roll`, `spiral`,
    /// `roll_spiral`, `short_period_real`, `phugoid_real`, `unassigned`).
    pub name: String,
    /// Eigenvalue `[re, im]`, 1/s, im ≥ 0.
    pub eigenvalue: [f64; 2],
    /// Natural frequency |λ|, rad/s.
    pub wn_rad_s: f64,
    /// Damping ratio −re/|λ|.
    pub zeta: f64,
    /// Damped frequency, rad/s (null for real roots).
    pub damped_freq_rad_s: Option<f64>,
    /// Period, s (null for real roots).
    pub period_s: Option<f64>,
    /// Time constant −1/λ, s (stable real roots; null otherwise).
    pub time_constant_s: Option<f64>,
    /// Time to half amplitude, s (stable modes; null otherwise).
    pub t_half_s: Option<f64>,
    /// Time to double amplitude, s (unstable modes; null otherwise).
    pub t_double_s: Option<f64>,
    /// Cycles to half amplitude (stable oscillatory modes; null otherwise).
    pub cycles_to_half: Option<f64>,
    /// Confidence of the name, 0..1.
    pub confidence: f64,
    /// Confidence below 0.6.
    pub ambiguous: bool,
    /// Share of the scaled eigenvector's energy in the longitudinal states.
    pub longitudinal_fraction: f64,
    /// Scaled eigenvector magnitudes (largest 1), named.
    pub content: Named,
    /// Why it was named so.
    pub reason: String,
}

impl ModeWire {
    /// The wire form of a mode.
    pub fn of(m: &Mode) -> Self {
        ModeWire {
            name: m.name.to_string(),
            eigenvalue: m.eigenvalue,
            wn_rad_s: m.wn_rad_s,
            zeta: m.zeta,
            damped_freq_rad_s: m.damped_freq_rad_s,
            period_s: m.period_s,
            time_constant_s: m.time_constant_s,
            t_half_s: m.t_half_s,
            t_double_s: m.t_double_s,
            cycles_to_half: m.cycles_to_half,
            confidence: m.confidence,
            ambiguous: m.ambiguous,
            longitudinal_fraction: m.longitudinal_fraction,
            content: Named {
                names: crate::modes::CONTENT
                    .iter()
                    .map(|s| s.to_string())
                    .collect(),
                units: vec!["1".to_string(); crate::modes::CONTENT.len()],
                values: m.content.to_vec(),
            },
            reason: m.reason.clone(),
        }
    }
    /// Every mode of a set.
    pub fn all(m: &ModeSet) -> Vec<ModeWire> {
        m.modes.iter().map(ModeWire::of).collect()
    }
}

/// `fq linearise --json`.
#[derive(Debug, Clone, Serialize)]
pub struct LinearDocument {
    /// Always [`LINEAR_SCHEMA`].
    pub schema_version: &'static str,
    /// The fq version that wrote it.
    pub fq_version: &'static str,
    /// The model.
    pub model: ModelRef,
    /// Where the condition came from.
    pub condition_source: String,
    /// The condition of the trim.
    pub condition: Condition,
    /// The form asked for (`--form`), discretised when `dt_s` is set.
    pub state_space: StateSpaceWire,
    /// Zero-order-hold step, s (null: continuous).
    pub dt_s: Option<f64>,
    /// Every continuous form of the linearisation.
    pub linear_models: LinearModels,
    /// The modes, named.
    pub modes: Vec<ModeWire>,
    /// Mode-set quantities.
    pub mode_summary: super::ModeSummary,
    /// Hand-method estimates.
    pub approximations: Vec<Approximation>,
    /// The trim linearised about.
    pub trim: Trim,
}

impl LinearDocument {
    /// The document of one linearisation.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        m: &dyn FlightModel,
        condition_source: &str,
        t: &TrimPoint,
        lin: &Linearisation,
        chosen: &StateSpace,
        dt_s: Option<f64>,
        modes: &ModeSet,
    ) -> Self {
        LinearDocument {
            schema_version: LINEAR_SCHEMA,
            fq_version: env!("CARGO_PKG_VERSION"),
            model: ModelRef::of(m),
            condition_source: condition_source.to_string(),
            condition: Condition::of(t),
            state_space: StateSpaceWire::of(chosen),
            dt_s,
            linear_models: LinearModels::of(lin),
            modes: ModeWire::all(modes),
            mode_summary: super::ModeSummary::of(modes),
            approximations: modes.approximations.clone(),
            trim: Trim::of(t, m.engines()),
        }
    }
}

/// `fq assess --json` and `report.json` (schema `fq-report/2`).
#[derive(Debug, Clone, Serialize)]
pub struct ReportDocument<'a> {
    /// Always [`super::SCHEMA_VERSION`].
    pub schema_version: &'static str,
    /// The fq version that wrote it.
    pub fq_version: &'static str,
    /// Units, axes and orders that hold for the whole document.
    pub conventions: &'a super::Conventions,
    /// The model.
    pub model: &'a super::ModelInfo,
    /// The condition of the trim.
    pub condition: &'a Condition,
    /// The trim.
    pub trim: Trim,
    /// The modes, named.
    pub modes: Vec<ModeWire>,
    /// Mode-set quantities.
    pub mode_summary: &'a super::ModeSummary,
    /// Hand-method estimates.
    pub approximations: &'a [Approximation],
    /// The values the criteria read.
    pub mode_values: &'a crate::criteria::ModeValues,
    /// The graded requirements.
    pub criteria: &'a super::CriteriaReport,
    /// Static stability checks.
    pub statics: &'a crate::stability::StaticStability,
    /// How Class and Category were chosen.
    pub classification: &'a crate::pipeline::Classification,
    /// Worst Level over the evaluated requirements (4 = worse than Level 3; null: none).
    pub overall_level: Option<u8>,
    /// Cooper-Harper range of the overall Level (null without one).
    pub cooper_harper: &'a Option<crate::criteria::CooperHarperRange>,
    /// Every form of the linearisation.
    pub linear_models: LinearModels,
    /// Published values shown side by side, passed through (null: none).
    pub comparison: &'a Option<serde_json::Value>,
    /// With `fq assess --sas`: the gains file and the `fq-sas/1` document of the
    /// augmented aircraft (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sas: Option<&'a super::sas::AssessSas>,
}

impl<'a> ReportDocument<'a> {
    /// The document of a report.
    pub fn of(r: &'a super::Report) -> Self {
        ReportDocument {
            schema_version: super::SCHEMA_VERSION,
            fq_version: r.fq_version,
            conventions: &r.conventions,
            model: &r.model,
            condition: &r.condition,
            trim: Trim::of(&r.trim, &r.model.engines),
            modes: r.modes.iter().map(ModeWire::of).collect(),
            mode_summary: &r.mode_summary,
            approximations: &r.approximations,
            mode_values: &r.mode_values,
            criteria: &r.criteria,
            statics: &r.statics,
            classification: &r.classification,
            overall_level: r.overall_level,
            cooper_harper: &r.cooper_harper,
            linear_models: LinearModels::of(&r.linear_models),
            comparison: &r.comparison,
            sas: r.sas.as_ref(),
        }
    }
}
