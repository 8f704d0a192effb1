//! Numerical linearisation about a trim point: A, B, C, D with names and units.
//!
//! Central differences with a step per variable scaled to its size; each
//! Jacobian is taken at two steps (h and 2h) and combined by Richardson
//! extrapolation (the four-point stencil), and the difference between the two is
//! reported as an error estimate. The α̇ and β̇ terms of the model make the
//! equations implicit; they are solved exactly in the form E·δẋ = A·δx + B·δu,
//! then A := E⁻¹A, B := E⁻¹B.

use crate::eom::{self, Context, FcsDynamics, JacobianMethod, N_STATES, StateVec, idx};
use crate::fd;
use crate::model::{Controls, Workspace};
use crate::trim::TrimPoint;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use std::borrow::Cow;

/// A signal's name or unit: a string, borrowed for the built-in states, inputs and
/// outputs (a linearisation names ~80 signals; owning them cost more heap work than
/// its algebra) and owned for an FCS state's. Reads as a `str` (`Deref`, `as_str`,
/// `==` with string types, `Display`); serialises as a string.
#[derive(Clone, PartialEq, Eq, Hash, Serialize)]
#[serde(transparent)]
pub struct Label(Cow<'static, str>);

impl Label {
    /// The text.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl std::ops::Deref for Label {
    type Target = str;
    fn deref(&self) -> &str {
        &self.0
    }
}

impl std::fmt::Debug for Label {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self.as_str(), f)
    }
}

impl std::fmt::Display for Label {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl From<&'static str> for Label {
    fn from(s: &'static str) -> Label {
        Label(Cow::Borrowed(s))
    }
}

impl From<String> for Label {
    fn from(s: String) -> Label {
        Label(Cow::Owned(s))
    }
}

impl PartialEq<str> for Label {
    fn eq(&self, o: &str) -> bool {
        self.as_str() == o
    }
}

impl PartialEq<&str> for Label {
    fn eq(&self, o: &&str) -> bool {
        self.as_str() == *o
    }
}

impl PartialEq<String> for Label {
    fn eq(&self, o: &String) -> bool {
        self.as_str() == o.as_str()
    }
}

/// A named signal with its unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Signal {
    /// Name.
    pub name: Label,
    /// Unit.
    pub unit: Label,
}

fn sig(name: &'static str, unit: &'static str) -> Signal {
    Signal {
        name: name.into(),
        unit: unit.into(),
    }
}

/// Inputs of the full linear model, in order.
pub const INPUTS: [(&str, &str); 7] = [
    ("elevator_cmd", "norm"),
    ("aileron_cmd", "norm"),
    ("rudder_cmd", "norm"),
    ("throttle_cmd", "norm"),
    ("u_gust", "m/s"),
    ("v_gust", "m/s"),
    ("w_gust", "m/s"),
];

/// The largest zero-order-hold step [`StateSpace::try_discretise`] accepts, s: well
/// beyond the longest period of interest (a phugoid of ~100 s) and small enough that
/// `exp(A·dt)` stays finite for the modes of an aircraft.
pub const MAX_DT_S: f64 = 100.0;
/// The most squarings the discretisation does (a scaling of 2⁻⁶⁴).
pub const MAX_SQUARINGS: i32 = 64;

/// A continuous-time state-space model ẋ = A x + B u, y = C x + D u, every matrix
/// with its state, input and output names and units. Matrices are row-major.
#[derive(Debug, Clone, Serialize)]
pub struct StateSpace {
    /// Which form this is (`full_body`, `longitudinal_body`, `longitudinal_stability`, ...).
    pub form: String,
    /// States.
    pub states: Vec<Signal>,
    /// Inputs.
    pub inputs: Vec<Signal>,
    /// Outputs.
    pub outputs: Vec<Signal>,
    /// A, rows = states.
    #[serde(serialize_with = "ser_mat")]
    pub a: DMatrix<f64>,
    /// B.
    #[serde(serialize_with = "ser_mat")]
    pub b: DMatrix<f64>,
    /// C.
    #[serde(serialize_with = "ser_mat")]
    pub c: DMatrix<f64>,
    /// D.
    #[serde(serialize_with = "ser_mat")]
    pub d: DMatrix<f64>,
    /// Error estimate of each A element (|J_h − J_2h|, same units as A).
    #[serde(serialize_with = "ser_mat")]
    pub a_error: DMatrix<f64>,
    /// Error estimate of each B element.
    #[serde(serialize_with = "ser_mat")]
    pub b_error: DMatrix<f64>,
}

/// Serialise a matrix as an array of rows.
pub fn ser_mat<S: serde::Serializer>(m: &DMatrix<f64>, s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(m.nrows()))?;
    for i in 0..m.nrows() {
        let row: Vec<f64> = (0..m.ncols()).map(|j| m[(i, j)]).collect();
        seq.serialize_element(&row)?;
    }
    seq.end()
}

impl StateSpace {
    /// Index of a state by name.
    pub fn state_index(&self, name: &str) -> Option<usize> {
        self.states.iter().position(|s| s.name == name)
    }
    /// Zero-order-hold discretisation at step `dt` (s): `x[k+1] = Φ x[k] + Γ u[k]`.
    /// [`StateSpace::discretise`] with the step checked: positive, at most
    /// [`MAX_DT_S`], and every entry of the result finite; an error names `--dt`.
    pub fn try_discretise(&self, dt: f64) -> crate::Result<StateSpace> {
        if !(dt.is_finite() && dt > 0.0 && dt <= MAX_DT_S) {
            return Err(crate::Error::Invalid(format!(
                "--dt {dt}: the step must be positive and at most {MAX_DT_S} s"
            )));
        }
        let out = self.discretise(dt);
        if !(out.a.iter().chain(out.b.iter()).all(|v| v.is_finite())) {
            return Err(crate::Error::Invalid(format!(
                "--dt {dt}: the discrete matrices overflow at this step (an unstable mode grows beyond f64); use a smaller step"
            )));
        }
        Ok(out)
    }
    pub fn discretise(&self, dt: f64) -> StateSpace {
        let n = self.a.nrows();
        let m = self.b.ncols();
        // exp([[A, B], [0, 0]] dt) by scaling and squaring of a Taylor series.
        let mut big = DMatrix::zeros(n + m, n + m);
        big.view_mut((0, 0), (n, n)).copy_from(&(&self.a * dt));
        big.view_mut((0, n), (n, m)).copy_from(&(&self.b * dt));
        let norm = big.amax() * (n + m) as f64;
        // The number of squarings comes from the input: bounded, so a huge step
        // cannot loop for ever (1e307 s gave i32::MAX squarings). Beyond the bound the
        // result overflows; `try_discretise` reports that.
        let s = if norm > 0.5 {
            ((norm / 0.5).log2().ceil()).min(MAX_SQUARINGS as f64) as i32
        } else {
            0
        };
        let scaled = &big / 2f64.powi(s);
        let mut term = DMatrix::identity(n + m, n + m);
        let mut sum = DMatrix::identity(n + m, n + m);
        for k in 1..20 {
            term = &term * &scaled / k as f64;
            sum += &term;
        }
        for _ in 0..s {
            sum = &sum * &sum;
        }
        let mut out = self.clone();
        out.form = format!("{}_discrete_dt{dt}", self.form);
        out.a = sum.view((0, 0), (n, n)).into_owned();
        out.b = sum.view((0, n), (n, m)).into_owned();
        out
    }
}

