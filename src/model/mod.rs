//! The aircraft model: a JSBSim FDM XML file loaded, converted to SI and
//! compiled into flat programs over an array of f64.
//!
//! The public interface below is what the rest of fq uses (eom, trim, cli).
//! Everything it returns is SI: metres, kilograms, seconds, newtons, radians.
//!
//! # Loading ([`Aircraft::load`])
//! - [`xml`]: a small XML reader keeping file, line, column and element path
//!   of every element (DOCTYPE entities included); every error is a located
//!   [`crate::error::ModelError`], and no input panics.
//! - Includes (`file=`) resolve with JSBSim's search rules: systems in the
//!   aircraft directory, `Systems/`, `systems/`, `<root>/systems/`; engines and
//!   thrusters in `Engines/`, `engines/`, `Engine/`, `engine/`, `<root>/engine/`.
//!   Missing and recursive includes are located errors.
//! - [`units`]: every `unit=` is converted with JSBSim's own table
//!   (FGXMLElement's rounded constants), so a model reads exactly as in JSBSim.
//! - [`load`], [`fcs`]: each `<function>`, FCS component and declared property
//!   becomes a statement `property = expression` ([`program::Expr`]); every
//!   property name is resolved to an index. Properties read but never written
//!   are held at 0 with a note, unless they look like a misspelling of a known
//!   one (an error with a "did you mean" hint).
//! - The statements are ordered by their dependencies (JSBSim's frame-to-frame
//!   settling, done in one pass) and compiled into flat stack-machine programs
//!   ([`program::Op`]): before the engines, after the engines, the part that
//!   depends on `aero/cl-squared`, and a diagnostics part that does not affect
//!   forces (autopilots, instruments; run when `Workspace::diagnostics` is set).
//!
//! # Evaluating ([`Aircraft::evaluate`])
//! The built-in properties (`aero/qbar-psf`, `aero/alpha-rad`, `aero/bi2vel`,
//! `velocities/*`, `atmosphere/*`, `fcs/*-cmd-norm`, ...) are set from the
//! [`AirState`] and [`Controls`] in JSBSim's units, the programs run, the
//! engines are solved, and the axis sums are turned into body forces and
//! moments exactly as FGAerodynamics does: DRAG/SIDE/LIFT through Tw2b with
//! drag and lift negated, moments about AERORP moved to the CG with r × F,
//! `apply_at_cg` forces without a moment. `aero/cl-squared` is the steady
//! value (from the current lift). FCS feedback of accelerations (n-pilot, Nz)
//! is solved as a fixed point. No allocation and no string look-up per call.
//!
//! # FCS at steady state ([`fcs`])
//! summer, pure_gain, scheduled_gain, aerosurface_scale, switch (AND/OR
//! tests), fcs_function, kinematic (output = clamped, scaled input), actuator
//! (bias and deadband), deadband, sensor (gain, bias), filters at their DC gain
//! (washout 0) unless the workspace turns their states on ([`Workspace::fcs_on`], for the
//! linearisation's FCS states), `clipto`; PID = Kp·input + held integral (+ Kd·pvdot);
//! integrators held; angle/waypoint/gyro/accelerometer held at 0 (noted).
//!
//! # Propulsion at steady state ([`propulsion`])
//! Turbines (FGTurbine's trim thrust), pistons (FGPiston's power with the
//! manifold lag settled, the propeller rpm JSBSim's time-march reaches),
//! turboprops (FGTurboProp at steady N1), propellers with CT/CP(J, pitch),
//! tip-Mach tables, a constant-speed governor, the reaction torque, the
//! gyroscopic moment and P-factor. Not modelled: windmilling drag of stopped
//! engines, supercharger boost, water injection, rockets, electric motors.
//!
//! # Mass ([`mass`])
//! Empty + point masses + tank contents, CG and inertia as FGMassBalance, the
//! inertia stored as the textbook tensor (JSBSim's `<ixz>` is −Ixz).

