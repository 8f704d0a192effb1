//! Trim: find the controls and attitude for a steady flight condition.
//!
//! The problem ([`TrimSpec`]) is separate from the solver ([`solver`]): each trim type
//! picks unknowns and equations, and the solver is a bounded Levenberg–Marquardt
//! iteration on the scaled residuals. Why it stopped is data ([`TrimStatus`]), never
//! a log line. A trim that did not converge is never passed on to the linearisation
//! or the criteria: [`TrimPoint::require_converged`] turns it into an error.

pub mod solver;

use crate::dual::Scalar;
use crate::eom::{self, Context, StateVec, idx};
use crate::model::{Controls, Evaluation};
use crate::units::SpeedSpec;
use serde::Serialize;

/// How the lateral-directional balance is closed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Lateral {
    /// Bank angle fixed (rad); sideslip is solved for. Wings level is `Bank(0.0)`.
    Bank(f64),
    /// Sideslip fixed (rad); bank is solved for.
    Sideslip(f64),
}

/// The manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Manoeuvre {
    /// Straight flight (level, climbing or descending at the flight-path angle).
    Straight,
    /// Steady turn at a bank angle (rad). With `rate: None`, coordinated: zero lateral
    /// specific force, turn rate solved for. With `rate: Some(ψ̇)`, the turn rate is fixed
    /// (rad/s) and the sideslip balances the side force, as JSBSim's tTurn does with
    /// ψ̇ = g·tan φ / V.
    Turn {
        /// Bank angle, rad (positive right).
        bank: f64,
        /// Fixed turn rate, rad/s (None: solved for a coordinated turn).
        rate: Option<f64>,
    },
    /// Coordinated turn at a fixed turn rate ψ̇ (rad/s about the vertical, positive right):
    /// zero lateral specific force, the bank solved for.
    TurnRate {
        /// Turn rate, rad/s.
        rate: f64,
    },
    /// Coordinated turn at a load factor n normal to the flight path (g): zero lateral
    /// specific force, the bank solved for, and the turn rate that makes n exact,
    /// ψ̇ = g·sqrt(n² − cos²γ)/(V·cos γ) (see [`turn_rate_for_load_factor`]).
    TurnLoadFactor {
        /// Load factor normal to the flight path, g (at least cos γ).
        load_factor: f64,
    },
    /// Symmetric pull-up at a load factor (g), wings level: q = (n − cos γ)·g/V, with n
    /// normal to the flight path (the body-axis n_z is then n·cos α).
    Pullup {
        /// Load factor normal to the flight path, g.
        load_factor: f64,
    },
}

/// The turn rate (rad/s) at which a steady turn has load factor `n` normal to the flight
/// path, at true airspeed `v` (m/s), flight-path angle `gamma` (rad) and gravity `g` (m/s²).
///
/// In a steady turn about the vertical the inertial acceleration is a = ψ̇ × V, horizontal,
/// of size ψ̇·V·cos γ and normal to V; the specific force f = a − g has the component
/// g·sin γ along V, so its part normal to the flight path is
/// n·g = sqrt((ψ̇·V·cos γ)² + (g·cos γ)²), whence ψ̇ = g·sqrt(n² − cos²γ)/(V·cos γ). This
/// holds whatever α, β and the thrust line are; bank = acos(1/n) is exact only when the
/// lift is the whole specific force (α = 0, no thrust component). `None` when n < cos γ.
pub fn turn_rate_for_load_factor(n: f64, v: f64, gamma: f64, g: f64) -> Option<f64> {
    let c = gamma.cos();
    let d = n * n - c * c;
    (d >= 0.0 && v > 0.0 && c > 0.0).then(|| g * d.sqrt() / (v * c))
}

/// What to trim for.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimSpec {
    /// Geometric altitude, m.
    pub altitude: f64,
    /// Airspeed as given.
    pub speed: SpeedSpec,
    /// Flight-path angle, rad.
    pub gamma: f64,
    /// Manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// Lateral balance for straight flight and pull-ups.
    pub lateral: Lateral,
    /// Engines that are off (0-based).
    pub engines_out: Vec<usize>,
    /// Fixed settings: flaps, gear, speedbrake (and the start values of the trimmed controls).
    pub controls: Controls,
    /// Solve the lateral-directional balance (aileron, rudder, β or φ). When false (symmetric
    /// aircraft in symmetric flight), they are held at zero and only α, θ, elevator and
    /// throttle are solved; the lateral residuals are still checked.
    pub lateral_balance: bool,
}

impl TrimSpec {
    /// Straight and level flight at an altitude and speed.
    pub fn level(altitude: f64, speed: SpeedSpec) -> Self {
        TrimSpec {
            altitude,
            speed,
            gamma: 0.0,
            manoeuvre: Manoeuvre::Straight,
            lateral: Lateral::Bank(0.0),
            engines_out: Vec::new(),
            controls: Controls::default(),
            lateral_balance: true,
        }
    }
    /// True airspeed, m/s.
    pub fn true_airspeed(&self) -> f64 {
        crate::atmosphere::tas_of(self.speed, &crate::atmosphere::isa(self.altitude))
    }
}

