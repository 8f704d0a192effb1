//! Static stability at a trim point, from the nonlinear model (seed 004, equations 10 to 13):
//! dCm/dCL < 0 (with the static margin and the neutral point), Cm at CL = 0 > 0,
//! Cnβ > 0 and Clβ < 0. Coefficients are aerodynamic only, moments about the CG,
//! stability axes, controls fixed at their trim values.

use crate::eom::{self, Context, idx};
use crate::model::Evaluation;
use crate::trim::TrimPoint;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// One static check.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StaticCheck {
    /// Identifier (`dcm_dcl`, `cm_at_zero_lift`, `cn_beta`, `cl_beta`).
    pub id: Cow<'static, str>,
    /// What is required, in words.
    pub requirement: Cow<'static, str>,
    /// The value.
    pub value: f64,
    /// Its unit.
    pub unit: Cow<'static, str>,
    /// Whether the requirement holds.
    pub pass: bool,
    /// The seed-004 equation it implements.
    pub source: Cow<'static, str>,
}

/// Static stability results.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StaticStability {
    /// The checks.
    pub checks: Vec<StaticCheck>,
    /// Stick-fixed static margin, fraction of c̄ (= −dCm/dCL).
    pub static_margin: f64,
    /// Stick-fixed neutral point, structural x (aft), m.
    pub neutral_point_x: f64,
    /// CG, structural x (aft), m.
    pub cg_x: f64,
    /// Lift coefficient at the trim.
    pub cl_trim: f64,
    /// Drag coefficient at the trim.
    pub cd_trim: f64,
}

#[derive(Clone, Copy)]
struct Coeffs {
    cl: f64,
    cd: f64,
    cm: f64,
    cl_roll: f64,
    cn: f64,
}

/// Lift, drag and the stability-axis roll and yaw moments of a body-axis force `f` and
/// moment `mo` at angle of attack α (`sa`, `ca`: its sine and cosine).
fn stability_axes(f: [f64; 3], mo: [f64; 3], (sa, ca): (f64, f64)) -> [f64; 4] {
    [
        f[0] * sa - f[2] * ca,
        -f[0] * ca - f[2] * sa,
        mo[0] * ca + mo[2] * sa,
        -mo[0] * sa + mo[2] * ca,
    ]
}

/// The coefficients of lift, drag, pitching moment `pitch`, and the stability-axis roll
/// and yaw moments ([`stability_axes`]), at dynamic pressure `qbar`.
fn to_coeffs(ctx: &Context, qbar: f64, [lift, drag, l_s, n_s]: [f64; 4], pitch: f64) -> Coeffs {
    let m = &ctx.model.metrics();
    let qs = qbar * m.wing_area;
    Coeffs {
        cl: lift / qs,
        cd: drag / qs,
        cm: pitch / (qs * m.chord),
        cl_roll: l_s / (qs * m.wingspan),
        cn: n_s / (qs * m.wingspan),
    }
}

fn coeffs(ctx: &Context, ev: &Evaluation) -> Coeffs {
    let axes = stability_axes(ev.aero_force, ev.aero_moment, ev.alpha.sin_cos());
    to_coeffs(ctx, ev.qbar, axes, ev.aero_moment[1])
}

/// The derivatives of [`coeffs`] along a change of the state with the aerodynamic force
/// and moment changing by `dfm` (rows as [`eom::Jacobian::aero_dx`]) and the angle of
/// attack by `d_alpha` (1 along α, 0 along β), the dynamic pressure held (a change of α
/// or β at constant airspeed and altitude). The axes turn with α: d(lift, drag, l, n)/dα
/// at a fixed body-axis load is (−drag, lift, n, −l).
fn coeff_slopes(ctx: &Context, ev: &Evaluation, dfm: &[f64; 6], d_alpha: f64) -> Coeffs {
    let sc = ev.alpha.sin_cos();
    let [lift, drag, l_s, n_s] = stability_axes(ev.aero_force, ev.aero_moment, sc);
    let d = stability_axes([dfm[0], dfm[1], dfm[2]], [dfm[3], dfm[4], dfm[5]], sc);
    let turn = [-drag, lift, n_s, -l_s];
    let axes = std::array::from_fn(|i| d[i] + turn[i] * d_alpha);
    to_coeffs(ctx, ev.qbar, axes, dfm[4])
}

