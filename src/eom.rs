//! Flat-earth six-degree-of-freedom rigid-body equations of motion.
//!
//! One function, [`derivative`], serves trim and linearisation. The state is
//! body-axis velocity, body rates, Euler angles and position (north, east,
//! altitude); see [`STATES`] for names and units. The model's forces depend on
//! α̇ and β̇, which depend on the state derivative: the equations are implicit,
//! F(ẋ, x, u) = 0. [`derivative`] takes α̇ and β̇ as arguments; trim sets them to
//! zero (ẋ = 0 there), and the linearisation solves the implicit form
//! E·δẋ = A·δx + B·δu (see `linearise`).
//!
//! Gravity is the inverse-square field g = g₀·(R/(R+h))² with the US76 Earth radius,
//! along the local vertical. The Earth's rotation and curvature are ignored
//! (their effect on a trim is of the order V²/(R·g) ≈ 0.1 %).

use crate::atmosphere;
use crate::dual::{Scalar, Tangent};
use crate::model::{AirState, Controls, Evaluation, FlightModel, SteadyLoad, Workspace};
use nalgebra::{Matrix3, Vector3};

/// Number of states.
pub const N_STATES: usize = 12;

/// State indices.
pub mod idx {
    /// Body x velocity u, m/s.
    pub const U: usize = 0;
    /// Body y velocity v, m/s.
    pub const V: usize = 1;
    /// Body z velocity w, m/s.
    pub const W: usize = 2;
    /// Roll rate p, rad/s.
    pub const P: usize = 3;
    /// Pitch rate q, rad/s.
    pub const Q: usize = 4;
    /// Yaw rate r, rad/s.
    pub const R: usize = 5;
    /// Bank angle φ, rad.
    pub const PHI: usize = 6;
    /// Pitch attitude θ, rad.
    pub const THETA: usize = 7;
    /// Heading ψ, rad.
    pub const PSI: usize = 8;
    /// North position, m.
    pub const XN: usize = 9;
    /// East position, m.
    pub const YE: usize = 10;
    /// Altitude (geometric, above sea level), m.
    pub const H: usize = 11;
}

/// State names and units, in index order.
pub const STATES: [(&str, &str); N_STATES] = [
    ("u", "m/s"),
    ("v", "m/s"),
    ("w", "m/s"),
    ("p", "rad/s"),
    ("q", "rad/s"),
    ("r", "rad/s"),
    ("phi", "rad"),
    ("theta", "rad"),
    ("psi", "rad"),
    ("x_north", "m"),
    ("y_east", "m"),
    ("h", "m"),
];

/// A state vector.
pub type StateVec = [f64; N_STATES];

/// Gravity at a geometric altitude, m/s².
pub fn gravity(h: f64) -> f64 {
    let r = atmosphere::EARTH_RADIUS;
    atmosphere::G0 * (r / (r + h)).powi(2)
}

/// The gravity model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum Gravity {
    /// Flat Earth: g = g₀·(R/(R+h))², US76 radius, along the local vertical.
    #[default]
    Standard,
    /// What JSBSim's round, rotating Earth gives a flight heading north at the equator
    /// (its default position): J2 gravitation at the WGS84 equatorial radius, less the
    /// centrifugal acceleration of the Earth's rotation. (JSBSim's trim holds the body
    /// rates at zero, so its flight path is straight, not curved with the Earth: no V²/r.)
    /// Used for the cross-checks against JSBSim's trims and linearisations.
    JsbsimEquator,
}

/// WGS84 equatorial radius, m.
pub const WGS84_A: f64 = 6_378_137.0;
/// Earth's gravitational parameter GM, m³/s² (JSBSim: 14.0764417572e15 ft³/s²).
pub const GM: f64 = 14.076_441_757_2e15 * 0.3048 * 0.3048 * 0.3048;
/// Earth's J2 (JSBSim FGInertia).
pub const J2: f64 = 1.082_629_82e-3;
/// Earth's rotation rate, rad/s (JSBSim FGInertia).
pub const OMEGA_EARTH: f64 = 7.292_115e-5;

impl Gravity {
    /// Effective gravity (m/s², along the local vertical) at altitude `h` with horizontal
    /// ground speed `v_h` (no model uses `v_h` yet; it is there for a curved-Earth model).
    pub fn effective(self, h: f64, _v_h: f64) -> f64 {
        match self {
            Gravity::Standard => gravity(h),
            Gravity::JsbsimEquator => {
                let r = WGS84_A + h;
                GM / (r * r) * (1.0 + 1.5 * J2 * (WGS84_A / r).powi(2))
                    - OMEGA_EARTH * OMEGA_EARTH * r
            }
        }
    }
}

/// Precomputed mass data for the equations of motion.
#[derive(Debug, Clone)]
pub struct RigidBody {
    /// Mass, kg.
    pub mass: f64,
    /// Inertia tensor, kg·m².
    pub inertia: Matrix3<f64>,
    /// Its inverse.
    pub inertia_inv: Matrix3<f64>,
}

impl RigidBody {
    /// From the aircraft's mass properties.
    pub fn of(model: &dyn FlightModel) -> crate::Result<RigidBody> {
        let mp = model.mass();
        let i = Matrix3::from_fn(|r, c| mp.inertia[r][c]);
        let inv = i.try_inverse().ok_or_else(|| {
            crate::Error::numerical(
                crate::error::NumericalKind::SingularInertia,
                format!("{}: the inertia tensor is singular", model.source()),
            )
        })?;
        if mp.mass.is_nan() || mp.mass <= 0.0 {
            return Err(crate::Error::numerical(
                crate::error::NumericalKind::NonPositiveMass,
                format!(
                    "{}: the mass is not positive ({} kg)",
                    model.source(),
                    mp.mass
                ),
            ));
        }
        Ok(RigidBody {
            mass: mp.mass,
            inertia: i,
            inertia_inv: inv,
        })
    }
}