use crate::atmosphere::Air;
use std::path::{Path, PathBuf};

mod build;
mod builtins;
mod compiled;
#[doc(hidden)] // internal: public for the parser fuzz tests, not a supported API
pub mod fcs;
pub mod flight_model;
#[doc(hidden)] // internal: public for the parser fuzz tests, not a supported API
pub mod load;
pub mod mass;
#[doc(hidden)] // internal: public for the parser fuzz tests, not a supported API
pub mod program;
pub mod propulsion;
pub mod reset;
#[doc(hidden)] // internal: public for the parser fuzz tests, not a supported API
pub mod scattered;
#[doc(hidden)] // internal: public for the parser fuzz tests, not a supported API
pub mod table;
pub mod units;
#[doc(hidden)] // internal: public for the parser fuzz tests, not a supported API
pub mod xml;

use compiled::Compiled;
pub use compiled::FcsState;
pub use flight_model::FlightModel;

/// Reference geometry, SI.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Wing reference area S, m².
    pub wing_area: f64,
    /// Wing span b, m.
    pub wingspan: f64,
    /// Mean aerodynamic chord c̄, m.
    pub chord: f64,
    /// Aerodynamic reference point in the structural frame (x aft, y right, z up), m.
    pub aero_rp: [f64; 3],
}

/// Mass properties, SI.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MassProperties {
    /// Total mass (empty + point masses + fuel), kg.
    pub mass: f64,
    /// CG in the structural frame (x aft, y right, z up), m.
    pub cg: [f64; 3],
    /// Inertia tensor about the CG in body axes (x fwd, y right, z down), kg·m²,
    /// textbook form: [[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]] with
    /// Ixz = +∫xz dm (JSBSim's `<ixz>` is minus this; the loader flips it).
    pub inertia: [[f64; 3]; 3],
}

/// Pilot commands (normalised, as JSBSim's `fcs/*-cmd-norm`) and engine settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Controls {
    /// Elevator command, −1..1 (`fcs/elevator-cmd-norm`; + is nose down).
    pub elevator: f64,
    /// Aileron command, −1..1 (`fcs/aileron-cmd-norm`; + rolls right).
    pub aileron: f64,
    /// Rudder command, −1..1 (`fcs/rudder-cmd-norm`; + yaws left).
    pub rudder: f64,
    /// Pitch trim command, −1..1 (`fcs/pitch-trim-cmd-norm`).
    pub pitch_trim: f64,
    /// Flap command, 0..1 (`fcs/flap-cmd-norm`).
    pub flaps: f64,
    /// Speedbrake command, 0..1.
    pub speedbrake: f64,
    /// Gear position, 0 (up) ..1 (down) (`gear/gear-cmd-norm`).
    pub gear: f64,
    /// Throttle command per engine, 0..1 (`fcs/throttle-cmd-norm[i]`), one entry per
    /// engine of the model; a missing entry reads as 0.
    pub throttle: Vec<f64>,
    /// Whether each engine runs, one entry per engine; a stopped engine gives no
    /// thrust, and a missing entry reads as running.
    pub engine_running: Vec<bool>,
}

impl Default for Controls {
    /// Centred surfaces, gear up, and no engine entries (see [`Controls::for_engines`]).
    fn default() -> Self {
        Controls::for_engines(0)
    }
}

impl Controls {
    /// Centred surfaces, gear up, and `n` engines running at zero throttle.
    pub fn for_engines(n: usize) -> Self {
        Controls {
            elevator: 0.0,
            aileron: 0.0,
            rudder: 0.0,
            pitch_trim: 0.0,
            flaps: 0.0,
            speedbrake: 0.0,
            gear: 0.0,
            throttle: vec![0.0; n],
            engine_running: vec![true; n],
        }
    }
    /// Give the controls `n` engines: entries added run at zero throttle, extra ones go.
    pub fn resize_engines(&mut self, n: usize) {
        self.throttle.resize(n, 0.0);
        self.engine_running.resize(n, true);
    }
    /// Set every engine's throttle to `t`.
    pub fn set_throttles(&mut self, t: f64) {
        self.throttle.iter_mut().for_each(|x| *x = t);
    }
}