/// Evaluate the static checks at a converged trim, linearised as `lin` (when it was).
/// The slopes (dCm/dCL, the secant's first dCL/dα, Cnβ, Clβ) are exact in straight
/// flight, from the trim's own Jacobian ([`eom::Jacobian::aero_wind_slopes`]: no
/// evaluation of the model). Where a kink at the trim lies on the sideslip's direction
/// (most models' |β| in symmetric flight), Cnβ and Clβ are the limit of central
/// differences, from the one-sided derivatives the linearisation took
/// ([`crate::linearise::Linearisation::sideslip_aero_slopes`]). In a turn, without those,
/// or with `--jacobian fd`, they are central differences over ±1e-4 rad. Cm at CL = 0 is
/// found by a secant on α, evaluating the model.
pub fn static_stability(
    ctx: &Context,
    trim: &TrimPoint,
    lin: Option<&crate::linearise::Linearisation>,
) -> StaticStability {
    checks(ctx, trim, None, lin.and_then(|l| l.sideslip_aero_slopes))
}

/// [`static_stability`] with every slope by central differences over ±`h` rad, whatever
/// the trim's Jacobian (the exact slopes' cross-check, tests/jacobian.rs).
pub fn static_stability_fd(ctx: &Context, trim: &TrimPoint, h: f64) -> StaticStability {
    checks(ctx, trim, Some(h), None)
}

/// The secant for Cm at CL = 0 stops when the product of its last two lifts is below
/// this and takes Cm on the line through them at CL = 0, within ½·|Cm''|·this (Cm'' =
/// d²Cm/dCL², of order 1 and less: 5e-12 for |Cm''| = 1), instead of evaluating on to
/// |CL| < 1e-10, where Cm itself is within |dCm/dCL|·1e-10. The f16 at 20 000 ft,
/// Mach 0.7: lifts −9e-3, 3.5e-4, −5.6e-9 (the product 2e-12), stopping one evaluation
/// (a fixed point of four passes) earlier.
const CM_ZERO_PRODUCT: f64 = 1e-11;