/// How the trim and the linearisation take the Jacobian of ẋ = f(x, u).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JacobianMethod {
    /// Exact first derivatives from one evaluation on dual numbers ([`jacobian`]),
    /// where the model provides them ([`FlightModel::evaluate_dual`]); finite
    /// differences otherwise.
    #[default]
    Exact,
    /// Finite differences: the trim's central differences and the linearisation's
    /// Richardson stencil with its error estimate (`fd`).
    FiniteDifference,
}

/// Which dynamic FCS elements (the filters of [`FlightModel::fcs_states`]) the
/// linearisation makes states of the linear model. Trim holds every filter at its steady
/// state whatever this says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FcsDynamics {
    /// None: every filter at its DC gain, folded into the rigid-body matrices
    /// (as JSBSim's FGLinearization does).
    Off,
    /// Every filter.
    On,
    /// The filters on a path from the aircraft back to it: a filter is kept when its
    /// state reaches the rigid-body derivatives (a nonzero Jacobian entry, directly or
    /// through other kept filters) and its input is driven by the rigid-body states or
    /// the controls (likewise). A disengaged autopilot's filters, whose output a switch
    /// cuts off or whose input is constant, add no roots; the others are held at DC.
    #[default]
    Auto,
}

/// Everything [`derivative`] needs besides the state.
#[derive(Clone)]
pub struct Context<'a> {
    /// The model.
    pub model: &'a dyn FlightModel,
    /// Mass data.
    pub body: RigidBody,
    /// Gravity model.
    pub gravity: Gravity,
    /// How trim and linearisation take derivatives.
    pub jacobian: JacobianMethod,
    /// Which FCS filters the linearisation makes states.
    pub fcs: FcsDynamics,
}

impl<'a> Context<'a> {
    /// A context for a model (a loaded [`crate::model::Aircraft`] or any other
    /// [`FlightModel`]).
    pub fn new(model: &'a dyn FlightModel) -> crate::Result<Self> {
        Ok(Context {
            model,
            body: RigidBody::of(model)?,
            gravity: Gravity::Standard,
            jacobian: JacobianMethod::default(),
            fcs: FcsDynamics::default(),
        })
    }
}

/// The air-relative state for the model at `x` with a gust (body axes, m/s).
pub fn air_state(x: &StateVec, gust_body: [f64; 3], alpha_dot: f64, beta_dot: f64) -> AirState {
    AirState {
        altitude: x[idx::H],
        uvw: [
            x[idx::U] - gust_body[0],
            x[idx::V] - gust_body[1],
            x[idx::W] - gust_body[2],
        ],
        pqr: [x[idx::P], x[idx::Q], x[idx::R]],
        alpha_dot,
        beta_dot,
        euler: [x[idx::PHI], x[idx::THETA], x[idx::PSI]],
        air: atmosphere::isa(x[idx::H]),
    }
}

/// The state derivative ẋ = f(x, u; α̇, β̇, gust) and the model evaluation.
pub fn derivative(
    ctx: &Context,
    ws: &mut Workspace,
    x: &StateVec,
    u: &Controls,
    alpha_dot: f64,
    beta_dot: f64,
    gust_body: [f64; 3],
) -> (StateVec, Evaluation) {
    let s = air_state(x, gust_body, alpha_dot, beta_dot);
    put_steady_load(ctx, ws, x, Tangent::cst);
    let ev = ctx.model.evaluate(ws, &s, u);
    (
        rigid_body(&ctx.body, ctx.gravity, x, ev.force(), ev.moment()),
        ev,
    )
}

/// The force and moment (body axes, about the CG; N and N·m) under which the
/// rigid-body equations ([`rigid_body_s`]) hold state `x` steady: u̇ = v̇ = ẇ = 0 and
/// ṗ = q̇ = ṙ = 0. What a trimmed model's forces are, and what [`Workspace::steady`]
/// evaluations feed an FCS that reads accelerations.
pub fn steady_load_s<S: Scalar>(
    body: &RigidBody,
    gravity: Gravity,
    x: &[S; N_STATES],
) -> ([S; 3], [S; 3]) {
    let (u, v, w) = (x[idx::U], x[idx::V], x[idx::W]);
    let (p, q, r) = (x[idx::P], x[idx::Q], x[idx::R]);
    let (sphi, cphi) = (x[idx::PHI].sin(), x[idx::PHI].cos());
    let (sth, cth) = (x[idx::THETA].sin(), x[idx::THETA].cos());
    let m = body.mass;
    let g = gravity_s(gravity, x[idx::H]);
    let force = [
        (q * w - r * v + g * sth) * m,
        (r * u - p * w - g * sphi * cth) * m,
        (p * v - q * u - g * cphi * cth) * m,
    ];
    (force, omega_cross_j_omega(body, [p, q, r]))
}

/// ω × (J ω) of body rates `om` (the gyroscopic term of Euler's equations), N·m.
fn omega_cross_j_omega<S: Scalar>(body: &RigidBody, om: [S; 3]) -> [S; 3] {
    let ii = |i: usize, j: usize| body.inertia[(i, j)];
    let h: [S; 3] = std::array::from_fn(|i| om[0] * ii(i, 0) + om[1] * ii(i, 1) + om[2] * ii(i, 2));
    [
        om[1] * h[2] - om[2] * h[1],
        om[2] * h[0] - om[0] * h[2],
        om[0] * h[1] - om[1] * h[0],
    ]
}