/// Trim unknowns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Var {
    /// Angle of attack, rad.
    Alpha,
    /// Sideslip, rad.
    Beta,
    /// Bank, rad.
    Phi,
    /// Pitch attitude, rad.
    Theta,
    /// Elevator command, normalised.
    Elevator,
    /// Aileron command, normalised.
    Aileron,
    /// Rudder command, normalised.
    Rudder,
    /// Throttle command of the running engines, normalised.
    Throttle,
    /// Turn rate about the vertical, rad/s.
    TurnRate,
}

impl Var {
    /// Name and unit for reports.
    pub fn name_unit(self) -> (&'static str, &'static str) {
        match self {
            Var::Alpha => ("alpha", "rad"),
            Var::Beta => ("beta", "rad"),
            Var::Phi => ("phi", "rad"),
            Var::Theta => ("theta", "rad"),
            Var::Elevator => ("elevator_cmd", "norm"),
            Var::Aileron => ("aileron_cmd", "norm"),
            Var::Rudder => ("rudder_cmd", "norm"),
            Var::Throttle => ("throttle_cmd", "norm"),
            Var::TurnRate => ("turn_rate", "rad/s"),
        }
    }
}

/// Why the solver stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum TrimStatus {
    /// Every scaled residual is below the tolerance.
    Converged,
    /// A control or angle is at its limit and the residuals cannot be driven to zero.
    Saturated {
        /// The variables at their limits.
        variables: Vec<String>,
    },
    /// The step became too small before the residuals did: no equilibrium in range.
    NoEquilibrium,
    /// The Jacobian is singular (a control has no effect).
    Singular,
    /// The iteration limit was reached.
    IterationLimit,
    /// The model returned a non-finite value.
    NonFinite,
}

/// One residual, with its axis name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Residual {
    /// Equation name (`u_dot`, `gamma`, ...).
    pub name: &'static str,
    /// The residual in SI units.
    pub value_si: f64,
    /// Its SI unit.
    pub unit: &'static str,
    /// Scaled, dimensionless (accelerations / g, angular accelerations · reference length / g).
    pub scaled: f64,
}

/// One trimmed variable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimVariable {
    /// Name.
    pub name: &'static str,
    /// Value in `unit`.
    pub value: f64,
    /// Unit (SI, or `norm` for normalised commands).
    pub unit: &'static str,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// At a bound.
    pub saturated: bool,
}

/// The outcome of a trim.
#[derive(Debug, Clone, Serialize)]
pub struct TrimPoint {
    /// What was asked.
    pub spec: TrimSpec,
    /// Why the solver stopped.
    pub status: TrimStatus,
    /// Iterations used: Levenberg-Marquardt steps (each with a fresh Jacobian) and chord
    /// steps (each one plain evaluation) together, over every start tried.
    pub iterations: usize,
    /// Residuals per equation.
    pub residuals: Vec<Residual>,
    /// The unknowns.
    pub variables: Vec<TrimVariable>,
    /// 2-norm condition number of the scaled Jacobian at the solution.
    pub jacobian_condition: f64,
    /// The full state at the trim.
    pub state: StateVec,
    /// The controls at the trim.
    pub controls: Controls,
    /// The state derivative at the trim.
    pub state_dot: StateVec,
    /// The model evaluation at the trim (α, β, V, q̄, Mach, forces).
    #[serde(skip)]
    pub evaluation: Evaluation,
    /// True airspeed, m/s.
    pub vt: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub qbar: f64,
    /// Flight-path angle, rad.
    pub gamma: f64,
    /// Body-axis normal load factor n_z = −F_z/(m g) (aerodynamic and propulsive force;
    /// what an accelerometer at the CG reads; cos α in level flight).
    pub load_factor: f64,
    /// Surface positions and other FCS outputs read back from the model, with JSBSim names.
    pub surfaces: Vec<(String, f64)>,
    /// Scaled residual tolerance used.
    pub tolerance: f64,
    /// The exact Jacobian at the solution (the evaluation that gave
    /// [`TrimPoint::jacobian_condition`]), kept for the linearisation at this point and
    /// for a neighbour's warm start; `None` when it was taken by differences.
    #[serde(skip)]
    pub exact: Option<std::sync::Arc<TrimJacobian>>,
}

/// The exact Jacobian a trim ends with ([`TrimPoint::exact`]).
///
/// The linearisation at the trim takes the model's Jacobian from here instead of
/// evaluating it again ([`TrimJacobian::model_at`]: only for the same model, mass,
/// gravity, state and controls, bit for bit, so the result is the same), and
/// [`trim_from`] steps from a neighbour's solution with the neighbour's unknowns'
/// columns (chord steps: any fixed matrix close enough converges, and the residuals
/// decide).
#[derive(Debug)]
pub struct TrimJacobian {
    /// The model's address (`&dyn FlightModel` data pointer).
    model_id: usize,
    /// Mass and inertia (bits).
    body: [u64; 10],
    gravity: eom::Gravity,
    /// The state and controls it was computed at.
    state: StateVec,
    controls: Controls,
    /// ∂ẋ/∂(x, u) of the model ([`eom::jacobian`]).
    model: eom::Jacobian,
    /// The unknowns' names, in order, and their SI residual columns
    /// ([`Problem::jacobian_exact`]).
    names: Vec<&'static str>,
    cols: Vec<[f64; 9]>,
    /// The acceleration fixed point at the same state and controls, when the model
    /// solves one ([`crate::model::Workspace::fixed_point_seed`]).
    fixed_point: Option<crate::model::FixedPointSeed>,
}