fn checks(
    ctx: &Context,
    trim: &TrimPoint,
    fd_step: Option<f64>,
    sideslip: Option<[f64; 6]>,
) -> StaticStability {
    let mut ws = ctx.model.workspace();
    let x0 = trim.state;
    let c = &trim.controls;
    let vt = trim.vt;
    let (a0, b0) = (trim.evaluation.alpha, trim.evaluation.beta);
    let at = |ws: &mut crate::model::Workspace, alpha: f64, beta: f64| {
        let mut x = eom::state_from_wind(
            vt,
            alpha,
            beta,
            [x0[idx::PHI], x0[idx::THETA], 0.0],
            [0.0; 3],
            x0[idx::H],
        );
        x[idx::PSI] = 0.0;
        let (_, ev) = eom::derivative(ctx, ws, &x, c, 0.0, 0.0, [0.0; 3]);
        coeffs(ctx, &ev)
    };
    let h = fd_step.unwrap_or(1e-4);
    // at the trim itself (straight flight: no rates to take out) the trim's own evaluation
    let c0 = if trim.straight() {
        coeffs(ctx, &trim.evaluation)
    } else {
        at(&mut ws, a0, b0)
    };
    // the slopes: exact, from the trim's own Jacobian; else central differences over ±h
    let (da, db) = match fd_step {
        None => {
            let (da, db) = trim.exact_wind_slopes(ctx);
            (da, db.or(sideslip))
        }
        Some(_) => (None, None),
    };
    let (dcm_dcl, cl_alpha) = match da {
        Some(d) => {
            let k = coeff_slopes(ctx, &trim.evaluation, &d, 1.0);
            (k.cm / k.cl, k.cl)
        }
        None => {
            let cp = at(&mut ws, a0 + h, b0);
            let cm_ = at(&mut ws, a0 - h, b0);
            (
                (cp.cm - cm_.cm) / (cp.cl - cm_.cl),
                crate::fd::central(cp.cl, cm_.cl, h),
            )
        }
    };
    let (cn_beta, cl_beta) = match db {
        Some(d) => {
            let k = coeff_slopes(ctx, &trim.evaluation, &d, 0.0);
            (k.cn, k.cl_roll)
        }
        None => {
            let bp = at(&mut ws, a0, b0 + h);
            let bm = at(&mut ws, a0, b0 - h);
            (
                crate::fd::central(bp.cn, bm.cn, h),
                crate::fd::central(bp.cl_roll, bm.cl_roll, h),
            )
        }
    };
    // Cm at CL = 0: secant on alpha from the trim.
    let mut al = a0;
    let mut cl_a = cl_alpha;
    let mut cm_zero = f64::NAN;
    // the coefficients at the last evaluated alpha: the next pass starts where this one
    // ended unless the clamp moved it (the evaluation is a function of alpha, so reusing
    // it gives the same numbers without evaluating the model again)
    let mut last: (f64, Coeffs) = (a0, c0);
    for _ in 0..30 {
        let k = if last.0.to_bits() == al.to_bits() {
            last.1
        } else {
            at(&mut ws, al, b0)
        };
        if k.cl.abs() < 1e-10 {
            cm_zero = k.cm;
            break;
        }
        if cl_a.abs() < 1e-9 {
            break;
        }
        let next = al - k.cl / cl_a;
        let kn = at(&mut ws, next, b0);
        last = (next, kn);
        if (kn.cl - k.cl).abs() > 1e-14 {
            cl_a = (kn.cl - k.cl) / (next - al);
        }
        al = next.clamp(-0.6, 0.6);
        cm_zero = kn.cm;
        if kn.cl.abs() < 1e-10 {
            break;
        }
        // close enough to extrapolate: Cm at CL = 0 on the line through the last two
        // points, off by ½·Cm''·CL₁·CL₂ (Cm'' = d²Cm/dCL²)
        if (kn.cl * k.cl).abs() < CM_ZERO_PRODUCT && (kn.cl - k.cl).abs() > 0.0 {
            cm_zero = kn.cm - kn.cl * (kn.cm - k.cm) / (kn.cl - k.cl);
            break;
        }
    }
    let sm = -dcm_dcl;
    let cg_x = ctx.model.mass().cg[0];
    let checks = vec![
        StaticCheck {
            id: "dcm_dcl".into(),
            requirement: "dCm/dCL < 0 (longitudinal static stability)".into(),
            value: dcm_dcl,
            unit: "1".into(),
            pass: dcm_dcl < 0.0,
            source: "seed 004, eq. 10".into(),
        },
        StaticCheck {
            id: "cm_at_zero_lift".into(),
            requirement: "Cm at CL = 0 > 0 (trimmable at positive lift)".into(),
            value: cm_zero,
            unit: "1".into(),
            pass: cm_zero > 0.0,
            source: "seed 004, eq. 11".into(),
        },
        StaticCheck {
            id: "cn_beta".into(),
            requirement: "Cn_beta > 0 (directional static stability)".into(),
            value: cn_beta,
            unit: "1/rad".into(),
            pass: cn_beta > 0.0,
            source: "seed 004, eq. 12".into(),
        },
        StaticCheck {
            id: "cl_beta".into(),
            requirement: "Cl_beta < 0 (lateral static stability, dihedral effect)".into(),
            value: cl_beta,
            unit: "1/rad".into(),
            pass: cl_beta < 0.0,
            source: "seed 004, eq. 13".into(),
        },
    ];
    StaticStability {
        checks,
        static_margin: sm,
        neutral_point_x: cg_x + sm * ctx.model.metrics().chord,
        cg_x,
        cl_trim: c0.cl,
        cd_trim: c0.cd,
    }
}