/// Set the workspace's [`SteadyLoad`] at state `x` for the next evaluation of a model that
/// reads it ([`FlightModel::steady_evaluations`]); `tangent` lifts a state scalar to a
/// [`Tangent`] (constant for an `f64` evaluation).
fn put_steady_load<S: Scalar>(
    ctx: &Context,
    ws: &mut Workspace,
    x: &[S; N_STATES],
    tangent: impl Fn(S) -> Tangent,
) {
    if ctx.model.steady_evaluations() {
        let (force, moment) = steady_load_s(&ctx.body, ctx.gravity, x);
        ws.steady_load = Some(SteadyLoad {
            force: force.map(&tangent),
            moment: moment.map(&tangent),
        });
    }
}

/// The rigid-body state derivative under applied force and moment (body axes, about the CG).
pub fn rigid_body(
    body: &RigidBody,
    gravity: Gravity,
    x: &StateVec,
    force: [f64; 3],
    moment: [f64; 3],
) -> StateVec {
    let (u, v, w) = (x[idx::U], x[idx::V], x[idx::W]);
    let (p, q, r) = (x[idx::P], x[idx::Q], x[idx::R]);
    let (sphi, cphi) = x[idx::PHI].sin_cos();
    let (sth, cth) = x[idx::THETA].sin_cos();
    let (spsi, cpsi) = x[idx::PSI].sin_cos();
    let m = body.mass;
    // Body to NED: transpose of the 3-2-1 direction cosine matrix.
    let vn = u * cth * cpsi
        + v * (sphi * sth * cpsi - cphi * spsi)
        + w * (cphi * sth * cpsi + sphi * spsi);
    let ve = u * cth * spsi
        + v * (sphi * sth * spsi + cphi * cpsi)
        + w * (cphi * sth * spsi - sphi * cpsi);
    let vd = -u * sth + v * sphi * cth + w * cphi * cth;
    let g = gravity.effective(x[idx::H], vn.hypot(ve));

    let udot = r * v - q * w - g * sth + force[0] / m;
    let vdot = p * w - r * u + g * sphi * cth + force[1] / m;
    let wdot = q * u - p * v + g * cphi * cth + force[2] / m;

    let omega = Vector3::new(p, q, r);
    let h = body.inertia * omega;
    let mom = Vector3::new(moment[0], moment[1], moment[2]);
    let omega_dot = body.inertia_inv * (mom - omega.cross(&h));

    let phidot = p + sth / cth * (q * sphi + r * cphi);
    let thetadot = q * cphi - r * sphi;
    let psidot = (q * sphi + r * cphi) / cth;

    [
        udot,
        vdot,
        wdot,
        omega_dot[0],
        omega_dot[1],
        omega_dot[2],
        phidot,
        thetadot,
        psidot,
        vn,
        ve,
        -vd,
    ]
}

/// Gravity at altitude `h` on any scalar ([`Gravity::effective`] with its derivative).
fn gravity_s<S: Scalar>(g: Gravity, h: S) -> S {
    match g {
        Gravity::Standard => {
            let r = atmosphere::EARTH_RADIUS;
            (S::cst(r) / (h + r)).powi(2) * atmosphere::G0
        }
        Gravity::JsbsimEquator => {
            let r = h + WGS84_A;
            let r2 = r * r;
            S::cst(GM) / r2 * ((S::cst(WGS84_A) / r).powi(2) * (1.5 * J2) + 1.0)
                - r * (OMEGA_EARTH * OMEGA_EARTH)
        }
    }
}

/// [`rigid_body`] on any scalar (the same equations; used for the exact Jacobian).
pub fn rigid_body_s<S: Scalar>(
    body: &RigidBody,
    gravity: Gravity,
    x: &[S; N_STATES],
    force: [S; 3],
    moment: [S; 3],
) -> [S; N_STATES] {
    let (u, v, w) = (x[idx::U], x[idx::V], x[idx::W]);
    let (p, q, r) = (x[idx::P], x[idx::Q], x[idx::R]);
    let (sphi, cphi) = (x[idx::PHI].sin(), x[idx::PHI].cos());
    let (sth, cth) = (x[idx::THETA].sin(), x[idx::THETA].cos());
    let (spsi, cpsi) = (x[idx::PSI].sin(), x[idx::PSI].cos());
    let m = body.mass;
    let vn = u * cth * cpsi
        + v * (sphi * sth * cpsi - cphi * spsi)
        + w * (cphi * sth * cpsi + sphi * spsi);
    let ve = u * cth * spsi
        + v * (sphi * sth * spsi + cphi * cpsi)
        + w * (cphi * sth * spsi - sphi * cpsi);
    let vd = -(u * sth) + v * sphi * cth + w * cphi * cth;
    let g = gravity_s(gravity, x[idx::H]);
    let udot = r * v - q * w - g * sth + force[0] / m;
    let vdot = p * w - r * u + g * sphi * cth + force[1] / m;
    let wdot = q * u - p * v + g * cphi * cth + force[2] / m;
    let c = omega_cross_j_omega(body, [p, q, r]);
    let rhs: [S; 3] = std::array::from_fn(|i| moment[i] - c[i]);
    let inv = |i: usize, j: usize| body.inertia_inv[(i, j)];
    let od: [S; 3] =
        std::array::from_fn(|i| rhs[0] * inv(i, 0) + rhs[1] * inv(i, 1) + rhs[2] * inv(i, 2));
    let phidot = p + sth / cth * (q * sphi + r * cphi);
    let thetadot = q * cphi - r * sphi;
    let psidot = (q * sphi + r * cphi) / cth;
    [
        udot, vdot, wdot, od[0], od[1], od[2], phidot, thetadot, psidot, vn, ve, -vd,
    ]
}