/// The linearisation of one trim point in several forms.
#[derive(Debug, Clone, Serialize)]
pub struct Linearisation {
    /// Full body-axis model: states u v w p q r φ θ ψ h.
    pub full: StateSpace,
    /// Longitudinal, body axes: u w q θ.
    pub longitudinal_body: StateSpace,
    /// Longitudinal, stability/wind axes: V α q θ.
    pub longitudinal: StateSpace,
    /// Lateral-directional, body axes: v p r φ.
    pub lateral_body: StateSpace,
    /// Lateral-directional, stability axes: β p_s r_s φ.
    pub lateral: StateSpace,
    /// The E matrix of the implicit form (full states), before inversion.
    #[serde(serialize_with = "ser_mat")]
    pub e: DMatrix<f64>,
    /// Largest relative error estimate over A's significant elements.
    pub max_relative_error: f64,
    /// n/α at the trim, g per rad: q̄·S·C_Lα/W, the lift-curve slope taken from the
    /// nonlinear model at constant speed with the controls fixed (MIL-F-8785C §3.2.2.1.1's
    /// "steady-state normal acceleration change per unit change in angle of attack").
    pub n_alpha_g_per_rad: f64,
    /// Model evaluations the matrices are built from (a dual-number evaluation counts
    /// one; the trim's last one counts when the linearisation reuses it).
    pub evaluations: usize,
    /// The derivatives of the aerodynamic body force (0-2, N/rad) and moment about the CG
    /// (3-5, N·m/rad) with respect to the sideslip at constant airspeed, in straight
    /// flight at zero sideslip (|v|/V at most 1e-14) where the v lane met a kink (most
    /// models' |β|, or a sideslip table's breakpoint at 0):
    /// the half difference of the one-sided derivatives along ±v that the v column is
    /// taken from, the limit of central differences. The static checks' Cnβ and Clβ
    /// ([`crate::stability::static_stability`]); `None` elsewhere (the trim's exact
    /// Jacobian gives them, or they are differenced).
    #[serde(skip)]
    pub sideslip_aero_slopes: Option<[f64; 6]>,
}

/// Linearisation settings.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Step multiplier (1.0 = default steps).
    pub step_scale: f64,
    /// Solve the α̇/β̇ terms in implicit form (true, the default). False drops them
    /// (E = I): only for demonstrating what that costs.
    pub implicit: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            step_scale: 1.0,
            implicit: true,
        }
    }
}

/// Full-state indices kept in the analysis model (ψ and h included; x, y never).
pub const FULL: [usize; 10] = [
    idx::U,
    idx::V,
    idx::W,
    idx::P,
    idx::Q,
    idx::R,
    idx::PHI,
    idx::THETA,
    idx::PSI,
    idx::H,
];

struct Eval<'a> {
    ctx: &'a Context<'a>,
    ws: Workspace,
    n_throttle: Vec<usize>,
    /// The perturbed controls, reused (no allocation per evaluation).
    c: Controls,
    count: usize,
    /// The FCS states' rates of the last [`Eval::f_aug`].
    rates: Vec<f64>,
    /// ∂(aerodynamic force, moment)/∂v at the trim from one-sided derivatives, where the
    /// v column met a kink there ([`one_sided_columns`]).
    v_aero: Option<[f64; 6]>,
}

impl Eval<'_> {
    /// ẋ for perturbed state, inputs (7) and α̇, β̇.
    fn f(&mut self, x: &StateVec, c0: &Controls, du: &[f64; 7], ad: f64, bd: f64) -> StateVec {
        let c = &mut self.c;
        c.clone_from(c0);
        c.elevator += du[0];
        c.aileron += du[1];
        c.rudder += du[2];
        for &e in &self.n_throttle {
            c.throttle[e] += du[3];
        }
        self.count += 1;
        eom::derivative(self.ctx, &mut self.ws, x, c, ad, bd, [du[4], du[5], du[6]]).0
    }

    /// The augmented derivative (the [`FULL`] rows of ẋ, then the FCS states' rates) with
    /// the FCS states on at `z`.
    fn f_aug(
        &mut self,
        x: &StateVec,
        c0: &Controls,
        du: &[f64; 7],
        ad: f64,
        bd: f64,
        z: &[f64],
    ) -> DVector<f64> {
        self.ws.fcs_on = true;
        self.ws.fcs_states.clear();
        self.ws.fcs_states.extend_from_slice(z);
        let xd = self.f(x, c0, du, ad, bd);
        self.rates.resize(z.len(), 0.0);
        self.ctx.model.fcs_rates(&self.ws, &mut self.rates);
        self.ws.fcs_on = false;
        DVector::from_iterator(
            FULL.len() + z.len(),
            FULL.iter()
                .map(|&i| xd[i])
                .chain(self.rates.iter().copied()),
        )
    }
}

/// The raw Jacobian columns: A, its error estimate, B, its error estimate, the α̇ and β̇
/// columns of E, and the names of the FCS states after the [`FULL`] ones.
type Columns = (
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DVector<f64>,
    DVector<f64>,
    Vec<Signal>,
);

/// The largest |v|/V at which a trim counts as at zero sideslip for
/// [`Linearisation::sideslip_aero_slopes`]: the sideslip's direction is then the v lane's
/// to this relative size, below the slopes' rounding.
const SYMMETRIC_V: f64 = 1e-14;