fn model_id(ctx: &Context) -> usize {
    ctx.model as *const dyn crate::model::FlightModel as *const () as usize
}

fn body_bits(ctx: &Context) -> [u64; 10] {
    let b = &ctx.body;
    let mut out = [0u64; 10];
    out[0] = b.mass.to_bits();
    for (o, v) in out[1..].iter_mut().zip(b.inertia.iter()) {
        *o = v.to_bits();
    }
    out
}

impl TrimJacobian {
    /// The Jacobian of `p` at its solution: the model's at state `state` and controls
    /// `controls`, and the unknowns' columns.
    pub(crate) fn new(
        p: &Problem,
        state: StateVec,
        controls: Controls,
        model: eom::Jacobian,
        cols: Vec<[f64; 9]>,
        fixed_point: Option<crate::model::FixedPointSeed>,
    ) -> TrimJacobian {
        TrimJacobian {
            model_id: model_id(p.ctx),
            body: body_bits(p.ctx),
            gravity: p.ctx.gravity,
            state,
            controls,
            model,
            names: p.vars.iter().map(|v| v.name_unit().0).collect(),
            cols,
            fixed_point,
        }
    }

    /// The model's Jacobian, if it was computed with this context's model, mass and
    /// gravity at exactly this state and these controls.
    pub fn model_at(&self, ctx: &Context, x: &StateVec, c: &Controls) -> Option<&eom::Jacobian> {
        let same_state = self
            .state
            .iter()
            .zip(x.iter())
            .all(|(a, b)| a.to_bits() == b.to_bits());
        (self.model_id == model_id(ctx)
            && self.body == body_bits(ctx)
            && self.gravity == ctx.gravity
            && same_state
            && self.controls == *c)
            .then_some(&self.model)
    }

    /// The acceleration fixed point the model solved at this state and controls, on the
    /// same conditions as [`TrimJacobian::model_at`].
    pub fn fixed_point_at(
        &self,
        ctx: &Context,
        x: &StateVec,
        c: &Controls,
    ) -> Option<&crate::model::FixedPointSeed> {
        self.model_at(ctx, x, c).and(self.fixed_point.as_ref())
    }

    /// The unknowns' SI residual columns, if `p` has the same unknowns in the same order.
    fn columns_for(&self, p: &Problem) -> Option<&[[f64; 9]]> {
        (self.names.len() == p.vars.len()
            && self
                .names
                .iter()
                .zip(&p.vars)
                .all(|(n, v)| *n == v.name_unit().0))
        .then_some(self.cols.as_slice())
    }
}

/// A steady glide's figures (a trim with no engine running).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Glide {
    /// Flight-path angle, rad (negative: descending).
    pub gamma_rad: f64,
    /// Sink rate −V·sin γ, m/s.
    pub sink_rate_m_s: f64,
    /// Lift over drag (aerodynamic, stability axes).
    pub lift_to_drag: f64,
    /// tan γ + D/L: zero in a steady glide (a check of the equilibrium).
    pub tan_gamma_plus_d_over_l: f64,
}