/// The exact first derivatives of ẋ = f(x, u; α̇, β̇, gust) at a point (no gust,
/// α̇ = β̇ = 0), from one evaluation on dual numbers ([`jacobian`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobian {
    /// ẋ at the point (the dual evaluation's values).
    pub f0: StateVec,
    /// ∂ẋᵢ/∂xⱼ, `dx[i][j]` (the positions x, y have no effect: zero columns).
    pub dx: [[f64; N_STATES]; N_STATES],
    /// ∂ẋᵢ/∂uⱼ for the elevator, aileron, rudder and common throttle commands.
    pub du: [[f64; 4]; N_STATES],
    /// ∂ẋᵢ/∂gustⱼ for a body-axis wind (u, v, w), m/s.
    pub dgust: [[f64; 3]; N_STATES],
    /// ∂ẋ/∂α̇.
    pub d_alpha_dot: StateVec,
    /// ∂ẋ/∂β̇.
    pub d_beta_dot: StateVec,
    /// ∂Fᵢ/∂xⱼ of the total (aerodynamic and propulsive) body force, N per state unit.
    pub force_dx: [[f64; N_STATES]; 3],
    /// ∂Fᵢ/∂uⱼ for the four controls of [`Jacobian::du`].
    pub force_du: [[f64; 4]; 3],
    /// ∂/∂xⱼ of the aerodynamic body force (rows 0-2, N per state unit) and moment about
    /// the CG (rows 3-5, N·m per state unit): [`crate::model::Evaluation::aero_force`]
    /// and [`crate::model::Evaluation::aero_moment`] (what the static checks and n/α
    /// differentiate, [`Jacobian::aero_wind_slopes`]).
    pub aero_dx: [[f64; N_STATES]; 6],
    /// The [`crate::dual::lane`]s along which the model met a kink or a jump exactly at
    /// the point (bit i for lane i; [`crate::dual::take_kinks`]): their derivatives are
    /// the mean of the one-sided ones, which a composition of kinks (sign(β)·f(|β|)) can
    /// get wrong; the linearisation takes finite differences for those columns.
    pub kinked: u32,
    /// The tangents of the keys behind [`Jacobian::kinked`]: a direction along which
    /// none of them moves is differentiable there ([`Jacobian::aero_wind_slopes`]).
    pub kink_keys: crate::dual::KinkKeys,
}

impl Jacobian {
    /// The derivatives of the aerodynamic force and moment ([`Jacobian::aero_dx`], the
    /// same six rows) with respect to the angle of attack and to the sideslip (rad) at
    /// constant true airspeed, the Euler angles, rates and altitude held, at the state
    /// `x` the Jacobian was taken at: along ∂(u, v, w)/∂α = (−w, 0, u) and
    /// ∂(u, v, w)/∂β = (−u·v, u² + w², −w·v)/√(u² + w²). Each is `None` where a key that
    /// met a kink or a jump exactly there moves along the direction
    /// ([`Jacobian::kink_keys`]; in symmetric flight most models' |β| kinks at β = 0, on
    /// the β direction; a Mach breakpoint moves along neither): the callers then take
    /// central differences, whose stencil straddles it.
    pub fn aero_wind_slopes(&self, x: &StateVec) -> (Option<[f64; 6]>, Option<[f64; 6]>) {
        use crate::dual::lane;
        let (u, v, w) = (x[idx::U], x[idx::V], x[idx::W]);
        let uw = (u * u + w * w).sqrt();
        if uw <= 0.0 || !uw.is_finite() {
            return (None, None);
        }
        let along = |d: [f64; 3]| -> Option<[f64; 6]> {
            let mut lanes = [0.0; crate::dual::LANES];
            lanes[lane::UVW..lane::UVW + 3].copy_from_slice(&d);
            if self.kink_keys.moves_along(&lanes) {
                return None;
            }
            let s: [f64; 6] = std::array::from_fn(|a| {
                let r = &self.aero_dx[a];
                r[idx::U] * d[0] + r[idx::V] * d[1] + r[idx::W] * d[2]
            });
            s.iter().all(|v| v.is_finite()).then_some(s)
        };
        (along([-w, 0.0, u]), along([-u * v / uw, uw, -w * v / uw]))
    }
}

/// A direction in which [`one_sided_derivatives`] differentiates ẋ: a change of the
/// state, of α̇, β̇ and of the controls (the gust held).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Direction {
    /// The state's change (per unit of the direction).
    pub dx: StateVec,
    /// α̇'s change, rad/s.
    pub alpha_dot: f64,
    /// β̇'s change, rad/s.
    pub beta_dot: f64,
    /// The elevator, aileron, rudder and common throttle commands' changes (norm).
    pub du: [f64; 4],
}

/// The most directions one [`one_sided_derivatives`] call takes (a lane each).
pub const MAX_DIRECTIONS: usize = crate::dual::LANES;