/// Linearise about a converged trim point.
pub fn linearise(ctx: &Context, trim: &TrimPoint, opt: &Options) -> crate::Result<Linearisation> {
    if !trim.converged() {
        return Err(trim.failure());
    }
    let x0 = trim.state;
    let c0 = &trim.controls;
    let vt = trim.vt;
    let mut ev = Eval {
        ctx,
        ws: ctx.model.workspace(),
        n_throttle: (0..c0.throttle.len())
            .filter(|&e| c0.engine_running.get(e).copied().unwrap_or(true))
            .collect(),
        c: c0.clone(),
        count: 0,
        rates: Vec::new(),
        v_aero: None,
    };
    let s = opt.step_scale;
    // Steps: velocities 1e-5·V, rates 1e-5·(2V/b or 2V/c) rad/s, angles 1e-5 rad, altitude 0.1 m.
    let m = &ctx.model.metrics();
    let rate_lat = 2.0 * vt / m.wingspan.max(1e-3);
    let rate_lon = 2.0 * vt / m.chord.max(1e-3);
    let mut hx = [0.0; N_STATES];
    hx[idx::U] = 1e-5 * vt;
    hx[idx::V] = 1e-5 * vt;
    hx[idx::W] = 1e-5 * vt;
    hx[idx::P] = 1e-5 * rate_lat;
    hx[idx::Q] = 1e-5 * rate_lon;
    hx[idx::R] = 1e-5 * rate_lat;
    hx[idx::PHI] = 1e-5;
    hx[idx::THETA] = 1e-5;
    hx[idx::PSI] = 1e-5;
    hx[idx::XN] = 1.0;
    hx[idx::YE] = 1.0;
    hx[idx::H] = 0.1;
    let hu = [1e-5, 1e-5, 1e-5, 1e-5, 1e-5 * vt, 1e-5 * vt, 1e-5 * vt];

    let fcs = if ctx.fcs != FcsDynamics::Off && !ctx.model.fcs_states().is_empty() {
        fcs_columns(&mut ev, &x0, c0, &hx, &hu, s)
    } else {
        None
    };
    let (a_raw, a_err, b_raw, b_err, f_ad, f_bd, fcs_states) = match fcs {
        Some(c) => c,
        None => {
            // the trim ended with this very evaluation (same model, state and controls)
            let pre = trim.exact.as_ref().and_then(|j| j.model_at(ctx, &x0, c0));
            // and its acceleration fixed point there: the one-sided columns' evaluation
            // at the trim does not solve it again
            if let Some(seed) = trim
                .exact
                .as_ref()
                .and_then(|j| j.fixed_point_at(ctx, &x0, c0))
            {
                ev.ws.adopt_fixed_point(seed);
            }
            rigid_columns(&mut ev, &x0, c0, &hx, &hu, s, pre)
        }
    };
    let ns = FULL.len() + fcs_states.len();

    // α̇ = a·(u̇, v̇, ẇ), β̇ = b·(u̇, v̇, ẇ) at the trim (air-relative velocity = x0's, no wind).
    let uvw = [x0[idx::U], x0[idx::V], x0[idx::W]];
    let mut grad_a = DVector::zeros(ns);
    let mut grad_b = DVector::zeros(ns);
    for (j, pos) in [(0, 0), (1, 1), (2, 2)] {
        let mut d = [0.0; 3];
        d[j] = 1.0;
        let (a, b) = eom::alpha_beta_dot(uvw, d);
        grad_a[pos] = a;
        grad_b[pos] = b;
    }
    let e = if opt.implicit {
        DMatrix::identity(ns, ns) - &f_ad * grad_a.transpose() - &f_bd * grad_b.transpose()
    } else {
        DMatrix::identity(ns, ns)
    };
    // one solve for A, B and their error estimates side by side: the triangular solves
    // work column by column, so each column is what its own solve gives, bit for bit
    let lu = e.clone().lu();
    let nu = b_raw.ncols();
    let mut rhs = DMatrix::zeros(ns, 2 * (ns + nu));
    rhs.columns_mut(0, ns).copy_from(&a_raw);
    rhs.columns_mut(ns, nu).copy_from(&b_raw);
    rhs.columns_mut(ns + nu, ns).copy_from(&a_err);
    rhs.columns_mut(2 * ns + nu, nu).copy_from(&b_err);
    if !lu_solve(&lu, &mut rhs) {
        return Err(crate::Error::numerical(
            crate::error::NumericalKind::SingularMatrix,
            "the implicit-form matrix E is singular",
        ));
    }
    let a = rhs.columns(0, ns).into_owned();
    let b = rhs.columns(ns, nu).into_owned();
    let a_error = rhs.columns(ns + nu, ns).abs();
    let b_error = rhs.columns(2 * ns + nu, nu).abs();

    let scale = a.amax().max(1e-12);
    let mut max_rel: f64 = 0.0;
    for i in 0..ns {
        for j in 0..ns {
            if a[(i, j)].abs() > 1e-6 * scale {
                max_rel = max_rel.max(a_error[(i, j)] / a[(i, j)].abs());
            }
        }
    }

    let states: Vec<Signal> = FULL
        .iter()
        .map(|&i| sig(eom::STATES[i].0, eom::STATES[i].1))
        .chain(fcs_states)
        .collect();
    let inputs: Vec<Signal> = INPUTS.iter().map(|&(n, u)| sig(n, u)).collect();
    let g = ctx.gravity.effective(x0[idx::H], vt * trim.gamma.cos());
    // Outputs: the states, then V, alpha, beta, n_z.
    let (c, d, outputs) = outputs_full(&a, &b, &x0, vt, g, &states);
    let full = StateSpace {
        form: "full_body".into(),
        states,
        inputs,
        outputs,
        a,
        b,
        c,
        d,
        a_error,
        b_error,
    };
    let n_alpha = n_alpha(ctx, &mut ev.ws, trim, g);
    // at v = 0, ∂(u, v, w)/∂β = (0, V, 0) at constant airspeed and α; a symmetric trim
    // ends with v at rounding level (the f16's 1e-17 m/s), where the direction's u and w
    // components, v/V of its v component, are below the slopes' own rounding
    let sideslip_aero_slopes = ev
        .v_aero
        .filter(|_| trim.straight() && x0[idx::V].abs() <= SYMMETRIC_V * vt)
        .map(|d| d.map(|v| v * vt));
    let (lon_b, lon_s) = longitudinal_forms(&full, &x0, vt);
    let (lat_b, lat_s) = lateral_forms(&full, &x0, vt);
    Ok(Linearisation {
        full,
        longitudinal_body: lon_b,
        longitudinal: lon_s,
        lateral_body: lat_b,
        lateral: lat_s,
        e,
        max_relative_error: max_rel,
        n_alpha_g_per_rad: n_alpha,
        evaluations: ev.count,
        sideslip_aero_slopes,
    })
}