impl TrimPoint {
    /// The glide figures, if this trim is a steady glide (no throttle among its unknowns
    /// because no engine runs).
    pub fn glide(&self) -> Option<Glide> {
        if self.variables.iter().any(|v| v.name == "throttle_cmd") {
            return None;
        }
        let ev = &self.evaluation;
        let (sa, ca) = ev.alpha.sin_cos();
        let f = ev.aero_force;
        let lift = f[0] * sa - f[2] * ca;
        let drag = -f[0] * ca - f[2] * sa;
        Some(Glide {
            gamma_rad: self.gamma,
            sink_rate_m_s: -self.vt * self.gamma.sin(),
            lift_to_drag: lift / drag,
            tan_gamma_plus_d_over_l: self.gamma.tan() + drag / lift,
        })
    }
    /// The aerodynamic force and moment's derivatives with respect to α and β at the trim
    /// ([`eom::Jacobian::aero_wind_slopes`]) from the trim's own exact Jacobian, in
    /// straight flight (no body rates: the state the static checks and n/α perturb is the
    /// trim's) with [`eom::JacobianMethod::Exact`]; each `None` where they must be
    /// differenced instead (a turn, `--jacobian fd`, a kink along the direction).
    pub fn exact_wind_slopes(&self, ctx: &Context) -> (Option<[f64; 6]>, Option<[f64; 6]>) {
        let x = &self.state;
        self.exact
            .as_ref()
            .filter(|_| self.straight() && ctx.jacobian == eom::JacobianMethod::Exact)
            .and_then(|j| j.model_at(ctx, x, &self.controls))
            .map_or((None, None), |j| j.aero_wind_slopes(x))
    }
    /// Whether the trim is in straight flight: no body rates (p = q = r = 0 exactly).
    pub fn straight(&self) -> bool {
        [idx::P, idx::Q, idx::R]
            .iter()
            .all(|&i| self.state[i] == 0.0)
    }
    /// Whether the trim converged.
    pub fn converged(&self) -> bool {
        matches!(self.status, TrimStatus::Converged)
    }
    /// A surface position or other FCS output read back at the trim (JSBSim name and units).
    pub fn surface(&self, property: &str) -> Option<f64> {
        self.surfaces
            .iter()
            .find(|(n, _)| n == property)
            .map(|(_, v)| *v)
    }
    /// The worst scaled residual.
    pub fn worst_residual(&self) -> Option<&Residual> {
        self.residuals
            .iter()
            .max_by(|a, b| a.scaled.abs().total_cmp(&b.scaled.abs()))
    }
    /// Ok(self) if converged; otherwise an error carrying the diagnostics.
    pub fn require_converged(self) -> crate::Result<TrimPoint> {
        if self.converged() {
            Ok(self)
        } else {
            Err(self.failure())
        }
    }
    /// The error a trim that did not converge is: its status and diagnostics.
    pub fn failure(&self) -> crate::Error {
        crate::Error::Trim(Box::new(crate::error::TrimFailure {
            status: self.status.clone(),
            diagnostics: self.diagnostics(),
        }))
    }
    /// A human-readable account of the result.
    pub fn diagnostics(&self) -> String {
        let mut s = String::new();
        let status = match &self.status {
            TrimStatus::Converged => "converged".to_string(),
            TrimStatus::Saturated { variables } => {
                format!("saturated: {} at its limit", variables.join(", "))
            }
            TrimStatus::NoEquilibrium => {
                "no equilibrium in range (the residuals stop decreasing)".into()
            }
            TrimStatus::Singular => "singular Jacobian (a control has no effect)".into(),
            TrimStatus::IterationLimit => "iteration limit reached".into(),
            TrimStatus::NonFinite => "the model returned a non-finite value".into(),
        };
        s.push_str(&format!("{status} after {} iterations\n", self.iterations));
        s.push_str("  residuals (scaled; SI):\n");
        for r in &self.residuals {
            s.push_str(&format!(
                "    {:<8} {:>12.3e}   {:>12.4e} {}\n",
                r.name, r.scaled, r.value_si, r.unit
            ));
        }
        s.push_str("  variables:\n");
        for v in &self.variables {
            let (val, unit) = if v.unit == "rad" {
                (v.value.to_degrees(), "deg")
            } else {
                (v.value, v.unit)
            };
            s.push_str(&format!(
                "    {:<13} {:>12.6} {}{}\n",
                v.name,
                val,
                unit,
                if v.saturated { "  (at limit)" } else { "" }
            ));
        }
        s
    }
}

/// The problem: the unknowns, bounds and residual function of one trim type.
pub struct Problem<'a> {
    /// The equations of motion.
    pub ctx: &'a Context<'a>,
    /// What to trim for.
    pub spec: TrimSpec,
    /// True airspeed, m/s.
    pub vt: f64,
    /// Unknowns.
    pub vars: Vec<Var>,
    /// Lower and upper bounds of each unknown.
    pub bounds: Vec<(f64, f64)>,
    /// Reference lengths for scaling angular accelerations: (b/2, c̄, b/2).
    pub ref_len: [f64; 3],
    /// A steady glide: no engine runs, so there is no throttle to trim and the
    /// flight-path angle is an unknown (the γ equation is dropped).
    pub glide: bool,
}

/// Residual names and units.
pub const RESIDUALS: [(&str, &str); 9] = [
    ("u_dot", "m/s2"),
    ("v_dot", "m/s2"),
    ("w_dot", "m/s2"),
    ("p_dot", "rad/s2"),
    ("q_dot", "rad/s2"),
    ("r_dot", "rad/s2"),
    ("gamma", "rad"),
    ("a_y", "m/s2"),
    ("psi_dot", "rad/s"),
];