/// What [`one_sided_derivatives`] gives, one entry per direction.
#[derive(Debug, Clone, PartialEq)]
pub struct OneSidedDerivatives {
    /// f′(x; d) of ẋ.
    pub xdot: Vec<StateVec>,
    /// The same derivatives of the aerodynamic body force (0-2, N) and moment about the
    /// CG (3-5, N·m): [`crate::model::Evaluation::aero_force`] and
    /// [`crate::model::Evaluation::aero_moment`].
    pub aero: Vec<[f64; 6]>,
    /// The directions (bit i for direction i) that met a jump exactly at the point:
    /// they have no such derivative.
    pub jumps: u32,
}

/// The one-sided directional derivatives f′(x; d) of ẋ = f(x, u; α̇, β̇) at `x`, `u` (no
/// gust, α̇ = β̇ = 0) along each of `dirs` (changes of the state, α̇, β̇ and controls; at
/// most [`MAX_DIRECTIONS`]), exact through kinks: one dual-number evaluation with a lane
/// per direction, each lane taking at every kink the branch its direction moves into ([`crate::dual::OneSided`]). For a direction
/// d and its opposite −d, (f′(x; d) − f′(x; −d))/2 is the limit of central differences
/// along d. Also those of the aerodynamic force and moment, and the directions that met
/// a jump exactly at the point, which have no such derivative
/// ([`crate::dual::take_jumps`]). `None` if the model gives no exact derivatives or
/// `dirs` is too long.
pub fn one_sided_derivatives(
    ctx: &Context,
    ws: &mut Workspace,
    x: &StateVec,
    u: &Controls,
    dirs: &[Direction],
) -> Option<OneSidedDerivatives> {
    if dirs.len() > MAX_DIRECTIONS {
        return None;
    }
    let lanes = |v: f64, of: &dyn Fn(&Direction) -> f64| {
        let mut t = Tangent::cst(v);
        for (l, d) in dirs.iter().enumerate() {
            t.d[l] = of(d);
        }
        t
    };
    let xs: [Tangent; N_STATES] = std::array::from_fn(|k| lanes(x[k], &|d| d.dx[k]));
    let s = air_state_s(
        &xs,
        lanes(0.0, &|d| d.alpha_dot),
        lanes(0.0, &|d| d.beta_dot),
    );
    put_steady_load(ctx, ws, &xs, |t| t);
    ws.control_tangents = Some(std::array::from_fn(|i| lanes(0.0, &|d| d.du[i])));
    // this evaluation's kinks are its own business: the record is left as it was
    let kinks_before = crate::dual::take_kinks();
    crate::dual::take_jumps();
    let ev = {
        let _one_sided = crate::dual::OneSided::on();
        ctx.model.evaluate_dual(ws, &s, u)
    };
    ws.control_tangents = None;
    let jumps = crate::dual::take_jumps() & (((1u64 << dirs.len()) - 1) as u32);
    crate::dual::take_kinks();
    crate::dual::restore_kinks(kinks_before);
    let ev = ev?;
    let xd = rigid_body_s(&ctx.body, ctx.gravity, &xs, ev.force(), ev.moment());
    let xdot = (0..dirs.len())
        .map(|l| std::array::from_fn(|i| xd[i].d[l]))
        .collect();
    let fm = |i: usize| {
        if i < 3 {
            ev.aero_force[i]
        } else {
            ev.aero_moment[i - 3]
        }
    };
    let aero = (0..dirs.len())
        .map(|l| std::array::from_fn(|i| fm(i).d[l]))
        .collect();
    Some(OneSidedDerivatives { xdot, aero, jumps })
}

/// The air state of state `xs` (no gust, no wind) with α̇ and β̇ given, the atmosphere
/// at its altitude with the altitude's tangent ([`atmosphere::isa_s`]).
fn air_state_s<S: Scalar>(xs: &[S; N_STATES], alpha_dot: S, beta_dot: S) -> AirState<S> {
    AirState {
        altitude: xs[idx::H],
        uvw: [xs[idx::U], xs[idx::V], xs[idx::W]],
        pqr: [xs[idx::P], xs[idx::Q], xs[idx::R]],
        alpha_dot,
        beta_dot,
        euler: [xs[idx::PHI], xs[idx::THETA], xs[idx::PSI]],
        air: atmosphere::isa_s(xs[idx::H]),
    }
}

/// ẋ at a state and controls whose tangents are the caller's directions (one lane each of
/// [`crate::dual::Narrow`]: `xs` the state's, `du` the elevator, aileron, rudder and
/// common throttle commands', their values `u`'s), no gust, α̇ = β̇ = 0, in one steady
/// pass of the model ([`FlightModel::evaluate_narrow`], the load that holds `xs` steady
/// fed to an FCS that reads accelerations): ẋ with its directional derivatives, the
/// total body force (N), and the directions (bit i for lane i) that met a kink or a jump
/// exactly at the point (the thread's kink record is left as it was). `None` when the
/// model has no such pass (the caller takes [`jacobian`]).
pub fn steady_directions(
    ctx: &Context,
    ws: &mut Workspace,
    xs: &[crate::dual::Narrow; N_STATES],
    u: &Controls,
    du: &[crate::dual::Narrow; 4],
) -> Option<(
    [crate::dual::Narrow; N_STATES],
    [crate::dual::Narrow; 3],
    u32,
)> {
    use crate::dual::Narrow;
    let s = air_state_s(xs, Narrow::cst(0.0), Narrow::cst(0.0));
    let load = steady_load_s(&ctx.body, ctx.gravity, xs);
    let before = crate::dual::take_record();
    let ev = ctx.model.evaluate_narrow(ws, &s, u, du, &load);
    let kinked = crate::dual::take_kinks();
    crate::dual::take_jumps();
    crate::dual::merge_record(before);
    let ev = ev?;
    let (f, m) = (ev.force(), ev.moment());
    Some((rigid_body_s(&ctx.body, ctx.gravity, xs, f, m), f, kinked))
}