/// `lu.solve_mut(rhs)` by the same operations in the same order as nalgebra's: the row
/// permutation, then per column the unit-lower forward and the upper back substitution,
/// each update `y += (−c)·x` (nalgebra's axpy computes `a·x·1 + 1·y`, the same
/// number). Bit for bit nalgebra's result, on contiguous columns: its generic axpy over
/// matrix views cost as much as the rest of the linearisation's algebra.
#[allow(clippy::float_cmp)] // nalgebra's test for a singular factor is exact zero
fn lu_solve(lu: &nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>, rhs: &mut DMatrix<f64>) -> bool {
    let n = rhs.nrows();
    if n == 0 {
        return true;
    }
    lu.p().permute_rows(rhs);
    let (l, u) = (lu.l(), lu.u());
    let (l, u) = (l.as_slice(), u.as_slice());
    // each column's operations in nalgebra's order; the columns taken in turn at each
    // step, so that their divisions (independent of one another) overlap where one
    // column's are a chain
    let data = rhs.as_mut_slice();
    for i in 0..n - 1 {
        let li = &l[i * n..(i + 1) * n];
        for b in data.chunks_exact_mut(n) {
            let coeff = b[i];
            for j in i + 1..n {
                b[j] += -coeff * li[j];
            }
        }
    }
    for i in (0..n).rev() {
        let diag = u[i * n + i];
        if diag == 0.0 {
            return false;
        }
        let ui = &u[i * n..i * n + i];
        for b in data.chunks_exact_mut(n) {
            let coeff = b[i] / diag;
            b[i] = coeff;
            for j in 0..i {
                b[j] += -coeff * ui[j];
            }
        }
    }
    true
}

/// The rigid-body columns with every FCS filter at steady state: the exact Jacobian
/// (the columns through a kink by the Richardson stencil) or finite differences. `pre`:
/// the model's exact Jacobian at `x0`, `c0` if the trim already evaluated it
/// ([`crate::trim::TrimPoint::exact`]); it is counted as an evaluation all the same.
fn rigid_columns(
    ev: &mut Eval,
    x0: &StateVec,
    c0: &Controls,
    hx: &[f64; N_STATES],
    hu: &[f64; 7],
    s: f64,
    pre: Option<&eom::Jacobian>,
) -> Columns {
    let ctx = ev.ctx;
    let exact = if ctx.jacobian == JacobianMethod::Exact {
        match pre {
            Some(j) => Some(j.clone()),
            None => eom::jacobian(ctx, &mut ev.ws, x0, c0),
        }
    } else {
        None
    };
    let (a, ae, b, be, fa, fb) = match exact {
        Some(j) => {
            ev.count += 1;
            let (mut a, mut ae, mut b, mut be, mut fa, mut fb) = exact_columns(&j);
            if j.kinked != 0 {
                // the columns through a kink at the point from one-sided derivatives
                // (`one_sided_columns`), one through a jump by the Richardson stencil; a
                // gust column whose velocity's state column is taken too follows from it
                // (`gust_from_state`) without evaluations of its own
                let cols = kinked_columns(j.kinked);
                let mut sided = one_sided_columns(ev, x0, c0, &cols);
                let mut f0 = None;
                for (i, &(kind, k, col)) in cols.iter().enumerate() {
                    if kind == 1 && k >= 4 {
                        // a gust column: `kinked_columns` lists it with its velocity's
                        // state column, from which it follows below
                        continue;
                    }
                    let (c, e) = match sided[i].take() {
                        Some(c) => {
                            let e = c.abs() * EXACT_ROUNDING;
                            (c, e)
                        }
                        None => {
                            let f0 = *f0.get_or_insert_with(|| ev.f(x0, c0, &[0.0; 7], 0.0, 0.0));
                            let h = match kind {
                                0 => hx[k] * s,
                                1 => hu[k] * s,
                                _ => 1e-4 * s,
                            };
                            fd_column(ev, x0, c0, &f0, kind, k, h)
                        }
                    };
                    match kind {
                        0 => {
                            a.set_column(col, &c);
                            ae.set_column(col, &e);
                        }
                        1 => {
                            b.set_column(col, &c);
                            be.set_column(col, &e);
                        }
                        2 => fa = c,
                        _ => fb = c,
                    }
                }
                for &(kind, k, col) in &cols {
                    if kind == 0 && (idx::U..=idx::W).contains(&k) {
                        let i = k - idx::U;
                        let (c, e) = gust_from_state(
                            &j,
                            i,
                            &a.column(col).into_owned(),
                            &ae.column(col).into_owned(),
                        );
                        b.set_column(4 + i, &c);
                        be.set_column(4 + i, &e);
                    }
                }
            }
            (a, ae, b, be, fa, fb)
        }
        None => finite_difference_columns(ev, x0, c0, hx, hu, s),
    };
    (a, ae, b, be, fa, fb, Vec::new())
}

/// The step of an FCS state's finite difference: 1e-6 of its steady value, at least
/// 1e-6 of its unit (the filters are linear in their states; what follows them is
/// smooth at this scale).
const FCS_STEP: f64 = 1e-6;