impl<'a> Problem<'a> {
    /// Set up the problem for a spec.
    pub fn new(ctx: &'a Context<'a>, mut spec: TrimSpec) -> crate::Result<Self> {
        let ac = ctx.model;
        // One throttle and one running flag per engine of the model.
        spec.controls.resize_engines(ac.n_engines());
        let vt = spec.true_airspeed();
        if !(vt.is_finite() && vt > 0.0) {
            return Err(crate::Error::Invalid(format!(
                "the airspeed {vt} m/s is not usable"
            )));
        }
        let (lo, hi) = crate::atmosphere::VALID_ALTITUDE_M;
        if !(lo..=hi).contains(&spec.altitude) {
            return Err(crate::Error::Invalid(format!(
                "altitude {} m is outside the atmosphere model ({} km to {} km)",
                spec.altitude,
                lo / 1000.0,
                hi / 1000.0
            )));
        }
        for &e in &spec.engines_out {
            if e >= ac.n_engines() {
                return Err(crate::Error::Invalid(format!(
                    "--engine-out {}: the model has {} engine(s), numbered 1 to {}",
                    e + 1,
                    ac.n_engines(),
                    ac.n_engines()
                )));
            }
        }
        let (amin, amax) = ac
            .alpha_limits()
            .unwrap_or((-10f64.to_radians(), 30f64.to_radians()));
        let mut vars = vec![Var::Alpha, Var::Theta, Var::Elevator];
        let mut bounds = vec![
            (amin, amax),
            (-89f64.to_radians(), 89f64.to_radians()),
            (-1.0, 1.0),
        ];
        let mut out: Vec<usize> = spec.engines_out.clone();
        out.sort_unstable();
        out.dedup();
        let glide = ac.n_engines() <= out.len();
        if !glide {
            vars.push(Var::Throttle);
            bounds.push((0.0, 1.0));
        } else if spec.gamma.abs() > 0.0 {
            return Err(crate::Error::Invalid(format!(
                "the flight-path angle {:.3} deg cannot be imposed: with no engine running the trim is a steady glide, whose angle is solved (leave --gamma out)",
                spec.gamma.to_degrees()
            )));
        }
        if spec.lateral_balance {
            vars.push(Var::Aileron);
            bounds.push((-1.0, 1.0));
            vars.push(Var::Rudder);
            bounds.push((-1.0, 1.0));
            match (spec.manoeuvre, spec.lateral) {
                (Manoeuvre::TurnRate { .. } | Manoeuvre::TurnLoadFactor { .. }, _) => {
                    vars.push(Var::Beta);
                    bounds.push((-30f64.to_radians(), 30f64.to_radians()));
                    vars.push(Var::Phi);
                    bounds.push((-85f64.to_radians(), 85f64.to_radians()));
                }
                (Manoeuvre::Turn { rate, .. }, _) => {
                    vars.push(Var::Beta);
                    bounds.push((-30f64.to_radians(), 30f64.to_radians()));
                    if rate.is_none() {
                        vars.push(Var::TurnRate);
                        bounds.push((-1.0, 1.0));
                    }
                }
                (_, Lateral::Bank(_)) => {
                    vars.push(Var::Beta);
                    bounds.push((-30f64.to_radians(), 30f64.to_radians()));
                }
                (_, Lateral::Sideslip(_)) => {
                    vars.push(Var::Phi);
                    bounds.push((-80f64.to_radians(), 80f64.to_radians()));
                }
            }
        }
        let coordinated_at_rate = matches!(
            spec.manoeuvre,
            Manoeuvre::TurnRate { .. } | Manoeuvre::TurnLoadFactor { .. }
        );
        if coordinated_at_rate && !spec.lateral_balance {
            return Err(crate::Error::Invalid(
                "a turn at a given rate or load factor solves the bank: it needs the lateral balance".into(),
            ));
        }
        if let Manoeuvre::TurnLoadFactor { load_factor } = spec.manoeuvre
            && !(load_factor.is_finite() && load_factor >= spec.gamma.cos())
        {
            return Err(crate::Error::Invalid(format!(
                "load factor {load_factor}: a steady turn at a flight-path angle of {:.2} deg needs n >= cos(gamma) = {:.4}",
                spec.gamma.to_degrees(),
                spec.gamma.cos()
            )));
        }
        let m = ac.metrics();
        Ok(Problem {
            ctx,
            vt,
            vars,
            bounds,
            ref_len: [m.wingspan / 2.0, m.chord, m.wingspan / 2.0],
            spec,
            glide,
        })
    }

    /// Which equations are used: the six accelerations; γ unless gliding; a_y for turns.
    pub fn equations(&self) -> Vec<usize> {
        let mut eq = vec![0, 1, 2, 3, 4, 5];
        if !self.glide {
            eq.push(6);
        }
        if matches!(
            self.spec.manoeuvre,
            Manoeuvre::Turn { rate: None, .. }
                | Manoeuvre::TurnRate { .. }
                | Manoeuvre::TurnLoadFactor { .. }
        ) && self.spec.lateral_balance
        {
            eq.push(7);
        }
        eq
    }

    /// The fixed turn rate of the manoeuvre, rad/s (None when it is solved or there is none).
    pub fn fixed_turn_rate(&self) -> Option<f64> {
        match self.spec.manoeuvre {
            Manoeuvre::Turn { rate, .. } => rate,
            Manoeuvre::TurnRate { rate } => Some(rate),
            Manoeuvre::TurnLoadFactor { load_factor } => {
                let g = self
                    .ctx
                    .gravity
                    .effective(self.spec.altitude, self.vt * self.spec.gamma.cos());
                turn_rate_for_load_factor(load_factor, self.vt, self.spec.gamma, g)
            }
            _ => None,
        }
    }

    /// A first guess for the unknowns.
    pub fn initial_guess(&self, alpha: f64, throttle: f64) -> Vec<f64> {
        // A turn at a given rate starts from the classic bank, tan φ = ψ̇·V/g.
        let g = eom::gravity(self.spec.altitude);
        let phi0 = match (self.spec.manoeuvre, self.fixed_turn_rate()) {
            (Manoeuvre::TurnRate { .. } | Manoeuvre::TurnLoadFactor { .. }, Some(w)) => {
                (w * self.vt / g).atan()
            }
            _ => 0.0,
        };
        self.vars
            .iter()
            .map(|v| match v {
                Var::Alpha => alpha,
                Var::Theta => alpha + self.spec.gamma,
                Var::Throttle => throttle,
                Var::Phi => phi0,
                _ => 0.0,
            })
            .collect()
    }