/// The kinematic and air state the model is evaluated at, SI, body axes.
///
/// Generic over the scalar: `f64` (the default) for an evaluation, a
/// [`crate::dual::Tangent`] for one with derivatives ([`FlightModel::evaluate_dual`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AirState<S = f64> {
    /// Geometric altitude above sea level, m.
    pub altitude: S,
    /// Air-relative velocity in body axes (u, v, w), m/s.
    pub uvw: [S; 3],
    /// Body rates (p, q, r), rad/s.
    pub pqr: [S; 3],
    /// Rate of change of angle of attack, rad/s.
    pub alpha_dot: S,
    /// Rate of change of sideslip, rad/s.
    pub beta_dot: S,
    /// Euler angles (φ, θ, ψ), rad.
    pub euler: [S; 3],
    /// The air (normally `atmosphere::isa(altitude)`).
    pub air: Air<S>,
}

impl<S: crate::dual::Scalar> AirState<S> {
    /// Every scalar (the air's too) through `f`.
    pub fn map<T>(&self, f: impl Fn(S) -> T) -> AirState<T> {
        let a = &self.air;
        AirState {
            altitude: f(self.altitude),
            uvw: self.uvw.map(&f),
            pqr: self.pqr.map(&f),
            alpha_dot: f(self.alpha_dot),
            beta_dot: f(self.beta_dot),
            euler: self.euler.map(&f),
            air: crate::atmosphere::Air {
                temperature: f(a.temperature),
                pressure: f(a.pressure),
                density: f(a.density),
                sound_speed: f(a.sound_speed),
                viscosity: f(a.viscosity),
            },
        }
    }
    /// The values, without derivatives.
    pub fn re(&self) -> AirState {
        AirState {
            altitude: self.altitude.re(),
            uvw: self.uvw.map(S::re),
            pqr: self.pqr.map(S::re),
            alpha_dot: self.alpha_dot.re(),
            beta_dot: self.beta_dot.re(),
            euler: self.euler.map(S::re),
            air: self.air.re(),
        }
    }
}

/// Forces and moments at one state, SI, body axes, moments about the CG (generic over
/// the scalar as [`AirState`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Evaluation<S = f64> {
    /// Aerodynamic force, body axes, N (JSBSim `forces/fb[xyz]-aero-lbs`).
    pub aero_force: [S; 3],
    /// Aerodynamic moment about the CG, body axes, N·m (JSBSim `moments/[lmn]-aero-lbsft`).
    pub aero_moment: [S; 3],
    /// Propulsive force, body axes, N.
    pub prop_force: [S; 3],
    /// Propulsive moment about the CG, body axes, N·m.
    pub prop_moment: [S; 3],
    /// Angle of attack, rad.
    pub alpha: S,
    /// Sideslip, rad.
    pub beta: S,
    /// True airspeed, m/s.
    pub vt: S,
    /// Dynamic pressure, Pa.
    pub qbar: S,
    /// Mach number.
    pub mach: S,
}

impl<S: crate::dual::Scalar> Evaluation<S> {
    /// Total force (aero + propulsion), body axes, N. Gravity is not included.
    pub fn force(&self) -> [S; 3] {
        std::array::from_fn(|i| self.aero_force[i] + self.prop_force[i])
    }
    /// Total moment about the CG, body axes, N·m.
    pub fn moment(&self) -> [S; 3] {
        std::array::from_fn(|i| self.aero_moment[i] + self.prop_moment[i])
    }
}

/// A description of one engine, for reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EngineInfo {
    /// Engine name from its file.
    pub name: String,
    /// Engine kind (`turbine_engine`, `piston_engine`, ...).
    pub kind: String,
    /// Thruster kind (`direct`, `propeller`, ...).
    pub thruster: String,
}