/// The columns of the model augmented with the FCS filter states (the [`FULL`] rows and
/// columns, then one per kept state), or `None` when [`FcsDynamics::Auto`] keeps no
/// filter (the caller then takes [`rigid_columns`], the steady-state model). The
/// states' trim values are their steady ones at the trim (the trim is unchanged); the
/// augmented Jacobian comes from [`eom::jacobian_fcs`] (a column through a kink, and
/// every column with [`JacobianMethod::FiniteDifference`], by the Richardson stencil).
/// With `Auto` the states that are not on a loop through the aircraft are then left out
/// (exactly: what they do not reach, or what does not drive them, stays at steady state).
fn fcs_columns(
    ev: &mut Eval,
    x0: &StateVec,
    c0: &Controls,
    hx: &[f64; N_STATES],
    hu: &[f64; 7],
    s: f64,
) -> Option<Columns> {
    let ctx = ev.ctx;
    let info = ctx.model.fcs_states();
    let nf = info.len();
    let nr = FULL.len();
    let n = nr + nf;
    // the states' steady values at the trim
    let diag = ev.ws.diagnostics;
    ev.ws.diagnostics = true;
    let steady = ev.f(x0, c0, &[0.0; 7], 0.0, 0.0);
    let mut z0 = vec![0.0; nf];
    ctx.model.fcs_steady(&ev.ws, &mut z0);
    ev.ws.diagnostics = diag;
    let hz: Vec<f64> = z0.iter().map(|z| FCS_STEP * z.abs().max(1.0) * s).collect();
    if ctx.fcs == FcsDynamics::Auto {
        // the cheap question first (a disengaged autopilot's filters, the common case):
        // does any filter state reach the rigid-body derivatives at all? With every state
        // moved at once, an output a switch cuts off leaves them bit for bit the steady
        // state's (a lag's state-space output at its steady state is its DC output)
        let zp: Vec<f64> = z0.iter().zip(&hz).map(|(z, h)| z + h).collect();
        let moved = ev.f_aug(x0, c0, &[0.0; 7], 0.0, 0.0, &zp);
        if FULL
            .iter()
            .enumerate()
            .all(|(r, &i)| moved[r].to_bits() == steady[i].to_bits())
        {
            return None;
        }
    }
    let exact = if ctx.jacobian == JacobianMethod::Exact {
        eom::jacobian_fcs(ctx, &mut ev.ws, x0, c0, &z0)
    } else {
        None
    };
    let step = |kind: usize, k: usize| match kind {
        0 => hx[k] * s,
        1 => hu[k] * s,
        4 => hz[k],
        _ => 1e-4 * s,
    };
    let mut a = DMatrix::zeros(n, n);
    let mut ae = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, INPUTS.len());
    let mut be = DMatrix::zeros(n, INPUTS.len());
    let mut fa = DVector::zeros(n);
    let mut fb = DVector::zeros(n);
    // (kind, variable, column) of the columns to take by finite differences
    let mut fd: Vec<(usize, usize, usize)> = Vec::new();
    match exact {
        Some((j, fj)) => {
            ev.count += 1 + nf.div_ceil(crate::dual::LANES);
            let (ra, _, rb, _, rfa, rfb) = exact_columns(&j);
            a.view_mut((0, 0), (nr, nr)).copy_from(&ra);
            b.view_mut((0, 0), (nr, INPUTS.len())).copy_from(&rb);
            fa.rows_mut(0, nr).copy_from(&rfa);
            fb.rows_mut(0, nr).copy_from(&rfb);
            for i in 0..nf {
                for (c, &k) in FULL.iter().enumerate() {
                    a[(nr + i, c)] = fj.rate_dx[i][k];
                }
                for k in 0..4 {
                    b[(nr + i, k)] = fj.rate_du[i][k];
                }
                for k in 0..3 {
                    b[(nr + i, 4 + k)] = fj.rate_dgust[i][k];
                }
                fa[nr + i] = fj.rate_d_alpha_dot[i];
                fb[nr + i] = fj.rate_d_beta_dot[i];
                for k in 0..nf {
                    a[(nr + i, nr + k)] = fj.rate_dz[i][k];
                }
            }
            for k in 0..nf {
                for (r, &i) in FULL.iter().enumerate() {
                    a[(r, nr + k)] = fj.dx_dz[k][i];
                }
            }
            ae = a.abs() * EXACT_ROUNDING;
            be = b.abs() * EXACT_ROUNDING;
            fd.extend(kinked_columns(j.kinked));
            fd.extend(fj.kinked_z.iter().map(|&k| (4, k, nr + k)));
        }
        None => {
            fd.extend(FULL.iter().enumerate().map(|(c, &k)| (0, k, c)));
            fd.extend((0..INPUTS.len()).map(|k| (1, k, k)));
            fd.extend((0..nf).map(|k| (4, k, nr + k)));
            fd.push((2, 0, 0));
            fd.push((3, 0, 0));
        }
    }
    let f0 = if fd.is_empty() {
        DVector::zeros(0)
    } else {
        ev.f_aug(x0, c0, &[0.0; 7], 0.0, 0.0, &z0)
    };
    for (kind, k, col) in fd {
        let (c, e) = fd_column_fcs(ev, x0, c0, &z0, &f0, kind, k, step(kind, k));
        match kind {
            0 | 4 => {
                a.set_column(col, &c);
                ae.set_column(col, &e);
            }
            1 => {
                b.set_column(col, &c);
                be.set_column(col, &e);
            }
            2 => fa = c,
            _ => fb = c,
        }
    }
    let keep: Vec<usize> = match ctx.fcs {
        FcsDynamics::On => (0..nf).collect(),
        _ => on_a_loop(&a, &b, &fa, &fb, nr),
    };
    if keep.is_empty() {
        return None;
    }
    let rows: Vec<usize> = (0..nr).chain(keep.iter().map(|k| nr + k)).collect();
    let pick = |m: &DMatrix<f64>, cols: Option<&[usize]>| match cols {
        Some(c) => DMatrix::from_fn(rows.len(), c.len(), |i, j| m[(rows[i], c[j])]),
        None => DMatrix::from_fn(rows.len(), m.ncols(), |i, j| m[(rows[i], j)]),
    };
    let pickv = |v: &DVector<f64>| DVector::from_fn(rows.len(), |i, _| v[rows[i]]);
    let names = keep
        .iter()
        .map(|&k| Signal {
            name: info[k].name.clone().into(),
            unit: info[k].unit.clone().into(),
        })
        .collect();
    Some((
        pick(&a, Some(&rows)),
        pick(&ae, Some(&rows)),
        pick(&b, None),
        pick(&be, None),
        pickv(&fa),
        pickv(&fb),
        names,
    ))
}