    /// State and controls for a vector of unknowns.
    pub fn assemble(&self, z: &[f64]) -> (StateVec, Controls) {
        let spec = &self.spec;
        let mut alpha = 0.0;
        let mut beta = 0.0;
        let mut theta = 0.0;
        let mut turn_rate = self.fixed_turn_rate().unwrap_or(0.0);
        let mut phi = match (spec.manoeuvre, spec.lateral) {
            (Manoeuvre::Turn { bank, .. }, _) => bank,
            (Manoeuvre::TurnRate { .. } | Manoeuvre::TurnLoadFactor { .. }, _) => 0.0,
            (_, Lateral::Bank(b)) => b,
            (_, Lateral::Sideslip(_)) => 0.0,
        };
        if let (Manoeuvre::Straight | Manoeuvre::Pullup { .. }, Lateral::Sideslip(b)) =
            (spec.manoeuvre, spec.lateral)
        {
            beta = b;
        }
        let mut c = spec.controls.clone();
        for (i, v) in self.vars.iter().enumerate() {
            match v {
                Var::Alpha => alpha = z[i],
                Var::Beta => beta = z[i],
                Var::Phi => phi = z[i],
                Var::Theta => theta = z[i],
                Var::Elevator => c.elevator = z[i],
                Var::Aileron => c.aileron = z[i],
                Var::Rudder => c.rudder = z[i],
                Var::Throttle => c.set_throttles(z[i]),
                Var::TurnRate => turn_rate = z[i],
            }
        }
        for e in 0..c.throttle.len() {
            c.engine_running[e] = !spec.engines_out.contains(&e);
            if !c.engine_running[e] {
                c.throttle[e] = 0.0;
            }
        }
        let (sphi, cphi) = phi.sin_cos();
        let (sth, cth) = theta.sin_cos();
        let mut pqr = [
            -turn_rate * sth,
            turn_rate * sphi * cth,
            turn_rate * cphi * cth,
        ];
        if let Manoeuvre::Pullup { load_factor } = spec.manoeuvre {
            let g = self
                .ctx
                .gravity
                .effective(spec.altitude, self.vt * spec.gamma.cos());
            let q = (load_factor - spec.gamma.cos()) * g / self.vt;
            pqr = [0.0, q * cphi, -q * sphi];
        }
        let x = eom::state_from_wind(self.vt, alpha, beta, [phi, theta, 0.0], pqr, spec.altitude);
        (x, c)
    }

    /// All residuals (SI) at `z`, in the order of [`RESIDUALS`], and the evaluation.
    pub fn residuals_si(
        &self,
        ws: &mut crate::model::Workspace,
        z: &[f64],
    ) -> ([f64; 9], StateVec, Evaluation) {
        let (x, c) = self.assemble(z);
        let (xd, ev) = eom::derivative(self.ctx, ws, &x, &c, 0.0, 0.0, [0.0; 3]);
        let gamma = eom::flight_path_angle(&x, &xd);
        let ay = ev.force()[1] / self.ctx.body.mass;
        let r = [
            xd[idx::U],
            xd[idx::V],
            xd[idx::W],
            xd[idx::P],
            xd[idx::Q],
            xd[idx::R],
            gamma - self.spec.gamma,
            ay,
            xd[idx::PSI],
        ];
        (r, xd, ev)
    }

    /// The state of [`Problem::assemble`] on any scalar (the controls do not enter it),
    /// for the exact derivative of the state with respect to the unknowns.
    fn state_s<S: Scalar>(&self, z: &[S]) -> [S; eom::N_STATES] {
        let spec = &self.spec;
        let c = S::cst;
        let (mut alpha, mut beta, mut theta) = (c(0.0), c(0.0), c(0.0));
        let mut turn_rate = c(self.fixed_turn_rate().unwrap_or(0.0));
        let mut phi = c(match (spec.manoeuvre, spec.lateral) {
            (Manoeuvre::Turn { bank, .. }, _) => bank,
            (Manoeuvre::TurnRate { .. } | Manoeuvre::TurnLoadFactor { .. }, _) => 0.0,
            (_, Lateral::Bank(b)) => b,
            (_, Lateral::Sideslip(_)) => 0.0,
        });
        if let (Manoeuvre::Straight | Manoeuvre::Pullup { .. }, Lateral::Sideslip(b)) =
            (spec.manoeuvre, spec.lateral)
        {
            beta = c(b);
        }
        for (v, &zi) in self.vars.iter().zip(z) {
            match v {
                Var::Alpha => alpha = zi,
                Var::Beta => beta = zi,
                Var::Phi => phi = zi,
                Var::Theta => theta = zi,
                Var::TurnRate => turn_rate = zi,
                _ => {}
            }
        }
        let (sphi, cphi) = (phi.sin(), phi.cos());
        let (sth, cth) = (theta.sin(), theta.cos());
        let mut pqr = [
            -(turn_rate * sth),
            turn_rate * sphi * cth,
            turn_rate * cphi * cth,
        ];
        if let Manoeuvre::Pullup { load_factor } = spec.manoeuvre {
            let g = self
                .ctx
                .gravity
                .effective(spec.altitude, self.vt * spec.gamma.cos());
            let q = (load_factor - spec.gamma.cos()) * g / self.vt;
            pqr = [c(0.0), cphi * q, -(sphi * q)];
        }
        let mut x = [c(0.0); eom::N_STATES];
        x[idx::U] = alpha.cos() * beta.cos() * self.vt;
        x[idx::V] = beta.sin() * self.vt;
        x[idx::W] = alpha.sin() * beta.cos() * self.vt;
        x[idx::P] = pqr[0];
        x[idx::Q] = pqr[1];
        x[idx::R] = pqr[2];
        x[idx::PHI] = phi;
        x[idx::THETA] = theta;
        x[idx::H] = c(spec.altitude);
        x
    }