/// The exact Jacobian of ẋ at state `x` and controls `u` (no gust, α̇ = β̇ = 0): one
/// evaluation of the model on dual numbers ([`crate::dual::Tangent`], one lane per
/// air-state scalar and control), the atmosphere's altitude derivative
/// ([`atmosphere::isa_s`]) and the rigid-body equations ([`rigid_body_s`]). `None` if
/// the model gives no exact derivatives ([`FlightModel::evaluate_dual`]); the caller
/// then takes finite differences.
pub fn jacobian(ctx: &Context, ws: &mut Workspace, x: &StateVec, u: &Controls) -> Option<Jacobian> {
    use crate::dual::{Tangent, lane};
    let var = |k: usize, l: usize| Tangent::var(x[k], l);
    let altitude = var(idx::H, lane::H);
    let s = AirState {
        altitude,
        uvw: [
            var(idx::U, lane::UVW),
            var(idx::V, lane::UVW + 1),
            var(idx::W, lane::UVW + 2),
        ],
        pqr: [
            var(idx::P, lane::PQR),
            var(idx::Q, lane::PQR + 1),
            var(idx::R, lane::PQR + 2),
        ],
        alpha_dot: Tangent::var(0.0, lane::ALPHA_DOT),
        beta_dot: Tangent::var(0.0, lane::BETA_DOT),
        euler: [
            var(idx::PHI, lane::EULER),
            var(idx::THETA, lane::EULER + 1),
            var(idx::PSI, lane::EULER + 2),
        ],
        air: atmosphere::isa_s(altitude),
    };
    let mut xs = x.map(Tangent::cst);
    for (k, l) in [
        (idx::U, lane::UVW),
        (idx::V, lane::UVW + 1),
        (idx::W, lane::UVW + 2),
        (idx::P, lane::PQR),
        (idx::Q, lane::PQR + 1),
        (idx::R, lane::PQR + 2),
        (idx::PHI, lane::EULER),
        (idx::THETA, lane::EULER + 1),
        (idx::PSI, lane::EULER + 2),
        (idx::H, lane::H),
    ] {
        xs[k] = var(k, l);
    }
    put_steady_load(ctx, ws, &xs, |t| t);
    crate::dual::take_kinks();
    let ev = ctx.model.evaluate_dual(ws, &s, u)?;
    let kink_keys = crate::dual::take_kink_keys();
    let kinked = crate::dual::take_kinks();
    let (f, m) = (ev.force(), ev.moment());
    let xd = rigid_body_s(&ctx.body, ctx.gravity, &xs, f, m);
    let state_lane = |j: usize| match j {
        idx::U | idx::V | idx::W => Some(lane::UVW + j - idx::U),
        idx::P | idx::Q | idx::R => Some(lane::PQR + j - idx::P),
        idx::PHI | idx::THETA | idx::PSI => Some(lane::EULER + j - idx::PHI),
        idx::H => Some(lane::H),
        _ => None,
    };
    let mut jac = Jacobian {
        f0: xd.map(|v| v.v),
        dx: [[0.0; N_STATES]; N_STATES],
        du: [[0.0; 4]; N_STATES],
        dgust: [[0.0; 3]; N_STATES],
        d_alpha_dot: xd.map(|v| v.d[lane::ALPHA_DOT]),
        d_beta_dot: xd.map(|v| v.d[lane::BETA_DOT]),
        force_dx: [[0.0; N_STATES]; 3],
        force_du: [[0.0; 4]; 3],
        aero_dx: [[0.0; N_STATES]; 6],
        kinked,
        kink_keys,
    };
    for (a, fa) in ev
        .aero_force
        .iter()
        .chain(ev.aero_moment.iter())
        .enumerate()
    {
        for j in 0..N_STATES {
            if let Some(l) = state_lane(j) {
                jac.aero_dx[a][j] = fa.d[l];
            }
        }
    }
    for (a, fa) in f.iter().enumerate() {
        for j in 0..N_STATES {
            if let Some(l) = state_lane(j) {
                jac.force_dx[a][j] = fa.d[l];
            }
        }
        for (k, l) in [lane::ELEVATOR, lane::AILERON, lane::RUDDER, lane::THROTTLE]
            .into_iter()
            .enumerate()
        {
            jac.force_du[a][k] = fa.d[l];
        }
    }
    for (i, xi) in xd.iter().enumerate() {
        for j in 0..N_STATES {
            if let Some(l) = state_lane(j) {
                jac.dx[i][j] = xi.d[l];
            }
        }
        for (k, l) in [lane::ELEVATOR, lane::AILERON, lane::RUDDER, lane::THROTTLE]
            .into_iter()
            .enumerate()
        {
            jac.du[i][k] = xi.d[l];
        }
    }
    // a gust g lowers the air-relative velocity: ∂ẋ/∂g = −(∂ẋ/∂F·∂F/∂v_air + ∂ẋ/∂M·∂M/∂v_air),
    // with ẋ linear in F (u̇ v̇ ẇ = F/m) and M (ω̇ = I⁻¹M)
    for j in 0..3 {
        let l = lane::UVW + j;
        let df: [f64; 3] = std::array::from_fn(|a| f[a].d[l]);
        let dm: [f64; 3] = std::array::from_fn(|a| m[a].d[l]);
        for a in 0..3 {
            jac.dgust[idx::U + a][j] = -df[a] / ctx.body.mass;
            let inv = &ctx.body.inertia_inv;
            jac.dgust[idx::P + a][j] =
                -(inv[(a, 0)] * dm[0] + inv[(a, 1)] * dm[1] + inv[(a, 2)] * dm[2]);
        }
    }
    Some(jac)
}