/// The FCS states (indices from 0, the augmented model's rows and columns from `nr`) on a
/// loop through the aircraft ([`FcsDynamics::Auto`]): reaching the rigid-body rows (a
/// nonzero entry of A in their column, directly or through another such state) and
/// driven by the rigid-body states, the controls, α̇ or β̇ (directly or through another
/// such state). An entry is nonzero when it is not exactly 0: a filter whose output a
/// switch cuts off, or whose input is constant, has exact zeros there (the dual numbers
/// and the differences of bit-identical evaluations both give 0).
fn on_a_loop(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    fa: &DVector<f64>,
    fb: &DVector<f64>,
    nr: usize,
) -> Vec<usize> {
    let nf = a.nrows() - nr;
    let mut reach: Vec<bool> = (0..nf)
        .map(|k| (0..nr).any(|r| a[(r, nr + k)] != 0.0))
        .collect();
    let mut driven: Vec<bool> = (0..nf)
        .map(|k| {
            let i = nr + k;
            (0..nr).any(|c| a[(i, c)] != 0.0)
                || (0..b.ncols()).any(|c| b[(i, c)] != 0.0)
                || fa[i] != 0.0
                || fb[i] != 0.0
        })
        .collect();
    loop {
        let mut changed = false;
        for k in 0..nf {
            let couples = |i: usize, j: usize| i != j && a[(nr + i, nr + j)] != 0.0;
            if !reach[k] && (0..nf).any(|i| reach[i] && couples(i, k)) {
                reach[k] = true;
                changed = true;
            }
            if !driven[k] && (0..nf).any(|j| driven[j] && couples(k, j)) {
                driven[k] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    (0..nf).filter(|&k| reach[k] && driven[k]).collect()
}

/// One column of the FCS-augmented model by the Richardson stencil (kind 0: state k, 1:
/// input k, 2: α̇, 3: β̇, 4: FCS state k), with its error estimate.
#[allow(clippy::too_many_arguments)]
fn fd_column_fcs(
    ev: &mut Eval,
    x0: &StateVec,
    c0: &Controls,
    z0: &[f64],
    f0: &DVector<f64>,
    kind: usize,
    k: usize,
    h: f64,
) -> (DVector<f64>, DVector<f64>) {
    let mut z = z0.to_vec();
    let mut at = |d: f64| -> DVector<f64> {
        let mut x = *x0;
        let mut du = [0.0; 7];
        let (mut ad, mut bd) = (0.0, 0.0);
        z.copy_from_slice(z0);
        match kind {
            0 => x[k] += d,
            1 => du[k] += d,
            2 => ad = d,
            3 => bd = d,
            _ => z[k] += d,
        }
        ev.f_aug(&x, c0, &du, ad, bd, &z)
    };
    let (p1, m1, p2, m2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
    let n = f0.len();
    let mut rich = DVector::zeros(n);
    let mut err = DVector::zeros(n);
    for r in 0..n {
        let e = fd::richardson(f0[r], p1[r], m1[r], p2[r], m2[r], h);
        rich[r] = e.value;
        err[r] = e.error;
    }
    (rich, err)
}

/// A, B (with their Richardson error estimates) and the α̇, β̇ columns by finite
/// differences: the four-point stencil of `fd::richardson` per variable.
#[allow(clippy::type_complexity)]
fn finite_difference_columns(
    ev: &mut Eval,
    x0: &StateVec,
    c0: &Controls,
    hx: &[f64; N_STATES],
    hu: &[f64; 7],
    s: f64,
) -> (
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DVector<f64>,
    DVector<f64>,
) {
    let ns = FULL.len();
    let nu = INPUTS.len();
    let f0 = ev.f(x0, c0, &[0.0; 7], 0.0, 0.0);
    // Central differences at h and 2h, combined by Richardson extrapolation (the four-point
    // stencil, `fd::richardson`, which says what the error estimate is).
    let jac = |ev: &mut Eval, kind: usize, k: usize, h: f64| fd_column(ev, x0, c0, &f0, kind, k, h);

    let mut a_raw = DMatrix::zeros(ns, ns);
    let mut a_err = DMatrix::zeros(ns, ns);
    for (col, &k) in FULL.iter().enumerate() {
        let (j, e) = jac(ev, 0, k, hx[k] * s);
        a_raw.set_column(col, &j);
        a_err.set_column(col, &e);
    }
    let mut b_raw = DMatrix::zeros(ns, nu);
    let mut b_err = DMatrix::zeros(ns, nu);
    for (k, &h) in hu.iter().enumerate() {
        let (j, e) = jac(ev, 1, k, h * s);
        b_raw.set_column(k, &j);
        b_err.set_column(k, &e);
    }
    let (f_ad, _) = jac(ev, 2, 0, 1e-4 * s);
    let (f_bd, _) = jac(ev, 3, 0, 1e-4 * s);

    (a_raw, a_err, b_raw, b_err, f_ad, f_bd)
}

/// The columns of A (kind 0, state k), B (kind 1, input k) and the α̇ (2), β̇ (3) columns
/// of E that a kinked lane feeds: (kind, variable, column).
fn kinked_columns(mask: u32) -> Vec<(usize, usize, usize)> {
    use crate::dual::lane;
    let col = |k: usize| FULL.iter().position(|&i| i == k).unwrap_or(0);
    let mut v = Vec::new();
    let on = |l: usize| mask & (1 << l) != 0;
    if on(lane::H) {
        v.push((0, idx::H, col(idx::H)));
    }
    for i in 0..3 {
        if on(lane::UVW + i) {
            v.push((0, idx::U + i, col(idx::U + i)));
            v.push((1, 4 + i, 4 + i));
        }
        if on(lane::PQR + i) {
            v.push((0, idx::P + i, col(idx::P + i)));
        }
        if on(lane::EULER + i) {
            v.push((0, idx::PHI + i, col(idx::PHI + i)));
        }
    }
    for (i, l) in [lane::ELEVATOR, lane::AILERON, lane::RUDDER, lane::THROTTLE]
        .into_iter()
        .enumerate()
    {
        if on(l) {
            v.push((1, i, i));
        }
    }
    if on(lane::ALPHA_DOT) {
        v.push((2, 0, 0));
    }
    if on(lane::BETA_DOT) {
        v.push((3, 0, 0));
    }
    v
}

/// The columns of `cols` ([`kinked_columns`]) that one-sided derivatives give: a state's
/// (kind 0), a control's (1) and α̇'s, β̇'s (2, 3), each the half difference of the
/// derivatives along +e and −e ([`eom::one_sided_derivatives`]), the limit the Richardson stencil converges to
/// through any composition of kinks, without its truncation error (for the v column,
/// also the aerodynamic force's and moment's, kept in [`Eval::v_aero`]). `None` for a gust's
/// column (it follows from its velocity's), one through a jump, or when the model gives
/// no exact derivatives: those are differenced. One dual-number evaluation per eight
/// columns.
fn one_sided_columns(
    ev: &mut Eval,
    x0: &StateVec,
    c0: &Controls,
    cols: &[(usize, usize, usize)],
) -> Vec<Option<DVector<f64>>> {
    let mut out = vec![None; cols.len()];
    // every kind but the gust columns (those follow from their velocity's)
    let want: Vec<usize> = (0..cols.len())
        .filter(|&i| cols[i].0 != 1 || cols[i].1 < 4)
        .collect();
    for chunk in want.chunks(eom::MAX_DIRECTIONS / 2) {
        let mut dirs = Vec::with_capacity(2 * chunk.len());
        for &i in chunk {
            let (kind, k, _) = cols[i];
            for sign in [1.0, -1.0] {
                let mut d = eom::Direction {
                    dx: [0.0; N_STATES],
                    alpha_dot: 0.0,
                    beta_dot: 0.0,
                    du: [0.0; 4],
                };
                match kind {
                    0 => d.dx[k] = sign,
                    1 => d.du[k] = sign,
                    2 => d.alpha_dot = sign,
                    _ => d.beta_dot = sign,
                }
                dirs.push(d);
            }
        }
        ev.count += 1;
        let Some(der) = eom::one_sided_derivatives(ev.ctx, &mut ev.ws, x0, c0, &dirs) else {
            return out;
        };
        for (m, &i) in chunk.iter().enumerate() {
            if der.jumps & (0b11 << (2 * m)) != 0 {
                continue;
            }
            let (up, down) = (&der.xdot[2 * m], &der.xdot[2 * m + 1]);
            out[i] = Some(DVector::from_fn(FULL.len(), |r, _| {
                0.5 * (up[FULL[r]] - down[FULL[r]])
            }));
            if cols[i].0 == 0 && cols[i].1 == idx::V {
                let (up, down) = (&der.aero[2 * m], &der.aero[2 * m + 1]);
                ev.v_aero = Some(std::array::from_fn(|r| 0.5 * (up[r] - down[r])));
            }
        }
    }
    out
}

/// One column by the Richardson stencil (kind 0: state k, 1: input k, 2: α̇, 3: β̇), with
/// its error estimate.
fn fd_column(
    ev: &mut Eval,
    x0: &StateVec,
    c0: &Controls,
    f0: &StateVec,
    kind: usize,
    k: usize,
    h: f64,
) -> (DVector<f64>, DVector<f64>) {
    let mut at = |d: f64| -> StateVec {
        let mut x = *x0;
        let mut du = [0.0; 7];
        let (mut ad, mut bd) = (0.0, 0.0);
        match kind {
            0 => x[k] += d,
            1 => du[k] += d,
            2 => ad = d,
            _ => bd = d,
        }
        ev.f(&x, c0, &du, ad, bd)
    };
    let (p1, m1, p2, m2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
    let ns = FULL.len();
    let mut rich = DVector::zeros(ns);
    let mut err = DVector::zeros(ns);
    for (r, &i) in FULL.iter().enumerate() {
        let e = fd::richardson(f0[i], p1[i], m1[i], p2[i], m2[i], h);
        rich[r] = e.value;
        err[r] = e.error;
    }
    (rich, err)
}

/// The relative rounding bound reported as the error estimate of an exact Jacobian
/// element: a dual-number evaluation has no truncation error, and the rounding of its
/// few thousand operations stays below 64 ε of each derivative's size (the
/// finite-difference cross-check in `tests/jacobian.rs` finds agreement to 1e-12 of
/// max|A| where the Richardson stencil is exact, and within its estimate elsewhere).
pub const EXACT_ROUNDING: f64 = 64.0 * f64::EPSILON;

/// The gust column of body velocity component `i` (u, v, w) from that velocity's state
/// column `a_col` (and its error estimate `a_err`), taken by differences through a kink.
///
/// The model sees only the air-relative velocity, x − gust ([`eom::air_state`]), and the
/// rigid-body equations the inertial one, so ∂ẋ/∂gustᵢ = −(∂ẋ/∂xᵢ − kᵢ), where kᵢ is the
/// kinematic part of ∂ẋ/∂xᵢ (Coriolis terms, position and altitude rates: linear in the
/// velocity). kᵢ = ∂ẋ/∂xᵢ + ∂ẋ/∂gustᵢ of the exact Jacobian `j`, in which the
/// aerodynamic parts cancel, whatever they are at the kink. The same perturbation of the
/// air-relative velocity would give the direct difference to rounding: 4 evaluations
/// fewer per kinked velocity lane.
fn gust_from_state(
    j: &eom::Jacobian,
    i: usize,
    a_col: &DVector<f64>,
    a_err: &DVector<f64>,
) -> (DVector<f64>, DVector<f64>) {
    let n = a_col.len();
    // the kinematic rows (φ̇, θ̇, ψ̇, ḣ) see no force or moment: the air-relative velocity
    // does not reach them, and they are zero, as a direct difference gives them, not the
    // rounding the subtraction leaves
    let reached = |r: usize| FULL[r] < idx::PHI;
    let col = DVector::from_fn(n, |r, _| {
        let q = FULL[r];
        let kin = j.dx[q][idx::U + i] + j.dgust[q][i];
        if reached(r) { -(a_col[r] - kin) } else { 0.0 }
    });
    let err = DVector::from_fn(n, |r, _| if reached(r) { a_err[r] } else { 0.0 });
    (col, err)
}

/// A, B and the α̇, β̇ columns from the exact Jacobian, with the rounding bound
/// [`EXACT_ROUNDING`]·|element| as the error estimate.
#[allow(clippy::type_complexity)]
fn exact_columns(
    j: &eom::Jacobian,
) -> (
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DVector<f64>,
    DVector<f64>,
) {
    let ns = FULL.len();
    let nu = INPUTS.len();
    let a = DMatrix::from_fn(ns, ns, |r, c| j.dx[FULL[r]][FULL[c]]);
    let b = DMatrix::from_fn(ns, nu, |r, c| {
        if c < 4 {
            j.du[FULL[r]][c]
        } else {
            j.dgust[FULL[r]][c - 4]
        }
    });
    let f_ad = DVector::from_fn(ns, |r, _| j.d_alpha_dot[FULL[r]]);
    let f_bd = DVector::from_fn(ns, |r, _| j.d_beta_dot[FULL[r]]);
    let a_err = a.abs() * EXACT_ROUNDING;
    let b_err = b.abs() * EXACT_ROUNDING;
    (a, a_err, b, b_err, f_ad, f_bd)
}

/// n/α (g/rad): the change of aerodynamic lift with α at constant speed, over the weight:
/// exact from the trim's Jacobian in straight flight ([`eom::Jacobian::aero_wind_slopes`]),
/// else (a turn, a kink on the u or w lane, `--jacobian fd`) by central differences.
fn n_alpha(ctx: &Context, ws: &mut Workspace, trim: &TrimPoint, g: f64) -> f64 {
    let x0 = trim.state;
    let (a0, b0) = (trim.evaluation.alpha, trim.evaluation.beta);
    // exact, from the trim's own Jacobian: L = Fx·sin α − Fz·cos α
    if let Some(da) = trim.exact_wind_slopes(ctx).0 {
        let (sa, ca) = a0.sin_cos();
        let f = trim.evaluation.aero_force;
        let dl = da[0] * sa - da[2] * ca + f[0] * ca + f[2] * sa;
        return dl / (ctx.body.mass * g);
    }
    let h = 1e-5;
    let lift = |ws: &mut Workspace, a: f64| {
        let x = eom::state_from_wind(
            trim.vt,
            a,
            b0,
            [x0[idx::PHI], x0[idx::THETA], x0[idx::PSI]],
            [0.0; 3],
            x0[idx::H],
        );
        let (_, e) = eom::derivative(ctx, ws, &x, &trim.controls, 0.0, 0.0, [0.0; 3]);
        let (sa, ca) = a.sin_cos();
        e.aero_force[0] * sa - e.aero_force[2] * ca
    };
    let dl = fd::central(lift(ws, a0 + h), lift(ws, a0 - h), h);
    dl / (ctx.body.mass * g)
}

fn outputs_full(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    x0: &StateVec,
    vt: f64,
    g: f64,
    states: &[Signal],
) -> (DMatrix<f64>, DMatrix<f64>, Vec<Signal>) {
    let ns = states.len();
    let nu = b.ncols();
    let mut outputs: Vec<Signal> = states.to_vec();
    outputs.push(sig("V", "m/s"));
    outputs.push(sig("alpha", "rad"));
    outputs.push(sig("beta", "rad"));
    outputs.push(sig("n_z", "g"));
    let ny = outputs.len();
    let mut c = DMatrix::zeros(ny, ns);
    let d = {
        let mut d = DMatrix::zeros(ny, nu);
        // n_z = (q u − p v + g cosφ cosθ − ẇ)/g  (from the z-force equation).
        for j in 0..nu {
            d[(ns + 3, j)] = -b[(2, j)] / g;
        }
        d
    };
    for i in 0..ns {
        c[(i, i)] = 1.0;
    }
    let (u, v, w) = (x0[idx::U], x0[idx::V], x0[idx::W]);
    c[(ns, 0)] = u / vt;
    c[(ns, 1)] = v / vt;
    c[(ns, 2)] = w / vt;
    let uw2 = u * u + w * w;
    c[(ns + 1, 0)] = -w / uw2;
    c[(ns + 1, 2)] = u / uw2;
    let cb = uw2.sqrt() / vt;
    c[(ns + 2, 0)] = -u * v / (vt.powi(3) * cb);
    c[(ns + 2, 1)] = (vt * vt - v * v) / (vt.powi(3) * cb);
    c[(ns + 2, 2)] = -w * v / (vt.powi(3) * cb);
    let (p, q) = (x0[idx::P], x0[idx::Q]);
    let (sphi, cphi) = x0[idx::PHI].sin_cos();
    let (sth, cth) = x0[idx::THETA].sin_cos();
    let mut row = vec![0.0; ns];
    row[0] = q;
    row[1] = -p;
    row[3] = -v;
    row[4] = u;
    row[6] = -g * sphi * cth;
    row[7] = -g * cphi * sth;
    for j in 0..ns {
        c[(ns + 3, j)] = (row[j] - a[(2, j)]) / g;
    }
    (c, d, outputs)
}

fn sub(full: &StateSpace, rows: &[usize], ins: &[usize], form: &str) -> StateSpace {
    let pick = |m: &DMatrix<f64>, r: &[usize], c: &[usize]| {
        DMatrix::from_fn(r.len(), c.len(), |i, j| m[(r[i], c[j])])
    };
    let n = rows.len();
    StateSpace {
        form: form.into(),
        states: rows.iter().map(|&i| full.states[i].clone()).collect(),
        inputs: ins.iter().map(|&i| full.inputs[i].clone()).collect(),
        outputs: rows.iter().map(|&i| full.states[i].clone()).collect(),
        a: pick(&full.a, rows, rows),
        b: pick(&full.b, rows, ins),
        c: DMatrix::identity(n, n),
        d: DMatrix::zeros(n, ins.len()),
        a_error: pick(&full.a_error, rows, rows),
        b_error: pick(&full.b_error, rows, ins),
    }
}

/// Transform a state-space model to new states z = T x (A' = T A T⁻¹, B' = T B).
fn transform(
    ss: &StateSpace,
    t: &DMatrix<f64>,
    names: &[(&'static str, &'static str)],
    form: &str,
) -> StateSpace {
    let ti = t
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::identity(t.nrows(), t.ncols()));
    let n = t.nrows();
    let states: Vec<Signal> = names.iter().map(|&(a, b)| sig(a, b)).collect();
    StateSpace {
        form: form.into(),
        states: states.clone(),
        inputs: ss.inputs.clone(),
        outputs: states,
        a: t * &ss.a * &ti,
        b: t * &ss.b,
        c: DMatrix::identity(n, n),
        d: DMatrix::zeros(n, ss.b.ncols()),
        a_error: (t.abs() * &ss.a_error * ti.abs()),
        b_error: t.abs() * &ss.b_error,
    }
}

fn longitudinal_forms(full: &StateSpace, x0: &StateVec, vt: f64) -> (StateSpace, StateSpace) {
    // full indices: u0 v1 w2 p3 q4 r5 phi6 theta7 psi8 h9; inputs: elevator 0, throttle 3, w_gust 6, u_gust 4
    let body = sub(full, &[0, 2, 4, 7], &[0, 3, 4, 6], "longitudinal_body");
    let (u, w) = (x0[idx::U], x0[idx::W]);
    let v2 = u * u + w * w;
    let vv = v2.sqrt();
    let _ = vt;
    let t = DMatrix::from_row_slice(
        4,
        4,
        &[
            u / vv,
            w / vv,
            0.0,
            0.0,
            -w / v2,
            u / v2,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
        ],
    );
    let stab = transform(
        &body,
        &t,
        &[
            ("V", "m/s"),
            ("alpha", "rad"),
            ("q", "rad/s"),
            ("theta", "rad"),
        ],
        "longitudinal_stability",
    );
    (body, stab)
}

fn lateral_forms(full: &StateSpace, x0: &StateVec, vt: f64) -> (StateSpace, StateSpace) {
    let body = sub(full, &[1, 3, 5, 6], &[1, 2, 5], "lateral_body");
    let alpha = x0[idx::W].atan2(x0[idx::U]);
    let (sa, ca) = alpha.sin_cos();
    let cb = (x0[idx::U].powi(2) + x0[idx::W].powi(2)).sqrt() / vt;
    let t = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.0 / (vt * cb),
            0.0,
            0.0,
            0.0,
            0.0,
            ca,
            sa,
            0.0,
            0.0,
            -sa,
            ca,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
        ],
    );
    let stab = transform(
        &body,
        &t,
        &[
            ("beta", "rad"),
            ("p_s", "rad/s"),
            ("r_s", "rad/s"),
            ("phi", "rad"),
        ],
        "lateral_stability",
    );
    (body, stab)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`lu_solve`] gives nalgebra's `LU::solve_mut`, bit for bit: a 12 × 12 matrix of
    /// the implicit form's shape (the identity with two dense rows, as E is) and a full
    /// one, with a right-hand side of 40 columns, entries from a fixed pseudo-random
    /// sequence.
    #[test]
    fn the_solve_is_nalgebras_bit_for_bit() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let n = 12;
        let mut shaped = DMatrix::identity(n, n);
        for j in 0..n {
            shaped[(1, j)] += 0.3 * next();
            shaped[(2, j)] += 0.3 * next();
        }
        let full = DMatrix::from_fn(n, n, |i, j| next() + if i == j { 4.0 } else { 0.0 });
        for m in [shaped, full] {
            let lu = m.lu();
            let rhs = DMatrix::from_fn(n, 40, |_, _| next());
            let mut ours = rhs.clone();
            assert!(lu_solve(&lu, &mut ours));
            let mut theirs = rhs.clone();
            assert!(lu.solve_mut(&mut theirs));
            for (a, b) in ours.iter().zip(theirs.iter()) {
                assert_eq!(a.to_bits(), b.to_bits());
            }
        }
    }
}