    /// The exact Jacobian of [`Problem::residuals_si`] at `z`, one column of nine
    /// residual derivatives per unknown: the model's exact Jacobian
    /// ([`eom::jacobian`]) chained with the exact derivative of the state with respect
    /// to the unknowns. `None` when the model gives no exact derivatives (or there are
    /// more unknowns than lanes); the solver then takes central differences.
    pub fn jacobian_exact(
        &self,
        ws: &mut crate::model::Workspace,
        z: &[f64],
    ) -> Option<Vec<[f64; 9]>> {
        self.jacobian_exact_kinked(ws, z).map(|(cols, _)| cols)
    }

    /// [`Problem::jacobian_exact`] and, per unknown, whether its column moves a
    /// [`crate::dual::lane`] along which the model met a kink exactly at `z`
    /// ([`eom::Jacobian::kinked`]): there the exact column is the mean of the one-sided
    /// derivatives (on a control's clip, half the slope inside; through a chain of
    /// clips less), and the solver takes that column by central differences instead.
    pub fn jacobian_exact_kinked(
        &self,
        ws: &mut crate::model::Workspace,
        z: &[f64],
    ) -> Option<(Vec<[f64; 9]>, Vec<bool>)> {
        self.jacobian_exact_parts(ws, z)
            .map(|(cols, kinked, _)| (cols, kinked))
    }

    /// [`Problem::jacobian_exact_kinked`] from one steady pass with a lane per unknown
    /// ([`eom::steady_directions`], at most [`crate::dual::NARROW_LANES`] unknowns): each
    /// lane carries the state's and controls' derivatives with respect to its unknown, so
    /// the pass gives the residuals' columns directly, where the model's Jacobian takes
    /// sixteen lanes and a chain. An unknown's column is kinked when its own direction met
    /// a kink at `z` (a key that moves along it; the chained Jacobian flags every unknown
    /// that moves a kinked state lane, a superset). `None` when the model has no such pass
    /// (or there are more unknowns than lanes): the caller takes
    /// [`Problem::jacobian_exact_kinked`].
    pub fn jacobian_directions(
        &self,
        ws: &mut crate::model::Workspace,
        z: &[f64],
    ) -> Option<(Vec<[f64; 9]>, Vec<bool>)> {
        use crate::dual::{NARROW_LANES, Narrow};
        if z.len() > NARROW_LANES {
            return None;
        }
        let (x, c) = self.assemble(z);
        let zd: Vec<Narrow> = z
            .iter()
            .enumerate()
            .map(|(k, &v)| Narrow::var(v, k))
            .collect();
        let mut xs = self.state_s(&zd);
        // the values the f64 evaluations see, bit for bit (the positions have no lanes)
        for (a, b) in xs.iter_mut().zip(x.iter()) {
            a.v = *b;
        }
        let lane_of = |want: fn(&Var) -> bool| {
            let mut t = Narrow::cst(0.0);
            for (k, v) in self.vars.iter().enumerate() {
                if want(v) {
                    t.d[k] = 1.0;
                }
            }
            t
        };
        let du = [
            Narrow {
                v: c.elevator,
                ..lane_of(|v| matches!(v, Var::Elevator))
            },
            Narrow {
                v: c.aileron,
                ..lane_of(|v| matches!(v, Var::Aileron))
            },
            Narrow {
                v: c.rudder,
                ..lane_of(|v| matches!(v, Var::Rudder))
            },
            lane_of(|v| matches!(v, Var::Throttle)),
        ];
        let (xd, f, kinked) = eom::steady_directions(self.ctx, ws, &xs, &c, &du)?;
        let hdot = xd[idx::H].v;
        let cols = (0..z.len())
            .map(|k| {
                let dx = xs.map(|v| v.d[k]);
                self.residual_column(&x, hdot, &dx, &xd.map(|v| v.d[k]), f[1].d[k])
            })
            .collect();
        let kinked = (0..z.len()).map(|k| kinked & (1 << k) != 0).collect();
        Some((cols, kinked))
    }