/// A loaded, compiled aircraft model.
#[derive(Debug, Clone)]
pub struct Aircraft {
    /// Aircraft name (`fdm_config@name`).
    pub name: String,
    /// The file it was loaded from.
    pub path: PathBuf,
    /// Reference geometry.
    pub metrics: Metrics,
    /// Mass properties at load (empty + point masses + fuel).
    pub mass: MassProperties,
    /// Engines found.
    pub engines: Vec<EngineInfo>,
    /// Features met but not modelled, one line each.
    pub notes: Vec<String>,
    /// `<alphalimits>` if present, rad.
    pub alpha_limits: Option<(f64, f64)>,
    model: Compiled,
}

/// The force and moment that hold a state steady ([`Workspace::steady_load`]): those
/// for which the rigid-body equations give u̇ = v̇ = ẇ = ṗ = q̇ = ṙ = 0. Body axes, about
/// the CG; N and N·m, each with its tangent along the [`crate::dual::lane`]s of the
/// state (zero for an evaluation on `f64`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyLoad {
    /// Force, N.
    pub force: [crate::dual::Tangent; 3],
    /// Moment, N·m.
    pub moment: [crate::dual::Tangent; 3],
}

/// The force (N) and moment (N·m) that hold a state steady ([`SteadyLoad`]) on
/// [`crate::dual::Narrow`] numbers, for [`FlightModel::evaluate_narrow`].
pub type NarrowLoad = ([crate::dual::Narrow; 3], [crate::dual::Narrow; 3]);

/// Scratch space for evaluations (the property value array).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// Property values (JSBSim units, as the property names say).
    pub values: Vec<f64>,
    /// Height of the ground below the aircraft (m above ground level) for the
    /// ground-effect properties `aero/h_b-mac-ft` and `aero/h_b-cg-ft`; `None`
    /// means far from the ground (in flight, no ground effect).
    pub height_agl: Option<f64>,
    /// Also compute the properties that do not affect forces and moments
    /// (autopilot channels, instruments, FCS outputs nothing reads), so that
    /// [`Aircraft::property`] reports them; off by default for speed.
    pub diagnostics: bool,
    /// The Earth's rotation rate in north-east-down axes, rad/s, used only by
    /// the pilot-acceleration feedback some FCS read (JSBSim's inertial body
    /// rates); zero for fq's non-rotating flat Earth.
    pub earth_rate: [f64; 3],
    /// Evaluate the dynamic FCS filters as states ([`FlightModel::fcs_states`]) at the
    /// values [`Workspace::fcs_states`] instead of at their steady state (off: the
    /// default, what trim and every other evaluation use). Their derivatives are then
    /// read with [`FlightModel::fcs_rates`].
    pub fcs_on: bool,
    /// The filter states' values when [`Workspace::fcs_on`] (one per
    /// [`FlightModel::fcs_states`] entry; missing ones are 0).
    pub fcs_states: Vec<f64>,
    /// With [`Workspace::fcs_on`], on dual numbers: give filter state `first + l` the
    /// tangent lane `l` (l < [`crate::dual::LANES`]) instead of the controls their lanes
    /// (the caller passes a constant air state): the derivatives along the filter states.
    pub fcs_seed: Option<usize>,
    /// Evaluate as at a steady state (the trim's evaluations; off by default): an FCS
    /// that reads accelerations (load factor, pilot accelerations) reads those of
    /// [`Workspace::steady_load`], the force and moment that hold the evaluated state
    /// steady, in one pass, instead of the fixed point where they are the computed
    /// forces'. Where the state is steady (a trim) the two agree: the computed forces
    /// are then that load. No effect on a model whose FCS reads no acceleration, or
    /// whose passes carry values from one to the next (`Compiled::back_reads`): see
    /// [`FlightModel::steady_evaluations`].
    pub steady: bool,
    /// The force (N) and moment (N·m, about the CG) in body axes that hold the state of
    /// the next evaluation steady, with their tangents for a dual-number evaluation:
    /// [`crate::eom`] sets it before every evaluation of a model with
    /// [`FlightModel::steady_evaluations`], and the evaluation takes it (it belongs to
    /// one state). With [`Workspace::steady`] the accelerations are its; without, the
    /// fixed point starts from them.
    pub steady_load: Option<SteadyLoad>,
    /// On dual numbers, for a model whose FCS reads accelerations: differentiate the
    /// acceleration fixed point by iterating its tangent passes (three passes, two of
    /// them cut, with an extrapolation), not by the one pass with the accelerations on
    /// lanes of their own and the implicit function theorem (the default, false; the
    /// iteration also serves where that pass cannot). For cross-checks.
    pub iterate_tangent: bool,
    /// On dual numbers: the tangents of the elevator, aileron, rudder and common throttle
    /// commands (their values are the controls'), in place of one lane each
    /// ([`crate::dual::lane`]); for directional derivatives
    /// ([`crate::eom::one_sided_derivatives`]). `None`, the default: a lane each.
    pub control_tangents: Option<[crate::dual::Tangent; 4]>,
    /// Extra inputs written after the built-in ones on every evaluation
    /// (property index, value); see [`Aircraft::set_input`].
    extra: Vec<(usize, f64)>,
    stack: Vec<f64>,
    /// Property values and stack of [`Aircraft::evaluate_dual`] (sized on first use).
    dvalues: Vec<crate::dual::Tangent>,
    dstack: Vec<crate::dual::Tangent>,
    /// The same for the one pass on [`crate::dual::Wide`] numbers that differentiates an
    /// acceleration fixed point.
    wvalues: Vec<crate::dual::Wide>,
    wstack: Vec<crate::dual::Wide>,
    /// The same for [`Aircraft::evaluate_narrow`].
    nvalues: Vec<crate::dual::Narrow>,
    nstack: Vec<crate::dual::Narrow>,
    /// The last evaluation, when it solved the fixed point of an FCS that reads
    /// accelerations: an evaluation of the same inputs gives it again without the passes
    /// (valid while [`Workspace::values`] hold its passes; every evaluation replaces it).
    fixed_point_memo: Option<Box<compiled::FixedPointMemo>>,
    /// Passes of the model the last [`Aircraft::evaluate_dual`] made on dual numbers.
    dual_passes: usize,
}