/// The exact first derivatives of the dynamic FCS states' rates ż = g(x, z, u; α̇, β̇,
/// gust) and of ẋ along z, at a point with the states on ([`jacobian_fcs`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FcsJacobian {
    /// ż at the point.
    pub rate0: Vec<f64>,
    /// ∂żᵢ/∂xⱼ.
    pub rate_dx: Vec<[f64; N_STATES]>,
    /// ∂żᵢ/∂uⱼ for the controls of [`Jacobian::du`].
    pub rate_du: Vec<[f64; 4]>,
    /// ∂żᵢ/∂gustⱼ.
    pub rate_dgust: Vec<[f64; 3]>,
    /// ∂żᵢ/∂α̇.
    pub rate_d_alpha_dot: Vec<f64>,
    /// ∂żᵢ/∂β̇.
    pub rate_d_beta_dot: Vec<f64>,
    /// ∂ẋ/∂z_k, one state vector per FCS state k.
    pub dx_dz: Vec<StateVec>,
    /// ∂żᵢ/∂z_k, `rate_dz[i][k]`.
    pub rate_dz: Vec<Vec<f64>>,
    /// The FCS states along which the model met a kink or jump exactly at the point
    /// (their columns are not differentiable there).
    pub kinked_z: Vec<usize>,
}

/// [`jacobian`] with the model's dynamic FCS states on at the values `z` (the
/// [`FlightModel::fcs_states`]): the rigid-body Jacobian at fixed z, and the rates'
/// derivatives, from one dual evaluation with the air-state and control lanes and one
/// per [`crate::dual::LANES`] FCS states with the lanes on them. The workspace's FCS
/// settings are restored. `None` as [`jacobian`].
pub fn jacobian_fcs(
    ctx: &Context,
    ws: &mut Workspace,
    x: &StateVec,
    u: &Controls,
    z: &[f64],
) -> Option<(Jacobian, FcsJacobian)> {
    use crate::dual::{LANES, Tangent, lane};
    let nf = z.len();
    let saved = (ws.fcs_on, std::mem::take(&mut ws.fcs_states), ws.fcs_seed);
    ws.fcs_on = true;
    ws.fcs_states.extend_from_slice(z);
    ws.fcs_seed = None;
    let out = (|| {
        let j = jacobian(ctx, ws, x, u)?;
        let mut r = vec![Tangent::cst(0.0); nf];
        ctx.model.fcs_rates_dual(ws, &mut r);
        let state_lane = |k: usize| match k {
            idx::U | idx::V | idx::W => Some(lane::UVW + k - idx::U),
            idx::P | idx::Q | idx::R => Some(lane::PQR + k - idx::P),
            idx::PHI | idx::THETA | idx::PSI => Some(lane::EULER + k - idx::PHI),
            idx::H => Some(lane::H),
            _ => None,
        };
        let mut fj = FcsJacobian {
            rate0: r.iter().map(|t| t.v).collect(),
            rate_dx: r
                .iter()
                .map(|t| std::array::from_fn(|k| state_lane(k).map(|l| t.d[l]).unwrap_or(0.0)))
                .collect(),
            rate_du: r
                .iter()
                .map(|t| {
                    [lane::ELEVATOR, lane::AILERON, lane::RUDDER, lane::THROTTLE].map(|l| t.d[l])
                })
                .collect(),
            rate_dgust: r
                .iter()
                .map(|t| std::array::from_fn(|k| -t.d[lane::UVW + k]))
                .collect(),
            rate_d_alpha_dot: r.iter().map(|t| t.d[lane::ALPHA_DOT]).collect(),
            rate_d_beta_dot: r.iter().map(|t| t.d[lane::BETA_DOT]).collect(),
            dx_dz: vec![[0.0; N_STATES]; nf],
            rate_dz: vec![vec![0.0; nf]; nf],
            kinked_z: Vec::new(),
        };
        // the FCS states' lanes, LANES at a time, at a constant air state
        let altitude = Tangent::cst(x[idx::H]);
        let s = AirState {
            altitude,
            uvw: [x[idx::U], x[idx::V], x[idx::W]].map(Tangent::cst),
            pqr: [x[idx::P], x[idx::Q], x[idx::R]].map(Tangent::cst),
            alpha_dot: Tangent::cst(0.0),
            beta_dot: Tangent::cst(0.0),
            euler: [x[idx::PHI], x[idx::THETA], x[idx::PSI]].map(Tangent::cst),
            air: atmosphere::isa_s(altitude),
        };
        let xs = x.map(Tangent::cst);
        for first in (0..nf).step_by(LANES) {
            ws.fcs_seed = Some(first);
            crate::dual::take_kinks();
            let ev = ctx.model.evaluate_dual(ws, &s, u)?;
            let kinks = crate::dual::take_kinks();
            ctx.model.fcs_rates_dual(ws, &mut r);
            let xd = rigid_body_s(&ctx.body, ctx.gravity, &xs, ev.force(), ev.moment());
            for l in 0..LANES.min(nf - first) {
                let k = first + l;
                if kinks & (1 << l) != 0 {
                    fj.kinked_z.push(k);
                }
                fj.dx_dz[k] = xd.map(|v| v.d[l]);
                for (i, ri) in r.iter().enumerate() {
                    fj.rate_dz[i][k] = ri.d[l];
                }
            }
        }
        Some((j, fj))
    })();
    ws.fcs_on = saved.0;
    ws.fcs_states = saved.1;
    ws.fcs_seed = saved.2;
    out
}