    /// [`Problem::jacobian_exact_kinked`] and the model's Jacobian it was chained from
    /// (at the state and controls of [`Problem::assemble`]).
    pub(crate) fn jacobian_exact_parts(
        &self,
        ws: &mut crate::model::Workspace,
        z: &[f64],
    ) -> Option<(Vec<[f64; 9]>, Vec<bool>, eom::Jacobian)> {
        use crate::dual::lane;
        type Dz = crate::dual::Dual<9>;
        if z.len() > 9 {
            return None;
        }
        let (x, c) = self.assemble(z);
        let j = eom::jacobian(self.ctx, ws, &x, &c)?;
        let zd: Vec<Dz> = z.iter().enumerate().map(|(k, &v)| Dz::var(v, k)).collect();
        let xs = self.state_s(&zd);
        let hdot = j.f0[idx::H];
        let mut cols = Vec::with_capacity(z.len());
        let mut kinked = Vec::with_capacity(z.len());
        // the lane of each state (x, y have none)
        let state_lane = |i: usize| match i {
            idx::U..=idx::W => Some(lane::UVW + i - idx::U),
            idx::P..=idx::R => Some(lane::PQR + i - idx::P),
            idx::PHI..=idx::PSI => Some(lane::EULER + i - idx::PHI),
            idx::H => Some(lane::H),
            _ => None,
        };
        for (k, v) in self.vars.iter().enumerate() {
            let control = match v {
                Var::Elevator => Some(0),
                Var::Aileron => Some(1),
                Var::Rudder => Some(2),
                Var::Throttle => Some(3),
                _ => None,
            };
            let dx: [f64; eom::N_STATES] = std::array::from_fn(|i| xs[i].d[k]);
            let mut lanes = control.map_or(0u32, |c| 1 << (lane::ELEVATOR + c));
            for (i, d) in dx.iter().enumerate() {
                if *d != 0.0
                    && let Some(l) = state_lane(i)
                {
                    lanes |= 1 << l;
                }
            }
            kinked.push(lanes & j.kinked != 0);
            let along = |row: &[f64; eom::N_STATES], du: &[f64; 4]| -> f64 {
                let mut s: f64 = row.iter().zip(dx.iter()).map(|(a, b)| a * b).sum();
                if let Some(c) = control {
                    s += du[c];
                }
                s
            };
            let xdot: [f64; eom::N_STATES] = std::array::from_fn(|i| along(&j.dx[i], &j.du[i]));
            let dfy = along(&j.force_dx[1], &j.force_du[1]);
            cols.push(self.residual_column(&x, hdot, &dx, &xdot, dfy));
        }
        Some((cols, kinked, j))
    }

    /// One unknown's column of SI residual derivatives at state `x` (ḣ there `hdot`),
    /// from the state's derivative `dx` and ẋ's `xdot` along it and the total body side
    /// force's `dfy` (N): [`Problem::residuals_si`]' rows (u̇ v̇ ẇ ṗ q̇ ṙ, γ, the lateral
    /// specific force, ψ̇).
    fn residual_column(
        &self,
        x: &StateVec,
        hdot: f64,
        dx: &StateVec,
        xdot: &StateVec,
        dfy: f64,
    ) -> [f64; 9] {
        let vt = (x[idx::U].powi(2) + x[idx::V].powi(2) + x[idx::W].powi(2)).sqrt();
        // γ = asin(ḣ/V): dγ = (dḣ/V − ḣ·dV/V²)/√(1 − (ḣ/V)²)
        let dvt = (x[idx::U] * dx[idx::U] + x[idx::V] * dx[idx::V] + x[idx::W] * dx[idx::W]) / vt;
        let ratio = hdot / vt;
        let dgamma = if ratio.abs() < 1.0 {
            (xdot[idx::H] / vt - hdot * dvt / (vt * vt)) / (1.0 - ratio * ratio).sqrt()
        } else {
            0.0
        };
        [
            xdot[idx::U],
            xdot[idx::V],
            xdot[idx::W],
            xdot[idx::P],
            xdot[idx::Q],
            xdot[idx::R],
            dgamma,
            dfy / self.ctx.body.mass,
            xdot[idx::PSI],
        ]
    }

    /// Scale factors that make the residuals dimensionless.
    pub fn scales(&self) -> [f64; 9] {
        let g = eom::gravity(self.spec.altitude);
        [
            1.0 / g,
            1.0 / g,
            1.0 / g,
            self.ref_len[0] / g,
            self.ref_len[1] / g,
            self.ref_len[2] / g,
            1.0,
            1.0 / g,
            self.vt / g,
        ]
    }
}

/// Trim an aircraft: build the problem and solve it (cold: from the solver's starting
/// guesses in turn).
///
/// With the exact Jacobian (the default), a start whose exact steps stall goes on with the
/// kinked columns by central differences, then with every column by differences
/// ([`solver`]): at a kink the
/// exact Jacobian's mean of the one-sided slopes can steer the iteration into a control
/// limit where the differences' wider stencil does not (the Boeing314 at 6000 ft,
/// 110 KCAS: throttle saturated with exact derivatives, trimmed with differences).
pub fn trim(ctx: &Context, spec: TrimSpec) -> crate::Result<TrimPoint> {
    let problem = Problem::new(ctx, spec)?;
    Ok(solver::solve(&problem, &solver::Options::default(), None))
}

/// Trim from a neighbour's solution (warm start, for sweeps and uncertainty samples).
/// When the neighbour kept its exact Jacobian ([`TrimPoint::exact`]) and has the same
/// unknowns, chord steps with it first (one plain evaluation a step, on to 1e-3 of the
/// tolerance); if they do not converge inside the bounds, one Levenberg–Marquardt run
/// from the neighbour's solution. Its callers retry a failed warm start cold with
/// [`trim`].
pub fn trim_from(ctx: &Context, spec: TrimSpec, start: &TrimPoint) -> crate::Result<TrimPoint> {
    let problem = Problem::new(ctx, spec)?;
    let z0: Vec<f64> = problem
        .vars
        .iter()
        .map(|v| {
            start
                .variables
                .iter()
                .find(|tv| tv.name == v.name_unit().0)
                .map(|tv| tv.value)
                .unwrap_or(0.0)
        })
        .collect();
    let chord = start.exact.as_ref().and_then(|j| j.columns_for(&problem));
    Ok(solver::solve_from(
        &problem,
        &solver::Options::default(),
        z0,
        chord,
    ))
}