/// The last acceleration fixed point a workspace solved, with the property values its
/// passes left ([`Workspace::fixed_point_seed`]). Adopted by another workspace of the
/// same model ([`Workspace::adopt_fixed_point`]), an evaluation of the same inputs there
/// gives that result again, bit for bit, without the passes (the memo's key holds every
/// input, the model's generation included): the linearisation at a trim starts from the
/// trim's last fixed point (the f16's g-load loop, five passes).
#[derive(Debug, Clone)]
pub struct FixedPointSeed {
    memo: compiled::FixedPointMemo,
    values: Vec<f64>,
}

impl Workspace {
    /// The fixed point of this workspace's last evaluation, when it solved one (a model
    /// whose FCS reads accelerations, off [`Workspace::steady`]); `None` otherwise.
    pub fn fixed_point_seed(&self) -> Option<FixedPointSeed> {
        self.fixed_point_memo.as_ref().map(|m| FixedPointSeed {
            memo: (**m).clone(),
            values: self.values.clone(),
        })
    }

    /// Take `seed` ([`Workspace::fixed_point_seed`] of a workspace of the same model) as
    /// this workspace's last evaluation; ignored when the model's property count differs.
    pub fn adopt_fixed_point(&mut self, seed: &FixedPointSeed) {
        if seed.values.len() == self.values.len() {
            self.values.copy_from_slice(&seed.values);
            self.fixed_point_memo = Some(Box::new(seed.memo.clone()));
        }
    }