/// α̇ and β̇ from the body accelerations (u̇, v̇, ẇ) at velocity (u, v, w).
pub fn alpha_beta_dot(uvw: [f64; 3], uvw_dot: [f64; 3]) -> (f64, f64) {
    let [u, v, w] = uvw;
    let [ud, vd, wd] = uvw_dot;
    let uw2 = u * u + w * w;
    let vt2 = uw2 + v * v;
    let vt = vt2.sqrt();
    let alpha_dot = (u * wd - w * ud) / uw2;
    let vtdot = (u * ud + v * vd + w * wd) / vt;
    // β = asin(v/V): β̇ = (V v̇ − v V̇) / (V² cos β), V cos β = sqrt(u² + w²).
    let beta_dot = (vt * vd - v * vtdot) / (vt * uw2.sqrt());
    (alpha_dot, beta_dot)
}

/// The state for flight at true airspeed `vt`, angle of attack `alpha`, sideslip `beta`,
/// Euler angles and body rates, at altitude `h` (no wind).
pub fn state_from_wind(
    vt: f64,
    alpha: f64,
    beta: f64,
    euler: [f64; 3],
    pqr: [f64; 3],
    h: f64,
) -> StateVec {
    let mut x = [0.0; N_STATES];
    x[idx::U] = vt * alpha.cos() * beta.cos();
    x[idx::V] = vt * beta.sin();
    x[idx::W] = vt * alpha.sin() * beta.cos();
    x[idx::P] = pqr[0];
    x[idx::Q] = pqr[1];
    x[idx::R] = pqr[2];
    x[idx::PHI] = euler[0];
    x[idx::THETA] = euler[1];
    x[idx::PSI] = euler[2];
    x[idx::H] = h;
    x
}

/// Flight-path angle γ (rad) of a state: climb angle of the velocity over the ground.
pub fn flight_path_angle(x: &StateVec, xdot: &StateVec) -> f64 {
    let vt = (x[idx::U].powi(2) + x[idx::V].powi(2) + x[idx::W].powi(2)).sqrt();
    (xdot[idx::H] / vt).clamp(-1.0, 1.0).asin()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn body() -> RigidBody {
        let i = Matrix3::new(1.0e6, 0.0, -5.0e4, 0.0, 3.0e6, 0.0, -5.0e4, 0.0, 3.8e6);
        RigidBody {
            mass: 6.0e4,
            inertia: i,
            inertia_inv: i.try_inverse().unwrap(),
        }
    }

    /// Free fall from rest at sea level: u̇ = −g sinθ, ẇ = g cosθ (Stevens & Lewis eq. 1.7-18 with F = 0).
    #[test]
    fn free_fall_is_gravity() {
        let mut x = [0.0; N_STATES];
        x[idx::THETA] = 0.3;
        let d = rigid_body(&body(), Gravity::Standard, &x, [0.0; 3], [0.0; 3]);
        assert_relative_eq!(
            d[idx::U],
            -atmosphere::G0 * 0.3f64.sin(),
            max_relative = 1e-14
        );
        assert_relative_eq!(
            d[idx::W],
            atmosphere::G0 * 0.3f64.cos(),
            max_relative = 1e-14
        );
    }

    /// Torque-free rotation conserves the angular momentum magnitude: ω̇·(Iω) ... checked as
    /// d/dt |Iω|² = 2 (Iω)·(I ω̇) = 2 (Iω)·(−ω × Iω) = 0 (Euler's equations).
    #[test]
    fn torque_free_conserves_momentum() {
        let b = body();
        let mut x = [0.0; N_STATES];
        x[idx::U] = 100.0;
        x[idx::P] = 0.3;
        x[idx::Q] = -0.2;
        x[idx::R] = 0.1;
        let d = rigid_body(&b, Gravity::Standard, &x, [0.0; 3], [0.0; 3]);
        let om = Vector3::new(0.3, -0.2, 0.1);
        let h = b.inertia * om;
        let hdot = b.inertia * Vector3::new(d[idx::P], d[idx::Q], d[idx::R]);
        assert!(h.dot(&hdot).abs() < 1e-9 * h.norm_squared());
    }

    /// α̇ and β̇ against a finite difference of α = atan(w/u), β = asin(v/V).
    #[test]
    fn alpha_beta_dot_match_finite_difference() {
        let uvw = [200.0, 5.0, 12.0];
        let dot = [0.3, -0.7, 1.1];
        let dt = 1e-6;
        let ab = |x: [f64; 3]| {
            let vt = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
            (x[2].atan2(x[0]), (x[1] / vt).asin())
        };
        let p: [f64; 3] = std::array::from_fn(|i| uvw[i] + dot[i] * dt);
        let m: [f64; 3] = std::array::from_fn(|i| uvw[i] - dot[i] * dt);
        let (a1, b1) = ab(p);
        let (a0, b0) = ab(m);
        let (ad, bd) = alpha_beta_dot(uvw, dot);
        assert_relative_eq!(ad, (a1 - a0) / (2.0 * dt), max_relative = 1e-6);
        assert_relative_eq!(bd, (b1 - b0) / (2.0 * dt), max_relative = 1e-6);
    }
}