    /// How many passes of the model on dual numbers the last [`Aircraft::evaluate_dual`]
    /// in this workspace made: one, unless it differentiated an acceleration fixed point
    /// by iterating ([`Workspace::iterate_tangent`], or where the one implicit pass
    /// cannot serve).
    pub fn dual_passes(&self) -> usize {
        self.dual_passes
    }
}

impl Aircraft {
    /// Load a JSBSim FDM XML file.
    pub fn load(path: &Path) -> crate::Result<Aircraft> {
        Ok(build::build(path)?)
    }
    /// Load JSBSim FDM XML text (for models fq generates, such as the table model of
    /// an SDSA set); `path` names the text in errors and sets the include directory.
    pub fn from_xml_str(text: &str, path: &Path) -> crate::Result<Aircraft> {
        Ok(build::build_str(text, path)?)
    }
    /// Each engine's thruster: location in the structural frame (x aft, y right, z up), m,
    /// and thrust direction, a unit vector in body axes (x fwd, y right, z down).
    pub fn thrusters(&self) -> Vec<([f64; 3], [f64; 3])> {
        self.model
            .engines
            .iter()
            .map(|e| (e.loc_in.map(|v| v * crate::units::IN), e.dir))
            .collect()
    }
    /// Load with a cap of `max_bytes` on the bytes read for the model (all its files
    /// together, entity expansion included; default
    /// [`xml::DEFAULT_MAX_MODEL_BYTES`]) and [`xml::MAX_MODEL_FILES`] files.
    pub fn load_limited(path: &Path, max_bytes: u64) -> crate::Result<Aircraft> {
        Ok(build::build_within(path, &mut xml::Budget::new(max_bytes))?)
    }
    /// A fresh workspace for [`Aircraft::evaluate`].
    pub fn workspace(&self) -> Workspace {
        let values = self.model.fresh.clone();
        Workspace {
            values,
            height_agl: None,
            diagnostics: false,
            earth_rate: [0.0; 3],
            fcs_on: false,
            fcs_states: vec![0.0; self.model.filters.len()],
            fcs_seed: None,
            steady: false,
            steady_load: None,
            iterate_tangent: false,
            control_tangents: None,
            extra: Vec::new(),
            stack: Vec::with_capacity(self.model.max_depth + 8),
            dvalues: Vec::new(),
            dstack: Vec::new(),
            wvalues: Vec::new(),
            wstack: Vec::new(),
            nvalues: Vec::new(),
            nstack: Vec::new(),
            fixed_point_memo: None,
            dual_passes: 0,
        }
    }
    /// Neutral controls sized for this model's engines (every engine running, throttle 0).
    pub fn controls(&self) -> Controls {
        Controls::for_engines(self.n_engines())
    }
    /// Number of engines.
    pub fn n_engines(&self) -> usize {
        self.engines.len()
    }
    /// Perturb a function (or any computed property) by its name in the model file:
    /// its output becomes `scale · value + offset` wherever it is read (for uncertainty
    /// studies). An unknown name is an error with the nearest known names.
    pub fn perturb_function(&mut self, name: &str, scale: f64, offset: f64) -> crate::Result<()> {
        if !(scale.is_finite() && offset.is_finite()) {
            return Err(crate::Error::Invalid(format!(
                "perturbation of {name}: scale {scale} and offset {offset} must be finite"
            )));
        }
        let Some(i) = self.model.reg.get(name) else {
            let hint = self
                .model
                .reg
                .nearest(name, 0..self.model.reg.len())
                .map(|n| format!(" (did you mean {n}?)"))
                .unwrap_or_default();
            return Err(crate::Error::Invalid(format!(
                "{}: no function or property named {name}{hint}",
                self.path.display()
            )));
        };
        self.model.perturb_property(i, scale, offset);
        Ok(())
    }
    /// Scale the principal moments of inertia Ixx, Iyy, Izz (products unchanged), keeping
    /// mass and CG.
    pub fn scale_inertia(&mut self, k: [f64; 3]) {
        let (w, cg, mut j) = (self.model.weight_lbs, self.model.cg_in, self.model.j);
        for (a, f) in k.iter().enumerate() {
            j[a][a] *= f;
        }
        self.model.set_mass(w, cg, j);
        self.mass = self.model.mass_si();
    }
    /// Replace the total mass (kg) and/or the CG x position (structural frame,
    /// x aft, m). A new mass scales the inertia tensor with it (radii of
    /// gyration kept); a new CG keeps the inertia about the new CG unchanged.
    /// Workspaces made before this call must be made again.
    pub fn set_mass_override(&mut self, mass_kg: Option<f64>, cg_x_m: Option<f64>) {
        let (w0, cg0, j0) = self.model.mass_model.totals();
        let mut w = w0;
        if let Some(m) = mass_kg.filter(|m| m.is_finite() && *m > 0.0) {
            w = m / crate::units::LBM;
        }
        let k = if w0 > 0.0 { w / w0 } else { 1.0 };
        let mut cg = cg0;
        if let Some(x) = cg_x_m.filter(|x| x.is_finite()) {
            cg[0] = x / crate::units::IN;
        }
        let j = j0.map(|r| r.map(|v| v * k));
        self.model.set_mass(w, cg, j);
        self.mass = self.model.mass_si();
    }
    /// Change the loading: every tank's contents scaled by `fuel_fraction` of what the
    /// file loads, and point masses (0-based index, kg) set; then mass, CG and inertia are
    /// recomputed as at load (tank and point-mass parallel-axis terms about the new CG).
    /// Properties that report tank contents (`propulsion/tank[i]/contents-lbs`) keep the
    /// file's values. Workspaces made before this call must be made again.
    pub fn set_loading(
        &mut self,
        fuel_fraction: Option<f64>,
        point_masses: &[(usize, f64)],
    ) -> crate::Result<()> {
        let mm = &mut self.model.mass_model;
        if let Some(f) = fuel_fraction {
            if !(f.is_finite() && f >= 0.0) {
                return Err(crate::Error::Invalid(format!(
                    "fuel fraction {f} must be a finite number >= 0"
                )));
            }
            for t in &mut mm.tanks {
                t.weight_lbs *= f;
            }
        }
        for &(i, kg) in point_masses {
            let n = mm.points.len();
            let Some(p) = mm.points.get_mut(i) else {
                return Err(crate::Error::Invalid(format!(
                    "point mass {} does not exist: the model has {n} (numbered from 1)",
                    i + 1
                )));
            };
            if !(kg.is_finite() && kg >= 0.0) {
                return Err(crate::Error::Invalid(format!(
                    "point mass {} must be >= 0 kg",
                    i + 1
                )));
            }
            p.weight_lbs = kg / crate::units::LBM;
        }
        let (w, cg, j) = mm.totals();
        self.model.set_mass(w, cg, j);
        self.mass = self.model.mass_si();
        Ok(())
    }
    /// Forces and moments at one state.
    pub fn evaluate(&self, ws: &mut Workspace, s: &AirState, c: &Controls) -> Evaluation {
        self.model.evaluate(ws, s, c)
    }
    /// Forces and moments with their exact first derivatives along the tangent lanes of
    /// `s` and of the elevator, aileron, rudder and (common) throttle commands (see
    /// [`crate::dual::lane`]); the values are [`Aircraft::evaluate`]'s. `None` when the
    /// derivative cannot be had exactly (an FCS acceleration feedback whose tangent does
    /// not settle).
    pub fn evaluate_dual(
        &self,
        ws: &mut Workspace,
        s: &AirState<crate::dual::Tangent>,
        c: &Controls,
    ) -> Option<Evaluation<crate::dual::Tangent>> {
        self.model.evaluate_dual(ws, s, c)
    }
    /// A steady evaluation on [`crate::dual::Narrow`] numbers
    /// ([`FlightModel::evaluate_narrow`]).
    pub fn evaluate_narrow(
        &self,
        ws: &mut Workspace,
        s: &AirState<crate::dual::Narrow>,
        c: &Controls,
        ctl: &[crate::dual::Narrow; 4],
        load: &NarrowLoad,
    ) -> Option<Evaluation<crate::dual::Narrow>> {
        self.model.evaluate_narrow(ws, s, c, ctl, load)
    }
    /// The value of a property (in the units its name says) after the last
    /// evaluate. Properties that do not affect forces and moments are only
    /// computed when the workspace has `diagnostics` set (the standard surface
    /// positions `fcs/*-pos-rad|deg|norm` and `gear/gear-pos-norm` always are).
    pub fn property(&self, ws: &Workspace, name: &str) -> Option<f64> {
        self.model
            .reg
            .get(name)
            .and_then(|i| ws.values.get(i).copied())
    }
    /// Hold a property at a value on every evaluation of this workspace (for
    /// commands fq's [`Controls`] does not carry, such as
    /// `fcs/spoiler-cmd-norm` or `fcs/roll-trim-cmd-norm`). Returns false if
    /// the model has no such property (then nothing reads it).
    pub fn set_input(&self, ws: &mut Workspace, name: &str, value: f64) -> bool {
        match self.model.reg.get(name) {
            Some(i) => {
                ws.extra.retain(|(k, _)| *k != i);
                ws.extra.push((i, value));
                true
            }
            None => false,
        }
    }
    /// Properties of dynamic FCS elements (PID controllers, integrators) that
    /// fq holds at a value instead of integrating (0 unless set with
    /// [`Aircraft::set_input`]).
    pub fn held_properties(&self) -> Vec<&str> {
        self.model
            .held
            .iter()
            .map(|&i| self.model.reg.names[i].as_str())
            .collect()
    }
    /// The dynamic FCS filters' states (see [`FlightModel::fcs_states`]).
    pub fn fcs_states(&self) -> &[FcsState] {
        &self.model.filters
    }
    /// The pilot command properties (`fcs/elevator-cmd-norm`, ...,
    /// `gear/gear-cmd-norm`) that the model's FCS or aerodynamics read.
    pub fn commands_read(&self) -> &[String] {
        &self.model.commands_read
    }
    /// All property names of the model (diagnostics).
    pub fn property_names(&self) -> impl Iterator<Item = &str> {
        self.model
            .reg
            .names
            .iter()
            .map(String::as_str)
            .filter(|n| !n.starts_with("fq-internal/"))
    }
    /// Number of aerodynamic functions per axis (DRAG/X, SIDE/Y, LIFT/Z, ROLL, PITCH, YAW).
    pub fn aero_terms(&self) -> [usize; 6] {
        std::array::from_fn(|i| self.model.axis[i].len() + self.model.axis_cg[i].len())
    }
    /// Names of the aerodynamic functions of one axis (0..6).
    pub fn aero_term_names(&self, axis: usize) -> Vec<&str> {
        self.model
            .axis
            .get(axis)
            .map(|v| {
                v.iter()
                    .map(|&i| self.model.reg.names[i].as_str())
                    .collect()
            })
            .unwrap_or_default()
    }
    /// Ops in each compiled program (before engines, after engines,
    /// cl-squared dependent, diagnostics only).
    pub fn program_sizes(&self) -> [usize; 4] {
        std::array::from_fn(|i| self.model.ops[i].len())
    }
    /// Ops in the two programs a pass of the acceleration fixed point after the first
    /// runs in place of the first two of [`Aircraft::program_sizes`]: the statements
    /// that read an acceleration, a value one of them writes, or a value of the pass
    /// before (both 0 for a model whose FCS reads no acceleration).
    pub fn accel_program_sizes(&self) -> [usize; 2] {
        std::array::from_fn(|i| self.model.accel_ops[i].len())
    }
    /// Length of the compiled program (ops) and number of properties.
    pub fn program_size(&self) -> (usize, usize) {
        (
            self.model.ops.iter().map(Vec::len).sum(),
            self.model.reg.len(),
        )
    }
}
